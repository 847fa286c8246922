"""ANYmal C (`assets/anymal_c`) on flat ground, its twelve joints driven to
position targets through the actuator the scenario names: the legged
locomotion station of the ANYmal actuator-net slides (Hwangbo et al. 2019).

    action (12) ─► q* = pose + scale·action (+ gait) ─► [q*, 0, 0] ─► actuator ─► plant
        │                                                        ▲ effort │
        ▼                                                        └─ state ┘
    observation ◄─ LocomotionObservation ◄─ [state (sensing delay), command, gait phase]

`gait` "trot" adds `TrotGait`'s offsets to the targets (the policy corrects
a trot), and its phase to the observation; "none" leaves the policy alone.

`actuator` "ideal": τ = clip(kp·(q* − q) − kd·q̇, ±the URDF's effort limit)
(`PdActuator`); "actuator_net": the project's `ActuatorNet` trained by
`drakeloop actuator-net train --anymal` on the ANYmal knee's data, one network
for all twelve identical drives, sampled at the 400 Hz it was trained at. The
action is the policy's, held for its `control_period` (200 Hz) by whatever
drives the input (the environment, or `OnnxPolicy` in
`diagrams.quadruped.locomotion_policy_loop`); the observation is computed
from the state seen through `sensing_delay`.

The feet's 3 cm spheres and the base's boxes touch the ground; the other
collision shapes of the maker's URDF (the legs', the sensors') are filtered,
and collisions within the robot too (2.7 thousand plant steps a second
lying on the ground, against 1.4 with every shape).

Per-episode inertial and kinematic draws (`DrawMachine`) are written into a
Context's parameters, so an episode needs no rebuild.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from pydrake.geometry import (
    CollisionFilterDeclaration,
    GeometrySet,
    HalfSpace,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
    Sphere,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
from pydrake.multibody.tree import BodyIndex, FixedOffsetFrame, SpatialInertia
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    AffineSystem,
    DiscreteTimeDelay,
    MatrixGain,
    Multiplexer,
    ZeroOrderHold,
)

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario_fields import CheckFields, Field
from drakeloop.errors import ScenarioError
from drakeloop.systems.actuators.actuator_net import ActuatorNet
from drakeloop.systems.actuators.actuator_net_model import LoadModel
from drakeloop.systems.actuators.pd_actuator import PdActuator
from drakeloop.systems.primitives.trot_gait import TrotGait
from drakeloop.systems.sensors.locomotion_observation import LocomotionObservation

ACTUATORS = ("ideal", "actuator_net")
JOINTS = tuple(f"{leg}_{joint}" for leg in ("LF", "RF", "LH", "RH")
               for joint in ("HAA", "HFE", "KFE"))
FEET = ("LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT")
FOOT_RADIUS = 0.03  # m, the URDF's foot spheres
FOOT_CENTRE = np.array([0.0, 0.0, 0.0225])  # m, their centres in the FOOT frames
GAITS = ("none", "trot")
# The trot's diagonal pairs: LF with RH, RF with LH, half a period apart.
TROT_PHASE = [0.0, np.pi, np.pi, 0.0]  # rad, per leg in JOINTS' order
# The standing pose (rad, in JOINTS' order): the hips 0.4 rad forward of the
# vertical on the front legs and back on the hind legs, the knees bent 0.8 rad
# the other way (legged_gym's ANYmal C default pose).
STANDING_POSE = [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8]
NET_ORIENTATION = [-1.0, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0]


@dataclass
class QuadrupedStation:
    """ANYmal C on flat ground: one kind of scenario (`diagrams.scenario`, YAML tag
    `!QuadrupedStation`)."""

    robot: str = "anymal_c/urdf/anymal.urdf"  # in assets/, or a path
    actuator: str = "ideal"  # one of ACTUATORS
    # A trained actuator-net folder (weights + JSON), for actuator_net.
    actuator_model: str = ""
    # The ideal actuator's gains (ideal only): the project's ANYmal net's own
    # slopes at rest (its torque for a held position error, 49.6 N·m/rad over
    # ±0.3 rad, and for a held velocity, −1.5 N·m·s/rad over ±1 rad/s), so
    # that the two actuators differ in their dynamics, not their stiffness.
    position_gain: float = Field(50.0, unit="N·m/rad", positive=True)
    velocity_gain: float = Field(1.5, unit="N·m·s/rad", minimum=0.0)
    # How each drive is mounted, for the net (actuator_net only): +1 where the
    # joint's positive direction is the data's, −1 where the drive is mounted
    # mirrored. The one knee the net learned from carries the robot with
    # positive torque, and the net has barely seen large negative ones (its
    # torque for a held error of −1 rad is −24 N·m, for +1 rad +36); the default
    # is the sign of each joint's torque standing (ideal actuator, measured:
    # HFE −11.7/+6.7, KFE +16.5/−20.1 N·m front/hind, HAA ±0.1 left/right), so
    # that every drive carries the robot on the side the net knows.
    net_orientation: list[float] = Field(NET_ORIENTATION, length=12)
    standing_pose: list[float] = Field(STANDING_POSE, unit="rad", length=12)
    action_scale: float = Field(0.5, unit="rad", positive=True)  # target − pose per unit action
    start_height: float = Field(0.6, unit="m", positive=True)  # the base's origin at reset
    friction: float = Field(0.8, minimum=0.0)  # feet on the ground
    control_period: float = Field(0.005, unit="s", positive=True)  # the policy's 200 Hz
    # 2.5 ms: the net's sample period, and the step at which the stand holds
    # (see docs/results/locomotion.md for the measurement).
    time_step: float = Field(0.0025, unit="s", positive=True)
    sensing_delay: float = Field(0.0, unit="s", minimum=0.0)  # state → observation
    # The slides' randomisation, drawn per episode (`DrawMachine`): every body's
    # mass × (1 + u), |u| ≤ mass_spread; its centre of mass moved by up to
    # com_spread per axis; each joint's origin moved by up to joint_spread per
    # axis. `spread_floor`: draws of |u| below this fraction of the spread are
    # refused (an evaluation machine outside the training ranges).
    mass_spread: float = Field(0.15, minimum=0.0)
    com_spread: float = Field(0.02, unit="m", minimum=0.0)
    joint_spread: float = Field(0.02, unit="m", minimum=0.0)
    spread_floor: float = Field(0.0, minimum=0.0)
    # The gait the policy corrects (`systems.primitives.trot_gait`), added to
    # its targets: `none` (the slides': the policy alone) or `trot` (Lee et al.
    # 2020's prior: each leg folds by gait_lift at the hip and twice that at
    # the knee in swing and extends by gait_push in stance, diagonal pairs half
    # a period apart). Measured open loop with the ideal actuator: the drives'
    # 50 N·m/rad let two legs sag until the swing feet stay on the ground
    # without the push; with lift 0.3 and push 0.3 rad the feet are in the air
    # 23-34 % of the time.
    gait: str = "trot"  # one of GAITS
    gait_frequency: float = Field(2.0, unit="Hz", positive=True)
    gait_lift: float = Field(0.3, unit="rad", minimum=0.0)
    gait_push: float = Field(0.3, unit="rad", minimum=0.0)


def ValidateQuadrupedStation(params: QuadrupedStation) -> None:
    """Raises `ScenarioError` naming the first bad field."""
    CheckFields(params)
    if params.actuator not in ACTUATORS:
        raise ScenarioError(f"actuator '{params.actuator}': known are {list(ACTUATORS)}")
    if params.gait not in GAITS:
        raise ScenarioError(f"gait '{params.gait}': known are {list(GAITS)}")
    if params.actuator == "actuator_net" and not params.actuator_model:
        raise ScenarioError("actuator_model: actuator_net needs a trained net's folder "
                            "(drakeloop actuator-net train --anymal ...)")
    if params.time_step > params.control_period:
        raise ScenarioError(f"time_step ({params.time_step} s) must be <= "
                            f"control_period ({params.control_period} s)")
    ratio = params.control_period / params.time_step
    if abs(ratio - round(ratio)) > 1e-9 * ratio:
        raise ScenarioError(f"control_period ({params.control_period} s) must be a "
                            f"whole number of time_step ({params.time_step} s)")
    steps = params.sensing_delay / params.time_step
    if abs(steps - round(steps)) > 1e-9 * max(steps, 1.0):
        raise ScenarioError(f"sensing_delay ({params.sensing_delay} s) must be a whole "
                            f"number of time_step ({params.time_step} s)")
    if any(abs(x) != 1.0 for x in params.net_orientation):
        raise ScenarioError(f"net_orientation: each entry is +1 or -1, got "
                            f"{params.net_orientation}")
    if params.spread_floor >= 1.0:
        raise ScenarioError(f"spread_floor must be < 1, got {params.spread_floor}")


class QuadrupedLoop(NamedTuple):
    diagram: Diagram
    plant: object
    base: object  # the base body
    joints: list  # the twelve joints, in JOINTS' order
    feet: list  # the four foot bodies, in FEET' order
    effort_limit: np.ndarray  # N·m, per joint
    observation: LocomotionObservation
    joint_origins: list  # each joint's parent frame pose (RigidTransform) as built
    sensing_delay: object  # the buffer of the sensed state (delay or hold), or None


def _Robot(params):
    path = FindAsset(params.robot) if not params.robot.startswith("/") else params.robot
    return str(path)


def MakeQuadrupedLoop(params: QuadrupedStation = QuadrupedStation(),
                      meshcat=None) -> QuadrupedLoop:
    """Inputs `action` (12, in [−1, 1]: joint position targets q* = standing
    pose + action_scale·action, rad) and `command` (3: forward and lateral speed, m/s, yaw rate,
    rad/s); outputs `observation` (`LocomotionObservation`), `state` (the
    plant's), `effort` (12, N·m)."""
    ValidateQuadrupedStation(params)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=params.time_step, contact_model="point",
        discrete_contact_approximation="sap",
        # The state output is the current state, not the last step's sample:
        # the policy, updated at the instant of a step, sees that state.
        use_sampled_output_ports=False), builder)
    parser = Parser(plant)
    robot = _Robot(params)
    package = FindAsset("anymal_c/package.xml")
    parser.package_map().AddPackageXml(str(package))
    try:
        (model,) = parser.AddModels(robot)
    except RuntimeError as e:
        raise ScenarioError(f"robot: Drake cannot load {robot}: {e}") from None
    ground = plant.RegisterCollisionGeometry(
        plant.world_body(), RigidTransform(), HalfSpace(), "ground",
        CoulombFriction(params.friction, params.friction))
    try:
        joints = [plant.GetJointByName(name, model) for name in JOINTS]
        feet = [plant.GetBodyByName(name, model) for name in FEET]
    except RuntimeError as e:
        raise ScenarioError(f"robot: {robot} is not an ANYmal C ({e})") from None
    effort_limit = _EffortLimits(robot)
    for joint, limit in zip(joints, effort_limit):
        plant.AddJointActuator(f"{joint.name()}_drive", joint, limit)
    plant.Finalize()
    base = plant.GetBodyByName("base", model)
    _FilterCollisions(plant, scene_graph, ground, base, feet)
    plant.SetDefaultFloatingBaseBodyPose(base, RigidTransform([0.0, 0.0, params.start_height]))
    for joint, angle in zip(joints, params.standing_pose):
        joint.set_default_angle(angle)

    n = len(JOINTS)
    gait = params.gait != "none"
    command = builder.AddNamedSystem("command", _ActionToCommand(params, n))
    if gait:
        trot = builder.AddNamedSystem("gait", _Trot(params))
        targets = builder.AddNamedSystem("action_and_gait", Multiplexer([n, n]))
        builder.ExportInput(targets.get_input_port(0), "action")
        builder.Connect(trot.GetOutputPort("offset"), targets.get_input_port(1))
        builder.Connect(targets.get_output_port(), command.get_input_port())
    else:
        builder.ExportInput(command.get_input_port(), "action")
    joint_state = builder.AddNamedSystem("joint_state", MatrixGain(
        _JointStateSelector(plant, joints)))
    builder.Connect(plant.get_state_output_port(), joint_state.get_input_port())
    actuator = builder.AddNamedSystem("actuator", _Actuator(params, n, effort_limit))
    effort = _Oriented(builder, params, command.get_output_port(),
                       joint_state.get_output_port(), actuator)
    builder.Connect(effort, plant.get_actuation_input_port())

    observation = builder.AddNamedSystem("observation", LocomotionObservation(
        plant, base, joints, params.standing_pose, params.action_scale, params.control_period,
        gait))
    state = plant.get_state_output_port()
    # The observation is read when a step is due, before the step's events: a
    # buffer of k samples taken at the steps shows the state (k + 1) steps old
    # (a zero-order hold, k = 0, one step old).
    delay_steps = round(params.sensing_delay / params.time_step)
    delay = None
    if delay_steps > 0:
        size = plant.num_multibody_states()
        delay = builder.AddNamedSystem("sensing_delay", DiscreteTimeDelay(
            params.time_step, delay_steps - 1, size) if delay_steps > 1 else
            ZeroOrderHold(params.time_step, size))
        builder.Connect(state, delay.get_input_port())
        state = delay.get_output_port()
    builder.Connect(state, observation.GetInputPort("state"))
    builder.ConnectInput("action", observation.GetInputPort("action"))
    if gait:
        for name in ("offset", "phase"):
            builder.Connect(trot.GetOutputPort(name), observation.GetInputPort(name))
    builder.ExportInput(observation.GetInputPort("command"), "command")
    builder.ExportOutput(observation.GetOutputPort("observation"), "observation")
    builder.ExportOutput(plant.get_state_output_port(), "state")
    builder.ExportOutput(effort, "effort")
    if meshcat is not None:
        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, MeshcatVisualizerParams(
            role=Role.kProximity, prefix="robot", publish_period=1 / 32))
    diagram = builder.Build()
    defaults = plant.CreateDefaultContext()
    origins = [j.frame_on_parent().GetPoseInParentFrame(defaults)
               if isinstance(j.frame_on_parent(), FixedOffsetFrame) else None
               for j in joints]
    return QuadrupedLoop(diagram, plant, base, joints, feet, effort_limit, observation,
                         origins, delay)


