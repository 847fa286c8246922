"""The arm under Cartesian impedance control against the world's surface.

    motion_generator ─► controller ─► servo ─► plant ─► ft_sensor ─┐
                            ▲                    │                 │
                            └────── state ───────┴──── wrench ◄────┘

`MakeImpedanceLoop` builds it from a `ContactStation`, with the controller either fused
(`CartesianImpedanceController`, one callback) or wired up from its blocks.
"""

from typing import NamedTuple

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.common.eigen_geometry import AngleAxis, Quaternion
from pydrake.geometry import (
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    ProximityProperties,
    Role,
    RoleAssign,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.meshcat import ContactVisualizer, ContactVisualizerParams
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import (
    JointActuatorIndex,
    PdControllerGains,
    SpatialInertia,
)
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Adder, Gain, RandomSource, ZeroOrderHold
from pydrake.trajectories import PiecewisePose

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_station import (
    ROBOTS,
    WORLDS,
    ContactStation,
    ValidateContactStation,
)
from drakeloop.diagrams.effect_parts import EffectParts
from drakeloop.effects import MakeEffect
from drakeloop.errors import InputError, ScenarioError
from drakeloop.systems.actuators.joint_velocity_servo_diagram import (
    JointVelocityServoDiagram,
)
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers.acceleration_integrator import (
    AccelerationIntegrator,
)
from drakeloop.systems.controllers.cartesian_impedance_controller import (
    CartesianImpedanceController,
)
from drakeloop.systems.controllers.cartesian_to_joint_velocity import (
    CartesianToJointVelocity,
)
from drakeloop.systems.controllers.force_generator import ForceGenerator
from drakeloop.systems.controllers.force_regulator import ForceRegulator
from drakeloop.systems.controllers.motion_generator import MotionGenerator
from drakeloop.systems.controllers.payload_compensator import PayloadCompensator
from drakeloop.systems.sensors.force_torque_sensor import ForceTorqueSensor
from drakeloop.systems.sensors.one_euro_filter import OneEuroFilter
from drakeloop.systems.sensors.tool_state_sensor import ToolStateSensor

# Ports the loop exports, each from the named subsystem's port.
EXPORTED_OUTPUTS = (
    "state", "wrench", "interaction_wrench", "joint_velocity_command",
    "cartesian_velocity_command", "brake_factor", "desired_pose", "net_actuation",
)


class ContactGeometry(NamedTuple):
    """Where the experiment starts, found from the built plant."""

    q0: np.ndarray           # (n,) rad, the start configuration
    X_WT0: RigidTransform    # the tool centre point's start pose


def _SetSurfaceContact(plant, scene_graph, body_name, geometry_name, contact):
    """Replaces the surface's proximity properties with the scenario's."""
    inspector = scene_graph.model_inspector()
    frame_id = plant.GetBodyFrameIdOrThrow(plant.GetBodyByName(body_name).index())
    for geometry_id in inspector.GetGeometries(frame_id, Role.kProximity):
        if inspector.GetName(geometry_id).endswith(geometry_name):
            props = ProximityProperties(
                inspector.GetProximityProperties(geometry_id))
            props.UpdateProperty(
                "material", "point_contact_stiffness", contact.stiffness)
            props.UpdateProperty(
                "material", "hunt_crossley_dissipation", contact.dissipation)
            props.UpdateProperty(
                "material", "coulomb_friction",
                CoulombFriction(contact.friction, contact.friction))
            scene_graph.AssignRole(
                plant.get_source_id(), geometry_id, props, RoleAssign.kReplace)
            return inspector.GetShape(geometry_id), inspector.GetPoseInFrame(
                geometry_id)
    raise InputError(
        f"world: no collision geometry '{geometry_name}' on body '{body_name}'")


class ArmStation(NamedTuple):
    """The plant, its servo and sensor as `AddArmStation` added them."""

    plant: object
    scene_graph: object
    arm: object              # the arm's ModelInstanceIndex
    kinematics: ArmKinematics
    servo: JointVelocityServoDiagram | None  # None: torque-controlled
    sensor: ForceTorqueSensor
    geometry: ContactGeometry
    tool_mass: float         # kg, the tool and the payload the controller knows
    p_SC_S: np.ndarray       # (3,) m, their centre of mass in the sensor frame
    effect_values: list      # (handle, values) of the scenario's effects


def AddArmStation(builder: DiagramBuilder, scenario: ContactStation, *,
                  torque_controlled=False, world=None,
                  contact_model="point") -> ArmStation:
    """Adds the arm and world ("plant", "scene_graph"), the joint velocity servo
    ("servo") and the force-torque sensor ("ft_sensor"), wired together; the
    servo's `velocity_command` input is left for the caller. `torque_controlled`:
    no servo, the plant's actuation input (N·m) is left for the caller.

    `world`: None for the scenario's `world` (a URDF with a surface); else a
    function that adds the world to the plant before it is finalized,
    `world(plant, scene_graph) -> p_WS` (3,) m, the surface point the tool
    starts `start_height` above, pointing down (e.g. `AddHoleFixture`).
    `contact_model`: the plant's ("point", "hydroelastic_with_fallback", ...).
    """
    robot = ROBOTS[scenario.robot]
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=scenario.time_step, contact_model=contact_model,
                             discrete_contact_approximation="sap"), builder)
    parser = Parser(plant)
    arm_urdf = FindAsset(robot.urdf)
    (arm,) = parser.AddModels(str(arm_urdf))
    plant.WeldFrames(plant.world_frame(),
                     plant.GetFrameByName(robot.base_link, arm))
    if world is None:
        spec = WORLDS[scenario.world]
        parser.AddModels(str(FindAsset(spec.urdf)))
        surface_shape, X_BG = _SetSurfaceContact(
            plant, scene_graph, spec.surface_body, spec.surface_geometry,
            scenario.contact)
    else:
        p_WS = np.asarray(world(plant, scene_graph), float)

    payload = scenario.payload
    tool = plant.GetBodyByName(robot.tool_body, arm)
    if payload.mass > 0:
        payload_body = plant.AddRigidBody(
            "payload", arm, SpatialInertia.PointMass(
                payload.mass, np.asarray(payload.center_of_mass)))
        plant.WeldFrames(tool.body_frame(), payload_body.body_frame())

    parts = EffectParts(builder, plant, arm, scenario.controller_period)
    effects = [_ArmEffect(i, config) for i, config in enumerate(scenario.effects)]
    for effect in effects:
        effect.ModifyPlant(parts)

    servo_params = scenario.servo
    actuators = [JointActuatorIndex(i) for i in range(plant.num_actuators())
                 if plant.get_joint_actuator(
                     JointActuatorIndex(i)).model_instance() == arm]
    for i, index in enumerate([] if torque_controlled else actuators):
        plant.get_mutable_joint_actuator(index).set_controller_gains(
            PdControllerGains(p=servo_params.integral_gain[i],
                              d=servo_params.proportional_gain[i]))
    plant.Finalize()
    plant.set_name("plant")
    effect_values = [(effect.Insert(parts), dict(config.parameters))
                     for effect, config in zip(effects, scenario.effects)]
    if parts.forces:
        total = builder.AddNamedSystem(
            "effect_forces", Adder(len(parts.forces), plant.num_velocities()))
        for i, port in enumerate(parts.forces):
            builder.Connect(port, total.get_input_port(i))
        builder.Connect(total.get_output_port(),
                        plant.get_applied_generalized_force_input_port())

    kinematics = ArmKinematics(arm_urdf, robot.tool_frame)
    if world is None:
        p_WS = _SurfaceTop(plant, spec, surface_shape, X_BG)
    geometry = _FindStart(kinematics, robot, p_WS, scenario.start_height)
    plant.SetDefaultPositions(arm, geometry.q0)

    servo = None
    if not torque_controlled:
        servo = builder.AddNamedSystem("servo", JointVelocityServoDiagram(
            arm_urdf, robot.base_link, scenario.time_step,
            windup_limit=kinematics.effort_limit / np.asarray(
                servo_params.integral_gain),
            initial_position=geometry.q0,
            gravity_feedforward=servo_params.gravity_feedforward))
        builder.Connect(plant.get_state_output_port(arm),
                        servo.GetInputPort("estimated_state"))
        builder.Connect(servo.GetOutputPort("desired_state"),
                        plant.get_desired_state_input_port(arm))
        builder.Connect(servo.GetOutputPort("actuation"),
                        plant.get_actuation_input_port(arm))

    sensor = builder.AddNamedSystem("ft_sensor", ForceTorqueSensor(
        plant, robot.sensor_joint, bias=scenario.sensor.bias))
    builder.Connect(plant.get_reaction_forces_output_port(),
                    sensor.GetInputPort("reaction_forces"))
    if any(s > 0 for s in scenario.sensor.noise_std):
        noise = builder.AddNamedSystem("sensor_noise", RandomSource(
            RandomDistribution.kGaussian, 6, scenario.controller_period))
        scale = builder.AddNamedSystem(
            "sensor_noise_scale", Gain(np.asarray(scenario.sensor.noise_std)))
        builder.Connect(noise.get_output_port(), scale.get_input_port())
        builder.Connect(scale.get_output_port(), sensor.GetInputPort("noise"))

    known_mass = payload.mass if payload.known_to_controller else 0.0
    tool_mass = tool.default_mass() + known_mass
    p_SC_S = ((tool.default_mass() * tool.default_com()
               + known_mass * np.asarray(payload.center_of_mass)) / tool_mass)
    return ArmStation(plant, scene_graph, arm, kinematics, servo, sensor,
                      geometry, tool_mass, p_SC_S, effect_values)


