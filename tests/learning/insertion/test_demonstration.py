"""Demonstration-initialised residuals: the scripted slow landing's rule on
observations built by hand, discounted returns worked out by hand, behaviour
cloning of a known function, and a training run that starts from the clone."""

import json

import numpy as np
import pandas as pd
import pytest
import torch
from stable_baselines3.common.policies import ActorCriticPolicy

from drakeloop.errors import InputError
from drakeloop.learning.crawler.weights import ReadWeights
from drakeloop.learning.insertion.demonstration import (
    CloneDemonstrations,
    SlowLanding,
    _Returns,
)
from drakeloop.learning.insertion.env import InsertionEnv
from drakeloop.learning.insertion.train import PolicyKwargs, Train
from drakeloop.systems.controllers.insertion_observation import Observe

TOP = np.array([0.4, 0.1, 0.2])  # m


def _Observation(tip_z, nominal_z, correction_z):
    """An observation with the tip, the nominal reference and the correction at
    these heights (m) above TOP, no force."""
    correction = np.array([0.0, 0.0, correction_z])
    return Observe(TOP + [0, 0, tip_z], TOP + [0, 0, nominal_z + correction_z],
                   np.zeros(3), correction, TOP)


@pytest.mark.parametrize("tip_z, nominal_z, correction_z, action_z", [
    (0.006, 0.005, 0.0, 0.0),  # more than 4 mm above: nothing yet
    (0.0035, 0.002, 0.0, 1.0),  # within 4 mm, the nominal still descending: rise
    (0.0025, 0.0, 0.0015, 1.0),  # 1.5 of the 2 mm risen: on
    (0.001, -0.002, 0.002, 0.0),  # risen 2 mm: hold
    (-0.001, -0.004, 0.002, -0.5),  # the nominal at its press depth: give back at -1/2
    (-0.001, -0.004, 0.0002, -0.4),  # the last 0.2 mm: 0.2 / 0.5 mm per unit action
    (-0.001, -0.004, 0.0, 0.0),  # all given back
    (0.003, -0.006, 0.0, 0.0),  # pushing in (below the press depth): no rise again
])
def test_the_slow_landing_rises_then_gives_back(tip_z, nominal_z, correction_z,
                                                action_z):
    action = SlowLanding(_Observation(tip_z, nominal_z, correction_z))
    np.testing.assert_allclose(action, [0.0, 0.0, action_z], atol=1e-5)


def test_returns_are_discounted_to_the_episode_end():
    steps = [(np.zeros(2), np.zeros(3), r) for r in (1.0, -2.0, 10.0)]
    _, _, returns = _Returns(steps, 0.5)
    # 10; -2 + 0.5·10 = 3; 1 + 0.5·3 = 2.5
    np.testing.assert_allclose(returns, [2.5, 3.0, 10.0])


def test_cloning_fits_the_mean_and_the_value_and_leaves_the_exploration():
    torch.manual_seed(0)
    observation_space, action_space = InsertionEnv.Spaces()
    policy = ActorCriticPolicy(observation_space, action_space, lambda _: 1e-3,
                               **PolicyKwargs())
    log_std = policy.log_std.detach().clone()
    observations = np.random.default_rng(1).uniform(-1, 1, (512, 12)).astype(np.float32)
    actions = np.stack([0.5 * np.tanh(observations[:, 2]), np.zeros(512),
                        -0.3 * observations[:, 11]], axis=1)
    returns = 400.0 - 100.0 * observations[:, 2]
    fit = CloneDemonstrations(policy, dict(observations=observations, actions=actions,
                                           returns=returns), epochs=300)
    with torch.no_grad():
        obs = torch.as_tensor(observations)
        mean = policy.get_distribution(obs).distribution.mean.numpy()
        value = policy.predict_values(obs).numpy()[:, 0]
    # a smooth target: within a few percent of the actions' and returns' spread
    assert np.sqrt(np.mean((mean - actions) ** 2)) < 0.02
    assert np.sqrt(np.mean((value - returns) ** 2)) < 5.0
    assert fit["action_rmse"] == pytest.approx(np.sqrt(np.mean((mean - actions) ** 2)),
                                               rel=1e-4)
    assert torch.equal(policy.log_std.detach(), log_std)
    with pytest.raises(InputError, match="epochs must be >= 1"):
        CloneDemonstrations(policy, dict(observations=observations, actions=actions,
                                         returns=returns), epochs=0)


