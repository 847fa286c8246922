"""The crawler driven by a trained policy exported to ONNX, as one Drake diagram:

    command ─┬─► observation [v̂, ω̂, v_cmd, ω_cmd] ─► OnnxPolicy (20 Hz) ─► a
             │        ▲ measured_velocity                                    │
             │        └──────────── crawler loop ◄── wheel speeds ◄──────────┘
             └─► IVK (residual policies: wheel speeds = IVK + 8 · 0.25 r, r the
                       running sum of the network's outputs within bounds that
                       keep the wheels in range, 0 for a command past them;
                       systems/controllers/residual_step.py)

It does what `learning.crawler.env.CrawlerEnv` and `learning.crawler.policy.Policy` do step by step
(the observation clipped to the environment's bounds, the action clipped to
[−1, 1] and scaled to ±8 rad/s, held for the control period), but for one plant
step: the servo takes each new action 5 ms after the policy computes it (Drake's
discrete updates at one instant all read the state before it), where the
environment applies it at once.
"""

import json
from pathlib import Path
from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, Gain, Multiplexer, PassThrough, Saturation

from drakeloop.diagrams.crawler.crawler_loop import (
    CrawlerLoop,
    CrawlerStation,
    MakeCrawlerLoop,
)
from drakeloop.systems.controllers.correction_bounds_system import (
    CorrectionBoundsSystem,
)
from drakeloop.systems.controllers.inverse_velocity_kinematics import (
    InverseVelocityKinematics,
)
from drakeloop.systems.controllers.onnx_policy import OnnxPolicy
from drakeloop.systems.controllers.residual_step import (
    OBSERVATION_HIGH,
    RESIDUAL_INCREMENT,
    RESIDUAL_SCALE,
    WHEEL_SPEED,
)


class CrawlerPolicyLoop(NamedTuple):
    diagram: Diagram
    crawler: CrawlerLoop  # the inner loop (its plant, base, diagram)
    policy: OnnxPolicy


def MakeCrawlerPolicyLoop(params: CrawlerStation, policy_dir) -> CrawlerPolicyLoop:
    """Input `command` [v, ω]; outputs `measured_velocity`, `velocity` (true),
    `state`, `wheel_speed_command` (rad/s). `policy_dir` holds `policy.onnx`
    and `policy.json` (`drakeloop crawler train` writes both)."""
    policy_dir = Path(policy_dir)
    meta_file = policy_dir / "policy.json"
    if not meta_file.is_file():
        raise FileNotFoundError(f"{meta_file} does not exist: not a trained policy")
    residual = bool(json.loads(meta_file.read_text())["residual"])
    builder = DiagramBuilder()
    crawler = MakeCrawlerLoop(params, wheel_speed_input=True)
    plant_loop = builder.AddNamedSystem("crawler", crawler.diagram)
    command = builder.AddNamedSystem("command", PassThrough(2))
    observation = builder.AddNamedSystem("observation", Multiplexer([2, 2]))
    builder.Connect(plant_loop.GetOutputPort("measured_velocity"),
                    observation.get_input_port(0))
    builder.Connect(command.get_output_port(), observation.get_input_port(1))
    bounded = builder.AddNamedSystem("observation_bounds", Saturation(
        -OBSERVATION_HIGH, OBSERVATION_HIGH))
    builder.Connect(observation.get_output_port(), bounded.get_input_port())
    policy = builder.AddNamedSystem("policy", OnnxPolicy(
        policy_dir / "policy.onnx", params.control_period,
        increment=RESIDUAL_INCREMENT if residual else None))
    builder.Connect(bounded.get_output_port(), policy.GetInputPort("observation"))
    if residual:
        scale = builder.AddNamedSystem("residual_scale",
                                       Gain(WHEEL_SPEED * RESIDUAL_SCALE, 2))
        ivk = builder.AddNamedSystem("ivk", InverseVelocityKinematics(
            wheel_speed_limit=WHEEL_SPEED))
        adder = builder.AddNamedSystem("ivk_plus_residual", Adder(2, 2))
        builder.Connect(policy.GetOutputPort("action"), scale.get_input_port())
        builder.Connect(command.get_output_port(), ivk.GetInputPort("command"))
        builder.Connect(ivk.GetOutputPort("wheel_speed_command"), adder.get_input_port(0))
        builder.Connect(scale.get_output_port(), adder.get_input_port(1))
        bounds = builder.AddNamedSystem("correction_bounds", CorrectionBoundsSystem())
        builder.Connect(command.get_output_port(), bounds.GetInputPort("command"))
        builder.Connect(bounds.GetOutputPort("bounds"), policy.GetInputPort("bounds"))
        speeds = builder.AddNamedSystem("wheel_speed_limit", Saturation(
            -WHEEL_SPEED * np.ones(2), WHEEL_SPEED * np.ones(2)))
        builder.Connect(adder.get_output_port(), speeds.get_input_port())
    else:
        speeds = builder.AddNamedSystem("wheel_speed_scale", Gain(WHEEL_SPEED, 2))
        builder.Connect(policy.GetOutputPort("action"), speeds.get_input_port())
    builder.Connect(speeds.get_output_port(),
                    plant_loop.GetInputPort("wheel_speed_command"))
    builder.ExportInput(command.get_input_port(), "command")
    for name in ("measured_velocity", "velocity", "state"):
        builder.ExportOutput(plant_loop.GetOutputPort(name), name)
    builder.ExportOutput(speeds.get_output_port(), "wheel_speed_command")
    diagram = builder.Build()
    diagram.set_name("crawler_policy_loop")
    return CrawlerPolicyLoop(diagram, crawler, policy)