def _ArmEffect(index, config):
    """The effect of `config`, if it can enter the arm's contact loop: those that
    add a generalized force or set a plant parameter (the servo's implicit PD
    leaves no actuator path to delay or clip, and the arm has no rotors)."""
    try:
        effect = MakeEffect(config.name, config.target)
    except ValueError as e:
        raise ScenarioError(f"effects[{index}]: {e}") from None
    if effect.stage != "load":
        raise ScenarioError(
            f"effects[{index}]: {config.name} cannot enter the arm's contact loop "
            "(friction, effort offsets and payloads can)")
    return effect


def ApplyEffects(loop: Diagram, root_context) -> None:
    """Sets the scenario's effect values in `root_context` (a Context of `loop`
    or of a diagram that contains it)."""
    for handle, values in loop.effect_values:
        handle.Set(root_context, values)


def _CheckMotionStart(motion, X_WT0, position_tolerance=1e-3, angle_tolerance=0.01):
    """A motion that starts away from the tool would yank the arm at t = 0 (its
    inputs, if any, at zero)."""
    context = motion.CreateDefaultContext()
    for i in range(motion.num_input_ports()):
        port = motion.get_input_port(i)
        port.FixValue(context, np.zeros(port.size()))
    pose = motion.GetOutputPort("desired_pose").Eval(context)
    X_WD = RigidTransform(Quaternion(pose[3:] / np.linalg.norm(pose[3:])), pose[:3])
    offset = np.linalg.norm(X_WD.translation() - X_WT0.translation())
    angle = AngleAxis(X_WT0.rotation().InvertAndCompose(X_WD.rotation()).matrix()
                      ).angle()
    if offset > position_tolerance or angle > angle_tolerance:
        raise InputError(
            f"the motion starts {1e3 * offset:.1f} mm and {np.degrees(angle):.2f}° "
            f"from the tool's start pose (p = {np.round(X_WT0.translation(), 4)} m); "
            "start it there (StartGeometry(scenario).X_WT0)")


