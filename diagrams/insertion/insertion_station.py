"""The insertion station: arm6 under the impedance loop holding a peg above a hole
in a compliant fixture (hydroelastic contact), or a sun gear above three free
planets (`part: sun_gear`, the gear stage). One kind of scenario
(`diagrams.scenario`); `ValidateInsertionStation` checks every number and name.

The arm, servo, sensor and controller parameters are the contact station's
(`ContactStation`'s field types); the world is the hole fixture
(`hole_fixture.AddHoleFixture`) or the gear stage (`gear_stage.AddGearStage`),
the motion a search (`SearchParams`)."""

import math
from dataclasses import dataclass, field

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_station import (
    ROBOTS,
    CheckArmLoop,
    FilterParams,
    ImpedanceParams,
    PayloadParams,
    SensorParams,
    ServoParams,
)
from drakeloop.diagrams.effects_overlay import EffectConfig
from drakeloop.diagrams.scenario_fields import CheckFields, Field
from drakeloop.errors import ScenarioError

PEG_RADIUS = 0.010  # m, the peg of assets/arm6/arm6_peg.urdf (peg.obj)
SUN_FACE_BOTTOM = 0.08  # m below the flange: the sun gear's tip, arm6_gear.urdf's TCP
SUN_ADAPTER_BOTTOM = 0.02  # m below the flange: where arm6_gear.urdf's adapter ends
PARTS = ("peg", "sun_gear")  # the parts an insertion robot holds: its tool body's name


@dataclass(frozen=True)
class HoleParams:
    """A round hole, modelled as a regular polygon of wall boxes whose inscribed
    circle has the peg's radius plus the clearance (the corners are
    1/cos(π/sides) − 1 of the radius further out: 0.2 mm at 16 sides)."""

    position: list[float] = Field([0.45, 0.13], unit="m", length=2)  # believed (x, y)
    offset_x: float = Field(0.0, unit="m")  # true − believed: what `randomise` draws
    offset_y: float = Field(0.0, unit="m")
    clearance: float = Field(0.5e-3, unit="m", positive=True)  # radial
    depth: float = Field(0.03, unit="m", positive=True)
    fixture_height: float = Field(0.04, unit="m", positive=True)
    wall_thickness: float = Field(0.03, unit="m", positive=True)
    sides: int = Field(16, minimum=6)


@dataclass(frozen=True)
class FixtureContact:
    """The fixture's compliant hydroelastic material; the peg is rigid."""

    hydroelastic_modulus: float = Field(1.0e9, unit="Pa", positive=True)
    dissipation: float = Field(5.0, unit="s/m", minimum=0.0)  # Hunt–Crossley
    relaxation_time: float = Field(0.01, unit="s", positive=True)  # SAP's
    friction: float = Field(0.3, minimum=0.0)


@dataclass(frozen=True)
class PegParams:
    """The peg's true mass and centre of mass against its URDF's (which the
    controller's gravity compensation keeps): the mass scaled, the centre moved
    in the peg body's frame, the central inertia scaled with the mass; what
    `randomise` draws (the actuator-net slides' ±15 % and ±2 cm)."""

    mass_scale: float = Field(1.0, positive=True)
    com_offset_x: float = Field(0.0, unit="m")
    com_offset_y: float = Field(0.0, unit="m")
    com_offset_z: float = Field(0.0, unit="m")


@dataclass(frozen=True)
class GearStageParams:
    """The gear stage (`gear_stage.AddGearStage`): pin gears, a sun of `sun_pins`
    on its pitch circle and three planets of `planet_pins` at the same pin pitch,
    every pin a capsule of `pin_radius`; each hub `clearance` inside its pins'
    reach into it (the radial play of a seated mesh)."""

    sun_pitch_radius: float = Field(0.010, unit="m", positive=True)
    sun_pins: int = Field(10, minimum=3)
    planet_pins: int = Field(10, minimum=3)
    pin_radius: float = Field(0.0012, unit="m", positive=True)
    clearance: float = Field(0.0005, unit="m", positive=True)
    planet_turn: float = Field(0.0)  # the planets' start, in pin pitches (k/3 more)
    planet_damping: float = Field(1e-4, unit="N·m·s/rad", minimum=0.0)


def PlanetPitchRadius(gear: GearStageParams) -> float:
    """m: the planets' pitch radius, at the sun's pin pitch."""
    return gear.sun_pitch_radius * gear.planet_pins / gear.sun_pins


@dataclass(frozen=True)
class SearchParams:
    """The nominal insertion: move down, press, search on an Archimedean spiral
    about the believed hole until the peg drops in, then push in; for a gear,
    turned to and fro about the tool's axis as well (`wiggle_angle`)."""

    approach_speed: float = Field(0.01, unit="m/s", positive=True)
    press_depth: float = Field(0.004, unit="m", minimum=0.0)  # reference below contact
    spiral_pitch: float = Field(0.0015, unit="m", positive=True)  # radius per turn
    spiral_speed: float = Field(0.004, unit="m/s", minimum=0.0)  # 0: no search
    spiral_radius: float = Field(0.003, unit="m", minimum=0.0)  # largest
    drop: float = Field(0.002, unit="m", positive=True)  # below the top: in the hole
    insert_speed: float = Field(0.01, unit="m/s", positive=True)
    period: float = Field(0.01, unit="s", positive=True)
    # About the tool's axis from the search on (0: none; the gear stage's).
    wiggle_angle: float = Field(0.0, unit="rad", minimum=0.0)
    wiggle_frequency: float = Field(1.0, unit="Hz", positive=True)


