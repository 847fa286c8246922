"""A trained locomotion policy walking ANYmal C, all in one Drake diagram:

    command (constant) ─► station ─► observation ─► OnnxPolicy (200 Hz) ─► action ─┐
                             ▲                                                    │
                             └────────────────────────────────────────────────────┘

The policy is the actor `drakeloop locomotion train` exported as `policy.onnx`,
run by onnxruntime (`systems.controllers.onnx_policy`); the station is
`quadruped_station`'s. The observation's history is sampled at mid-period
(`LocomotionObservation`), so this diagram walks as the environment does, to
float32 round-off.
"""

from pathlib import Path
from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drakeloop.diagrams.quadruped.quadruped_station import (
    MakeQuadrupedLoop,
    QuadrupedLoop,
    QuadrupedStation,
)
from drakeloop.systems.controllers.onnx_policy import OnnxPolicy


class LocomotionPolicyLoop(NamedTuple):
    diagram: Diagram
    station: QuadrupedLoop
    policy: OnnxPolicy


def MakeLocomotionPolicyLoop(params: QuadrupedStation, policy_dir, command,
                             meshcat=None) -> LocomotionPolicyLoop:
    """The station driven by the policy in `policy_dir/policy.onnx`, holding
    `command` [v_x (m/s), v_y (m/s), ω (rad/s)]; outputs `state` and `effort`."""
    station = MakeQuadrupedLoop(params, meshcat)
    builder = DiagramBuilder()
    plant_loop = builder.AddNamedSystem("station", station.diagram)
    policy = builder.AddNamedSystem("policy", OnnxPolicy(
        Path(policy_dir) / "policy.onnx", params.control_period))
    source = builder.AddNamedSystem("command", ConstantVectorSource(
        np.asarray(command, float)))
    builder.Connect(source.get_output_port(), plant_loop.GetInputPort("command"))
    builder.Connect(plant_loop.GetOutputPort("observation"), policy.GetInputPort("observation"))
    builder.Connect(policy.GetOutputPort("action"), plant_loop.GetInputPort("action"))
    for name in ("state", "effort"):
        builder.ExportOutput(plant_loop.GetOutputPort(name), name)
    return LocomotionPolicyLoop(builder.Build(), station, policy)
