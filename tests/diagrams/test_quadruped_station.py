"""ANYmal C's locomotion station: the maker's robot, its actuators, what the
policy sees, and the per-episode machine draws."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.quadruped.quadruped_station import (
    JOINTS,
    NET_ORIENTATION,
    STANDING_POSE,
    DrawMachine,
    MakeQuadrupedLoop,
    QuadrupedStation,
)
from drakeloop.diagrams.scenario import LoadScenario, ValidateScenario
from drakeloop.errors import ScenarioError
from drakeloop.systems.actuators.actuator_net_model import ActuatorNetModel

G = 9.81


def _Run(loop, seconds, action=np.zeros(12), command=np.zeros(3)):
    context = loop.diagram.CreateDefaultContext()
    loop.diagram.GetInputPort("action").FixValue(context, action)
    loop.diagram.GetInputPort("command").FixValue(context, command)
    simulator = Simulator(loop.diagram, context)
    simulator.AdvanceTo(seconds)
    return context


def test_the_scenario_file_is_anymal_c_with_the_urdf_s_twelve_drives():
    setup = LoadScenario("anymal").setup
    loop = MakeQuadrupedLoop(setup)
    assert [j.name() for j in loop.joints] == list(JOINTS)
    assert loop.plant.num_actuators() == 12
    np.testing.assert_array_equal(loop.effort_limit, 80.0)  # <limit effort="80.0">
    context = loop.plant.CreateDefaultContext()
    assert loop.plant.CalcTotalMass(context) == pytest.approx(52.1, abs=0.1)


def test_standing_on_the_ideal_actuator_the_feet_carry_the_robot_s_weight():
    """Static equilibrium after settling: the ground's normal forces sum to m·g
    and the base is still (a physical law, not the code's numbers)."""
    loop = MakeQuadrupedLoop(QuadrupedStation(gait="none"))
    context = _Run(loop, 4.0)  # the stance sways for ~3 s on kd 1.5
    plant_context = loop.plant.GetMyContextFromRoot(context)
    results = loop.plant.get_contact_results_output_port().Eval(plant_context)
    normal = sum(abs(results.point_pair_contact_info(i).contact_force()[2])
                 for i in range(results.num_point_pair_contacts()))
    bodies = {loop.plant.get_body(results.point_pair_contact_info(i).bodyB_index()).name()
              for i in range(results.num_point_pair_contacts())} | {
        loop.plant.get_body(results.point_pair_contact_info(i).bodyA_index()).name()
        for i in range(results.num_point_pair_contacts())}
    mass = loop.plant.CalcTotalMass(plant_context)
    assert normal == pytest.approx(mass * G, rel=0.002)
    assert bodies - {"world"} == {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"}
    velocity = loop.plant.EvalBodySpatialVelocityInWorld(plant_context, loop.base)
    assert np.linalg.norm(velocity.translational()) < 2e-3


def test_the_ideal_actuator_is_a_pd_law_within_the_limits():
    """τ = kp·(q* − q) − kd·q̇ at a state set by hand, and clipped at 80 N·m."""
    params = QuadrupedStation(position_gain=50.0, velocity_gain=1.5, action_scale=0.5,
                              gait="none")
    loop = MakeQuadrupedLoop(params)
    context = loop.diagram.CreateDefaultContext()
    plant_context = loop.plant.GetMyMutableContextFromRoot(context)
    q = np.array(STANDING_POSE) + 0.1
    qdot = np.linspace(-1.0, 1.0, 12)
    for joint, angle, rate in zip(loop.joints, q, qdot):
        joint.set_angle(plant_context, angle)
        joint.set_angular_rate(plant_context, rate)
    action = np.linspace(-1.0, 1.0, 12)
    action[0] = 1e3  # the target 500 rad away: the limit
    loop.diagram.GetInputPort("action").FixValue(context, action)
    loop.diagram.GetInputPort("command").FixValue(context, np.zeros(3))
    effort = loop.diagram.GetOutputPort("effort").Eval(context)
    expected = 50.0 * (np.array(STANDING_POSE) + 0.5 * action - q) - 1.5 * qdot
    assert effort[0] == 80.0
    np.testing.assert_allclose(effort[1:], expected[1:], rtol=1e-12)


def test_the_actuator_net_drives_the_joints_each_in_its_mounting(tmp_path):
    """A net whose weights are zero gives its output bias as torque on every
    joint, whatever the state, signed by how the drive is mounted: the net is
    what drives the plant."""
    n_in, hidden = 6, 4
    model = ActuatorNetModel(
        sample_period=0.0025, history=[0.0, 0.01, 0.02],
        weights=[np.zeros((hidden, n_in)), np.zeros(hidden), np.zeros((1, hidden)),
                 np.zeros(1)],
        input_mean=np.zeros(n_in), input_std=np.ones(n_in), output_mean=7.0,
        output_std=1.0, effort_limit=40.0)
    folder = model.Save(tmp_path / "net")
    loop = MakeQuadrupedLoop(QuadrupedStation(actuator="actuator_net",
                                              actuator_model=str(folder)))
    context = _Run(loop, 0.01)
    np.testing.assert_allclose(loop.diagram.GetOutputPort("effort").Eval(context),
                               7.0 * np.array(NET_ORIENTATION))
    with pytest.raises(ScenarioError, match="actuator_model: actuator_net needs"):
        MakeQuadrupedLoop(QuadrupedStation(actuator="actuator_net"))
    with pytest.raises(ScenarioError, match=r"time_step \(0.005 s\) must be <= the net's"):
        MakeQuadrupedLoop(QuadrupedStation(actuator="actuator_net", time_step=0.005,
                                           actuator_model=str(folder)))


def test_the_observation_sees_gravity_velocities_and_the_command():
    """Base rolled by 0.3 rad and moving at 0.7 m/s along world x: gravity's
    direction in the base frame is [0, −sin 0.3, −cos 0.3], the base velocity
    in its frame is R_WBᵀ·[0.7, 0, 0], the command is passed through."""
    loop = MakeQuadrupedLoop(QuadrupedStation(gait="none"))
    context = loop.diagram.CreateDefaultContext()
    plant_context = loop.plant.GetMyMutableContextFromRoot(context)
    roll = 0.3
    loop.plant.SetFreeBodyPose(plant_context, loop.base,
                               RigidTransform(RollPitchYaw(roll, 0.0, 0.0), [0, 0, 0.6]))
    v = loop.plant.GetVelocities(plant_context)
    v[3:6] = [0.7, 0.0, 0.0]
    loop.plant.SetVelocities(plant_context, v)
    loop.diagram.GetInputPort("action").FixValue(context, np.zeros(12))
    loop.diagram.GetInputPort("command").FixValue(context, [0.5, -0.2, 0.9])
    observation = loop.diagram.GetOutputPort("observation").Eval(context)
    assert observation.shape == (108,)
    np.testing.assert_allclose(observation[:3], [0.0, -np.sin(roll), -np.cos(roll)],
                               atol=1e-12)
    np.testing.assert_allclose(observation[3:6], [0.7, 0.0, 0.0], atol=1e-12)  # roll about x
    np.testing.assert_allclose(observation[-3:], [0.5, -0.2, 0.9])
    np.testing.assert_allclose(observation[9:21], 0.0, atol=1e-12)  # the standing pose


def test_the_history_holds_the_last_three_errors_and_actions():
    """Sampled at mid-period: after the first three periods of a held action
    the history holds it three times, and the errors q* − q of those samples."""
    params = QuadrupedStation(gait="none")
    loop = MakeQuadrupedLoop(params)
    action = np.full(12, 0.2)
    context = _Run(loop, 3 * params.control_period, action)
    observation = loop.diagram.GetOutputPort("observation").Eval(context)
    errors, actions = observation[33:69], observation[69:105]
    np.testing.assert_allclose(actions, 0.2)
    # The newest error is the target against the joints at the last sample, at
    # 2.5 periods: they are moving towards it, so it is below the first one.
    first, newest = errors[24:36], errors[:12]
    np.testing.assert_allclose(first, 0.5 * 0.2, atol=0.06)
    assert np.all(np.abs(newest) <= np.abs(first) + 1e-9)


def test_a_drawn_machine_stays_within_its_spreads_and_a_floor_leaves_the_middle_out():
    params = QuadrupedStation(mass_spread=0.15, com_spread=0.02, joint_spread=0.02)
    loop = MakeQuadrupedLoop(params)
    nominal = loop.plant.CalcTotalMass(loop.plant.CreateDefaultContext())
    rng = np.random.default_rng(4)
    for _ in range(5):
        context = loop.plant.CreateDefaultContext()
        draws = DrawMachine(loop, params, context, rng)
        low, high = draws["mass_scale"]
        assert 0.85 <= low <= high <= 1.15
        assert draws["com_shift"] <= 0.02 and draws["joint_shift"] <= 0.02
        assert 0.85 * nominal < loop.plant.CalcTotalMass(context) < 1.15 * nominal
    outside = dataclasses.replace(params, mass_spread=0.25, spread_floor=0.6)
    draws = DrawMachine(loop, outside, loop.plant.CreateDefaultContext(), rng)
    scales = np.array(draws["mass_scale"])
    assert np.all(np.abs(scales - 1.0) >= 0.15 - 1e-12)  # outside the training ±15 %
    with pytest.raises(ScenarioError, match="spread_floor must be < 1"):
        ValidateScenario(LoadScenario("anymal", overrides=["spread_floor=1.0"]))


def test_the_net_in_its_mountings_carries_the_robot_as_the_ideal_actuator_does(tmp_path):
    """The project's ANYmal knee net (trained on the shared data when it is
    here): standing on it, the robot settles within 2 cm of where it settles on
    the ideal PD at the net's own slopes; mounted all alike (+1), the drives
    whose standing torque is negative ask the net for torques it never saw, and
    the robot sinks."""
    from drakeloop.learning.actuator_net.data import LoadAnymalWindows
    from drakeloop.learning.actuator_net.train import Train, TrainSettings
    folder = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "anymal_actuator"
    if not folder.exists():
        pytest.skip(f"{folder} is not here (the shared folder is missing)")
    net = Train([LoadAnymalWindows(folder)], TrainSettings()).Save(tmp_path / "net")

    def Height(**fields):
        loop = MakeQuadrupedLoop(QuadrupedStation(gait="none", **fields))
        context = _Run(loop, 3.0)
        plant_context = loop.plant.GetMyContextFromRoot(context)
        return loop.plant.EvalBodyPoseInWorld(plant_context, loop.base).translation()[2]

    ideal = Height()
    assert 0.4 < ideal < 0.5  # crouched on 50 N·m/rad, from 0.6 m
    assert Height(actuator="actuator_net", actuator_model=str(net)) == \
        pytest.approx(ideal, abs=0.02)
    assert Height(actuator="actuator_net", actuator_model=str(net),
                  net_orientation=[1.0] * 12) < ideal - 0.1


def test_bad_fields_are_refused_naming_them():
    with pytest.raises(ScenarioError, match=r"actuator 'sea': known are \['ideal', "):
        LoadScenario("anymal", overrides=["actuator=sea"])
    with pytest.raises(ScenarioError, match="control_period .* must be a whole number "
                                            "of time_step"):
        LoadScenario("anymal", overrides=["control_period=0.006"])
    with pytest.raises(ScenarioError, match=r"sensing_delay \(0.003 s\) must be a whole"):
        LoadScenario("anymal", overrides=["sensing_delay=0.003"])
    with pytest.raises(ScenarioError, match="standing_pose must have 12 entries"):
        LoadScenario("anymal", overrides=["standing_pose=[0.0]"])


def test_the_trot_with_no_action_lifts_the_diagonal_pairs_in_turn():
    """The ideal actuator, the action held at zero, the trot (2 Hz) alone for
    3 s after 1 s: each foot is off the ground part of the time, the feet of a
    diagonal pair (LF with RH, RF with LH) together, and the two pairs never
    all at once: the robot on two feet at a time, as a trot is."""
    from drakeloop.diagrams.quadruped.quadruped_station import FOOT_CENTRE, FOOT_RADIUS
    loop = MakeQuadrupedLoop(QuadrupedStation())
    context = loop.diagram.CreateDefaultContext()
    loop.diagram.GetInputPort("action").FixValue(context, np.zeros(12))
    loop.diagram.GetInputPort("command").FixValue(context, np.zeros(3))
    simulator = Simulator(loop.diagram, context)
    plant_context = loop.plant.GetMyContextFromRoot(context)
    airborne = []
    for k in range(1, 1601):  # 4 s at 2.5 ms
        simulator.AdvanceTo(k * 0.0025)
        if k > 400:
            airborne.append([(loop.plant.EvalBodyPoseInWorld(plant_context, foot)
                              @ FOOT_CENTRE)[2] - FOOT_RADIUS > 0.01 for foot in loop.feet])
    airborne = np.array(airborne)  # LF, RF, LH, RH
    assert np.all(airborne.mean(axis=0) > 0.1)
    first, second = airborne[:, [0, 3]].any(axis=1), airborne[:, [1, 2]].any(axis=1)
    assert not np.any(first & second)
    together = airborne[:, 0] == airborne[:, 3]
    assert together.mean() > 0.8 and (airborne[:, 1] == airborne[:, 2]).mean() > 0.8
