"""The whole impedance controller of seed section 2.3 in one callback, for speed."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers._impedance_math import (
    CommandedAcceleration,
    DampedPseudoInverseVelocity,
    DesiredWrench,
    InteractionWrench,
    NextContactState,
    OneEuroStep,
)
from drakeloop.systems.sensors.tool_state_sensor import PoseVector


class CartesianImpedanceController(LeafSystem):
    """Force filter, payload compensator, force generator, force regulator with
    braking, acceleration integrator and damped pseudo-inverse, fused.

    .. pydrake_system::

        name: CartesianImpedanceController
        input_ports:
        - estimated_state
        - wrench
        - desired_pose
        - desired_velocity
        output_ports:
        - joint_velocity_command
        - cartesian_velocity_command
        - interaction_wrench
        - brake_factor

    The same arithmetic (`_impedance_math`) and the same sampling as the wired-up
    blocks (OneEuroFilter → PayloadCompensator → ForceGenerator → ForceRegulator →
    AccelerationIntegrator → CartesianToJointVelocity → ZeroOrderHold, see
    `diagrams.impedance_loop`), so both give the same trajectory to round-off; it
    computes the tool kinematics once per tick with pinocchio instead of once per
    block. Every `period` s it updates, from the values before the tick: the
    filter, the contact state [α, in_contact], ẋ_cmd, and the held joint command
    q̇_cmd = IK(ẋ_cmd, q) (a one-tick computational delay, as on the robot).

    Ports: `estimated_state` (2n,) [q; v]; `wrench` (6,) the raw sensor reading in
    the sensor frame; `desired_pose` (7,), `desired_velocity` (6,) in W;
    `joint_velocity_command` (n,) rad/s; `cartesian_velocity_command` (6,) ẋ_cmd;
    `interaction_wrench` (6,) ft_act at the tool centre point in W; `brake_factor`
    (1,) α.

    Args: as the blocks of the same names (units there), plus
        kinematics: `ArmKinematics` of the arm, tool frame = tool centre point.
        p_TS_T: (3,) m, sensor origin in the tool frame.
    Numeric parameters: "stiffness", "damping", "force_gain", "brake_gain",
    "switching" [release_factor, contact_on_force, contact_off_force,
    use_braking], "filter" [min_cutoff, beta, derivative_cutoff, bypass],
    "payload" [mass, p_SC_S, inertia_C_S], "ik_damping".
    """

    def __init__(self, kinematics: ArmKinematics, *, period, stiffness, damping,
                 force_gain, brake_gain, release_factor, contact_on_force,
                 contact_off_force, use_braking, min_cutoff, beta,
                 derivative_cutoff, bypass, p_TS_T, payload_mass=0.0,
                 p_SC_S=(0.0, 0.0, 0.0), inertia_C_S=(0.0, 0.0, 0.0),
                 ik_damping=0.01, velocity_limits=None,
                 gravity=(0.0, 0.0, -9.81)):
        super().__init__()
        self._kinematics = kinematics
        n = kinematics.num_joints
        self._n = n
        self._period = period
        self._p_TS_T = np.asarray(p_TS_T, dtype=float)
        self._gravity = np.asarray(gravity, dtype=float)
        self._velocity_limits = (kinematics.velocity_limits.copy()
                                 if velocity_limits is None
                                 else np.asarray(velocity_limits, dtype=float))

        def Parameter(value):
            return self.DeclareNumericParameter(
                BasicVector(np.asarray(value, dtype=float)))

        self._stiffness_index = Parameter(stiffness)
        self._damping_index = Parameter(damping)
        self._force_gain_index = Parameter(force_gain)
        self._brake_gain_index = Parameter(brake_gain)
        self._switching_index = Parameter([
            release_factor, contact_on_force, contact_off_force,
            float(use_braking)])
        self._filter_index = Parameter([
            min_cutoff, beta, derivative_cutoff, float(bypass)])
        self._payload_index = Parameter(
            np.concatenate([[payload_mass], p_SC_S, inertia_C_S]))
        self._ik_damping_index = Parameter([ik_damping])

        self._state_port = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._wrench_port = self.DeclareVectorInputPort("wrench", 6)
        self._desired_pose_port = self.DeclareVectorInputPort("desired_pose", 7)
        self._desired_velocity_port = self.DeclareVectorInputPort(
            "desired_velocity", 6)
        # State layout: x̂ (6), ẋ̂ (6), initialised (1), α (1), in_contact (1),
        # ẋ_cmd (6), q̇_cmd (n).
        self._slices = dict(
            x_hat=slice(0, 6), dx_hat=slice(6, 12), initialised=12, alpha=13,
            in_contact=14, twist=slice(15, 21), qdot=slice(21, 21 + n))
        self._state_index = self.DeclareDiscreteState(21 + n)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        state_ticket = {self.discrete_state_ticket(self._state_index)}
        self.DeclareVectorOutputPort(
            "joint_velocity_command", n,
            lambda c, o: o.SetFromVector(self._State(c)[self._slices["qdot"]]),
            prerequisites_of_calc=state_ticket)
        self.DeclareVectorOutputPort(
            "cartesian_velocity_command", 6,
            lambda c, o: o.SetFromVector(self._State(c)[self._slices["twist"]]),
            prerequisites_of_calc=state_ticket)
        self.DeclareVectorOutputPort(
            "interaction_wrench", 6,
            lambda c, o: o.SetFromVector(self._InteractionWrench(c)[0]))
        self.DeclareVectorOutputPort(
            "brake_factor", 1,
            lambda c, o: o.SetAtIndex(0, self._State(c)[self._slices["alpha"]]),
            prerequisites_of_calc=state_ticket)

    def SetGains(self, context, **gains):
        """Sets any of stiffness, damping, force_gain, brake_gain (6 each) and
        brake_release_factor in this controller's `context`."""
        vectors = dict(stiffness=self._stiffness_index, damping=self._damping_index,
                       force_gain=self._force_gain_index,
                       brake_gain=self._brake_gain_index)
        unknown = set(gains) - set(vectors) - {"brake_release_factor"}
        if unknown:
            raise ValueError(f"unknown gain(s) {sorted(unknown)}")
        for name, index in vectors.items():
            if name in gains:
                context.get_mutable_numeric_parameter(index).SetFromVector(gains[name])
        if "brake_release_factor" in gains:
            context.get_mutable_numeric_parameter(self._switching_index).SetAtIndex(
                0, float(gains["brake_release_factor"]))

    def _State(self, context):
        return context.get_discrete_state(self._state_index).value()

    def _Parameter(self, context, index):
        return context.get_numeric_parameter(index).value()

    def _InteractionWrench(self, context):
        """ft_act and the tool kinematics it was computed from."""
        x = self._state_port.Eval(context)
        tool, J = self._kinematics.ToolStateAndJacobian(
            x[:self._n], x[self._n:])
        raw = self._wrench_port.Eval(context)
        bypass = self._Parameter(context, self._filter_index)[3]
        filtered = raw if bypass > 0.5 else self._State(context)[
            self._slices["x_hat"]]
        wrench = InteractionWrench(
            filtered, tool.R_WF, tool.p_WF, tool.V_WF, np.zeros(6),
            self._p_TS_T, self._Parameter(context, self._payload_index),
            self._gravity)
        return wrench, tool, J, raw

    def _Update(self, context, discrete_state):
        s = self._slices
        state = self._State(context)
        wrench_actual, tool, J, raw = self._InteractionWrench(context)
        param = lambda index: self._Parameter(context, index)  # noqa: E731

        wrench_desired = DesiredWrench(
            PoseVector(tool.R_WF, tool.p_WF), tool.V_WF,
            self._desired_pose_port.Eval(context),
            self._desired_velocity_port.Eval(context),
            param(self._stiffness_index), param(self._damping_index))
        alpha = state[s["alpha"]]
        acceleration = CommandedAcceleration(
            alpha, param(self._brake_gain_index), param(self._force_gain_index),
            wrench_desired, wrench_actual, tool.V_WF)
        release, f_on, f_off, use_braking = param(self._switching_index)
        alpha_next, contact_next = NextContactState(
            alpha, state[s["in_contact"]], wrench_actual, use_braking, release,
            f_on, f_off)
        min_cutoff, beta, d_cutoff, _ = param(self._filter_index)
        if state[s["initialised"]] < 0.5:
            x_hat, dx_hat = raw, np.zeros(6)
        else:
            x_hat, dx_hat = OneEuroStep(
                raw, state[s["x_hat"]], state[s["dx_hat"]], self._period,
                min_cutoff, beta, d_cutoff)
        twist = state[s["twist"]]
        qdot = DampedPseudoInverseVelocity(
            J, twist, param(self._ik_damping_index)[0], self._velocity_limits)

        next_state = np.empty_like(state)
        next_state[s["x_hat"]] = x_hat
        next_state[s["dx_hat"]] = dx_hat
        next_state[s["initialised"]] = 1.0
        next_state[s["alpha"]] = alpha_next
        next_state[s["in_contact"]] = contact_next
        next_state[s["twist"]] = twist + acceleration * self._period
        next_state[s["qdot"]] = qdot
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(
            next_state)