def StartGeometry(scenario: ContactStation) -> ContactGeometry:
    """Where the scenario's runs start (from a station built for the purpose)."""
    return AddArmStation(DiagramBuilder(), scenario, torque_controlled=True).geometry


def ContactReference(scenario: ContactStation, geometry: ContactGeometry) -> PiecewisePose:
    """The contact experiment's reference: the start pose held
    `start_height + reference_depth` lower, inside the surface."""
    X0 = geometry.X_WT0
    X_ref = RigidTransform(X0.rotation(), X0.translation() - [
        0, 0, scenario.start_height + scenario.reference_depth])
    return PiecewisePose.MakeLinear([0.0, 1.0], [X_ref, X_ref])


def MakeImpedanceLoop(scenario: ContactStation, *, meshcat=None,
                      trajectory: PiecewisePose | None = None,
                      motion: LeafSystem | None = None) -> Diagram:
    """Builds the arm, world, servo, sensor and impedance controller of a scenario.

    Subsystems: "plant", "scene_graph", "servo", "ft_sensor", "motion_generator",
    and "controller" (fused) or "force_filter", "tool_state", "payload_compensator",
    "force_generator", "force_regulator", "acceleration_integrator",
    "cartesian_to_joint_velocity", "command_hold" (wired up); "sensor_noise" when
    the sensor is noisy. Exported outputs: see `EXPORTED_OUTPUTS`. The diagram's
    default Context starts the tool `start_height` above the surface, at rest;
    `ApplyEffects(diagram, context)` puts the scenario's effect values in it.

    Args:
        scenario: validated here; not modified.
        meshcat: if given, the scene (and contact forces) are drawn there.
        trajectory: the tool's reference pose over time (default: the contact
            experiment's, `ContactReference`).
        motion: instead of a trajectory, a system with the motion generator's
            `desired_pose` and `desired_velocity` outputs (e.g. a
            `CartesianDmpSource`); it must start at the tool's start pose
            (`StartGeometry(scenario).X_WT0`), within 1 mm and 0.01 rad.

    Raises:
        InputError: both `trajectory` and `motion`, or a motion that starts
            elsewhere than the tool.
    """
    ValidateContactStation(scenario)
    return BuildImpedanceLoop(scenario, meshcat=meshcat, trajectory=trajectory,
                              motion=motion)


