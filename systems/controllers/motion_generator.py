"""The motion generator: holds or moves the Cartesian reference at 10 Hz (seed 2.3.3)."""

import numpy as np
from pydrake.systems.framework import LeafSystem
from pydrake.trajectories import PiecewisePose

from drakeloop.systems.sensors.tool_state_sensor import PoseVector


class MotionGenerator(LeafSystem):
    """Samples a Cartesian trajectory every `period` s and holds it in between.

    .. pydrake_system::

        name: MotionGenerator
        output_ports:
        - desired_pose
        - desired_velocity

    `desired_pose` (7,) [p (m); q_wxyz] and `desired_velocity` (6,) [v; ω] in W,
    the trajectory's value and derivative at the last sample time (zero-order hold,
    as the seed's 10 Hz generator feeding a 500 Hz loop). Past its end the
    trajectory holds its last pose with zero velocity.

    Args:
        trajectory: a PiecewisePose (e.g. `PiecewisePose.MakeLinear`); one with a
            single pose repeated holds that pose.
        period: s, 0.1 for the seed's 10 Hz.
    """

    def __init__(self, trajectory: PiecewisePose, period: float = 0.1):
        super().__init__()
        self._trajectory = trajectory
        pose, velocity = self._Sample(0.0)
        # Two state groups, so that each output is a state output port, read
        # without a Python callback.
        self._pose_index = self.DeclareDiscreteState(pose)
        self._velocity_index = self.DeclareDiscreteState(velocity)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("desired_pose", self._pose_index)
        self.DeclareStateOutputPort("desired_velocity", self._velocity_index)

    def _Sample(self, t):
        X = self._trajectory.GetPose(t)
        if t >= self._trajectory.end_time():
            V = np.zeros(6)
        else:
            V6 = self._trajectory.GetVelocity(t)  # [ω; v]
            V = np.concatenate([V6[3:], V6[:3]])
        return PoseVector(X.rotation().matrix(), X.translation()), V

    def _Update(self, context, discrete_state):
        pose, velocity = self._Sample(context.get_time())
        discrete_state.get_mutable_vector(self._pose_index).SetFromVector(pose)
        discrete_state.get_mutable_vector(self._velocity_index).SetFromVector(
            velocity)
