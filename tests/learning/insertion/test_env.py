"""The insertion environment: the checkers, a seed's determinism, the reward's
terms by hand, and the residual reaching the controller's reference."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from drakeloop.diagrams.scenario import LoadScenario, WithOverrides
from drakeloop.errors import InputError
from drakeloop.learning.insertion.env import REWARD, InsertionEnv
from drakeloop.systems.controllers.insertion_observation import (
    CONTROL_PERIOD,
    CORRECTION_LIMIT,
    CORRECTION_SPEED,
    STIFFNESS_INCREMENT,
    STIFFNESS_RANGE,
)


@pytest.fixture(scope="module")
def env():
    return InsertionEnv(randomise={})


def test_passes_gymnasium_and_stable_baselines3_checks(env):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env
    check_env(env, skip_render_check=True)
    sb3_check_env(env)
    variable = InsertionEnv(randomise={}, variable_impedance=True)
    assert variable.observation_space.shape == (15,)
    assert variable.action_space.shape == (6,)
    check_env(variable, skip_render_check=True)
    sb3_check_env(variable)


def test_the_same_seed_gives_the_same_randomised_rollout():
    def Rollout(seed):  # gymnasium 1.x's form: the module registers the ids
        env = gym.make("drakeloop.learning.environments:drakeloop/PegInsertion-v0")
        obs, info = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        out = [obs]
        for _ in range(25):
            obs, reward, *_ = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
            out += [obs, [reward]]
        return info["randomised"], np.concatenate(out)

    (draw_a, a), (draw_b, b), (draw_c, _) = Rollout(4), Rollout(4), Rollout(5)
    assert draw_a == draw_b and draw_a != draw_c
    np.testing.assert_array_equal(a, b)


def test_the_curriculum_leaves_an_exempt_path_at_its_full_range():
    full = InsertionEnv().reset(seed=6)[1]["randomised"]
    narrow = InsertionEnv(curriculum=0.0, curriculum_exempt=("hole.offset_x",)).reset(
        seed=6)[1]["randomised"]
    nominal = LoadScenario("insertion").setup
    assert narrow["hole.offset_x"] == full["hole.offset_x"] != 0.0
    assert narrow["hole.offset_y"] == nominal.hole.offset_y != full["hole.offset_y"]
    assert narrow["fixture.friction"] == nominal.fixture.friction


def test_the_action_moves_the_reference_by_its_speed_and_stops_at_the_limit(env):
    obs, _ = env.reset(seed=0)
    reference = obs[3:6] / 100  # m about the believed top
    for _ in range(3):
        obs, *_ = env.step(np.array([1.0, -1.0, 0.0], np.float32))
    step = CORRECTION_SPEED * CONTROL_PERIOD  # 0.5 mm per step
    np.testing.assert_allclose(obs[9:], np.array([3, -3, 0]) * step / CORRECTION_LIMIT,
                               atol=1e-6)
    # the controller's reference moved with it (its z by the nominal approach)
    moved = obs[3:6] / 100 - reference
    np.testing.assert_allclose(moved[:2], [3 * step, -3 * step], atol=1e-6)
    for _ in range(20):
        obs, *_ = env.step(np.array([1.0, 0.0, 0.0], np.float32))
    assert obs[9] == pytest.approx(1.0)  # held at the limit


def _NominalEpisode(env, options=None):
    """(rewards, infos, terminated, truncated) of an episode without correction."""
    env.reset(seed=0, options=options)
    rewards, infos = [], []
    for _ in range(120):
        _, reward, terminated, truncated, info = env.step(np.zeros(3, np.float32))
        rewards.append(reward)
        infos.append(info)
        if terminated or truncated:
            break
    return rewards, infos, terminated, truncated


@pytest.fixture(scope="module")
def nominal_episode(env):
    return _NominalEpisode(env)


def test_the_nominal_reference_earns_the_tables_terms_and_the_success_bonus(
        nominal_episode):
    """No correction: the straight drop of the nominal insertion. Each step's
    reward is −1, −5 in the air, and the goal and alignment terms; the last adds
    +500 less the mean force."""
    rewards, infos, terminated, truncated = nominal_episode
    assert terminated and not truncated and infos[-1]["success"]
    # in the air (no force) the reward is −6 plus goal and alignment terms in [0, 2]
    air = [r for r, i in zip(rewards[:-1], infos) if i["force"] < 2.0]
    assert air and all(REWARD["step"] + REWARD["no_contact"] <= r <= -4.0 for r in air)
    forces = [i["force"] for i in infos]
    bonus = REWARD["success"] - np.mean(forces)
    assert rewards[-1] - bonus == pytest.approx(
        REWARD["step"] + REWARD["no_contact"] + 2.0, abs=0.1)  # at the goal, aligned


def test_the_force_penalties_are_weighted_and_scaled_by_the_curriculum():
    """The peg pressed on the top (the hole out of reach, no spiral) until the
    episode runs out at 3 s, with the end's weights 3 on the mean force and 2
    on the peak and the curriculum's factor 0.5 on both: every step's reward as
    with the thesis' weights (1, 0), the last one 0.5 · (3 · mean + 2 · peak) −
    mean = 0.5 · mean + peak lower; without the scaling the factor leaves the
    weights alone (3 · mean − mean)."""
    setup = WithOverrides(LoadScenario("insertion").setup, {
        "hole.offset_x": 0.0029, "search.spiral_speed": 0.0, "duration": 3.0})

    def Episode(**weights):
        rewards, infos, terminated, truncated = _NominalEpisode(
            InsertionEnv(setup=setup, randomise={}, **weights),
            options={"curriculum": 0.5})
        assert truncated and not terminated and not infos[-1]["success"]
        return rewards, infos

    rewards, infos = Episode()
    mean_force = np.mean([i["force"] for i in infos])
    peak = infos[-1]["peak_force"]
    assert peak > mean_force > 5.0  # pressed from about 2 s
    weighted, _ = Episode(force_penalty=3.0, peak_force_penalty=2.0,
                          scale_penalties=True)
    assert len(weighted) == len(rewards) == 30
    np.testing.assert_array_equal(weighted[:-1], rewards[:-1])
    assert weighted[-1] - rewards[-1] == pytest.approx(-(0.5 * mean_force + peak),
                                                       rel=1e-9)
    unscaled, _ = Episode(force_penalty=3.0)
    assert unscaled[-1] - rewards[-1] == pytest.approx(-2.0 * mean_force, rel=1e-9)
    with pytest.raises(InputError, match="peak_force_penalty must be a finite number"):
        InsertionEnv(randomise={}, peak_force_penalty=-1.0)


@pytest.mark.parametrize("action", [1.0, -1.0])
def test_the_stiffness_action_scales_the_press_as_hookes_law(action):
    """The hole out of reach and no spiral: the peg rests on the top with the
    reference `press_depth` below it, so the controller presses with
    K_z · press_depth (5000 N/m · 4 mm = 20 N), times the factor the action has
    set: ×2 after five steps of +1 (e = 1), ×½ after five of −1."""
    setup = WithOverrides(LoadScenario("insertion").setup,
                          {"hole.offset_x": 0.0029, "search.spiral_speed": 0.0})
    env = InsertionEnv(setup=setup, randomise={}, variable_impedance=True)
    obs, _ = env.reset(seed=0)
    forces = []
    for _ in range(50):  # 5 s: the approach touches at about 2 s
        obs, _, _, _, info = env.step(np.r_[0, 0, 0, 0, 0, action].astype(np.float32))
        forces.append(-env._Measure()[1][2])
    assert 5 * STIFFNESS_INCREMENT == pytest.approx(1.0)  # e at its bound
    factor = STIFFNESS_RANGE ** action
    np.testing.assert_allclose(info["stiffness_scale"], [1.0, 1.0, factor])
    assert obs[-1] == pytest.approx(action)  # e, observed
    press = setup.impedance.stiffness[2] * setup.search.press_depth
    assert np.mean(forces[-10:]) == pytest.approx(factor * press, rel=0.08)
