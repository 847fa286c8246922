"""A wheel's velocity servo, as a Roboclaw motor controller runs it: PI on the
wheel speed, torque-limited, with anti-windup; the torque computed implicitly
by the plant's own PD actuation (SAP), so the servo stays stable at the plant's
step whatever the wheels' inertia."""

import numpy as np
from pydrake.multibody.tree import PdControllerGains
from pydrake.symbolic import MakeVectorVariable
from pydrake.symbolic import max as Max
from pydrake.symbolic import min as Min
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

KP, KI = 0.5, 5.0  # N·m·s/rad, N·m/rad: the crawler's wheel servo (ours)


class WheelVelocityServo(Diagram):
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

    The update is one of Drake's `SymbolicVectorSystem`s (discrete, state
    φ_ref, n rad, starting at 0) behind a `Multiplexer` of the two inputs, so
    the simulation calls no Python: a crawler step (ideal variant) costs 3.5 ms
    instead of the 4.9 ms of the same law as a Python LeafSystem, with the same
    numbers bit for bit.

    .. pydrake_system::

        name: WheelVelocityServo
        input_ports:
        - wheel_speed_command
        - wheel_position
        output_ports:
        - desired_state

    Args:
        period: h, s (the plant's step).
        ki: K_i, N·m/rad; torque_limit: τ_max, N·m; integral_limit: N·m (inf:
            none); they set the anti-windup band, the gains that act are the
            plant's (`SetServoGains`).
    """

    def __init__(self, num_wheels=2, period=0.001, ki=KI, torque_limit=2.0,
                 integral_limit=np.inf):
        super().__init__()
        band = min(torque_limit, integral_limit) / ki if ki > 0 else np.inf  # rad
        reference = MakeVectorVariable(num_wheels, "phi_ref")
        command = MakeVectorVariable(num_wheels, "phi_dot_cmd")
        position = MakeVectorVariable(num_wheels, "phi")
        update = [Min(Max(r + period * c, p - band), p + band)
                  for r, c, p in zip(reference, command, position)]
        builder = DiagramBuilder()
        law = builder.AddNamedSystem("law", SymbolicVectorSystem(
            state=reference, input=np.concatenate([command, position]),
            dynamics=update, output=np.concatenate([reference, command]),
            time_period=period))
        inputs = builder.AddNamedSystem("inputs", Multiplexer([num_wheels, num_wheels]))
        builder.Connect(inputs.get_output_port(), law.get_input_port())
        builder.ExportInput(inputs.get_input_port(0), "wheel_speed_command")
        builder.ExportInput(inputs.get_input_port(1), "wheel_position")
        builder.ExportOutput(law.get_output_port(), "desired_state")
        builder.BuildInto(self)


def SetServoGains(actuators, kp=KP, ki=KI):
    """Gives each of `actuators` (JointActuators of a not yet finalised plant) the
    servo's PI gains as PD gains: position gain K_i (N·m/rad), velocity gain K_p
    (N·m·s/rad). The torque limit is each actuator's effort limit."""
    for actuator in actuators:
        actuator.set_controller_gains(PdControllerGains(p=ki, d=kp))
