"""The magnetic crawler on a surface (`assets/crawler`), as a Drake diagram.

    command [v, ω] ─► IVK ─► wheel servo (PI) ─► plant ◄── adhesion, tether
                       (or wheel_speed_command from a policy)   │
    measured_velocity ◄── sensor (noise, bias) ◄── base twist ◄─┘

The crawler drives on a floor (normal +z, gravity into it) or on a vertical
steel wall (normal +x, gravity along it); the magnets pull each wheel towards
the surface (135 N), a tether can pull the body towards its anchor, and the
base-velocity sensor adds Gaussian noise (from a RandomSource: the seed lives in
the Context) and a sinusoidal bias.
"""

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.geometry import HalfSpace
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    ExternallyAppliedSpatialForceMultiplexer,
    MultibodyPlantConfig,
)
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Gain, MatrixGain, RandomSource

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario_fields import CheckFields, Field
from drakeloop.errors import ScenarioError
from drakeloop.systems.actuators.wheel_velocity_servo import (
    SetServoGains,
    WheelVelocityServo,
)
from drakeloop.systems.controllers.inverse_velocity_kinematics import (
    WHEEL_RADIUS,
    InverseVelocityKinematics,
)
from drakeloop.systems.disturbances.magnetic_adhesion import MagneticAdhesion
from drakeloop.systems.disturbances.tether_force import MODES, TetherForce
from drakeloop.systems.sensors.base_twist import BaseTwist
from drakeloop.systems.sensors.base_velocity_sensor import BaseVelocitySensor

SURFACES = ("floor", "wall")
WHEELS = ("left_wheel", "right_wheel", "caster_wheel")


@dataclass(frozen=True)
class CrawlerStation:
    """The magnetic crawler on a floor or a wall, its tether, its velocity
    sensor's noise: one kind of scenario (`diagrams.scenario`, YAML tag
    `!CrawlerStation`; the six variants of the crawler seed are the files
    `assets/scenarios/crawler_<variant>.yaml`)."""

    surface: str = "floor"
    friction: float = 0.8  # wheel on steel
    adhesion: float = 135.0  # N per wheel
    tether: str = ""  # "" (none) or one of MODES
    tether_force: float = 10.0  # N
    tether_anchor: list[float] = field(default_factory=lambda: [0.0, 0.0, 30.0])
    noise_std: list[float] = field(default_factory=lambda: [0.0, 0.0])  # m/s, rad/s
    bias_amplitude: list[float] = field(default_factory=lambda: [0.0, 0.0])
    bias_period: float = 10.0  # s
    control_period: float = 0.05  # s, the policy's 20 Hz
    # N·m, the wheel servo's integral limit ("IMax"), ours: climbing, a wheel
    # needs up to 1.1 N·m (gravity and a 20 N tether), so it holds its speed on
    # the floor but not on the wall (0.066 m/s for 0.1 up, 0.124 down), as the
    # seed's operators see their crawler do (section 1.2)
    servo_integral_limit: float = Field(0.5, unit="N·m", unbounded=True)  # inf: none
    time_step: float = 0.005  # s
    # SAP's default 1.0 regularises the stiff wheel contacts by an amount that
    # grows with the step (at 5 ms the wheels crept 17 % slower than at 1 ms);
    # at 0.1 the speeds agree at 1 and 5 ms (measured, floor and wall)
    sap_near_rigid_threshold: float = 0.1


def ValidateCrawlerStation(params: CrawlerStation) -> None:
    """Raises `ScenarioError` naming the first bad field."""
    CheckFields(params)
    if params.surface not in SURFACES:
        raise ScenarioError(f"surface '{params.surface}': use one of {SURFACES}")
    if params.tether and params.tether not in MODES:
        raise ScenarioError(f"tether '{params.tether}': use '' or one of {MODES}")
    for name, length in (("tether_anchor", 3), ("noise_std", 2),
                         ("bias_amplitude", 2)):
        if len(getattr(params, name)) != length:
            raise ScenarioError(f"{name} must have {length} entries, got "
                                f"{len(getattr(params, name))}")
    for name in ("bias_period", "control_period", "time_step"):
        if not getattr(params, name) > 0:
            raise ScenarioError(f"{name} must be > 0 (s), got {getattr(params, name)}")
    for name in ("friction", "adhesion", "tether_force", "servo_integral_limit",
                 "sap_near_rigid_threshold"):
        if getattr(params, name) < 0:
            raise ScenarioError(f"{name} must be >= 0, got {getattr(params, name)}")


class CrawlerLoop(NamedTuple):
    diagram: Diagram
    plant: object
    base: object  # the base body


def _Surface(plant, params):
    friction = CoulombFriction(params.friction, params.friction)
    if params.surface == "floor":
        X_WS, normal = RigidTransform(), np.array([0.0, 0.0, 1.0])
    else:  # the wall x = 0, its face towards +x; HalfSpace's normal is its +z
        X_WS = RigidTransform(RollPitchYaw(0.0, np.pi / 2, 0.0), [0.0, 0.0, 0.0])
        normal = np.array([1.0, 0.0, 0.0])
    plant.RegisterCollisionGeometry(plant.world_body(), X_WS, HalfSpace(),
                                    params.surface, friction)
    return normal


