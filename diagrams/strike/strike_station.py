"""A strike station: arm6 on a pedestal swings a paddle on its flange through a
ball on a tee, which flies and lands on the floor near a target. One kind of
scenario (`diagrams.scenario`, YAML tag `!StrikeStation`), after the "hit ball
precisely" task of Schaal's slides (30 and 39).

The swing is a discrete movement primitive in joint space imitated from a
minimum-jerk demonstration from `start` to `swing_end` over `swing_duration`;
policy improvement (`learning.primitives.improvement`) varies the weights of
`improved_joints`.
"""

import math
from dataclasses import dataclass, field

from drakeloop.diagrams.joint.joint_station import CascadedControllerParams, _CheckList
from drakeloop.errors import ScenarioError

ARM6_GAINS = CascadedControllerParams(
    position_gain=[40.0] * 6, velocity_gain=[300.0, 300.0, 200.0, 40.0, 40.0, 40.0],
    effort_gain=[1.0] * 6, output_limit=[150.0, 150.0, 150.0, 28.0, 28.0, 28.0])


@dataclass(frozen=True)
class StrikeStation:
    robot: str = "arm6/arm6.urdf"
    pedestal_height: float = 0.5  # m, the arm's base above the floor
    controller: CascadedControllerParams = field(default_factory=lambda: ARM6_GAINS)
    paddle_size: list[float] = field(default_factory=lambda: [0.012, 0.18, 0.16])  # m
    paddle_mass: float = 0.3  # kg
    ball_radius: float = 0.033  # m
    ball_mass: float = 0.058  # kg
    friction: float = 0.4  # Coulomb coefficient of every contact
    tee: list[float] = field(default_factory=lambda: [-0.62, -0.24, 0.66])  # m, ball centre
    target: list[float] = field(default_factory=lambda: [-0.33, -1.1])  # m on the floor
    start: list[float] = field(default_factory=lambda: [-0.7, -1.2, 1.5, -1.9, -1.57, 0.0])
    swing_end: list[float] = field(default_factory=lambda: [0.6, -1.2, 1.5, -1.9, -1.57, 0.0])
    swing_duration: float = 0.8  # s
    weights_per_joint: int = 8
    improved_joints: list[int] = field(default_factory=lambda: [0, 5])
    # rad: how far one weight's σ₀ moves the swing's target (improvement.Exploration)
    exploration: float = 0.1
    flight_limit: float = 2.5  # s simulated at most
    time_step: float = 0.001  # s, the plant's and the controller's


def ValidateStrikeStation(scenario: StrikeStation) -> StrikeStation:
    """Raises `ScenarioError` naming the first bad field; returns the scenario."""
    for name in ("pedestal_height", "paddle_mass", "ball_radius", "ball_mass",
                 "swing_duration", "exploration", "flight_limit", "time_step"):
        value = getattr(scenario, name)
        if not (math.isfinite(value) and value > 0):
            raise ScenarioError(f"{name} must be > 0, got {value}")
    if not (math.isfinite(scenario.friction) and scenario.friction >= 0):
        raise ScenarioError(f"friction must be >= 0, got {scenario.friction}")
    _CheckList(scenario.paddle_size, "paddle_size", 3, positive=True)
    _CheckList(scenario.tee, "tee", 3)
    _CheckList(scenario.target, "target", 2)
    if scenario.tee[2] <= scenario.ball_radius:
        raise ScenarioError(f"tee[2] ({scenario.tee[2]:g} m) must be above the ball's "
                            f"radius: the ball would be in the floor")
    c = scenario.controller
    _CheckList(scenario.start, "start", 6)
    _CheckList(scenario.swing_end, "swing_end", 6)
    _CheckList(c.position_gain, "controller.position_gain", 6, minimum=0.0)
    _CheckList(c.velocity_gain, "controller.velocity_gain", 6, minimum=0.0)
    _CheckList(c.effort_gain, "controller.effort_gain", 6, minimum=0.0)
    _CheckList(c.output_limit, "controller.output_limit", 6, positive=True)
    if scenario.weights_per_joint < 2:
        raise ScenarioError(f"weights_per_joint must be >= 2, got "
                            f"{scenario.weights_per_joint}")
    if not scenario.improved_joints:
        raise ScenarioError("improved_joints: name at least one joint (0..5)")
    for i, j in enumerate(scenario.improved_joints):
        if not 0 <= j < 6 or j in scenario.improved_joints[:i]:
            raise ScenarioError(f"improved_joints[{i}] must be a distinct joint index "
                                f"0..5, got {j}")
    if scenario.flight_limit <= scenario.swing_duration:
        raise ScenarioError(f"flight_limit ({scenario.flight_limit:g} s) must be longer "
                            f"than swing_duration ({scenario.swing_duration:g} s)")
    return scenario
