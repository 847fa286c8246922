"""A wheel's velocity servo, as a Roboclaw motor controller runs it: PI on the
wheel speed, torque-limited, with anti-windup."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class WheelVelocityServo(LeafSystem):
    """Per wheel, every `period`: e = φ̇_cmd − φ̇, I ← clip(I + h e, ±τ_max / K_i),
    τ = clip(K_p e + K_i I, ±τ_max) (N·m), held between updates.

    .. pydrake_system::

        name: WheelVelocityServo
        input_ports:
        - wheel_speed_command
        - wheel_speed
        output_ports:
        - torque

    Parameters (Context): K_p (N·m·s/rad), K_i (N·m/rad), τ_max (N·m).
    State: the integrals (n) and the held torques (n).
    """

    def __init__(self, num_wheels=2, period=0.001, kp=0.5, ki=5.0, torque_limit=2.0):
        super().__init__()
        self._n, self._h = num_wheels, period
        self.DeclareNumericParameter(BasicVector([kp, ki, torque_limit]))
        self._command = self.DeclareVectorInputPort("wheel_speed_command", num_wheels)
        self._speed = self.DeclareVectorInputPort("wheel_speed", num_wheels)
        self._x = self.DeclareDiscreteState(2 * num_wheels)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareVectorOutputPort(
            "torque", num_wheels,
            lambda c, o: o.SetFromVector(c.get_discrete_state(self._x).value()[
                self._n:]), {self.xd_ticket()})

    def _Update(self, context, discrete_state):
        kp, ki, limit = context.get_numeric_parameter(0).value()
        x = context.get_discrete_state(self._x).value()
        error = self._command.Eval(context) - self._speed.Eval(context)
        windup = limit / ki if ki > 0 else np.inf
        integral = np.clip(x[:self._n] + self._h * error, -windup, windup)
        torque = np.clip(kp * error + ki * integral, -limit, limit)
        discrete_state.get_mutable_vector(self._x).SetFromVector(
            np.concatenate([integral, torque]))