@dataclass(frozen=True)
class InsertionStation:
    """Peg-in-hole insertion with arm6 under the impedance loop, or the gear
    stage's sun onto its planets (`part`)."""

    robot: str = "arm6_peg"
    part: str = "peg"  # or "sun_gear" (the gear stage, `gear`)
    hole: HoleParams = field(default_factory=HoleParams)
    gear: GearStageParams = field(default_factory=GearStageParams)
    fixture: FixtureContact = field(default_factory=FixtureContact)
    peg: PegParams = field(default_factory=PegParams)
    search: SearchParams = field(default_factory=SearchParams)
    fused_controller: bool = True
    impedance: ImpedanceParams = field(default_factory=lambda: ImpedanceParams(
        damping=[1500.0, 1500.0, 1500.0, 60.0, 60.0, 60.0]))
    filter: FilterParams = field(default_factory=FilterParams)
    servo: ServoParams = field(default_factory=ServoParams)
    sensor: SensorParams = field(default_factory=SensorParams)
    payload: PayloadParams = field(default_factory=PayloadParams)
    start_height: float = Field(0.02, unit="m", positive=True)  # tip above the top
    success_depth: float = Field(0.02, unit="m", positive=True)  # tip below the top
    force_limit: float = Field(40.0, unit="N", positive=True)  # at success
    # The peak force is the largest mean of the force over this window
    # (`insertion_loop.PeakForce`); at least one plant step.
    force_window: float = Field(0.01, unit="s", positive=True)
    duration: float = Field(12.0, unit="s", positive=True)
    seed: int = 0
    time_step: float = Field(0.001, unit="s", positive=True)
    controller_period: float = Field(0.002, unit="s", positive=True)
    effects: list[EffectConfig] = field(default_factory=list)


def ValidateInsertionStation(scenario: InsertionStation) -> None:
    """Raises `ScenarioError` naming the first bad field."""
    CheckFields(scenario)
    if scenario.robot not in ROBOTS:
        raise ScenarioError(
            f"robot: unknown robot '{scenario.robot}'; known: {sorted(ROBOTS)}")
    FindAsset(ROBOTS[scenario.robot].urdf)
    if scenario.part not in PARTS:
        raise ScenarioError(
            f"part: unknown part '{scenario.part}'; known: {sorted(PARTS)}")
    if ROBOTS[scenario.robot].tool_body != scenario.part:
        holding = [name for name, spec in ROBOTS.items()
                   if spec.tool_body == scenario.part]
        raise ScenarioError(
            f"robot: '{scenario.robot}' does not hold the part '{scenario.part}'; "
            f"robots that do: {holding}")
    CheckArmLoop(scenario)
    if scenario.part == "sun_gear":
        _CheckGearStage(scenario)
    hole = scenario.hole
    if hole.depth >= hole.fixture_height:
        raise ScenarioError(
            f"hole.depth must be less than hole.fixture_height (the floor), got "
            f"{hole.depth} and {hole.fixture_height}")
    if scenario.success_depth > hole.depth:
        raise ScenarioError(
            f"success_depth must not exceed hole.depth, got {scenario.success_depth} "
            f"and {hole.depth}")
    if scenario.force_window < scenario.time_step:
        raise ScenarioError(
            f"force_window must be at least time_step (one plant step), got "
            f"{scenario.force_window} and {scenario.time_step}")
    if scenario.search.drop >= scenario.success_depth:
        raise ScenarioError(
            "search.drop must be less than success_depth, got "
            f"{scenario.search.drop} and {scenario.success_depth}")


def _CheckGearStage(scenario: InsertionStation) -> None:
    """The pins of two gears must interleave with play at the pitch point (half
    a pin pitch wider than two pins and the clearance), the hubs be solid, and
    the sun fit on its tool (from `SUN_FACE_BOTTOM` below the flange up to
    the adapter at most)."""
    gear, depth = scenario.gear, scenario.hole.depth
    half_pitch = math.pi * gear.sun_pitch_radius / gear.sun_pins
    if half_pitch <= 2 * gear.pin_radius + gear.clearance:
        raise ScenarioError(
            f"gear.pin_radius: two pins ({2 * gear.pin_radius:.4g} m) and the "
            f"clearance ({gear.clearance:.4g} m) do not fit in half a pin pitch "
            f"({half_pitch:.4g} m at {gear.sun_pins} pins on "
            f"{gear.sun_pitch_radius:.4g} m)")
    for name, radius in (("sun_pitch_radius", gear.sun_pitch_radius),
                         ("planet_pins", PlanetPitchRadius(gear))):
        if radius - gear.pin_radius - gear.clearance <= 0:
            raise ScenarioError(
                f"gear.{name}: the hub's radius {radius:.4g} m less the pin's and "
                "the clearance is not positive")
    if depth > SUN_FACE_BOTTOM - SUN_ADAPTER_BOTTOM:
        raise ScenarioError(
            f"hole.depth: the gears' face width {depth} m exceeds the "
            f"{SUN_FACE_BOTTOM - SUN_ADAPTER_BOTTOM:.3g} m between the sun's tip and "
            "its flange adapter")
