"""The arm's contact station: the seed's impedance loop (or the QP baseline)
pressing the tool onto the world's surface. One kind of scenario
(`diagrams.scenario`); `ValidateContactStation` checks every number (finite, in
range, right length) and every name."""

import math
from dataclasses import dataclass, field

from drakeloop.assets import FindAsset
from drakeloop.diagrams.effects_overlay import EffectConfig
from drakeloop.diagrams.scenario_fields import CheckFields, Field
from drakeloop.errors import ScenarioError


@dataclass(frozen=True)
class ImpedanceParams:
    """The 25 parameters of the seed's controller (eq. 2.20) plus its switches.

    Order within each 6-vector: linear x, y, z, rotation x, y, z (eq. 2.12).
    """

    stiffness: list[float] = Field(
        [5000.0, 5000.0, 5000.0, 300.0, 300.0, 300.0], unit="N/m, N·m/rad",
        minimum=0.0, length=6)
    damping: list[float] = Field(
        [5000.0, 5000.0, 5000.0, 60.0, 60.0, 60.0], unit="N·s/m, N·m·s/rad",
        minimum=0.0, length=6)
    force_gain: list[float] = Field(
        [0.008, 0.008, 0.008, 0.3, 0.3, 0.3], unit="(m/s²)/N, (rad/s²)/(N·m)",
        minimum=0.0, length=6)
    brake_gain: list[float] = Field(
        [30.0] * 6, unit="1/s", minimum=0.0, length=6)
    brake_release_factor: float = Field(
        0.002, unit="1/tick", positive=True)
    contact_on_force: float = Field(2.0, unit="N", positive=True)
    contact_off_force: float = Field(1.0, unit="N", minimum=0.0)
    use_braking: bool = True
    ik_damping: float = Field(0.01, unit="m", minimum=0.0)


@dataclass(frozen=True)
class QpParams:
    """The operational-space QP baseline (`OperationalSpaceQpController`); its
    impedance uses `ImpedanceParams.stiffness` and `damping`. The virtual mass
    keeps the damping pole D/Λ_d within reach of the controller period (at
    2 ms, Λ_d ≥ 20 kg for D = 5000 N·s/m). The measured force is fed back along
    the surface normal only (z): fed back along the surface, where the tool
    sticks, it drives a stick-slip instability within a second of contact."""


    virtual_mass: list[float] = Field(
        [25.0, 25.0, 25.0, 0.5, 0.5, 0.5], unit="kg, kg·m²", positive=True,
        length=6)
    force_feedback: list[float] = Field(
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], unit="1", minimum=0.0, length=6)
    posture_gains: list[float] = Field([25.0, 10.0], unit="1/s², 1/s",
                                        minimum=0.0, length=2)
    lookahead: float = Field(0.05, unit="s", positive=True)


@dataclass(frozen=True)
class FilterParams:
    """One Euro filter of the force signal; bypassed for clean simulated signals."""

    min_cutoff: float = Field(10.0, unit="Hz", positive=True)
    beta: float = Field(0.01, unit="s", minimum=0.0)
    derivative_cutoff: float = Field(10.0, unit="Hz", positive=True)
    bypass: bool = True


@dataclass(frozen=True)
class ServoParams:
    """The robot's joint velocity PI (see `JointVelocityServo`)."""

    proportional_gain: list[float] = Field(
        [300.0, 300.0, 300.0, 50.0, 50.0, 50.0], unit="N·m·s/rad",
        minimum=0.0, length=6)
    integral_gain: list[float] = Field(
        [9000.0, 9000.0, 9000.0, 1500.0, 1500.0, 1500.0], unit="N·m/rad",
        positive=True, length=6)
    gravity_feedforward: bool = True


@dataclass(frozen=True)
class SensorParams:
    """Force-torque sensor imperfections, [f (N); τ (N·m)] in the sensor frame."""

    noise_std: list[float] = Field([0.0] * 6, unit="N, N·m", minimum=0.0,
                                    length=6)
    bias: list[float] = Field([0.0] * 6, unit="N, N·m", length=6)


@dataclass(frozen=True)
class ContactParams:
    """Compliant point contact of the surface (Drake's point contact model)."""

    stiffness: float = Field(1.0e5, unit="N/m", positive=True)
    dissipation: float = Field(10.0, unit="s/m", minimum=0.0)
    friction: float = Field(0.4, minimum=0.0)


@dataclass(frozen=True)
class PayloadParams:
    """A point mass mounted on the tool, after the sensor."""

    mass: float = Field(0.0, unit="kg", minimum=0.0)
    center_of_mass: list[float] = Field([0.0, 0.0, 0.05], unit="m", length=3)
    known_to_controller: bool = True


@dataclass(frozen=True)
class ContactStation:
    """The arm under impedance control (or the QP baseline) against the world's
    surface: one kind of `diagrams.scenario.Scenario`."""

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
    start_height: float = Field(0.05, unit="m", positive=True)
    reference_depth: float = Field(0.02, unit="m", minimum=0.0)
    duration: float = Field(15.0, unit="s", positive=True)
    seed: int = 0
    time_step: float = Field(0.001, unit="s", positive=True)
    controller_period: float = Field(0.002, unit="s", positive=True)
    motion_period: float = Field(0.1, unit="s", positive=True)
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
    "arm6_peg": RobotSpec(  # the insertion task's (`insertion_station`)
        urdf="arm6/arm6_peg.urdf", tool_frame="tcp", tool_body="peg",
        sensor_joint="ft_sensor_joint", base_link="base_link",
        initial_guess=(math.pi, -1.5, 2.1, -2.2, -1.5708, -1.5708)),
    "arm6_gear": RobotSpec(  # the insertion task's gear stage (`gear_stage`)
        urdf="arm6/arm6_gear.urdf", tool_frame="tcp", tool_body="sun_gear",
        sensor_joint="ft_sensor_joint", base_link="base_link",
        initial_guess=(math.pi, -1.5, 2.1, -2.2, -1.5708, -1.5708)),
}
WORLDS = {
    "wood_block_table": WorldSpec(
        urdf="worlds/wood_block_table.urdf", surface_body="wood_block",
        surface_geometry="wood_block_top"),
}


def ValidateContactStation(scenario: ContactStation) -> None:
    """Raises `ScenarioError` naming the first bad field."""
    CheckFields(scenario)
    if scenario.robot not in ROBOTS:
        raise ScenarioError(
            f"robot: unknown robot '{scenario.robot}'; known: {sorted(ROBOTS)}")
    if scenario.world not in WORLDS:
        raise ScenarioError(
            f"world: unknown world '{scenario.world}'; known: {sorted(WORLDS)}")
    FindAsset(ROBOTS[scenario.robot].urdf)
    FindAsset(WORLDS[scenario.world].urdf)
    CheckArmLoop(scenario)


def CheckArmLoop(scenario) -> None:
    """What every arm task's impedance loop needs of its scenario (this kind's,
    the insertion's): the controller's period a whole number of plant steps, the
    contact thresholds in order. Raises `ScenarioError` naming the field."""
    ratio = scenario.controller_period / scenario.time_step
    if abs(ratio - round(ratio)) > 1e-9:
        raise ScenarioError(
            "controller_period must be a whole multiple of time_step, got "
            f"{scenario.controller_period} and {scenario.time_step}")
    if scenario.impedance.contact_off_force > scenario.impedance.contact_on_force:
        raise ScenarioError(
            "impedance.contact_off_force must not exceed "
            "impedance.contact_on_force")
