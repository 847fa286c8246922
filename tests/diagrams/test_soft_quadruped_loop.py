"""The soft quadruped's diagram and environment: the chambers' torque map by
hand, and laws of the symmetric robot (no drift under symmetric inflation; the
gait of the opposite chambers walks it back exactly as far)."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as GymnasiumCheck
from stable_baselines3.common.env_checker import check_env as Sb3Check

from drakeloop.diagrams.quadruped.soft_quadruped_loop import (
    BENCHMARK_GAIT,
    LEGS,
    ChamberTorques,
    MakeSoftQuadrupedLoop,
)
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.learning.mbrl.env import ForwardVelocity, SoftQuadrupedEnv


def test_one_chamber_bends_its_leg_at_both_joints_and_sweeps_it():
    params = LoadScenario("soft_quadruped").setup
    loop = MakeSoftQuadrupedLoop(params)
    plant = loop.plant
    B = ChamberTorques(plant, plant.GetModelInstanceByName("soft_quadruped"), params)
    pressures = np.zeros(8)
    pressures[0] = 40.0  # front_left's chamber a only
    tau = B @ pressures
    expected = np.zeros(plant.num_actuated_dofs())
    for joint, value in (("front_left_sweep", 1.5e-4 * 40),
                         ("front_left_bend_inner", 3e-4 * 40),
                         ("front_left_bend_outer", 3e-4 * 40)):
        expected[plant.GetJointActuatorByName(f"{joint}_chambers").input_start()] = value
    np.testing.assert_allclose(tau, expected, atol=1e-15)
    both = np.zeros(8)
    both[6:8] = 40.0  # front_right's two chambers: sweeps cancel, bends add
    tau = B @ both
    sweep = plant.GetJointActuatorByName("front_right_sweep_chambers").input_start()
    bend = plant.GetJointActuatorByName("front_right_bend_inner_chambers").input_start()
    assert tau[sweep] == 0.0 and tau[bend] == pytest.approx(2 * 3e-4 * 40)


@pytest.fixture(scope="module")
def env():
    return SoftQuadrupedEnv(episode_steps=40, heading_spread=0.0)


def _Walk(env, patterns, steps=40):
    observation, _ = env.reset(seed=0)
    start, total = observation, 0.0
    for k in range(steps):
        observation, reward, *_ = env.step(patterns[k % len(patterns)])
        total += reward
    return start, observation, total


def test_shut_valves_leave_it_at_rest_and_all_open_lift_it_without_drift(env):
    start, end, total = _Walk(env, [np.zeros(8)], steps=10)
    np.testing.assert_allclose(end[12:16], 0.0, atol=1e-7)
    start, end, total = _Walk(env, [np.ones(8)], steps=10)
    np.testing.assert_allclose(end[12:14], 0.0, atol=1e-6)  # m: symmetric, no push
    np.testing.assert_allclose(end[8:12], [1, 0, 0, 0], atol=1e-6)
    height = env._loop.plant.GetPositions(env._loop.plant.GetMyContextFromRoot(
        env._simulator.get_context()))[6]
    assert height > 0.02  # m: the bent legs hold the torso up (4 mm at rest)


def test_the_gait_walks_forward_and_its_mirror_walks_back_as_far(env):
    _, forward_end, forward = _Walk(env, BENCHMARK_GAIT)
    # the other chamber of every leg: the robot's front-back mirror image
    pull = BENCHMARK_GAIT.reshape(4, len(LEGS), 2)[:, :, ::-1].reshape(4, 8)
    _, back_end, back = _Walk(env, pull)
    assert forward_end[12] > 0.05  # m in 14 s
    assert back == pytest.approx(-forward, rel=1e-4)
    # the returns are eq. 8 summed: Δx / T in mm/s per step
    assert forward == pytest.approx(1000 * forward_end[12] / 0.35, rel=1e-4)


def test_reward_is_the_forward_velocity_of_each_step():
    o = np.zeros((2, 16))
    following = o.copy()
    following[:, 12] = [0.0007, -0.00035]
    np.testing.assert_allclose(ForwardVelocity(o, following, 0.35), [2.0, -1.0])


def test_the_environments_pass_both_checkers_and_repeat_under_a_seed():
    for continuous in (False, True):
        GymnasiumCheck(SoftQuadrupedEnv(continuous=continuous, episode_steps=4),
                       skip_render_check=True)
        Sb3Check(SoftQuadrupedEnv(continuous=continuous, episode_steps=4), warn=False)
    runs = []
    for _ in range(2):
        env = SoftQuadrupedEnv(episode_steps=6)
        observation, info = env.reset(seed=3)
        env.action_space.seed(3)
        trace = [observation, info["heading"]]
        for _ in range(6):
            trace.append(env.step(env.action_space.sample())[0])
        runs.append(np.concatenate([np.ravel(x) for x in trace]))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert abs(runs[0][16]) <= 0.05 and runs[0][16] != 0.0  # a heading drawn at reset
