"""Pose and twist of the tool centre point, from the arm's joint state."""

import numpy as np
import pinocchio as pin
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RotationMatrix
from pydrake.systems.framework import LeafSystem, ValueProducer

from drakeloop.systems.arm_kinematics import ArmKinematics


def PoseVector(R_WF, p_WF) -> np.ndarray:
    """(7,) [p (m); q_wxyz] from a rotation matrix and a position.

    Uses pinocchio's conversion: Drake's RotationMatrix validates its input and
    costs ~10× more per call, which shows at 500 Hz.
    """
    q = pin.Quaternion(R_WF)
    if q.w < 0:   # one sign for the same rotation: w ≥ 0, as Drake returns it
        return np.array([*p_WF, -q.w, -q.x, -q.y, -q.z])
    return np.array([*p_WF, q.w, q.x, q.y, q.z])


def RotationFromPose(pose) -> np.ndarray:
    """(3, 3) rotation of a (7,) pose vector."""
    return RotationMatrix(Quaternion(pose[3:] / np.linalg.norm(pose[3:]))).matrix()


class ToolStateSensor(LeafSystem):
    """Forward kinematics of the tool frame (pinocchio).

    .. pydrake_system::

        name: ToolStateSensor
        input_ports:
        - estimated_state
        output_ports:
        - pose
        - velocity

    `estimated_state` is (2n,) [q; v]; `pose` (7,) [p (m); q_wxyz] and `velocity`
    (6,) [v (m/s); ω (rad/s)] of the tool frame in the world.

    Args:
        kinematics: the arm's `ArmKinematics` (its tool frame is reported).
    """

    def __init__(self, kinematics: ArmKinematics):
        super().__init__()
        self._kinematics = kinematics
        n = kinematics.n
        self._n = n
        self._state_port = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._cache = self.DeclareCacheEntry(
            "tool_state",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros(13)),
                calc=self._CalcToolState),
            prerequisites_of_calc={self._state_port.ticket()})
        self.DeclareVectorOutputPort("pose", 7, self._CalcPose)
        self.DeclareVectorOutputPort("velocity", 6, self._CalcVelocity)

    def _CalcToolState(self, context, cache_value):
        x = self._state_port.Eval(context)
        s = self._kinematics.ToolState(x[:self._n], x[self._n:])
        cache_value.set_value(np.concatenate([PoseVector(s.R_WF, s.p_WF), s.V_WF]))

    def _CalcPose(self, context, output):
        output.SetFromVector(self._cache.Eval(context)[:7])

    def _CalcVelocity(self, context, output):
        output.SetFromVector(self._cache.Eval(context)[7:])
