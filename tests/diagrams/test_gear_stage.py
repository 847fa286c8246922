"""The insertion task's gear stage: the pin gears' geometry, the search's wiggle,
and the sun pushed onto three free planets in closed loop (hydroelastic)."""

import math

import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.impedance_loop import ApplyEffects
from drakeloop.diagrams.insertion.insertion_loop import MakeInsertionLoop
from drakeloop.diagrams.scenario import LoadSetup, WithOverrides
from drakeloop.errors import ScenarioError
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers.spiral_search_insertion import (
    APPROACH,
    SEARCH,
    SpiralSearchInsertion,
)

CENTRE = np.array([0.45, 0.13])  # the scenario's carrier, believed and true
MID = 0.04 - 0.015  # half way down the planets' 30 mm face


def _Gear(**overrides):
    return WithOverrides(LoadSetup("insertion_gear"), overrides)


def test_the_pins_and_hubs_stand_where_the_pin_gears_put_them():
    """Sun and planets of 10 pins on 10 mm pitch radii, pins of 1.2 mm, 0.5 mm
    clearance: each hub 10 − 1.2 − 0.5 = 8.3 mm in radius; planet 0's centre
    20 mm from the sun's on x, its pin 5 (at 180°, unturned) at 10 mm."""
    loop = MakeInsertionLoop(_Gear())
    context = loop.CreateDefaultContext()
    scene_graph = loop.GetSubsystemByName("scene_graph")
    query = scene_graph.get_query_output_port().Eval(
        scene_graph.GetMyContextFromRoot(context))

    def Nearest(p):
        return min(d.distance for d in query.ComputeSignedDistanceToPoint(p))

    # 8.55 mm out on x: 10 − 8.55 − 1.2 = 0.25 mm from planet 0's pin 5
    assert Nearest([*(CENTRE + [0.00855, 0.0]), MID]) == pytest.approx(2.5e-4, abs=1e-9)
    # 8.5 mm from planet 0's centre towards 162° (between pins 4 and 5, 3.25 mm
    # from each pin's axis): 0.2 mm from the hub
    planet = CENTRE + [0.020, 0.0]
    towards = np.array([math.cos(math.radians(162)), math.sin(math.radians(162))])
    assert Nearest([*(planet + 0.0085 * towards), MID]) == pytest.approx(2e-4, abs=1e-9)
    # the sun, 2 cm above: 15 mm up its axis from its tip is 8.3 mm inside its hub
    plant = loop.GetSubsystemByName("plant")
    X_WT = plant.GetFrameByName("tcp").CalcPoseInWorld(plant.GetMyContextFromRoot(context))
    assert Nearest(X_WT @ np.array([0.0, 0.0, -0.015])) == pytest.approx(-0.0083, abs=1e-9)
    # its pin 0 on the tool's x at 10 mm: 11.5 mm out is 0.3 mm beyond that pin
    assert Nearest(X_WT @ np.array([0.0115, 0.0, -0.015])) == pytest.approx(3e-4, abs=1e-9)


def test_the_search_turns_the_tool_to_and_fro_once_it_searches():
    """±0.05 rad at 2 Hz about the vertical from the search on: yaw =
    0.05·sin(4π·τ), its rate the change over each 10 ms period."""
    kinematics = ArmKinematics(FindAsset("arm6/arm6_gear.urdf"), "tcp")
    R_down = RotationMatrix.MakeXRotation(np.pi)
    p0 = np.array([0.45, 0.13, 0.06])
    q0 = kinematics.SolveToolPose(R_down.matrix(), p0, (
        math.pi, -1.5, 2.1, -2.2, -1.5708, -1.5708))
    system = SpiralSearchInsertion(
        kinematics, RigidTransform(R_down, p0), [0.45, 0.13, 0.04], approach_speed=0.01,
        press_depth=0.004, pitch=0.0015, spiral_speed=0.004, spiral_radius=0.003,
        drop=0.002, insert_speed=0.01, insert_depth=0.02, period=0.01,
        wiggle_angle=0.05, wiggle_frequency=2.0)
    context = system.CreateDefaultContext()
    system.GetInputPort("estimated_state").FixValue(
        context, np.concatenate([q0, np.zeros(6)]))

    def Step():
        update = system.EvalUniquePeriodicDiscreteUpdate(context)
        for group in range(update.num_groups()):
            context.SetDiscreteState(group, update.get_vector(group).CopyToVector())
        pose = system.GetOutputPort("desired_pose").Eval(context)
        R = RotationMatrix(Quaternion(pose[3:] / np.linalg.norm(pose[3:])))
        yaw = math.atan2(*(R.matrix() @ R_down.matrix().T)[[1, 0], 0])
        return (yaw, system.GetOutputPort("desired_velocity").Eval(context)[5],
                system.GetOutputPort("phase").Eval(context)[0])

    yaw, rate, phase = Step()
    while phase == APPROACH:
        assert yaw == 0.0 and rate == 0.0
        yaw, rate, phase = Step()
    assert phase == SEARCH
    yaws = [yaw]
    for _ in range(60):
        yaws.append(Step()[0])
    tau = 0.01 * np.arange(1, 62)
    np.testing.assert_allclose(yaws, 0.05 * np.sin(4 * np.pi * tau), atol=1e-12)
    _, rate, _ = Step()
    assert rate == pytest.approx(0.05 * (math.sin(4 * np.pi * 0.62)
                                         - math.sin(4 * np.pi * 0.61)) / 0.01)