def StartPose(params, heading=0.0) -> RigidTransform:
    """The base on the surface, wheels touching it, heading `heading` (rad) about
    the surface normal (on the wall, 0 drives up)."""
    height = 0.03 + WHEEL_RADIUS  # base origin above the surface
    if params.surface == "floor":
        return RigidTransform(RollPitchYaw(0.0, 0.0, heading), [0.0, 0.0, height])
    # base z along the wall's normal (+x), base x up (+z) at heading 0
    R_W_up = RotationMatrix(np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0],
                                      [1.0, 0.0, 0.0]]))
    return RigidTransform(R_W_up @ RollPitchYaw(0.0, 0.0, heading).ToRotationMatrix(),
                          [height, 0.0, 1.0])


def MakeCrawlerLoop(params: CrawlerStation = CrawlerStation(), *,
                    wheel_speed_input=False) -> CrawlerLoop:
    """Input `command` [v, ω] (through IVK), or `wheel_speed_command` (2, rad/s)
    when `wheel_speed_input`; outputs `measured_velocity` [v̂, ω̂], `velocity`
    (true [v, ω]), `state` (the plant's)."""
    ValidateCrawlerStation(params)
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=params.time_step, contact_model="point",
        discrete_contact_approximation="sap",
        sap_near_rigid_threshold=params.sap_near_rigid_threshold), builder)
    (crawler,) = Parser(plant).AddModels(str(FindAsset("crawler/crawler.urdf")))
    normal = _Surface(plant, params)
    wheels = [plant.GetJointByName(f"{w}_joint", crawler) for w in WHEELS[:2]]
    actuators = [plant.GetJointActuatorByName(f"{w}_motor", crawler)
                 for w in WHEELS[:2]]  # the desired-state port's order
    SetServoGains(actuators)
    plant.Finalize()
    base = plant.GetBodyByName("base", crawler)
    plant.SetDefaultFloatingBaseBodyPose(base, StartPose(params))

    servo = builder.AddNamedSystem("wheel_servo", WheelVelocityServo(
        period=params.time_step, torque_limit=actuators[0].effort_limit(),
        integral_limit=params.servo_integral_limit))
    select = np.zeros((2, plant.num_multibody_states()))
    for i, joint in enumerate(wheels):
        select[i, joint.position_start()] = 1.0
    angles = builder.AddNamedSystem("wheel_angles", MatrixGain(select))
    builder.Connect(plant.get_state_output_port(), angles.get_input_port())
    builder.Connect(angles.get_output_port(), servo.GetInputPort("wheel_position"))
    builder.Connect(servo.GetOutputPort("desired_state"),
                    plant.get_desired_state_input_port(crawler))
    if wheel_speed_input:
        builder.ExportInput(servo.GetInputPort("wheel_speed_command"),
                            "wheel_speed_command")
    else:
        ivk = builder.AddNamedSystem("ivk", InverseVelocityKinematics())
        builder.Connect(ivk.GetOutputPort("wheel_speed_command"),
                        servo.GetInputPort("wheel_speed_command"))
        builder.ExportInput(ivk.GetInputPort("command"), "command")

    forces = [builder.AddNamedSystem("adhesion", MagneticAdhesion(
        [plant.GetBodyByName(w, crawler).index() for w in WHEELS], params.adhesion,
        normal)).GetOutputPort("spatial_forces")]
    if params.tether:
        tether = builder.AddNamedSystem("tether", TetherForce(
            plant, base.index(), params.tether_force, params.tether_anchor,
            params.tether, control_period=params.control_period))
        builder.Connect(plant.get_body_poses_output_port(),
                        tether.GetInputPort("body_poses"))
        forces.append(tether.GetOutputPort("spatial_forces"))
    mux = builder.AddNamedSystem("forces", ExternallyAppliedSpatialForceMultiplexer(
        len(forces)))
    for i, port in enumerate(forces):
        builder.Connect(port, mux.get_input_port(i))
    builder.Connect(mux.get_output_port(), plant.get_applied_spatial_force_input_port())

    twist = builder.AddNamedSystem("base_twist", BaseTwist(plant, base.index()))
    builder.Connect(plant.get_body_poses_output_port(), twist.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    twist.GetInputPort("body_spatial_velocities"))
    sensor = builder.AddNamedSystem("velocity_sensor", BaseVelocitySensor(
        params.bias_amplitude, params.bias_period))
    builder.Connect(twist.GetOutputPort("velocity"), sensor.GetInputPort("velocity"))
    if any(s > 0 for s in params.noise_std):
        noise = builder.AddNamedSystem("sensor_noise", RandomSource(
            RandomDistribution.kGaussian, 2, params.control_period))
        scale = builder.AddNamedSystem("sensor_noise_scale",
                                       Gain(np.asarray(params.noise_std, float)))
        builder.Connect(noise.get_output_port(), scale.get_input_port())
        builder.Connect(scale.get_output_port(), sensor.GetInputPort("noise"))
    builder.ExportOutput(sensor.GetOutputPort("measured_velocity"), "measured_velocity")
    builder.ExportOutput(twist.GetOutputPort("velocity"), "velocity")
    builder.ExportOutput(plant.get_state_output_port(), "state")
    diagram = builder.Build()
    diagram.set_name("crawler_loop")
    return CrawlerLoop(diagram, plant, base)
