"""The pull of a crawler's tether: a force on the body, from the crawler towards
the anchor (crawler seed, section 5.3.1)."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.errors import InputError

MODES = ("constant", "impulse", "sinusoidal")


class TetherForce(LeafSystem):
    """f = m(t) · (p_anchor − p) / ‖p_anchor − p‖ on `body` at its origin, with

        constant:    m(t) = F
        impulse:     m(t) = F during the first control step of every
                     `impulse_every` steps (t in [k N h, k N h + h)), else 0
        sinusoidal:  m(t) = F · (1 + sin(2π t / T)) / 2   (a tether that
                     tightens and slackens, never pushes)

    .. pydrake_system::

        name: TetherForce
        input_ports:
        - body_poses
        output_ports:
        - spatial_forces

    `body_poses` is the plant's body-poses port; `spatial_forces` goes to its
    applied-spatial-force port. Parameters (Context): [F (N), anchor (3, m, in W),
    mode (0 constant, 1 impulse, 2 sinusoidal), T (s), N (control steps), h (s)].

    Args:
        plant: the MultibodyPlant (for its port types).
        body_index: the body the tether pulls (a BodyIndex).
        magnitude: F, N.
        anchor: (3,) m.
        mode: one of `MODES`.
        period: T, s (sinusoidal).
        impulse_every: N, control steps (impulse; 100 in the seed).
        control_period: h, s (impulse; 0.05 s at the seed's 20 Hz).
    """

    def __init__(self, plant, body_index, magnitude=10.0, anchor=(0.0, 0.0, 30.0),
                 mode="constant", period=5.0, impulse_every=100,
                 control_period=0.05):
        super().__init__()
        if mode not in MODES:
            raise InputError(f"tether mode '{mode}': use one of {MODES}")
        self._body_index = body_index
        self.DeclareNumericParameter(BasicVector(
            [magnitude, *anchor, MODES.index(mode), period, impulse_every,
             control_period]))
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", plant.get_body_poses_output_port().Allocate())
        self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._Calc)

    def Magnitude(self, context) -> float:
        F, _, _, _, mode, T, N, h = context.get_numeric_parameter(0).value()
        t = context.get_time()
        if mode == 0:
            return F
        if mode == 1:
            step = int(np.floor(t / h + 1e-9))
            return F if step % int(round(N)) == 0 else 0.0
        return F * (1.0 + np.sin(2 * np.pi * t / T)) / 2.0

    def Force(self, context, p_WB) -> np.ndarray:
        """(3,) N on the body whose origin is at `p_WB`."""
        anchor = context.get_numeric_parameter(0).value()[1:4]
        towards = anchor - np.asarray(p_WB)
        distance = np.linalg.norm(towards)
        if distance < 1e-9:
            return np.zeros(3)
        return self.Magnitude(context) * towards / distance

    def _Calc(self, context, output):
        p_WB = self._poses.Eval(context)[int(self._body_index)].translation()
        force = ExternallyAppliedSpatialForce()
        force.body_index = self._body_index
        force.p_BoBq_B = np.zeros(3)
        force.F_Bq_W = SpatialForce(np.zeros(3), self.Force(context, p_WB))
        output.set_value([force])