def _Push(setup, duration):
    """Runs the gear scenario `duration` s or until the tip is at `success_depth`;
    returns the tip's deepest below the planets' top (m), each planet's turn
    from its start (rad) and the interaction force's norm at the end (N)."""
    loop = MakeInsertionLoop(setup)
    simulator = Simulator(loop)
    context = simulator.get_mutable_context()
    ApplyEffects(loop, context)
    plant = loop.GetSubsystemByName("plant")
    joints = [plant.GetJointByName(f"planet_joint_{k}") for k in range(3)]
    plant_context = plant.GetMyContextFromRoot(context)
    start = np.array([joint.get_angle(plant_context) for joint in joints])
    tcp = plant.GetFrameByName("tcp")
    deepest = -np.inf
    for t in np.arange(0.1, duration + 1e-9, 0.1):
        simulator.AdvanceTo(t)
        deepest = max(deepest, 0.04 - tcp.CalcPoseInWorld(plant_context).translation()[2])
        if deepest >= setup.success_depth:
            break
    turns = np.array([joint.get_angle(plant_context) for joint in joints]) - start
    force = np.linalg.norm(loop.GetOutputPort("interaction_wrench").Eval(
        loop.GetMyContextFromRoot(context))[:3])
    return deepest, turns, force


def test_the_sun_goes_onto_planets_out_of_mesh_and_turns_them_into_it():
    """The carrier 1.5 mm off, planet 0 standing pin to pin with the sun: the
    spiral and the wiggle seat the sun, the planets turning to let it in."""
    deepest, turns, force = _Push(
        _Gear(**{"hole.offset_x": 0.0015, "gear.planet_turn": 0.0}), 10.0)
    assert deepest >= 0.02 and force < 40.0  # in, as `insertion eval` counts it
    assert np.max(np.abs(turns)) > 0.02  # a planet turned (a pin pitch: 0.63 rad)


def test_without_the_search_or_the_wiggle_the_sun_stays_on_the_planets():
    """2 mm is four times the radial play: no search, no entry. The spiral
    without the wiggle leaves the sun jammed on the pins 1.5 mm off."""
    held, _, _ = _Push(_Gear(**{"hole.offset_x": 0.002, "search.spiral_speed": 0.0}), 3.5)
    assert held < 1e-3
    jammed, _, _ = _Push(_Gear(**{"hole.offset_x": 0.0015, "search.wiggle_angle": 0.0}), 6.0)
    assert jammed < 2e-3


def test_the_gear_stage_is_checked_naming_the_field():
    with pytest.raises(ScenarioError, match="gear.pin_radius"):
        _Gear(**{"gear.pin_radius": 0.0015})  # 3 + 0.5 mm > half a pitch, 3.14 mm
    with pytest.raises(ScenarioError, match="robot: 'arm6_peg' does not hold"):
        _Gear(robot="arm6_peg")
    with pytest.raises(ScenarioError, match="part: unknown part"):
        _Gear(part="planet")
    with pytest.raises(ScenarioError, match="hole.depth"):
        _Gear(**{"hole.depth": 0.065, "hole.fixture_height": 0.08})
