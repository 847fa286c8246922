"""Scenarios: typed descriptions that fix a run completely (DESIGN.md rule 1).

A `Scenario` is loaded from YAML with Drake's `yaml_load_typed`; any field left
out keeps its default. `ValidateScenario` checks every number (finite, in range,
right length) and every name, and raises `ScenarioError` naming the field, e.g.
``impedance.stiffness[2] must be >= 0, got -5``.
"""

import copy
import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

from pydrake.common.yaml import yaml_load_typed

from drakeloop.assets import FindAsset
from drakeloop.diagrams.effects_overlay import (
    EffectConfig,
    LoadOverlayOf,
)
from drakeloop.errors import OverlayError, ScenarioError


def _Field(default, *, unit="", minimum=None, length=None, positive=False):
    metadata = dict(unit=unit, minimum=minimum, length=length, positive=positive)
    if isinstance(default, list):
        return field(default_factory=lambda: list(default), metadata=metadata)
    return field(default=default, metadata=metadata)


@dataclass
class ImpedanceParams:
    """The 25 parameters of the seed's controller (eq. 2.20) plus its switches.

    Order within each 6-vector: linear x, y, z, rotation x, y, z (eq. 2.12).
    """

    stiffness: list[float] = _Field(
        [5000.0, 5000.0, 5000.0, 300.0, 300.0, 300.0], unit="N/m, N·m/rad",
        minimum=0.0, length=6)
    damping: list[float] = _Field(
        [5000.0, 5000.0, 5000.0, 60.0, 60.0, 60.0], unit="N·s/m, N·m·s/rad",
        minimum=0.0, length=6)
    force_gain: list[float] = _Field(
        [0.008, 0.008, 0.008, 0.3, 0.3, 0.3], unit="(m/s²)/N, (rad/s²)/(N·m)",
        minimum=0.0, length=6)
    brake_gain: list[float] = _Field(
        [30.0] * 6, unit="1/s", minimum=0.0, length=6)
    brake_release_factor: float = _Field(
        0.002, unit="1/tick", positive=True)
    contact_on_force: float = _Field(2.0, unit="N", positive=True)
    contact_off_force: float = _Field(1.0, unit="N", minimum=0.0)
    use_braking: bool = True
    ik_damping: float = _Field(0.01, unit="m", minimum=0.0)


@dataclass
class QpParams:
    """The operational-space QP baseline (`OperationalSpaceQpController`); its
    impedance uses `ImpedanceParams.stiffness` and `damping`. The virtual mass
    keeps the damping pole D/Λ_d within reach of the controller period (at
    2 ms, Λ_d ≥ 20 kg for D = 5000 N·s/m). The measured force is fed back along
    the surface normal only (z): fed back along the surface, where the tool
    sticks, it drives a stick-slip instability within a second of contact."""


    virtual_mass: list[float] = _Field(
        [25.0, 25.0, 25.0, 0.5, 0.5, 0.5], unit="kg, kg·m²", positive=True,
        length=6)
    force_feedback: list[float] = _Field(
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], unit="1", minimum=0.0, length=6)
    posture_gains: list[float] = _Field([25.0, 10.0], unit="1/s², 1/s",
                                        minimum=0.0, length=2)
    lookahead: float = _Field(0.05, unit="s", positive=True)


@dataclass
class FilterParams:
    """One Euro filter of the force signal; bypassed for clean simulated signals."""

    min_cutoff: float = _Field(10.0, unit="Hz", positive=True)
    beta: float = _Field(0.01, unit="s", minimum=0.0)
    derivative_cutoff: float = _Field(10.0, unit="Hz", positive=True)
    bypass: bool = True


@dataclass
class ServoParams:
    """The robot's joint velocity PI (see `JointVelocityServo`)."""

    proportional_gain: list[float] = _Field(
        [300.0, 300.0, 300.0, 50.0, 50.0, 50.0], unit="N·m·s/rad",
        minimum=0.0, length=6)
    integral_gain: list[float] = _Field(
        [9000.0, 9000.0, 9000.0, 1500.0, 1500.0, 1500.0], unit="N·m/rad",
        positive=True, length=6)
    gravity_feedforward: bool = True


@dataclass
class SensorParams:
    """Force-torque sensor imperfections, [f (N); τ (N·m)] in the sensor frame."""

    noise_std: list[float] = _Field([0.0] * 6, unit="N, N·m", minimum=0.0,
                                    length=6)
    bias: list[float] = _Field([0.0] * 6, unit="N, N·m", length=6)


@dataclass
class ContactParams:
    """Compliant point contact of the surface (Drake's point contact model)."""

    stiffness: float = _Field(1.0e5, unit="N/m", positive=True)
    dissipation: float = _Field(10.0, unit="s/m", minimum=0.0)
    friction: float = _Field(0.4, minimum=0.0)


@dataclass
class PayloadParams:
    """A point mass mounted on the tool, after the sensor."""

    mass: float = _Field(0.0, unit="kg", minimum=0.0)
    center_of_mass: list[float] = _Field([0.0, 0.0, 0.05], unit="m", length=3)
    known_to_controller: bool = True


