"""The residual insertion policy's interface in numbers, and its observation as
a system.

What the environment (`learning.insertion_env`) and the policy in a diagram
(`diagrams.insertion_loop.MakeInsertionLoop(policy=...)`) share, so that
neither imports the other. Every `CONTROL_PERIOD` the action a ∈ [−1, 1]³
moves the reference's correction c (m, in W) by a·`CORRECTION_SPEED`·period,
c held within ±`CORRECTION_LIMIT` per axis; in units of the limit,
r = c / `CORRECTION_LIMIT` follows r ← clip(r + `CORRECTION_INCREMENT`·a, −1, 1).
The observation (12,), each entry clipped to [−1, 1]: the tip's and the
reference's position about the believed hole's top (cm), the interaction
force (per 20 N), and r.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drakeloop.systems.arm_kinematics import ArmKinematics

CONTROL_PERIOD = 0.1  # s (10 Hz)
CORRECTION_SPEED = 0.005  # m/s per unit action
CORRECTION_LIMIT = 0.005  # m per axis
CORRECTION_INCREMENT = CORRECTION_SPEED * CONTROL_PERIOD / CORRECTION_LIMIT
FORCE_SCALE = 20.0  # N per unit observation
POSITION_SCALE = 100.0  # per m: cm


def Observe(tip, reference, force, correction, top) -> np.ndarray:
    """The policy's observation (12,) float32 from the tip's and the
    reference's position (m, W), the interaction force (N) and the correction
    (m), about the believed hole's top `top` (m, W)."""
    observation = np.concatenate([
        POSITION_SCALE * (np.asarray(tip) - top),
        POSITION_SCALE * (np.asarray(reference) - top),
        np.asarray(force) / FORCE_SCALE, np.asarray(correction) / CORRECTION_LIMIT])
    return np.clip(observation, -1.0, 1.0).astype(np.float32)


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