def test_a_run_starts_from_the_clone_of_its_demonstrations(tmp_path):
    out = tmp_path / "run"
    Train(out, 48, randomise=False, rollout_steps=48, checkpoint_every=48,
          demonstrator="slow-landing", demonstration_episodes=1)
    shown = json.loads((out / "demonstrations.json").read_text())
    assert (shown["episodes"], shown["successes"]) == (1, 1)
    # the demonstration run again here, by the rule, at the nominal setup
    env = InsertionEnv(randomise={})
    observation, _ = env.reset(seed=0)
    observations, actions = [], []
    while True:
        action = SlowLanding(observation)
        observations.append(observation)
        actions.append(action)
        observation, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert info["success"] and shown["steps"] == len(actions)
    assert max(a[2] for a in actions) == 1.0 and min(a[2] for a in actions) == -0.5
    # the step-0 checkpoint is the clone: its mean action is the rule's
    policy = ActorCriticPolicy(*InsertionEnv.Spaces(), lambda _: 0.0, **PolicyKwargs())
    checkpoint = ReadWeights(out / "checkpoints" / "ppo_0_steps.pt")
    policy.load_state_dict(checkpoint["policy"])
    with torch.no_grad():
        mean = policy.get_distribution(torch.as_tensor(np.array(observations))
                                       ).distribution.mean.numpy()
    assert np.sqrt(np.mean((mean - np.array(actions)) ** 2)) < 0.1
    # the success schedule started from the demonstration's success:
    # R = (1 + PPO's successes) / 100, lr = 3e-4 · (0.05 + 0.95 · (1 − R))
    assert checkpoint["learning_rate_schedule"]["outcomes"] == [True]
    table = pd.read_csv(out / "training.csv")
    ratio = (1 + table.successes.cumsum()) / 100
    np.testing.assert_allclose(table.learning_rate, 3e-4 * (0.05 + 0.95 * (1 - ratio)),
                               rtol=1e-3)
    policy_json = json.loads((out / "policy.json").read_text())
    assert (policy_json["demonstrator"], policy_json["demonstration_episodes"]) == (
        "slow-landing", 1)
    with pytest.raises(InputError, match="other settings"):
        Train(out, 96, randomise=False, rollout_steps=48)  # without the demonstrator


def test_no_steps_makes_the_clone_the_policy(tmp_path):
    out = tmp_path / "clone"
    Train(out, 0, randomise=False, demonstrator="slow-landing", demonstration_episodes=1)
    clone = ReadWeights(out / "checkpoints" / "ppo_0_steps.pt")["policy"]
    policy = ReadWeights(out / "policy.pt")
    assert clone.keys() == policy.keys()
    assert all(torch.equal(clone[k], policy[k]) for k in clone)
    assert json.loads((out / "policy.json").read_text())["steps"] == 0
    assert not (out / "training.csv").exists()
    with pytest.raises(InputError, match=r"^--steps 0: only with --demonstrator"):
        Train(tmp_path / "ppo", 0)
    assert not (tmp_path / "ppo").exists()


def test_the_exploration_std_is_the_clone_s_and_kept_by_the_run(tmp_path):
    """The clone leaves the std alone: PPO fine-tunes it from the one asked."""
    out = tmp_path / "clone"
    Train(out, 0, randomise=False, demonstrator="slow-landing", demonstration_episodes=1,
          exploration_std=0.05)
    log_std = ReadWeights(out / "policy.pt")["log_std"].numpy()
    np.testing.assert_allclose(np.exp(log_std), [0.05] * 3, rtol=1e-6)
    assert json.loads((out / "run.json").read_text())["exploration_std"] == 0.05
    assert json.loads((out / "policy.json").read_text())["exploration_std"] == 0.05
    with pytest.raises(InputError, match="other settings.*exploration_std"):
        Train(out, 48, randomise=False, demonstrator="slow-landing",
              demonstration_episodes=1)  # the default, e^-2


@pytest.mark.parametrize("options, message", [
    (dict(demonstrator="teleoperation"), "--demonstrator 'teleoperation': known are"),
    (dict(exploration_std=0.0), "--exploration-std must be a finite number > 0"),
    (dict(exploration_std=float("inf")), "--exploration-std must be a finite number > 0"),
    (dict(exploration_std=True), "--exploration-std must be a finite number > 0"),
    (dict(demonstration_episodes=4), "--demonstration-episodes: only with"),
    (dict(demonstrator="slow-landing", demonstration_episodes=0),
     "--demonstration-episodes must be an integer >= 1")])
def test_bad_demonstration_options_are_refused_before_anything_is_written(
        tmp_path, options, message):
    with pytest.raises(InputError, match=f"^{message}"):
        Train(tmp_path / "run", 48, **options)
    assert not (tmp_path / "run").exists()
