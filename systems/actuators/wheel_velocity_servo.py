"""A wheel's velocity servo, as a Roboclaw motor controller runs it: PI on the
wheel speed, torque-limited, with anti-windup; the torque computed implicitly
by the plant's own PD actuation (SAP), so the servo stays stable at the plant's
step whatever the wheels' inertia."""

import numpy as np
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.framework import BasicVector, LeafSystem

KP, KI = 0.5, 5.0  # N·m·s/rad, N·m/rad: the crawler's wheel servo (ours)


class WheelVelocityServo(LeafSystem):
    """PI on the wheel speed, written as PD on a ramping position reference: the
    integral of the speed error ∫(φ̇_cmd − φ̇) dt is φ_ref − φ with
    φ_ref = ∫φ̇_cmd dt, so

        τ = K_p (φ̇_cmd − φ̇) + K_i (φ_ref − φ),  clipped to ±τ_max,

    which is the plant's PD actuation with position gain K_i and velocity gain
    K_p on the desired state [φ_ref, φ̇_cmd] (`SetServoGains`). This system
    keeps φ_ref: every `period`, φ_ref ← φ_ref + h φ̇_cmd, then clipped to
    φ ± τ_I / K_i: the integral term never gives more than τ_I = min(τ_max,
    integral limit) (anti-windup, and the Roboclaw's integral limit "IMax": a
    sustained load above it is carried by the P term alone, with a speed error).

    .. pydrake_system::

        name: WheelVelocityServo
        input_ports:
        - wheel_speed_command
        - wheel_position
        output_ports:
        - desired_state

    Parameters (Context): [K_i (N·m/rad), τ_max (N·m), integral limit (N·m)],
    for the anti-windup band; the gains that act are the plant's
    (`SetServoGains`).
    State: φ_ref (n, rad).

    Args:
        period: h, s (the plant's step).
    """

    def __init__(self, num_wheels=2, period=0.001, ki=KI, torque_limit=2.0,
                 integral_limit=np.inf):
        super().__init__()
        self._n, self._h = num_wheels, period
        self.DeclareNumericParameter(BasicVector([ki, torque_limit, integral_limit]))
        self._command = self.DeclareVectorInputPort("wheel_speed_command", num_wheels)
        self._position = self.DeclareVectorInputPort("wheel_position", num_wheels)
        self._x = self.DeclareDiscreteState(num_wheels)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareVectorOutputPort("desired_state", 2 * num_wheels, self._Desired)

    def _Desired(self, context, output):
        output.SetFromVector(np.concatenate([
            context.get_discrete_state(self._x).value(), self._command.Eval(context)]))

    def _Update(self, context, discrete_state):
        ki, limit, integral_limit = context.get_numeric_parameter(0).value()
        band = min(limit, integral_limit) / ki if ki > 0 else np.inf
        position = self._position.Eval(context)
        reference = context.get_discrete_state(self._x).value() \
            + self._h * self._command.Eval(context)
        discrete_state.get_mutable_vector(self._x).SetFromVector(
            np.clip(reference, position - band, position + band))


def SetServoGains(actuators, kp=KP, ki=KI):
    """Gives each of `actuators` (JointActuators of a not yet finalised plant) the
    servo's PI gains as PD gains: position gain K_i (N·m/rad), velocity gain K_p
    (N·m·s/rad). The torque limit is each actuator's effort limit."""
    for actuator in actuators:
        actuator.set_controller_gains(PdControllerGains(p=ki, d=kp))
