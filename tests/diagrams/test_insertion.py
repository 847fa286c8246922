"""The insertion task: the fixture's geometry, the nominal insertion's law, and
the nominal insertion in closed loop on the impedance loop (hydroelastic)."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.impedance_loop import ApplyEffects
from drakeloop.diagrams.insertion.hole_fixture import AddHoleFixture
from drakeloop.diagrams.insertion.insertion_loop import (
    MakeInsertionLoop,
    PeakForce,
    RunInsertion,
)
from drakeloop.diagrams.insertion.insertion_station import (
    PEG_RADIUS,
    HoleParams,
    InsertionStation,
)
from drakeloop.diagrams.scenario import LoadSetup, WithOverrides
from drakeloop.errors import ScenarioError
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers.spiral_search_insertion import (
    APPROACH,
    INSERT,
    SEARCH,
    SpiralSearchInsertion,
)


def test_the_hole_is_the_pegs_radius_plus_the_clearance_and_has_a_floor():
    scenario = InsertionStation(hole=HoleParams(offset_x=0.002, offset_y=-0.001))
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.001)
    AddHoleFixture(plant, scenario)
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    query = scene_graph.get_query_output_port().Eval(
        scene_graph.GetMyContextFromRoot(context))
    hole = scenario.hole
    centre = np.array([0.452, 0.129])  # the believed position plus the offset
    R = PEG_RADIUS + hole.clearance

    def Nearest(p):
        return min(d.distance for d in query.ComputeSignedDistanceToPoint(p))

    mid = hole.fixture_height - hole.depth / 2
    assert Nearest([*centre, mid]) == pytest.approx(R, abs=1e-9)  # R < depth / 2
    # toward a wall's middle: 1 mm inside the wall; toward a corner of the
    # polygon the wall is R / cos(π / sides) away
    face = centre + (R + 0.001) * np.array([1.0, 0.0])
    assert Nearest([*face, mid]) == pytest.approx(-0.001, abs=1e-9)
    corner = np.pi / hole.sides
    inside = centre + 0.999 * R / math.cos(corner) * np.array(
        [math.cos(corner), math.sin(corner)])
    assert Nearest([*inside, mid]) > 0
    # the floor: the hole's depth below the top, on the axis
    floor = hole.fixture_height - hole.depth
    assert Nearest([*centre, floor + 0.002]) == pytest.approx(0.002, abs=1e-9)


def _Search(kinematics, X_WT0, **kwargs):
    settings = dict(approach_speed=0.01, press_depth=0.004, pitch=0.0015,
                    spiral_speed=0.004, spiral_radius=0.003, drop=0.002,
                    insert_speed=0.01, insert_depth=0.02, period=0.01)
    settings.update(kwargs)
    return SpiralSearchInsertion(kinematics, X_WT0, [0.45, 0.13, 0.04], **settings)


def _Step(system, context):
    update = system.EvalUniquePeriodicDiscreteUpdate(context)
    for group in range(update.num_groups()):
        context.SetDiscreteState(group, update.get_vector(group).CopyToVector())
    pose = system.GetOutputPort("desired_pose").Eval(context)
    return pose[:3], system.GetOutputPort("phase").Eval(context)[0]


def test_the_search_approaches_presses_spirals_and_inserts_where_the_tip_drops():
    kinematics = ArmKinematics(FindAsset("arm6/arm6_peg.urdf"), "tcp")
    R_down = RotationMatrix.MakeXRotation(np.pi)
    p0 = np.array([0.45, 0.13, 0.06])
    q0 = kinematics.SolveToolPose(R_down.matrix(), p0, (
        math.pi, -1.5, 2.1, -2.2, -1.5708, -1.5708))
    system = _Search(kinematics, RigidTransform(R_down, p0))
    context = system.CreateDefaultContext()
    state = system.GetInputPort("estimated_state")
    state.FixValue(context, np.concatenate([q0, np.zeros(6)]))  # the tip held at p0
    # approach: 0.1 mm per 10 ms step down to 4 mm below the top (0.036)
    p, phase = _Step(system, context)
    assert phase == APPROACH and p[2] == pytest.approx(0.06 - 1e-4)
    steps = 1
    while phase == APPROACH:
        p, phase = _Step(system, context)
        steps += 1
    # 24 mm in 240 steps (one more where the sum of the steps rounds above)
    assert steps in (240, 241) and p[2] == pytest.approx(0.036, abs=1e-12)
    assert phase == SEARCH
    # the spiral: r = pitch·θ/2π, 40 µm of path per step, out to 3 mm
    radii, angles = [], []
    for _ in range(2000):
        p, phase = _Step(system, context)
        offset = p[:2] - [0.45, 0.13]
        radii.append(np.linalg.norm(offset))
        angles.append(np.unwrap([0.0, math.atan2(offset[1], offset[0])])[1])
    theta = np.unwrap(angles)
    spiral = np.array(radii) < 0.003 - 1e-9
    np.testing.assert_allclose(np.array(radii)[spiral],
                               0.0015 * theta[spiral] / (2 * np.pi), rtol=1e-9)
    assert max(radii) == pytest.approx(0.003) and not spiral[-1]
    path = np.sum(np.linalg.norm(np.diff(
        np.c_[np.array(radii) * np.cos(theta), np.array(radii) * np.sin(theta)],
        axis=0), axis=1))
    assert path == pytest.approx(1999 * 4e-5, rel=0.01)  # chords of 40 µm arcs
    # the tip drops 2.5 mm below the top, 1 mm off the believed centre: insert
    # from there, straight down at 0.1 mm per step
    q_in = kinematics.SolveToolPose(R_down.matrix(), np.array([0.451, 0.13, 0.0375]),
                                    q0)
    state.FixValue(context, np.concatenate([q_in, np.zeros(6)]))
    z = p[2]
    p, phase = _Step(system, context)
    assert phase == INSERT
    np.testing.assert_allclose(p, [0.451, 0.13, z - 1e-4], atol=1e-6)
    for _ in range(1000):
        p, phase = _Step(system, context)
    assert p[2] == pytest.approx(0.04 - 0.02 - 0.004)  # at depth, pressing


def _Nominal(**overrides):
    return WithOverrides(LoadSetup("insertion"), overrides)


def test_the_nominal_insertion_succeeds_at_the_nominal_parameters():
    run = RunInsertion(_Nominal())
    assert run.success and run.depth >= 0.02
    assert run.time < 5.0  # 2 cm of approach at 1 cm/s, 2 cm in at 1 cm/s
    # a straight drop: the peg never touches the fixture hard
    assert run.peak_force < 5.0


def test_a_two_millimetre_offset_needs_the_search():
    """2 mm is beyond the chamfer (0.5 mm) and the clearance (0.5 mm): without
    the search the peg stays on the fixture's top; the spiral finds the hole."""
    held = RunInsertion(_Nominal(**{"hole.offset_x": 0.002,
                                    "search.spiral_speed": 0.0, "duration": 3.5}))
    assert not held.success and held.depth < 1e-3  # pressed on the top
    found = RunInsertion(_Nominal(**{"hole.offset_x": 0.002}))
    assert found.success and found.depth >= 0.02
    # the press during the search is the largest 10 ms mean (about 40 N: 4 mm
    # below the top against the impedance's stiffness); the landing on the
    # stiff fixture the largest force at one plant step (about 120 N); a loop
    # that fought the fixture would reach the kN range
    assert 20.0 < found.peak_force < 60.0
    assert found.peak_force < found.step_peak_force < 200.0


