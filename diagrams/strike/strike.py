"""The strike task as a Diagram: a joint-space movement primitive drives arm6's
cascaded position controllers; a paddle on the flange strikes a free ball off a
tee; the rollout ends where the ball first touches the floor.

    DmpSource ─► CascadedPositionController ─► effort ─► plant (arm6 + paddle, ball,
        ▲ weights                                   ▲     tee, floor; frictional
        │ (Context parameter)        estimated_state └──── point contact)

Built once (`Strike(station)`); each rollout (`Strike.Landing`) sets the primitive's
weights in a fresh Context.
"""

from typing import NamedTuple

import numpy as np
from pydrake.geometry import (
    Box,
    CollisionFilterDeclaration,
    Cylinder,
    GeometrySet,
    Sphere,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    ContactModel,
    CoulombFriction,
)
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import MatrixGain

from drakeloop.descriptions import PopulatePackages
from drakeloop.diagrams.joint.joint_station import RobotFile, RobotUrdf
from drakeloop.diagrams.strike.strike_station import StrikeStation
from drakeloop.systems.controllers.cascaded_position_controller import (
    CascadedPositionController,
)
from drakeloop.systems.primitives.discrete_dmp import DiscreteDmp, Imitate
from drakeloop.systems.primitives.dmp_source import DmpSource

TEE_RADIUS = 0.012  # m


class Landing(NamedTuple):
    """Where a rollout's ball first touched the floor: point (2,) m, its
    distance to the target (m), the time (s), and whether the paddle hit it
    (False: the rollout ran to flight_limit and `point` is where the ball was)."""
    point: np.ndarray
    error: float
    time: float
    hit: bool


def Demonstration(station: StrikeStation, period: float = 0.001) -> DiscreteDmp:
    """The primitive imitated from a minimum-jerk swing from `start` to
    `swing_end` over `swing_duration` (the demonstration a user would record)."""
    t = np.arange(0.0, station.swing_duration + period / 2, period)
    s = t / station.swing_duration
    jerk = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    start, end = np.asarray(station.start), np.asarray(station.swing_end)
    return Imitate(t, start + np.outer(jerk, end - start), station.weights_per_joint)