@dataclass
class Scenario:
    """One run of the arm under impedance control against the world's surface."""

    robot: str = "arm6"
    world: str = "wood_block_table"
    fused_controller: bool = True
    impedance: ImpedanceParams = field(default_factory=ImpedanceParams)
    qp: QpParams = field(default_factory=QpParams)
    filter: FilterParams = field(default_factory=FilterParams)
    servo: ServoParams = field(default_factory=ServoParams)
    sensor: SensorParams = field(default_factory=SensorParams)
    contact: ContactParams = field(default_factory=ContactParams)
    payload: PayloadParams = field(default_factory=PayloadParams)
    start_height: float = _Field(0.05, unit="m", positive=True)
    reference_depth: float = _Field(0.02, unit="m", minimum=0.0)
    duration: float = _Field(15.0, unit="s", positive=True)
    seed: int = 0
    time_step: float = _Field(0.001, unit="s", positive=True)
    controller_period: float = _Field(0.002, unit="s", positive=True)
    motion_period: float = _Field(0.1, unit="s", positive=True)
    # Effects the arm has on top of its URDF (friction, effort offsets, payloads:
    # what enters as a generalized force or a plant parameter), and an overlay
    # file of more (as `drakeloop gap` writes).
    effects: list[EffectConfig] = field(default_factory=list)
    effects_overlay: str = ""


@dataclass(frozen=True)
class RobotSpec:
    urdf: str
    tool_frame: str
    tool_body: str
    sensor_joint: str
    base_link: str
    initial_guess: tuple


@dataclass(frozen=True)
class WorldSpec:
    urdf: str
    surface_body: str
    surface_geometry: str


ROBOTS = {
    "arm6": RobotSpec(
        urdf="arm6/arm6.urdf", tool_frame="tcp", tool_body="probe",
        sensor_joint="ft_sensor_joint", base_link="base_link",
        initial_guess=(math.pi, -1.5, 2.1, -2.2, -1.5708, -1.5708)),
}
WORLDS = {
    "wood_block_table": WorldSpec(
        urdf="worlds/wood_block_table.urdf", surface_body="wood_block",
        surface_geometry="wood_block_top"),
}


def _Check(value, name, metadata):
    if isinstance(value, bool):
        return
    if isinstance(value, list):
        length = metadata.get("length")
        if length is not None and len(value) != length:
            raise ScenarioError(
                f"{name} must have {length} entries, got {len(value)}")
        for i, item in enumerate(value):
            _Check(item, f"{name}[{i}]", metadata)
        return
    if not isinstance(value, (int, float)):
        return
    if not math.isfinite(value):
        raise ScenarioError(f"{name} must be a finite number, got {value}")
    minimum = metadata.get("minimum")
    if minimum is not None and value < minimum:
        raise ScenarioError(f"{name} must be >= {minimum:g}, got {value:g}")
    if metadata.get("positive") and value <= 0:
        raise ScenarioError(f"{name} must be > 0, got {value:g}")


def _Walk(obj, prefix):
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        name = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(value):
            _Walk(value, name + ".")
        else:
            _Check(value, name, f.metadata)


def ValidateScenario(scenario: Scenario) -> Scenario:
    """Raises `ScenarioError` naming the first bad field; returns the scenario."""
    _Walk(scenario, "")
    if scenario.robot not in ROBOTS:
        raise ScenarioError(
            f"robot: unknown robot '{scenario.robot}'; known: {sorted(ROBOTS)}")
    if scenario.world not in WORLDS:
        raise ScenarioError(
            f"world: unknown world '{scenario.world}'; known: {sorted(WORLDS)}")
    FindAsset(ROBOTS[scenario.robot].urdf)
    FindAsset(WORLDS[scenario.world].urdf)
    ratio = scenario.controller_period / scenario.time_step
    if abs(ratio - round(ratio)) > 1e-9:
        raise ScenarioError(
            "controller_period must be a whole multiple of time_step, got "
            f"{scenario.controller_period} and {scenario.time_step}")
    if scenario.impedance.contact_off_force > scenario.impedance.contact_on_force:
        raise ScenarioError(
            "impedance.contact_off_force must not exceed "
            "impedance.contact_on_force")
    return scenario


def LoadTyped(path: Path, schema, defaults):
    """`yaml_load_typed` of the file at `path` into the dataclass `schema` over
    `defaults`; a missing file or a bad field is a `ScenarioError` naming both."""
    if not path.is_file():
        raise ScenarioError(f"scenario file not found: {path}")
    try:
        return yaml_load_typed(schema=schema, filename=str(path), defaults=defaults)
    except Exception as e:  # yaml_load_typed raises plain RuntimeError/TypeError.
        raise ScenarioError(f"{path}: {e}") from e


def LoadScenario(source, *, base: Scenario | None = None) -> Scenario:
    """Loads a scenario from a YAML file.

    Fields the file leaves out keep the values of `base` (default: `Scenario()`);
    `base` itself is not modified.

    Raises:
        ScenarioError: the file is missing or unreadable, has an unknown field or
            a value of the wrong type, or fails `ValidateScenario`.
    """
    path = Path(source)
    scenario = LoadTyped(path, Scenario, copy.deepcopy(base) if base is not None
                         else Scenario())
    if scenario.effects_overlay:
        try:
            scenario.effects = [*scenario.effects,
                                *LoadOverlayOf(scenario.effects_overlay, path)]
        except OverlayError as e:
            raise ScenarioError(f"{path}: effects_overlay: {e}") from e
        scenario.effects_overlay = ""  # loaded; a copy must not load it twice
    try:
        return ValidateScenario(scenario)
    except ScenarioError as e:
        raise ScenarioError(f"{path}: {e}") from e


def ScenarioPath(name_or_path: str) -> Path:
    """The file of a scenario given by name (a file in assets/scenarios/) or by
    path (.yaml, .yml)."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    folder = Path(FindAsset("scenarios/README.md")).parent
    known = sorted(p.stem for p in folder.glob("*.yaml"))
    if name_or_path not in known:
        raise ScenarioError(
            f"unknown scenario '{name_or_path}'; known: {known}, or give a "
            "path to a .yaml file")
    return folder / f"{name_or_path}.yaml"


def FindScenario(name_or_path: str) -> Scenario:
    """A scenario by name (a file in assets/scenarios/) or by path."""
    return LoadScenario(ScenarioPath(name_or_path))