def BuildImpedanceLoop(scenario, *, meshcat=None, trajectory=None, motion=None,
                       world=None, contact_model="point",
                       variable_stiffness=False) -> Diagram:
    """`MakeImpedanceLoop` of a validated scenario, its world and contact model as
    `AddArmStation` takes them (a task's kind validates its own scenario and
    brings its world, e.g. `insertion_loop`). A `motion` with an input port
    `estimated_state` gets the arm's [q; v], one with `wrench` the sensor's;
    its other input ports are the loop's, under their names. With
    `variable_stiffness` (the fused controller only) the controller's input
    `stiffness_scale` (6,) is the loop's too (`CartesianImpedanceController`)."""
    if trajectory is not None and motion is not None:
        raise InputError("give the impedance loop a trajectory or a motion, not both")
    if variable_stiffness and not scenario.fused_controller:
        raise InputError("variable stiffness needs the fused controller: set "
                         "fused_controller: true in the scenario")
    builder = DiagramBuilder()
    station = AddArmStation(builder, scenario, world=world,
                            contact_model=contact_model)
    plant, arm, sensor = station.plant, station.arm, station.sensor
    geometry, kinematics = station.geometry, station.kinematics
    robot = ROBOTS[scenario.robot]

    if motion is None:
        motion = MotionGenerator(trajectory or ContactReference(scenario, geometry),
                                 scenario.motion_period)
    else:
        _CheckMotionStart(motion, geometry.X_WT0)
    builder.AddNamedSystem("motion_generator", motion)
    for name, port in (("estimated_state", plant.get_state_output_port(arm)),
                       ("wrench", sensor.GetOutputPort("wrench"))):
        if motion.HasInputPort(name):
            builder.Connect(port, motion.GetInputPort(name))
    for i in range(motion.num_input_ports()):  # the rest are the loop's inputs
        port = motion.get_input_port(i)
        if port.get_name() not in ("estimated_state", "wrench"):
            builder.ExportInput(port, port.get_name())

    X_TS = (plant.GetFrameByName(robot.tool_frame, arm).GetFixedPoseInBodyFrame()
            .inverse())  # the tool frame's body is the sensor frame S
    args = dict(
        p_TS_T=X_TS.translation(), payload_mass=station.tool_mass,
        p_SC_S=station.p_SC_S, inertia_C_S=np.zeros(3))
    if scenario.fused_controller:
        exported = _AddFusedController(
            builder, scenario, kinematics, plant, arm, sensor, motion, args,
            variable_stiffness)
    else:
        exported = _AddWiredController(
            builder, scenario, kinematics, plant, arm, sensor, motion, args)
    builder.Connect(exported["joint_velocity_command"],
                    station.servo.GetInputPort("velocity_command"))

    exported.update(
        net_actuation=plant.get_net_actuation_output_port(arm),
        state=plant.get_state_output_port(arm),
        wrench=sensor.GetOutputPort("wrench"),
        desired_pose=motion.GetOutputPort("desired_pose"))
    for name in EXPORTED_OUTPUTS:
        builder.ExportOutput(exported[name], name)

    if meshcat is not None:
        MeshcatVisualizer.AddToBuilder(
            builder, station.scene_graph, meshcat,
            MeshcatVisualizerParams(publish_period=1 / 32))
        ContactVisualizer.AddToBuilder(
            builder, plant, meshcat,
            ContactVisualizerParams(publish_period=1 / 32, newtons_per_meter=500))
    diagram = builder.Build()
    diagram.set_name("impedance_loop")
    diagram.effect_values = station.effect_values  # see ApplyEffects
    return diagram