class Strike:
    """The task's diagram and its rollouts.

    Args:
        station: the scenario's setup.
        dmp: the swing (default `Demonstration(station)`).
        meshcat: optional, to watch or record the strike.
    """

    def __init__(self, station: StrikeStation, dmp: DiscreteDmp | None = None,
                 meshcat=None):
        self.station = station
        self.dmp = dmp if dmp is not None else Demonstration(station)
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, station.time_step)
        plant.set_name("plant")
        plant.set_contact_model(ContactModel.kPoint)
        parser = Parser(plant)
        arm_station = _AsJointStation(station)
        PopulatePackages(parser.package_map(), RobotFile(arm_station))
        arm = parser.AddModels(str(RobotUrdf(arm_station)))[0]
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link", arm),
                         RigidTransform([0.0, 0.0, station.pedestal_height]))
        friction = CoulombFriction(station.friction, station.friction)
        size = np.asarray(station.paddle_size)
        paddle = plant.AddRigidBody("paddle", arm, SpatialInertia(
            station.paddle_mass, np.zeros(3), UnitInertia.SolidBox(*size)))
        plant.WeldFrames(plant.GetFrameByName("tcp", arm), paddle.body_frame(),
                         RigidTransform([0.0, 0.0, size[2] / 2]))
        paddle_geometry = plant.RegisterCollisionGeometry(
            paddle, RigidTransform(), Box(*size), "paddle", friction)
        plant.RegisterVisualGeometry(paddle, RigidTransform(), Box(*size), "paddle",
                                     [0.8, 0.2, 0.1, 1.0])
        r = station.ball_radius
        self._ball = plant.AddRigidBody("ball", plant.AddModelInstance("ball"), SpatialInertia(
            station.ball_mass, np.zeros(3), UnitInertia.SolidSphere(r)))
        plant.RegisterCollisionGeometry(self._ball, RigidTransform(), Sphere(r), "ball",
                                        friction)
        plant.RegisterVisualGeometry(self._ball, RigidTransform(), Sphere(r), "ball",
                                     [0.9, 0.9, 0.1, 1.0])
        world = plant.world_body()
        tee_top = station.tee[2] - r
        tee = plant.RegisterCollisionGeometry(
            world, RigidTransform([*station.tee[:2], tee_top / 2]),
            Cylinder(TEE_RADIUS, tee_top), "tee", friction)
        plant.RegisterVisualGeometry(world, RigidTransform([*station.tee[:2], tee_top / 2]),
                                     Cylinder(TEE_RADIUS, tee_top), "tee",
                                     [0.3, 0.3, 0.3, 1.0])
        # A slab, not a HalfSpace: Drake warns on every build that rigid half
        # spaces have no deformable contact.
        plant.RegisterCollisionGeometry(world, RigidTransform([0.0, 0.0, -0.05]),
                                        Box(10.0, 10.0, 0.1), "floor", friction)
        h = station.pedestal_height  # seen only: the base is welded in place
        plant.RegisterVisualGeometry(world, RigidTransform([0.0, 0.0, h / 2]),
                                     Cylinder(0.08, h), "pedestal", [0.4, 0.4, 0.45, 1.0])
        plant.RegisterVisualGeometry(world, RigidTransform([*station.target, 0.0005]),
                                     Cylinder(0.03, 0.001), "target", [0.1, 0.7, 0.1, 1])
        plant.Finalize()
        scene_graph.collision_filter_manager().Apply(  # the paddle swings through the tee
            CollisionFilterDeclaration().ExcludeBetween(GeometrySet(paddle_geometry),
                                                        GeometrySet(tee)))

        source = builder.AddSystem(DmpSource(self.dmp))
        source.set_name("primitive")
        controller = builder.AddSystem(CascadedPositionController(6, station.time_step))
        controller.set_name("controller")
        builder.Connect(source.GetOutputPort("desired_position"),
                        controller.GetInputPort("position_reference"))
        arm_state = builder.AddSystem(MatrixGain(_ArmRows(plant, arm)))
        builder.Connect(plant.get_state_output_port(), arm_state.get_input_port())
        builder.Connect(arm_state.get_output_port(),
                        controller.GetInputPort("estimated_state"))
        builder.Connect(controller.GetOutputPort("effort"),
                        plant.get_actuation_input_port(arm))
        if meshcat is not None:
            from pydrake.geometry import MeshcatVisualizer
            MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)
        self.diagram = builder.Build()
        self.plant, self.source, self.controller = plant, source, controller
        self._arm = arm

    def Context(self, weights=None):
        """A fresh root Context at the swing's start, ball at rest on the tee,
        with the primitive's `weights` (n, m) (default the demonstration's)."""
        s = self.station
        context = self.diagram.CreateDefaultContext()
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        self.plant.SetPositions(plant_context, self._arm, s.start)
        self.plant.SetFreeBodyPose(plant_context, self._ball, RigidTransform(s.tee))
        c = s.controller
        self.controller.SetGains(
            self.controller.GetMyMutableContextFromRoot(context),
            position_gain=c.position_gain, velocity_gain=c.velocity_gain,
            effort_gain=c.effort_gain, output_limit=c.output_limit)
        if weights is not None:
            self.source.SetWeights(self.source.GetMyMutableContextFromRoot(context),
                                   weights)
        return context

    def BallPosition(self, context) -> np.ndarray:
        plant_context = self.plant.GetMyContextFromRoot(context)
        return self.plant.EvalBodyPoseInWorld(plant_context, self._ball).translation()

    def Landing(self, weights=None, *, meshcat=None) -> Landing:
        """One rollout: where the ball lands, with the primitive's `weights`."""
        s = self.station
        context = self.Context(weights)
        simulator = Simulator(self.diagram, context)
        start = np.asarray(s.tee)
        touched = []

        def Monitor(root):
            p = self.BallPosition(root)
            moved = np.linalg.norm(p[:2] - start[:2]) > s.ball_radius
            if moved and p[2] <= s.ball_radius + 1e-3:
                touched.append(root.get_time())
                return EventStatus.ReachedTermination(self.diagram, "landed")
            return EventStatus.Succeeded()
        simulator.set_monitor(Monitor)
        if meshcat is not None:
            from drakeloop.diagrams.meshcat_view import BodyOrigins, FramePoints
            plant_context = self.plant.GetMyContextFromRoot(context)
            FramePoints(meshcat, [*BodyOrigins(self.plant, plant_context),
                                  [*s.target, 0.0]])
            meshcat.StartRecording()
        simulator.AdvanceTo(s.flight_limit)
        if meshcat is not None:
            meshcat.StopRecording()
            meshcat.PublishRecording()
        p = self.BallPosition(simulator.get_context())
        error = float(np.linalg.norm(p[:2] - np.asarray(s.target)))
        hit = np.linalg.norm(p[:2] - start[:2]) > s.ball_radius
        return Landing(p[:2].copy(), error, simulator.get_context().get_time(), bool(hit))


def _ArmRows(plant, arm) -> np.ndarray:
    """[q; v] of the arm (12) from the plant's whole state (the ball's too)."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    rows = np.zeros((12, nq + nv))
    q = plant.GetPositionsFromArray(arm, np.arange(nq, dtype=float)).astype(int)
    v = plant.GetVelocitiesFromArray(arm, np.arange(nv, dtype=float)).astype(int)
    rows[np.arange(6), q] = 1.0
    rows[6 + np.arange(6), nq + v] = 1.0
    return rows


def _AsJointStation(station: StrikeStation):
    from drakeloop.diagrams.joint.joint_station import JointStation
    return JointStation(robot=station.robot)
