"""`JointVelocityServo` built from Drake's primitives, so that it runs no Python."""

from pathlib import Path

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Demultiplexer,
    Gain,
    Multiplexer,
    Saturation,
    ZeroOrderHold,
)


class JointVelocityServoDiagram(Diagram):
    """The velocity PI of `JointVelocityServo` (the reference version, in
    Python; same ports, same numbers to round-off), wired from primitives:

        d = q − q₀,   z ← clip(z + h q̇_cmd − d, −L, L) + d   every h s
        desired_state = [q₀ + z; q̇_cmd],   actuation = g(q)

    that is q_ref ← clip(q_ref + h q̇_cmd, q − L, q + L) with q_ref = q₀ + z
    held as its offset from the start position q₀ (a ZeroOrderHold starts at
    zero, so the default Context starts at q_ref = q₀), and the clip taken
    about q (pydrake's Saturation has fixed limits only). g(q) is Drake's
    `InverseDynamics` in gravity-compensation mode on the nominal arm (its
    URDF alone, base welded at the world's origin, as `ArmKinematics` models
    it), or zero.

    .. pydrake_system::

        name: JointVelocityServoDiagram
        input_ports:
        - estimated_state
        - velocity_command
        output_ports:
        - desired_state
        - actuation

    Args:
        urdf: the arm's URDF; base_link: its root link, welded to the world.
        period, windup_limit, initial_position, gravity_feedforward: as
            `JointVelocityServo` (s, (n,) rad, (n,) rad, bool).
    """

    def __init__(self, urdf: Path, base_link: str, period: float, windup_limit,
                 initial_position, gravity_feedforward: bool = True):
        super().__init__()
        q0 = np.asarray(initial_position, dtype=float)
        limit = np.asarray(windup_limit, dtype=float)
        n = q0.size
        builder = DiagramBuilder()
        split = builder.AddNamedSystem("split", Demultiplexer([n, n]))
        start = builder.AddNamedSystem("start", ConstantVectorSource(q0))
        minus_start = builder.AddNamedSystem("minus_start", ConstantVectorSource(-q0))
        moved = builder.AddNamedSystem("moved", Adder(2, n))  # d
        minus_moved = builder.AddNamedSystem("minus_moved", Gain(-1.0, n))
        step = builder.AddNamedSystem("step", Gain(period, n))
        advanced = builder.AddNamedSystem("advanced", Adder(3, n))  # z + h q̇ − d
        clip = builder.AddNamedSystem("clip", Saturation(-limit, limit))
        offset = builder.AddNamedSystem("offset", Adder(2, n))
        hold = builder.AddNamedSystem("hold", ZeroOrderHold(period, n))  # z
        reference = builder.AddNamedSystem("reference", Adder(2, n))  # q_ref
        desired = builder.AddNamedSystem("desired", Multiplexer([n, n]))
        builder.ExportInput(split.get_input_port(), "estimated_state")
        builder.ExportInput(step.get_input_port(), "velocity_command")
        builder.ConnectInput("velocity_command", desired.get_input_port(1))
        for source, target in [
                (split.get_output_port(0), moved.get_input_port(0)),
                (minus_start.get_output_port(), moved.get_input_port(1)),
                (moved.get_output_port(), minus_moved.get_input_port()),
                (hold.get_output_port(), advanced.get_input_port(0)),
                (step.get_output_port(), advanced.get_input_port(1)),
                (minus_moved.get_output_port(), advanced.get_input_port(2)),
                (advanced.get_output_port(), clip.get_input_port()),
                (clip.get_output_port(), offset.get_input_port(0)),
                (moved.get_output_port(), offset.get_input_port(1)),
                (offset.get_output_port(), hold.get_input_port()),
                (hold.get_output_port(), reference.get_input_port(0)),
                (start.get_output_port(), reference.get_input_port(1)),
                (reference.get_output_port(), desired.get_input_port(0))]:
            builder.Connect(source, target)
        builder.ExportOutput(desired.get_output_port(), "desired_state")
        if gravity_feedforward:
            self.nominal = MultibodyPlant(0.0)
            (arm,) = Parser(self.nominal).AddModels(str(urdf))
            self.nominal.WeldFrames(self.nominal.world_frame(),
                                    self.nominal.GetFrameByName(base_link, arm))
            self.nominal.Finalize()
            gravity = builder.AddNamedSystem("gravity", InverseDynamics(
                self.nominal, InverseDynamics.InverseDynamicsMode.kGravityCompensation))
            builder.ConnectInput("estimated_state", gravity.get_input_port_estimated_state())
            builder.ExportOutput(gravity.get_output_port(), "actuation")
        else:
            zero = builder.AddNamedSystem("gravity", ConstantVectorSource(np.zeros(n)))
            builder.ExportOutput(zero.get_output_port(), "actuation")
        builder.BuildInto(self)