def _ControllerKwargs(scenario):
    g, f = scenario.impedance, scenario.filter
    return dict(
        period=scenario.controller_period, stiffness=g.stiffness,
        damping=g.damping, force_gain=g.force_gain, brake_gain=g.brake_gain,
        release_factor=g.brake_release_factor,
        contact_on_force=g.contact_on_force,
        contact_off_force=g.contact_off_force, use_braking=g.use_braking,
        min_cutoff=f.min_cutoff, beta=f.beta,
        derivative_cutoff=f.derivative_cutoff, bypass=f.bypass,
        ik_damping=g.ik_damping)


def _AddFusedController(builder, scenario, kinematics, plant, arm, sensor,
                        motion, payload_args, variable_stiffness=False):
    controller = builder.AddNamedSystem("controller", CartesianImpedanceController(
        kinematics, **_ControllerKwargs(scenario), **payload_args,
        variable_stiffness=variable_stiffness))
    if variable_stiffness:
        builder.ExportInput(controller.GetInputPort("stiffness_scale"),
                            "stiffness_scale")
    builder.Connect(plant.get_state_output_port(arm),
                    controller.GetInputPort("estimated_state"))
    builder.Connect(sensor.GetOutputPort("wrench"),
                    controller.GetInputPort("wrench"))
    builder.Connect(motion.GetOutputPort("desired_pose"),
                    controller.GetInputPort("desired_pose"))
    builder.Connect(motion.GetOutputPort("desired_velocity"),
                    controller.GetInputPort("desired_velocity"))
    return {name: controller.GetOutputPort(name) for name in (
        "joint_velocity_command", "cartesian_velocity_command",
        "interaction_wrench", "brake_factor")}


class ForceSensing(NamedTuple):
    tool_state: ToolStateSensor
    compensator: PayloadCompensator
    generator: ForceGenerator


