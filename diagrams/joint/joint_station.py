"""A joint station: a robot from a URDF, a joint-level controller, effects. One
kind of scenario (`diagrams.scenario`, YAML tag `!JointStation`).

The model the gap workflow compares logs with, and the machine the hidden-effect
tests and the demo generate logs from (DESIGN.md rule 1). An effects overlay
(`diagrams.effects_overlay`, written by `drakeloop gap`) adds effects to it.
"""

import dataclasses
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path

from drakeloop.assets import FindAsset
from drakeloop.descriptions import AsUrdf, IsUrdfConvertible
from drakeloop.diagrams.effects_overlay import EffectConfig
from drakeloop.errors import ScenarioError
from drakeloop.urdf import CheckUrdf, ExpandXacro, WithoutJointDynamics, WithWorldDeclared


@dataclass(frozen=True)
class CascadedControllerParams:
    """u = kv·(kp·(q_ref − q) − v), clipped to ±output_limit; effort = gain·u.

    One entry per actuated joint. An empty `position_gain` means no controller:
    the effort then comes from the log (open-loop replay).
    """

    position_gain: list[float] = field(default_factory=list)  # 1/s
    velocity_gain: list[float] = field(default_factory=list)  # u per (unit/s)
    effort_gain: list[float] = field(default_factory=list)  # N or N·m per u
    output_limit: list[float] = field(default_factory=list)  # u
    output_unit: str = "N·m"


@dataclass(frozen=True)
class ReferenceParams:
    """A multisine position reference per joint: offset + Σ a·sin(2π f t + φ).

    Used when a scenario generates its own motion (no logged reference). Phases
    are drawn from the scenario's seed.
    """

    offset: list[float] = field(default_factory=list)
    amplitude: list[float] = field(default_factory=list)
    frequencies: list[float] = field(default_factory=lambda: [0.2, 0.5, 1.1])


@dataclass(frozen=True)
class DesignMass:
    """A known mass that can be fixed to the robot for an experiment: `gap
    design` adds it where no motion tells two hypotheses apart (a drive gain
    and a mass-model scale). `body`: a link of the robot (e.g. its tool);
    `mass`: kg (0: none given)."""

    body: str = ""
    mass: float = 0.0  # kg


ACTUATOR_KINDS = ("controller", "ideal", "pd", "dc_motor", "sea", "net")


@dataclass(frozen=True)
class ActuatorParams:
    """What turns the reference into joint effort.

    `controller` (default): the cascaded controller's effort drives the joints
    directly. Otherwise the joints are position-controlled actuators fed
    [q_ref; q̇_ref; 0]: `ideal`, `pd`, `dc_motor`, `sea` (the models of
    `systems/actuators`, constructor `parameters` as named there, all joints
    alike) or `net`: an `ActuatorNet` loaded from the model folder `model`.
    """

    kind: str = "controller"
    model: str = ""
    parameters: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class JointStation:
    # An asset path (emps/emps.urdf) or a file path: .urdf, .xacro, MJCF (.xml,
    # .mjcf) or SDFormat (.sdf); the last two are written as a URDF by Drake's
    # parser (`drakeloop.descriptions.AsUrdf`).
    robot: str = ""
    # a .xacro's arguments (name → value), as `xacro robot.xacro name:=value` takes
    robot_args: dict[str, typing.Union[str, float, int, bool]] = field(
        default_factory=dict)
    # Where `package://NAME/...` points (NAME → folder), before the package.xml
    # files above the robot's file and ROS_PACKAGE_PATH.
    robot_packages: dict[str, str] = field(default_factory=dict)
    strip_joint_dynamics: bool = False  # drop URDF <dynamics damping/friction>
    gravity: list[float] = field(default_factory=lambda: [0.0, 0.0, -9.81])
    controller: CascadedControllerParams = field(
        default_factory=CascadedControllerParams)
    reference: ReferenceParams = field(default_factory=ReferenceParams)
    actuator: ActuatorParams = field(default_factory=ActuatorParams)
    effects: list[EffectConfig] = field(default_factory=list)
    effects_overlay: str = ""
    design_mass: DesignMass = field(default_factory=DesignMass)
    duration: float = 10.0
    time_step: float = 0.001
    controller_period: float = 0.001
    seed: int = 0


def RobotFile(scenario: JointStation, base_dir: Path | None = None) -> Path:
    """The file the scenario's `robot` names (beside `base_dir`, a file path, or
    an asset), as given."""
    if not scenario.robot:
        raise ScenarioError("robot: no URDF given")
    path = Path(scenario.robot)
    if not path.is_absolute() and base_dir is not None and (base_dir / path).is_file():
        return base_dir / path
    if path.is_file():
        return path
    try:
        return Path(FindAsset(scenario.robot))
    except FileNotFoundError:
        raise ScenarioError(
            f"robot: '{scenario.robot}' is neither a file nor an asset") from None


