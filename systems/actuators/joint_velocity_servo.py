"""The cobot's own joint-velocity servo: what a UR-class velocity interface does
inside. The Python reference of `JointVelocityServoDiagram`, which the arm station
runs (the same numbers from Drake's primitives, tested equal)."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.systems.arm_kinematics import ArmKinematics


class JointVelocityServo(LeafSystem):
    """Velocity PI with torque limits and gravity feed-forward, per joint.

    .. pydrake_system::

        name: JointVelocityServo
        input_ports:
        - estimated_state
        - velocity_command
        output_ports:
        - desired_state
        - actuation

    The PI runs inside the plant as its implicit joint PD controllers, which stay
    stable at stiff gains where an explicit 1 kHz loop would not: with the
    reference position q_ref = ∫ q̇_cmd dt held in this system's state,

        τ = Kp (q_ref − q) + Kd (q̇_cmd − q̇) + g(q)
          = Kd e + Kp ∫ e dt + g(q),    e = q̇_cmd − q̇,

    a velocity PI with proportional gain Kd and integral gain Kp, clamped by the
    plant to the actuators' effort limits. `desired_state` (2n,) = [q_ref; q̇_cmd]
    goes to the plant's desired-state port, `actuation` (n,) N·m = g(q) (pinocchio,
    nominal model without payload, as the robot's controller knows it) to its
    actuation port. Anti-windup: q_ref is kept within `windup_limit` rad of q, so
    the integral never asks for more than the effort limit.

    Args:
        kinematics: the arm's `ArmKinematics`, for g(q).
        period: s, the servo rate (the plant's step).
        windup_limit: (n,) rad, effort limit / Kp per joint (numeric parameter).
        initial_position: (n,) rad, q_ref at the start.
        gravity_feedforward: add g(q); without it the integral holds the arm.
    """

    def __init__(self, kinematics: ArmKinematics, period: float, windup_limit,
                 initial_position, gravity_feedforward: bool = True):
        super().__init__()
        self._kinematics = kinematics
        n = kinematics.n
        self._n = n
        self._period = period
        self._gravity_feedforward = gravity_feedforward
        self._windup_index = self.DeclareNumericParameter(
            BasicVector(np.asarray(windup_limit, dtype=float)))
        self._state_port = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._command_port = self.DeclareVectorInputPort("velocity_command", n)
        self._reference_index = self.DeclareDiscreteState(
            np.asarray(initial_position, dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareVectorOutputPort(
            "desired_state", 2 * n, self._CalcDesiredState)
        self.DeclareVectorOutputPort(
            "actuation", n, self._CalcActuation,
            prerequisites_of_calc={self._state_port.ticket()})

    def _Update(self, context, discrete_state):
        q = self._state_port.Eval(context)[:self._n]
        limit = context.get_numeric_parameter(self._windup_index).value()
        q_ref = (context.get_discrete_state(self._reference_index).value()
                 + self._period * self._command_port.Eval(context))
        discrete_state.get_mutable_vector(self._reference_index).SetFromVector(
            np.minimum(np.maximum(q_ref, q - limit), q + limit))

    def _CalcDesiredState(self, context, output):
        output.SetFromVector(np.concatenate([
            context.get_discrete_state(self._reference_index).value(),
            self._command_port.Eval(context)]))

    def _CalcActuation(self, context, output):
        if self._gravity_feedforward:
            q = self._state_port.Eval(context)[:self._n]
            output.SetFromVector(self._kinematics.Gravity(q))
        else:
            output.SetFromVector(np.zeros(self._n))
