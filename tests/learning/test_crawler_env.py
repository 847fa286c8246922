"""The crawler environment: gymnasium's checks, determinism, and IVK as a policy."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from drakeloop.learning.crawler.env import VARIANTS, CrawlerEnv
from drakeloop.learning.environments import CrawlerEnvId as EnvId
from drakeloop.systems.controllers.inverse_velocity_kinematics import WheelSpeeds
from drakeloop.systems.controllers.residual_step import WHEEL_SPEED


def test_passes_gymnasium_and_stable_baselines3_checks():
    from stable_baselines3.common.env_checker import check_env as sb3_check_env
    check_env(CrawlerEnv("noisy", episode_steps=50), skip_render_check=True)
    sb3_check_env(CrawlerEnv("tether-sinusoidal", episode_steps=50))


def test_the_same_seed_gives_the_same_100_step_rollout():
    def Rollout():
        env = gym.make(EnvId("tether-impulse"))
        obs, _ = env.reset(seed=7)
        out = [obs]
        rng = np.random.default_rng(0)
        for _ in range(100):
            obs, reward, *_ = env.step(rng.uniform(-1, 1, 2))
            out.append(np.append(obs, reward))
        return out
    a, b = Rollout(), Rollout()
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("variant", ["ideal", "wall-noisy"])
def test_ivk_as_a_policy_tracks_and_earns_reward(variant):
    env = CrawlerEnv(variant, episode_steps=200)
    obs, _ = env.reset(seed=1)
    rewards = []
    for _ in range(200):
        action = WheelSpeeds(obs[2], obs[3]) / WHEEL_SPEED
        obs, reward, terminated, truncated, _ = env.step(np.clip(action, -1, 1))
        rewards.append(reward)
        assert not terminated
    assert truncated
    assert np.mean(rewards[50:]) > 0.3  # tracking, though not perfectly


def test_every_variant_has_a_versioned_id():
    assert sorted(VARIANTS) == ["ideal", "noisy", "randomised", "tether-constant",
                                "tether-impulse", "tether-sinusoidal", "wall-noisy"]
    for variant in VARIANTS:
        assert EnvId(variant) in gym.registry