def RobotUrdf(scenario: JointStation, base_dir: Path | None = None) -> Path:
    """The URDF file of the scenario's robot (a .xacro expanded with its
    `robot_args`, an MJCF or SDFormat model written as URDF), dynamics tags
    stripped if asked, an undeclared `world` link its first joint welds to
    declared.

    Such a copy is written to a temporary folder; the original is never modified.
    """
    path = RobotFile(scenario, base_dir)
    if path.suffix == ".xacro":
        path = ExpandXacro(path, scenario.robot_args)
    elif scenario.robot_args:
        raise ScenarioError(f"robot_args: {sorted(scenario.robot_args)} given, but "
                            f"robot '{scenario.robot}' is not a .xacro file")
    elif IsUrdfConvertible(path):
        path = AsUrdf(path, scenario.robot_packages)
    CheckUrdf(path)
    path = WithWorldDeclared(path)
    if not scenario.strip_joint_dynamics:
        return path
    return WithoutJointDynamics(path)


def CheckEffectTarget(index, effect, joints, has_body, robot) -> None:
    """Refuses the scenario's effect number `index` whose target the robot does
    not have: a joint not among `joints`, a body `has_body` (name → bool)
    denies; `robot` names the file in the message."""
    kind = effect.target_kind
    joint = effect.target.split("/")[0] if kind == "position" else effect.target
    if kind in ("body", "bodies"):
        for body in effect.target.split(","):
            if not has_body(body):
                raise ScenarioError(f"effects[{index}].target: no body '{body}' "
                                    f"in {robot}")
    else:
        for name in joint.split(",") if kind == "joints" else [joint]:
            if name not in joints:
                raise ScenarioError(f"effects[{index}].target: no joint '{name}' in "
                                    f"{robot}; its joints: {joints}")


def _CheckList(values, name, length=None, positive=False, minimum=None):
    if length is not None and len(values) != length:
        raise ScenarioError(f"{name} must have {length} entries, got {len(values)}")
    for i, v in enumerate(values):
        if not math.isfinite(v):
            raise ScenarioError(f"{name}[{i}] must be finite, got {v}")
        if positive and v <= 0:
            raise ScenarioError(f"{name}[{i}] must be > 0, got {v:g}")
        if minimum is not None and v < minimum:
            raise ScenarioError(f"{name}[{i}] must be >= {minimum:g}, got {v:g}")


def CheckJointCounts(scenario: JointStation, joints: list[str]) -> None:
    """Raises `ScenarioError` naming the first per-joint list (controller gains
    and limits, reference offset and amplitude) whose length is not the robot's
    number of `joints`, and the joints; the values are `ValidateJointStation`'s."""
    c, r = scenario.controller, scenario.reference
    lists = {}
    if c.position_gain:
        lists |= {f"controller.{name}": getattr(c, name) for name in (
            "position_gain", "velocity_gain", "effort_gain", "output_limit")}
    if r.amplitude:
        lists |= {"reference.amplitude": r.amplitude, "reference.offset": r.offset}
    for name, values in lists.items():
        if len(values) != len(joints):
            raise ScenarioError(
                f"{name} must have {len(joints)} entries, got {len(values)} (robot "
                f"{scenario.robot} has {len(joints)} joints: {', '.join(joints)})")


def ValidateJointStation(scenario: JointStation):
    """Raises `ScenarioError` naming the first bad field; returns the scenario.
    The per-joint lists' lengths against a robot: `CheckJointCounts`."""
    for name in ("duration", "time_step", "controller_period"):
        value = getattr(scenario, name)
        if not (math.isfinite(value) and value > 0):
            raise ScenarioError(f"{name} must be > 0, got {value}")
    mass = scenario.design_mass.mass
    if not (math.isfinite(mass) and mass >= 0):
        raise ScenarioError(f"design_mass.mass must be >= 0 kg, got {mass}")
    if mass > 0 and not scenario.design_mass.body:
        raise ScenarioError("design_mass.body: the link the known mass is fixed to")
    if scenario.controller_period > scenario.duration:
        raise ScenarioError(f"duration {scenario.duration:g} s is shorter than one "
                            f"controller_period ({scenario.controller_period:g} s)")
    ratio = scenario.controller_period / scenario.time_step
    if abs(ratio - round(ratio)) > 1e-9:
        raise ScenarioError("controller_period must be a whole multiple of "
                            "time_step")
    _CheckList(scenario.gravity, "gravity", 3)
    if scenario.actuator.kind not in ACTUATOR_KINDS:
        raise ScenarioError(f"actuator.kind must be one of {ACTUATOR_KINDS}, got "
                            f"'{scenario.actuator.kind}'")
    if scenario.actuator.kind == "net" and not scenario.actuator.model:
        raise ScenarioError("actuator.model: a 'net' actuator needs a model folder")
    c = scenario.controller
    if c.position_gain:
        n = len(c.position_gain)
        # negative gains are positive feedback: the loop diverges
        _CheckList(c.position_gain, "controller.position_gain", n, minimum=0.0)
        _CheckList(c.velocity_gain, "controller.velocity_gain", n, minimum=0.0)
        _CheckList(c.effort_gain, "controller.effort_gain", n, minimum=0.0)
        _CheckList(c.output_limit, "controller.output_limit", n, positive=True)
    r = scenario.reference
    _CheckList(r.frequencies, "reference.frequencies", positive=True)
    for i, effect in enumerate(scenario.effects):
        if not effect.name or not effect.target:
            raise ScenarioError(f"effects[{i}] needs a name and a target")
    return scenario


def WithEffects(scenario: JointStation, effects) -> JointStation:
    """A copy of `scenario` with `effects` added (the scenario is not modified)."""
    return dataclasses.replace(scenario, effects=[*scenario.effects, *effects])