def test_the_peak_force_is_the_largest_mean_over_the_force_window():
    peak = PeakForce(InsertionStation(force_window=0.01))  # controller at 2 ms
    peak.Add(0.001, 500.0)  # before the controller's first tick: the raw sensor
    for k in range(2, 40):
        peak.Add(k * 1e-3, 100.0 if k == 20 else 5.0)
    peak.Add(0.039, 5.0)  # the same step again
    assert peak.step_peak == 100.0
    assert peak.peak == pytest.approx((9 * 5.0 + 100.0) / 10)


def test_the_windowed_peak_settles_as_the_plant_step_shrinks_and_one_steps_does_not():
    """The first touch of the stiff fixture lasts about a plant step: the force
    at that step grows as the step shrinks, the largest 10 ms mean does not."""
    coarse, fine = (RunInsertion(_Nominal(**{
        "hole.offset_x": 0.0015, "duration": 2.5, "time_step": step}))
        for step in (0.001, 0.00025))
    assert fine.step_peak_force > 2.0 * coarse.step_peak_force  # 108 → 267 N
    assert fine.peak_force == pytest.approx(coarse.peak_force, rel=0.1)  # 43, 41 N


def test_the_peg_weighs_its_true_mass_on_the_sensor_and_the_controller_keeps_the_urdfs():
    # the URDF's peg: 0.25 kg, its centre of mass on the tool axis
    g, mass = 9.81, 0.25
    heavier = WithOverrides(InsertionStation(), {"peg.mass_scale": 1.15,
                                                 "peg.com_offset_x": 0.02})
    loop = MakeInsertionLoop(heavier)
    simulator = Simulator(loop)
    ApplyEffects(loop, simulator.get_mutable_context())
    simulator.AdvanceTo(0.3)  # at rest above the hole
    context = simulator.get_context()
    wrench = loop.GetOutputPort("wrench").Eval(context)
    np.testing.assert_allclose(np.linalg.norm(wrench[:3]), 1.15 * mass * g, rtol=1e-3)
    # its moment about the sensor: the weight at 2 cm off the axis
    np.testing.assert_allclose(np.linalg.norm(wrench[3:]), 1.15 * mass * g * 0.02,
                               rtol=1e-3)
    # the controller removes the URDF's weight: the extra 15 % is left over
    interaction = loop.GetOutputPort("interaction_wrench").Eval(context)
    np.testing.assert_allclose(np.linalg.norm(interaction[:3]), 0.15 * mass * g,
                               rtol=0.05)


