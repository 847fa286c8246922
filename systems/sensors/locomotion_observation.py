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


def ObservationSize(num_joints: int, gait: bool = False) -> int:
    return 3 + 3 + 3 + 2 * num_joints + 2 * HISTORY * num_joints + 3 + (2 if gait else 0)


class LocomotionObservation(LeafSystem):
    """observation = [g_B (3): gravity's direction in the base frame;
    v_B (3, m/s) and 0.25·ω_B (3) of the base, in its frame; q − q_pose (n, rad);
    0.05·q̇ (n); the last three position errors q* − q (3n, rad, newest
    first); the last three actions (3n); the command (3: forward and lateral
    speed, m/s, yaw rate, rad/s); with a gait, its phase (2: sin, cos)].

    .. pydrake_system::

        name: LocomotionObservation
        input_ports:
        - state
        - action
        - command
        - offset
        - phase
        output_ports:
        - observation

    `offset` and `phase` exist with a gait (`systems.primitives.trot_gait`);
    the target is then q* = q_pose + scale·action + offset.

    The newest error and action are the present ones (the action input, the
    joints now); the two before them are samples taken every `period` at the
    instant the policy acts, before it acts. The action input is constant
    around those instants whichever way it is driven (an environment's fixed
    input, changed a plant step later, or `OnnxPolicy`'s output, changed at
    them), so both see the same observation.

    Args:
        plant: the robot's MultibodyPlant.
        base: its floating base body.
        joints: the n actuated joints, in the action's order.
        pose: q_pose (n, rad), the action's zero.
        action_scale: rad per unit of action (q* = q_pose + scale·action).
        period: s, the policy's.
        gait: whether the target has a gait's offset (inputs `offset`, `phase`).
    """

    def __init__(self, plant, base, joints, pose, action_scale: float, period: float,
                 gait: bool = False):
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
        self._gait = gait
        if gait:
            self._offset = self.DeclareVectorInputPort("offset", n)
            self._phase = self.DeclareVectorInputPort("phase", 2)
        # [errors (HISTORY − 1 earlier samples, newest first); actions (same)]
        self._history = self.DeclareDiscreteState(2 * (HISTORY - 1) * n)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Sample)
        self.DeclareVectorOutputPort("observation", ObservationSize(n, gait), self._Calc)

    def _Present(self, context):
        """(error q* − q, action) now."""
        action = self._action.Eval(context)
        target = self._pose + self._scale * action
        if self._gait:
            target = target + self._offset.Eval(context)
        return target - self._state.Eval(context)[self._q], action

    def _Sample(self, context, discrete_state):
        error, action = self._Present(context)
        old = context.get_discrete_state(self._history).value()
        n, m = self._n, (HISTORY - 1) * self._n
        errors, actions = old[:m], old[m:]
        discrete_state.get_mutable_vector(self._history).SetFromVector(np.concatenate([
            error, errors[:-n], action, actions[:-n]]))

    def _Calc(self, context, output: BasicVector):
        x = self._state.Eval(context)
        error, action = self._Present(context)
        history = context.get_discrete_state(self._history).value()
        m = (HISTORY - 1) * self._n
        w, *xyz = x[self._quaternion]
        norm = np.sqrt(w * w + np.dot(xyz, xyz))
        R = Quaternion(w / norm, *(np.asarray(xyz) / norm)).rotation()  # R_WB
        output.SetFromVector(np.concatenate([
            -R[2, :],  # gravity's direction (world −z) in the base frame
            R.T @ x[self._linear], ANGULAR_VELOCITY_SCALE * (R.T @ x[self._angular]),
            x[self._q] - self._pose, JOINT_VELOCITY_SCALE * x[self._v],
            error, history[:m], action, history[m:],
            self._command.Eval(context)] + ([self._phase.Eval(context)] if self._gait else [])))
