"""The residual insertion policy's interface in numbers, and its observation as
a system.

What the environment (`learning.insertion.env`) and the policy in a diagram
(`diagrams.insertion.insertion_loop.MakeInsertionLoop(policy=...)`) share, so that
neither imports the other. Every `CONTROL_PERIOD` the action a ∈ [−1, 1]³
moves the reference's correction c (m, in W) by a·`CORRECTION_SPEED`·period,
c held within ±`CORRECTION_LIMIT` per axis; in units of the limit,
r = c / `CORRECTION_LIMIT` follows r ← clip(r + `CORRECTION_INCREMENT`·a, −1, 1).
The observation (12,), each entry clipped to [−1, 1]: the tip's and the
reference's position about the believed hole's top (cm), the interaction
force (per 20 N), and r.

With variable impedance (optional) the action has three more entries, which
move the exponent e ∈ [−1, 1]³ of the translational stiffness' factor:
e ← clip(e + `STIFFNESS_INCREMENT`·a, −1, 1), factor `STIFFNESS_RANGE`^e per
axis (`StiffnessScale`, the controller's `stiffness_scale`); e is appended to
the observation (15,).
"""

import math

import numpy as np
from pydrake.systems.framework import LeafSystem

from drakeloop.systems.arm_kinematics import ArmKinematics

CONTROL_PERIOD = 0.1  # s (10 Hz)
CORRECTION_SPEED = 0.005  # m/s per unit action
CORRECTION_LIMIT = 0.005  # m per axis
CORRECTION_INCREMENT = CORRECTION_SPEED * CONTROL_PERIOD / CORRECTION_LIMIT
FORCE_SCALE = 20.0  # N per unit observation
POSITION_SCALE = 100.0  # per m: cm
STIFFNESS_RANGE = 2.0  # the stiffness' factor lies in [1/range, range]
STIFFNESS_INCREMENT = 0.2  # e's largest change per period: its range in 1 s


def Observe(tip, reference, force, correction, top,
            stiffness_exponent=None) -> np.ndarray:
    """The policy's observation (12,) float32 from the tip's and the
    reference's position (m, W), the interaction force (N) and the correction
    (m), about the believed hole's top `top` (m, W); with variable impedance
    (15,), the stiffness' exponent e (3,) appended."""
    observation = np.concatenate([
        POSITION_SCALE * (np.asarray(tip) - top),
        POSITION_SCALE * (np.asarray(reference) - top),
        np.asarray(force) / FORCE_SCALE, np.asarray(correction) / CORRECTION_LIMIT,
        [] if stiffness_exponent is None else stiffness_exponent])
    return np.clip(observation, -1.0, 1.0).astype(np.float32)


def StiffnessScale(exponent, exp=np.exp) -> np.ndarray:
    """The controller's `stiffness_scale` (6,): `STIFFNESS_RANGE`^e on x, y
    and z from the exponent e (3,), 1 on the rotations. With
    `exp=pydrake.symbolic.exp`, of symbolic variables (a
    `SymbolicVectorSystem`'s output)."""
    log_range = math.log(STIFFNESS_RANGE)  # a float: times a Variable, symbolic
    return np.array([exp(log_range * e) for e in exponent] + [1.0] * 3)


class InsertionObservation(LeafSystem):
    """The first 9 entries of `Observe` (the correction's 3 are the policy's own
    state, `OnnxPolicy` with an increment): the tip from the arm's state by
    forward kinematics (pinocchio), computed when read.

    .. pydrake_system::

        name: InsertionObservation
        input_ports:
        - state
        - interaction_wrench
        - desired_pose
        output_ports:
        - observation

    Args:
        kinematics: the arm's `ArmKinematics` (its tool frame the peg's tip).
        top: (3,) m in W, the believed hole's top.
    """

    def __init__(self, kinematics: ArmKinematics, top):
        super().__init__()
        self._kinematics = kinematics
        self._top = np.asarray(top, float)
        n = kinematics.n
        self._state = self.DeclareVectorInputPort("state", 2 * n)
        self._wrench = self.DeclareVectorInputPort("interaction_wrench", 6)
        self._pose = self.DeclareVectorInputPort("desired_pose", 7)
        self.DeclareVectorOutputPort("observation", 9, self._CalcObservation)

    def _CalcObservation(self, context, output):
        n = self._kinematics.n
        x = self._state.Eval(context)
        tip = self._kinematics.ToolState(x[:n], x[n:]).p_WF
        output.SetFromVector(Observe(
            tip, self._pose.Eval(context)[:3], self._wrench.Eval(context)[:3],
            np.zeros(3), self._top)[:9])