def test_the_scenario_is_checked_naming_the_field():
    with pytest.raises(ScenarioError, match="hole.clearance must be > 0"):
        _Nominal(**{"hole.clearance": 0.0})
    with pytest.raises(ScenarioError, match="success_depth must not exceed hole.depth"):
        _Nominal(**{"success_depth": 0.05})
    with pytest.raises(ScenarioError, match="search.drop"):
        _Nominal(**{"search.drop": 0.03})
    with pytest.raises(ScenarioError, match="robot: unknown robot"):
        _Nominal(robot="arm7")
    with pytest.raises(ScenarioError, match="force_window must be at least time_step"):
        _Nominal(force_window=0.0005)


@pytest.mark.parametrize("variant", ["arm6_peg", "arm6_gear"])
def test_the_peg_variant_is_the_same_arm_with_another_tool(variant):
    """arm6_peg.urdf (and the gear stage's arm6_gear.urdf) is a copy of arm6.urdf
    but for the tool: the joints, their placements, the links' inertias and the
    flange (sensor) frame agree."""
    import pinocchio as pin
    arm = pin.buildModelFromUrdf(str(FindAsset("arm6/arm6.urdf")))
    peg = pin.buildModelFromUrdf(str(FindAsset(f"arm6/{variant}.urdf")))
    assert list(arm.names) == list(peg.names)
    for i in range(1, arm.njoints - 1):  # the last joint's body carries the tool
        assert arm.jointPlacements[i].isApprox(peg.jointPlacements[i], 1e-15)
        assert arm.inertias[i].isApprox(peg.inertias[i], 1e-15)
    flange = [arm.frames[arm.getFrameId("ft_sensor_joint")],
              peg.frames[peg.getFrameId("ft_sensor_joint")]]
    assert flange[0].placement.isApprox(flange[1].placement, 1e-15)
    tcp = peg.frames[peg.getFrameId("tcp")].placement
    flange_to_tcp = flange[1].placement.inverse() * tcp
    np.testing.assert_allclose(flange_to_tcp.translation, [0, 0, 0.08], atol=1e-15)