def AddForceSensing(builder, scenario, kinematics, state, sensor, motion,
                    payload_args) -> ForceSensing:
    """The force-sensing chain both controllers share, wired up: the sensor's
    wrench through the One Euro filter ("force_filter") into the payload
    compensator ("payload_compensator", with the tool state of "tool_state"), and
    the force generator ("force_generator") of the motion generator's reference."""
    f, g = scenario.filter, scenario.impedance
    force_filter = builder.AddNamedSystem("force_filter", OneEuroFilter(
        6, scenario.controller_period, f.min_cutoff, f.beta, f.derivative_cutoff,
        f.bypass))
    tool_state = builder.AddNamedSystem("tool_state", ToolStateSensor(kinematics))
    compensator = builder.AddNamedSystem("payload_compensator", PayloadCompensator(
        payload_args["p_TS_T"], payload_args["payload_mass"],
        payload_args["p_SC_S"], payload_args["inertia_C_S"]))
    generator = builder.AddNamedSystem("force_generator", ForceGenerator(
        g.stiffness, g.damping))
    builder.Connect(sensor.GetOutputPort("wrench"), force_filter.GetInputPort("u"))
    builder.Connect(state, tool_state.GetInputPort("estimated_state"))
    builder.Connect(force_filter.GetOutputPort("y"),
                    compensator.GetInputPort("wrench"))
    for name in ("pose", "velocity"):
        builder.Connect(tool_state.GetOutputPort(name),
                        compensator.GetInputPort(name))
        builder.Connect(tool_state.GetOutputPort(name),
                        generator.GetInputPort(name))
    builder.Connect(motion.GetOutputPort("desired_pose"),
                    generator.GetInputPort("desired_pose"))
    builder.Connect(motion.GetOutputPort("desired_velocity"),
                    generator.GetInputPort("desired_velocity"))
    return ForceSensing(tool_state, compensator, generator)


def _AddWiredController(builder, scenario, kinematics, plant, arm, sensor,
                        motion, payload_args):
    k = _ControllerKwargs(scenario)
    period = k["period"]
    state = plant.get_state_output_port(arm)
    tool_state, compensator, generator = AddForceSensing(
        builder, scenario, kinematics, state, sensor, motion, payload_args)
    regulator = builder.AddNamedSystem("force_regulator", ForceRegulator(
        period, k["force_gain"], k["brake_gain"], k["release_factor"],
        k["contact_on_force"], k["contact_off_force"], k["use_braking"]))
    integrator = builder.AddNamedSystem(
        "acceleration_integrator", AccelerationIntegrator(6, period))
    ik = builder.AddNamedSystem("cartesian_to_joint_velocity",
                                CartesianToJointVelocity(kinematics, k["ik_damping"]))
    hold = builder.AddNamedSystem(
        "command_hold", ZeroOrderHold(period, kinematics.n))

    builder.Connect(generator.GetOutputPort("desired_wrench"),
                    regulator.GetInputPort("desired_wrench"))
    builder.Connect(compensator.GetOutputPort("interaction_wrench"),
                    regulator.GetInputPort("wrench"))
    builder.Connect(tool_state.GetOutputPort("velocity"),
                    regulator.GetInputPort("velocity"))
    builder.Connect(regulator.GetOutputPort("acceleration"),
                    integrator.GetInputPort("acceleration"))
    builder.Connect(integrator.GetOutputPort("velocity_command"),
                    ik.GetInputPort("cartesian_velocity_command"))
    builder.Connect(state, ik.GetInputPort("estimated_state"))
    builder.Connect(ik.GetOutputPort("joint_velocity_command"),
                    hold.get_input_port())
    return {
        "joint_velocity_command": hold.get_output_port(),
        "cartesian_velocity_command": integrator.GetOutputPort(
            "velocity_command"),
        "interaction_wrench": compensator.GetOutputPort("interaction_wrench"),
        "brake_factor": regulator.GetOutputPort("brake_factor"),
    }


def _SurfaceTop(plant, world, surface_shape, X_BG) -> np.ndarray:
    """The centre of the top face of the URDF world's surface box, m in W."""
    context = plant.CreateDefaultContext()
    X_WB = plant.EvalBodyPoseInWorld(
        context, plant.GetBodyByName(world.surface_body))
    X_WG = X_WB @ X_BG
    return np.array([*X_WG.translation()[:2],
                     X_WG.translation()[2] + surface_shape.height() / 2])


def _FindStart(kinematics, robot, p_WS, start_height) -> ContactGeometry:
    """The configuration that holds the tool, pointing down, `start_height` above
    the surface point p_WS."""
    p_WT0 = p_WS + [0.0, 0.0, start_height]
    R_WT0 = RotationMatrix.MakeXRotation(np.pi)  # tool z axis pointing down
    q0 = kinematics.SolveToolPose(R_WT0.matrix(), p_WT0, robot.initial_guess)
    return ContactGeometry(q0, RigidTransform(R_WT0, p_WT0))
