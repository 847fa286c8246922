"""A Cartesian movement primitive as a Drake source of a tool's desired pose,
with the ports of the impedance loop's motion generator."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.systems.primitives._transformation import FirstOrderHold
from drakeloop.systems.primitives.cartesian_dmp import CartesianDmp, OrientationStep
from drakeloop.systems.primitives.discrete_dmp import PhaseBasis, PhaseCenters


class CartesianDmpSource(LeafSystem):
    """Steps a `CartesianDmp` every `period` s and outputs the pose it describes.

    .. pydrake_system::

        name: CartesianDmpSource
        output_ports:
        - desired_pose
        - desired_velocity
        - phase

    `desired_pose` (7,) [p (m); q_wxyz] and `desired_velocity` (6,) [v (m/s);
    ω (rad/s)] in the world frame, as `MotionGenerator` gives them, so the
    primitive drives the impedance loop in its place. Discrete state [x; y (3);
    z (3); q (4); η (3)], updated as `CartesianDmp.Rollout` integrates at the
    same step: the position exactly for a target linear over a step, the
    orientation on the sphere. The goal (`SetGoal`) is a Context parameter and
    may change during the movement; τ is the primitive's.

    Args:
        dmp: the primitive; its start is where the source starts, at rest.
        period: s, the update step (the loop's controller period is a good one).
    """

    def __init__(self, dmp: CartesianDmp, period: float):
        super().__init__()
        self._dmp, self._period = dmp, float(period)
        linear = dmp.position
        g, tau = linear.gains, linear.duration
        self._tau, self._decay = tau, np.exp(-g.alpha_x * self._period / tau)
        self._hold = FirstOrderHold(g.alpha_z, g.beta_z, tau, self._period)
        self._angular_basis = PhaseCenters(dmp.weights.shape[1], dmp.gains.alpha_x,
                                           dmp.gains.overlap)
        self._goal_index = self.DeclareNumericParameter(
            BasicVector(np.concatenate([linear.goal, dmp.goal])))
        # the position starts with its demonstration's velocity, the rotation at rest
        initial = np.concatenate([[1.0], linear.start, linear.StartScaledVelocity(),
                                  dmp.start, np.zeros(3)])
        self._state = self.DeclareDiscreteState(initial)
        # the first step at t = period: over [k·period, (k+1)·period) the state
        # holds the motion at k·period (the rollout's sample k), as the motion
        # generator holds its trajectory's samples
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, self._period, self._Step)
        ticket = {self.discrete_state_ticket(self._state)}
        self.DeclareVectorOutputPort("desired_pose", 7, self._CalcPose, ticket)
        self.DeclareVectorOutputPort("desired_velocity", 6, self._CalcVelocity, ticket)
        self.DeclareVectorOutputPort(
            "phase", 1, lambda context, out: out.SetFromVector(
                self._Split(context)[0:1]), ticket)

    def SetGoal(self, context, position, orientation):
        """The goal: position (3,) m and a unit quaternion (4,) [w, x, y, z]."""
        context.get_mutable_numeric_parameter(self._goal_index).SetFromVector(
            np.concatenate([position, orientation]))

    def _Split(self, context):
        return context.get_discrete_state(self._state).value()

    def _Step(self, context, state):
        s = self._Split(context)
        x, y, z, q, eta = s[0], s[1:4], s[4:7], s[7:11], s[11:14]
        goal = context.get_numeric_parameter(self._goal_index).value()
        goal_position, goal_orientation = goal[:3], goal[3:]
        x_next = x * self._decay
        Phi, G0, G1 = self._hold
        linear = self._dmp.position
        yz = (Phi @ np.vstack([y, z])
              + np.outer(G0, linear.Target(x, goal=goal_position))
              + np.outer(G1, linear.Target(x_next, goal=goal_position)))
        dmp = self._dmp
        forcing = dmp.weights @ PhaseBasis(x, *self._angular_basis)
        q, eta = OrientationStep(q, eta, x, forcing, goal_orientation, dmp.start,
                                 dmp.gains, self._period, self._tau)
        state.get_mutable_vector(self._state).SetFromVector(
            np.concatenate([[x_next], yz[0], yz[1], q / np.linalg.norm(q), eta]))

    def _CalcPose(self, context, output):
        s = self._Split(context)
        q = s[7:11]
        output.SetFromVector(np.concatenate([s[1:4], q if q[0] >= 0 else -q]))

    def _CalcVelocity(self, context, output):
        s = self._Split(context)
        output.SetFromVector(np.concatenate([s[4:7], s[11:14]]) / self._tau)
