"""The arm, torque-controlled, under the operational-space QP baseline.

    motion_generator ─► force_generator ─► qp_controller ─► plant ─► ft_sensor ─┐
                              ▲                 ▲ ▲ │          │                │
                              └── tool_state ◄──┼─┴─┼─ state ──┘                │
                                  payload_compensator ◄─ force_filter ◄─────────┘
                                  (tool acceleration ◄┘ from the QP's solution)

The same station (plant, world, sensor), reference and sensor chain as the
impedance loop; the desired wrench is the same `ForceGenerator` law with the
scenario's stiffness and damping, so the two controllers are compared on equal
terms. `MakeQpContactLoop` runs the 1-D contact experiment, or tracks any tool
trajectory from the same start (`diagrams.contact.tracking_experiment`).
"""

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.trajectories import PiecewisePose

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_station import (
    ROBOTS,
    ContactStation,
    ValidateContactStation,
)
from drakeloop.diagrams.contact.impedance_loop import (
    AddArmStation,
    AddForceSensing,
    ContactReference,
)
from drakeloop.systems.controllers.motion_generator import MotionGenerator
from drakeloop.systems.controllers.operational_space_qp_controller import (
    OperationalSpaceQpController,
)
from drakeloop.systems.robot_dynamics import PinocchioRobot

EXPORTED_OUTPUTS = ("state", "wrench", "interaction_wrench", "desired_pose",
                    "actuation", "qp_status", "solve_time", "net_actuation")


def _AddQpController(builder, scenario, station, trajectory, compiled):
    plant, arm, kinematics = station.plant, station.arm, station.kinematics
    robot = ROBOTS[scenario.robot]
    p = scenario.qp
    period = scenario.controller_period
    motion = builder.AddNamedSystem("motion_generator", MotionGenerator(
        trajectory, scenario.motion_period))
    X_TS = (plant.GetFrameByName(robot.tool_frame, arm).GetFixedPoseInBodyFrame()
            .inverse())
    state = plant.get_state_output_port(arm)
    _, compensator, generator = AddForceSensing(
        builder, scenario, kinematics, state, station.sensor, motion,
        dict(p_TS_T=X_TS.translation(), payload_mass=station.tool_mass,
             p_SC_S=station.p_SC_S, inertia_C_S=np.zeros(3)))
    controller = builder.AddNamedSystem("qp_controller", OperationalSpaceQpController(
        PinocchioRobot(FindAsset(robot.urdf)), robot.tool_frame, period,
        virtual_mass=p.virtual_mass, force_feedback=p.force_feedback,
        posture=station.geometry.q0, posture_gains=p.posture_gains,
        lookahead=p.lookahead, acceleration_frame=robot.tool_body, compiled=compiled))
    builder.Connect(state, controller.GetInputPort("estimated_state"))
    builder.Connect(generator.GetOutputPort("desired_wrench"),
                    controller.GetInputPort("desired_wrench"))
    builder.Connect(compensator.GetOutputPort("interaction_wrench"),
                    controller.GetInputPort("interaction_wrench"))
    builder.Connect(controller.GetOutputPort("actuation"),
                    plant.get_actuation_input_port(arm))
    builder.Connect(controller.GetOutputPort("frame_acceleration"),
                    compensator.GetInputPort("acceleration"))
    exported = dict(
        state=state, wrench=station.sensor.GetOutputPort("wrench"),
        interaction_wrench=compensator.GetOutputPort("interaction_wrench"),
        desired_pose=motion.GetOutputPort("desired_pose"),
        actuation=controller.GetOutputPort("actuation"),
        qp_status=controller.GetOutputPort("status"),
        solve_time=controller.GetOutputPort("solve_time"),
        net_actuation=plant.get_net_actuation_output_port(arm))
    for name in EXPORTED_OUTPUTS:
        builder.ExportOutput(exported[name], name)


def MakeQpContactLoop(scenario: ContactStation, *, meshcat=None,
                      trajectory: PiecewisePose | None = None,
                      compiled: bool | None = None) -> Diagram:
    """The contact experiment's arm under the QP: the tool starts
    `start_height` above the surface; by default the reference is held
    `reference_depth` inside it (`ContactReference`), or follows `trajectory`.
    `compiled`: the controller's (None: compiled where a compiler is found).
    Exported outputs: `EXPORTED_OUTPUTS`."""
    ValidateContactStation(scenario)
    builder = DiagramBuilder()
    station = AddArmStation(builder, scenario, torque_controlled=True)
    _AddQpController(builder, scenario, station,
                     trajectory or ContactReference(scenario, station.geometry),
                     compiled)
    if meshcat is not None:
        MeshcatVisualizer.AddToBuilder(
            builder, station.scene_graph, meshcat,
            MeshcatVisualizerParams(publish_period=1 / 32))
    diagram = builder.Build()
    diagram.set_name("qp_contact_loop")
    diagram.effect_values = station.effect_values  # see impedance_loop.ApplyEffects
    return diagram