def StartSensing(loop: QuadrupedLoop, root_context) -> None:
    """Fills the sensing delay's buffer with the plant's state in `root_context`
    (as if the robot had been still there): call it after setting the state a
    run starts from (its default buffer is zeros, a base quaternion of zero)."""
    if loop.sensing_delay is None:
        return
    x = loop.plant.GetPositionsAndVelocities(loop.plant.GetMyContextFromRoot(root_context))
    context = loop.sensing_delay.GetMyMutableContextFromRoot(root_context)
    size = context.get_discrete_state_vector().size()
    context.SetDiscreteState(np.tile(x, size // len(x)))


def _EffortLimits(robot) -> np.ndarray:
    """Each joint's `<limit effort>` (N·m) in the URDF (Drake keeps it on the
    actuators a `<transmission>` makes, and the maker's URDF has none)."""
    import xml.etree.ElementTree as ET
    limits = {j.get("name"): j.find("limit") for j in ET.parse(robot).getroot().iter("joint")}
    try:
        return np.array([float(limits[name].get("effort")) for name in JOINTS])
    except (KeyError, AttributeError, TypeError, ValueError):
        raise ScenarioError(f"robot: {robot} gives no <limit effort> for every one of "
                            f"{list(JOINTS)}") from None


def _ActionToCommand(params, n):
    """The actuator's command [q*; 0; 0] (3n) from the action and, with a gait,
    its offset ([action; offset], 2n): q* = pose + scale·action (+ offset). A
    stateless AffineSystem."""
    inputs = [params.action_scale * np.eye(n)] + ([np.eye(n)] if params.gait != "none" else [])
    D = np.vstack([np.hstack(inputs), np.zeros((2 * n, n * len(inputs)))])
    y0 = np.concatenate([params.standing_pose, np.zeros(2 * n)])
    return AffineSystem(np.zeros((0, 0)), np.zeros((0, n * len(inputs))), np.zeros(0),
                        np.zeros((3 * n, 0)), D, y0)


def _Trot(params):
    """The trot of `gait_*` for ANYmal C's legs: each leg's flexion folds by
    lift and its knee by twice that, in the standing pose's sense (the foot
    rises straight up: 7.5 cm for 0.2 rad at the hip, measured)."""
    pose = np.asarray(params.standing_pose).reshape(4, 3)
    fold = np.concatenate([[0.0, np.sign(hfe), 2.0 * np.sign(kfe)] for _, hfe, kfe in pose])
    return TrotGait(fold, np.repeat(np.arange(4), 3), TROT_PHASE, params.gait_frequency,
                    params.gait_lift, params.gait_push)


def _Oriented(builder, params, command, state, actuator):
    """Connects the actuator between the command and the joints' state; for the
    net, each drive in its mounting (`net_orientation`): commands and state in,
    effort out, times the joint's sign. Returns the effort port."""
    if params.actuator != "actuator_net":
        builder.Connect(command, actuator.GetInputPort("command"))
        builder.Connect(state, actuator.GetInputPort("state"))
        return actuator.GetOutputPort("effort")
    sign = np.diag(params.net_orientation)
    for port, size, name in ((command, 3, "command"), (state, 2, "state")):
        flip = builder.AddNamedSystem(f"{name}_in_drive_frame", MatrixGain(
            np.kron(np.eye(size), sign)))
        builder.Connect(port, flip.get_input_port())
        builder.Connect(flip.get_output_port(), actuator.GetInputPort(name))
    out = builder.AddNamedSystem("effort_in_joint_frame", MatrixGain(sign))
    builder.Connect(actuator.GetOutputPort("effort"), out.get_input_port())
    return out.get_output_port()


def _Actuator(params, n, effort_limit):
    if params.actuator == "ideal":
        return PdActuator(n, kp=params.position_gain, kd=params.velocity_gain,
                          effort_limit=effort_limit)
    try:
        model = LoadModel(params.actuator_model)
    except (FileNotFoundError, OSError) as e:
        raise ScenarioError(f"actuator_model: {e}") from None
    if params.time_step > model.sample_period + 1e-12:
        raise ScenarioError(f"time_step ({params.time_step} s) must be <= the net's "
                            f"sample period ({model.sample_period} s)")
    return ActuatorNet(model, n, model.sample_period)


def _JointStateSelector(plant, joints) -> np.ndarray:
    """The (24 × states) matrix taking [q; v] of `joints` out of the plant's state."""
    n, nq = len(joints), plant.num_positions()
    S = np.zeros((2 * n, plant.num_multibody_states()))
    for i, joint in enumerate(joints):
        S[i, joint.position_start()] = 1.0
        S[n + i, nq + joint.velocity_start()] = 1.0
    return S


def _FilterCollisions(plant, scene_graph, ground, base, feet):
    """Only the feet's spheres and the base's shapes touch the ground; nothing of
    the robot touches itself."""
    inspector = scene_graph.model_inspector()
    robot, touching = [], []
    for index in range(plant.num_bodies()):
        body = plant.get_body(BodyIndex(index))
        if body.index() == plant.world_body().index():
            continue
        for geometry in plant.GetCollisionGeometriesForBody(body):
            robot.append(geometry)
            sphere = isinstance(inspector.GetShape(geometry), Sphere)
            if body.index() == base.index() or (body in feet and sphere):
                touching.append(geometry)
    others = [g for g in robot if g not in touching]
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeWithin(GeometrySet(robot))
        .ExcludeBetween(GeometrySet([ground]), GeometrySet(others)))


def DrawMachine(loop: QuadrupedLoop, params: QuadrupedStation, plant_context, rng) -> dict:
    """Writes one machine of the randomisation into `plant_context` (bodies'
    masses and centres of mass, joints' origins, from the plant's defaults);
    returns the draws' extremes {mass_scale: [min, max], com_shift, joint_shift}
    (m). Every draw is u ∈ ±[floor, 1]·spread, its sign and size uniform."""
    plant = loop.plant

    def Draw(spread, size=None):
        magnitude = rng.uniform(params.spread_floor, 1.0, size) * spread
        return magnitude * rng.choice([-1.0, 1.0], size)

    scales, shifts, moves = [], [], []
    for index in range(plant.num_bodies()):
        body = plant.get_body(BodyIndex(index))
        mass = body.default_mass()
        if body.index() == plant.world_body().index() or not mass > 0.05:
            continue
        M = body.default_spatial_inertia()
        p = M.get_com()
        central = M.CalcRotationalInertia().ShiftToCenterOfMass(mass, p)
        scale = 1.0 + Draw(params.mass_spread)
        shift = Draw(params.com_spread, 3)
        body.SetSpatialInertiaInBodyFrame(plant_context, SpatialInertia.MakeFromCentralInertia(
            mass * scale, p + shift, central * scale))
        scales.append(scale)
        shifts.append(np.max(np.abs(shift)))
    for joint, X in zip(loop.joints, loop.joint_origins):
        move = Draw(params.joint_spread, 3)
        if X is None:  # the joint sits at its parent's origin: no frame to move
            continue
        joint.frame_on_parent().SetPoseInParentFrame(plant_context, RigidTransform(
            X.rotation(), X.translation() + move))
        moves.append(np.max(np.abs(move)))
    return dict(mass_scale=[float(min(scales)), float(max(scales))],
                com_shift=float(max(shifts)), joint_shift=float(max(moves)))
