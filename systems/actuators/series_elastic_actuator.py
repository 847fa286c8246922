"""A series-elastic actuator: what an ideal actuator model leaves out."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.errors import InputError
from drakeloop.systems.actuators._command import DeclareCommandPorts, SplitCommand

# Parameter order in the Context (one vector per joint is not needed: one set,
# all joints alike, keeps the block small).
PARAMETERS = ("kp", "kd", "spring_stiffness", "motor_inertia", "current_bandwidth",
              "friction", "delay", "effort_limit")
DEFAULTS = dict(kp=50.0, kd=3.0, spring_stiffness=300.0, motor_inertia=0.05,
                current_bandwidth=2 * math.pi * 50, friction=0.3, delay=0.0025,
                effort_limit=40.0)


class SeriesElasticActuator(LeafSystem):
    """Motor, spring, joint: the ANYdrive-like actuator of the actuator-net seed.

    Per joint, every `period` h (semi-implicit Euler):

        τ_cmd   = clip(Kp·(q_des − θ) + Kd·(v_des − θ̇) + τ_ff, ±τ_max)  (PD on the
                  motor position θ, delayed by `delay`, a whole number of steps)
        τ_m    += (1 − exp(−h·ω_c))·(τ_cmd − τ_m)     (current loop of bandwidth ω_c)
        τ_s     = k·(θ − q)                            (the spring: the joint torque)
        J_m·θ̈   = τ_m − τ_s − F_c·tanh(θ̇/ε)            (motor inertia, gear friction)

    .. pydrake_system::

        name: SeriesElasticActuator
        input_ports:
        - command
        - state
        output_ports:
        - effort

    Args:
        num_joints: n.
        period: s.
        max_delay_steps: the delay buffer's length.

    Parameters (Context): kp (N·m/rad), kd (N·m·s/rad), spring_stiffness
    (N·m/rad), motor_inertia (kg·m², reflected to the joint), current_bandwidth
    (rad/s), friction (N·m), delay (s), effort_limit (N·m); `SetParameters`.
    State: θ, θ̇, τ_m (n each) and the delayed command buffer.
    """

    def __init__(self, num_joints: int, period: float, max_delay_steps: int = 20,
                 **parameters):
        super().__init__()
        self._n = num_joints
        self._h = period
        self._buffer_length = max_delay_steps + 1
        unknown = set(parameters) - set(PARAMETERS)
        if unknown:
            raise InputError(f"unknown parameter(s) {sorted(unknown)}; "
                             f"known: {PARAMETERS}")
        values = DEFAULTS | parameters
        self.DeclareNumericParameter(BasicVector([values[k] for k in PARAMETERS]))
        self._command, self._state = DeclareCommandPorts(self, num_joints)
        self._x = self.DeclareDiscreteState(3 * num_joints
                                            + self._buffer_length * num_joints)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareVectorOutputPort("effort", num_joints, self._CalcEffort,
                                     {self.xd_ticket(), self.all_input_ports_ticket()})

    def SetParameters(self, context, **values):
        p = context.get_mutable_numeric_parameter(0)
        unknown = set(values) - set(PARAMETERS)
        if unknown:
            raise InputError(f"unknown parameter(s) {sorted(unknown)}; "
                             f"known: {PARAMETERS}")
        for name, value in values.items():
            p.SetAtIndex(PARAMETERS.index(name), float(value))
        delay = p.GetAtIndex(PARAMETERS.index("delay"))
        if round(delay / self._h) >= self._buffer_length:
            raise InputError(f"delay {delay} s exceeds the buffer "
                             f"({self._buffer_length - 1} steps)")

    def SetMotorPosition(self, context, theta):
        """Starts the motor at θ (at rest, spring relaxed when θ = q)."""
        x = context.get_mutable_discrete_state(self._x)
        values = x.value().copy()
        values[:self._n] = theta
        x.SetFromVector(values)

    def _Split(self, context):
        x = context.get_discrete_state(self._x).value()
        n = self._n
        return x[:n], x[n:2 * n], x[2 * n:3 * n], x[3 * n:]  # the buffer, flat

    def _CalcEffort(self, context, output):
        theta = context.get_discrete_state(self._x).value()[:self._n]
        k = context.get_numeric_parameter(0).GetAtIndex(2)
        output.SetFromVector(k * (theta - self._state.Eval(context)[:self._n]))

    def _Update(self, context, discrete_state):
        # Called every step: the parameters as Python floats, the delay buffer
        # kept flat (newest command first), no per-call dict or stacking. The
        # unpacking is in PARAMETERS' order.
        (kp, kd, spring_stiffness, motor_inertia, current_bandwidth, gear_friction,
         delay, effort_limit) = context.get_numeric_parameter(0).value().tolist()
        theta, dtheta, tau_m, buffer = self._Split(context)
        n, h = self._n, self._h
        q = self._state.Eval(context)[:n]
        q_des, v_des, tau_ff = SplitCommand(self._command.Eval(context), n)
        pd = kp * (q_des - theta) + kd * (v_des - dtheta) + tau_ff
        pd = np.minimum(np.maximum(pd, -effort_limit), effort_limit)
        buffer = np.concatenate([pd, buffer[:-n]])
        steps = int(round(delay / h))
        tau_cmd = buffer[steps * n:(steps + 1) * n]
        tau_m = tau_m + (1.0 - math.exp(-h * current_bandwidth)) * (tau_cmd - tau_m)
        spring = spring_stiffness * (theta - q)
        friction = gear_friction * np.tanh(dtheta / 1e-2)
        dtheta = dtheta + h * (tau_m - spring - friction) / motor_inertia
        theta = theta + h * dtheta
        discrete_state.get_mutable_vector(self._x).SetFromVector(
            np.concatenate([theta, dtheta, tau_m, buffer]))
