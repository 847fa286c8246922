"""What a legged locomotion policy sees (Hwangbo et al. 2019, the ANYmal
actuator-net slides): the base's attitude and velocities, the joints, the
last joint position errors and actions, and the command."""

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.systems.framework import BasicVector, LeafSystem

HISTORY = 3  # the last three errors and actions
# Each group's scale, so that the network sees O(1) numbers (legged_gym's):
ANGULAR_VELOCITY_SCALE = 0.25  # per rad/s
JOINT_VELOCITY_SCALE = 0.05  # per rad/s


def ObservationSize(num_joints: int) -> int:
    return 3 + 3 + 3 + 2 * num_joints + 2 * HISTORY * num_joints + 3


class LocomotionObservation(LeafSystem):
    """observation = [g_B (3): gravity's direction in the base frame;
    v_B (3, m/s) and 0.25·ω_B (3) of the base, in its frame; q − q_pose (n, rad);
    0.05·q̇ (n); the last three position errors q* − q (3n, rad, newest
    first); the last three actions (3n); the command (3: forward and lateral
    speed, m/s, yaw rate, rad/s)].

    .. pydrake_system::

        name: LocomotionObservation
        input_ports:
        - state
        - action
        - command
        output_ports:
        - observation

    The history is sampled every `period` at mid-period (offset period/2), so
    that it holds the action in force whichever way the action is driven: a
    fixed input set at the period's start (an environment) or a policy
    updating at it (`OnnxPolicy`), which both see the same observation.

    Args:
        plant: the robot's MultibodyPlant.
        base: its floating base body.
        joints: the n actuated joints, in the action's order.
        pose: q_pose (n, rad), the action's zero.
        action_scale: rad per unit of action (q* = q_pose + scale·action).
        period: s, the policy's.
    """

    def __init__(self, plant, base, joints, pose, action_scale: float, period: float):
        super().__init__()
        n = self._n = len(joints)
        nq = plant.num_positions()
        self._q = np.array([j.position_start() for j in joints])
        self._v = nq + np.array([j.velocity_start() for j in joints])
        self._quaternion = base.floating_positions_start() + np.arange(4)
        self._angular = nq + base.floating_velocities_start_in_v() + np.arange(3)
        self._linear = self._angular + 3
        self._pose = np.asarray(pose, float)
        self._scale = float(action_scale)
        self._state = self.DeclareVectorInputPort("state", plant.num_multibody_states())
        self._action = self.DeclareVectorInputPort("action", n)
        self._command = self.DeclareVectorInputPort("command", 3)
        self._history = self.DeclareDiscreteState(2 * HISTORY * n)
        self.DeclarePeriodicDiscreteUpdateEvent(period, period / 2, self._Sample)
        self.DeclareVectorOutputPort("observation", ObservationSize(n), self._Calc,
                                     {self.input_port_ticket(self._state.get_index()),
                                      self.input_port_ticket(self._command.get_index()),
                                      self.xd_ticket()})

    def _Sample(self, context, discrete_state):
        x = self._state.Eval(context)
        action = self._action.Eval(context)
        error = self._pose + self._scale * action - x[self._q]
        old = context.get_discrete_state(self._history).value()
        n, h = self._n, HISTORY
        errors, actions = old[:h * n], old[h * n:]
        discrete_state.get_mutable_vector(self._history).SetFromVector(np.concatenate([
            error, errors[:-n], action, actions[:-n]]))

    def _Calc(self, context, output: BasicVector):
        x = self._state.Eval(context)
        w, *xyz = x[self._quaternion]
        norm = np.sqrt(w * w + np.dot(xyz, xyz))
        R = Quaternion(w / norm, *(np.asarray(xyz) / norm)).rotation()  # R_WB
        output.SetFromVector(np.concatenate([
            -R[2, :],  # gravity's direction (world −z) in the base frame
            R.T @ x[self._linear], ANGULAR_VELOCITY_SCALE * (R.T @ x[self._angular]),
            x[self._q] - self._pose, JOINT_VELOCITY_SCALE * x[self._v],
            context.get_discrete_state(self._history).value(),
            self._command.Eval(context)]))
