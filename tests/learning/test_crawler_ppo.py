"""Crawler PPO: the residual action, resumable training, the learning rate
schedule, the mean reward over training, the grid evaluation."""

import json
import tempfile
import zipfile

import numpy as np
import pytest

from drakeloop.cli import main
from drakeloop.learning.crawler.checkpoints import StepsToReward
from drakeloop.learning.crawler.env import CrawlerEnv
from drakeloop.learning.crawler.evaluation import MeanReward
from drakeloop.learning.crawler.policy import Policy
from drakeloop.learning.crawler.residual import ResidualIvk
from drakeloop.learning.crawler.train import Train
from drakeloop.learning.crawler.weights import ReadWeights
from drakeloop.systems.controllers.residual_step import (
    RESIDUAL_INCREMENT,
    RESIDUAL_SCALE,
    IvkAction,
)


def test_residual_action_is_ivk_plus_the_scaled_sum_of_the_policys_actions():
    env = ResidualIvk(CrawlerEnv("ideal", episode_steps=5))
    observation, _ = env.reset(seed=0, options=dict(command=[0.1, 0.5]))
    np.testing.assert_array_equal(observation[4:], [0, 0])  # r = 0 at reset
    sent, inner = [], env.env
    env.env.step = lambda action: (sent.append(action) or (
        inner._Observation(), 0.0, False, False, {}))  # the crawler does not move
    seen = [env.step(np.array([0.4, -3.0]))[0], env.step(np.array([0.4, -3.0]))[0]]
    # IVK: (0.1/0.025 ∓ 0.14·0.5/0.05) / 8 = (4 ∓ 1.4) / 8; r sums the actions,
    # each clipped to [−1, 1], times the increment
    ivk = np.array([2.6, 5.4]) / 8
    np.testing.assert_allclose(IvkAction(observation), ivk, atol=1e-6)
    for k, (action, observed) in enumerate(zip(sent, seen), start=1):
        r = k * RESIDUAL_INCREMENT * np.array([0.4, -1.0])
        np.testing.assert_allclose(action, ivk + RESIDUAL_SCALE * r, atol=1e-6)
        np.testing.assert_allclose(observed[4:], r, rtol=1e-6)  # and is observed
    # r stays in [−1, 1], and where that would take a wheel past its limit,
    # stops at the limit: the right wheel at 5.4/8 + 0.25 r ≤ 1 → r ≤ 1.3
    for _ in range(30):
        observed = env.step(np.array([-1.0, 1.0]))[0]
    np.testing.assert_allclose(observed[4:], [-1.0, 1.0])
    np.testing.assert_allclose(sent[-1], ivk + RESIDUAL_SCALE * np.array([-1.0, 1.0]),
                               atol=1e-6)
    env.reset(seed=0, options=dict(command=[0.15, 0.5]))  # (6 ∓ 1.4) / 8 rad/s
    for _ in range(30):
        observed = env.step(np.array([1.0, 1.0]))[0]
    np.testing.assert_allclose(observed[4:], [1.0, 0.075 / RESIDUAL_SCALE], atol=1e-6)
    np.testing.assert_allclose(sent[-1], [0.575 + RESIDUAL_SCALE, 1.0], atol=1e-6)
    # a command past the wheels' range (IVK: 8 ± 1.4 rad/s) is left to IVK
    env.reset(seed=0, options=dict(command=[0.2, 0.5]))
    for _ in range(5):
        observed = env.step(np.array([-1.0, -1.0]))[0]
    np.testing.assert_array_equal(observed[4:], [0.0, 0.0])
    np.testing.assert_allclose(sent[-1], [6.6 / 8, 1.0], atol=1e-6)


def test_training_resumes_from_its_checkpoint(tmp_path, capsys, monkeypatch):
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temporary))
    out = tmp_path / "ppo"
    common = ["crawler", "train", "--env", "ideal", "--workers", "1",
              "--checkpoint-every", "256", "--out", str(out)]
    assert main([*common, "--steps", "512", "--lr-schedule", "constant"]) == 0
    assert json.loads((out / "policy.json").read_text())["steps"] == 512
    assert main([*common, "--steps", "1024"]) == 0  # continues, does not restart
    meta = json.loads((out / "policy.json").read_text())
    assert meta["steps"] == 1024
    assert not list(temporary.glob("SB3-*"))  # SB3's default logger's empty folders
    assert meta["learning_rate"] == "constant"  # its own settings, not the default
    steps = sorted(int(p.stem.split("_")[1]) for p in (out / "checkpoints").glob("*.zip"))
    assert steps == [256, 512, 768, 1024]
    rows = (out / "training.csv").read_text().splitlines()
    assert rows[0] == "steps,wall_s,mean_reward"  # one row per 512-step rollout
    assert [int(r.split(",")[0]) for r in rows[1:]] == [512, 1024]
    assert (out / "policy.onnx").stat().st_size > 1000
    # a checkpoint can be evaluated in place of the final policy
    evaluation = tmp_path / "at-512"
    assert main(["crawler", "eval", "--policy", str(out), "--checkpoint", "512",
                 "--env", "ideal", "--grid", "2", "--settle", "2", "--steps", "3",
                 "--out", str(evaluation)]) == 0
    assert json.loads((evaluation / "evaluation.json").read_text())["checkpoint"] == 512
    with pytest.raises(FileNotFoundError, match=r"\[256, 512, 768, 1024\]"):
        Policy(out, checkpoint=300)
    # and each checkpoint's deterministic mean reward, at its training wall time
    rewards = tmp_path / "reward.csv"
    assert main(["crawler", "reward", "--policy", str(out), "--env", "ideal",
                 "--steps", "20", "--out", str(rewards)]) == 0
    table = np.loadtxt(rewards, delimiter=",", skiprows=1)
    walls = [float(r.split(",")[1]) for r in rows[1:]]  # at 512 and 1024
    np.testing.assert_array_equal(table[:, 0], [256, 512, 768, 1024])
    np.testing.assert_array_equal(table[:, 1], [walls[0], walls[0], walls[1], walls[1]])
    assert np.all((table[:, 2] > 0) & (table[:, 2] <= 1))
    assert main(["crawler", "reward", "--policy", str(out), "--out",
                 str(rewards)]) == 2  # an existing --out is a user error, one line
    assert "not overwriting" in capsys.readouterr().err


def test_the_learning_rate_decays_linearly_to_zero_over_the_run(tmp_path):
    """Four 512-step rollouts, each update at 1e-3 × the fraction of the run
    still to go after it; a checkpoint holds the rate of the update before it.
    The final rate is read from SB3's zip, from its tensors-only optimizer
    file (never its pickled `data`)."""
    Train("ideal", tmp_path, 2048, checkpoint_every=512)
    assert json.loads((tmp_path / "policy.json").read_text())["learning_rate"] == "linear"

    rates = [ReadWeights(tmp_path / "checkpoints" / f"ppo_{n}_steps.pt")
             ["optimizer"]["param_groups"][0]["lr"] for n in (512, 1024, 1536, 2048)]
    np.testing.assert_allclose(rates, [1e-3, 7.5e-4, 5e-4, 2.5e-4], rtol=1e-12)
    with zipfile.ZipFile(tmp_path / "policy.zip") as archive:
        (tmp_path / "final_optimizer.pth").write_bytes(archive.read("policy.optimizer.pth"))
    final = ReadWeights(tmp_path / "final_optimizer.pth")
    assert final["param_groups"][0]["lr"] == 0.0


def test_a_curriculum_run_narrows_its_randomisation_and_resumes_it(tmp_path):
    """The randomised variant over two 512-step rollouts, then resumed for a
    third: the factor follows the rollout count (0.3^(0.997^i)), and a resumed
    run keeps the setting."""
    from stable_baselines3.common.env_util import make_vec_env

    from drakeloop.errors import InputError
    from drakeloop.learning.crawler.residual import MakeEnv
    Train("randomised", tmp_path, 1024, curriculum=True, checkpoint_every=512)
    stage = json.loads((tmp_path / "curriculum.json").read_text())
    assert stage["iteration"] == 2
    assert stage["factor"] == pytest.approx(0.3 ** (0.997 ** 2), rel=1e-12)
    Train("randomised", tmp_path, 1536, curriculum=True, checkpoint_every=512)
    assert json.loads((tmp_path / "curriculum.json").read_text())["iteration"] == 3
    with pytest.raises(InputError, match="other settings"):
        Train("randomised", tmp_path, 2048, curriculum=False)
    # The factor reaches the environment inside SB3's wrappers, and its draws.
    vec = make_vec_env(MakeEnv, n_envs=1, seed=0,
                       env_kwargs=dict(variant="randomised", residual=False))
    vec.env_method("set_wrapper_attr", "curriculum", 0.0)
    assert vec.get_attr("curriculum") == [0.0]
    vec.reset()
    assert vec.get_attr("params")[0].friction == 0.8  # k = 0: the nominal
    vec.close()


class _Still:
    """Wheels held still."""

    def reset(self):
        pass

    def __call__(self, observation):
        return np.zeros(2)


def test_mean_reward_of_ivk_in_the_ideal_variant_is_near_one():
    """IVK is exact wherever the wheels can follow (measured on these four
    commands: 0.997; 0.85–0.98 over 40, by the draw); wheels held still earn
    0.12."""
    assert MeanReward(Policy("ivk"), "ideal", steps=1000, seed=3) > 0.9
    assert MeanReward(_Still(), "ideal", steps=1000, seed=3) < 0.5


def test_ivk_grid_evaluation(tmp_path):
    assert main(["crawler", "eval", "--policy", "ivk", "--env", "ideal", "--grid", "3",
                 "--settle", "10", "--steps", "20", "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "evaluation.json").read_text())
    rmse_v, rmse_w = np.array(result["grid"]["rmse_v"]), np.array(result["grid"]["rmse_w"])
    assert rmse_v[1, 1] < 0.005 and rmse_w[1, 1] < 0.01  # standing still
    # the corners ask 8 ± 2.8 rad/s of the wheels: past their 8 rad/s limit, so
    # IVK misses the yaw rate there (the seed's IVK weakness)
    assert rmse_w[0, 0] > 0.3 and rmse_w[2, 2] > 0.3
    assert (tmp_path / "heatmaps.png").stat().st_size > 10_000
    against = tmp_path / "again"
    assert main(["crawler", "eval", "--policy", "ivk", "--env", "ideal", "--grid", "3",
                 "--settle", "10", "--steps", "20", "--against", str(tmp_path),
                 "--out", str(against)]) == 0
    assert (against / "comparison.png").stat().st_size > 10_000


def _HeldCommandReward(policy, env):
    """Mean reward of `policy` on five held commands, 40 steps each after 20."""
    rewards = []
    for i, command in enumerate([(0.1, 0.0), (-0.1, 0.3), (0.05, -0.5), (0.15, 0.2),
                                 (0.0, 0.6)]):
        observation, _ = env.reset(seed=i, options=dict(command=command))
        for k in range(60):
            observation, reward, *_ = env.step(policy(observation))
            if k >= 20:
                rewards.append(reward)
    return float(np.mean(rewards))


def test_a_short_ppo_run_raises_the_reward_in_the_ideal_variant(tmp_path):
    """12k steps (about a minute here): the deterministic policy, which
    starts with its wheels nearly still (the zero action earns 0.04 here),
    earns at least twice that (measured: 0.20; 0.05 after 8k steps, 0.36
    after 20k)."""
    assert main(["crawler", "train", "--env", "ideal", "--steps", "12288",
                 "--out", str(tmp_path)]) == 0
    env = CrawlerEnv("ideal", episode_steps=60)
    still = _HeldCommandReward(lambda observation: np.zeros(2), env)
    trained = _HeldCommandReward(Policy(tmp_path), env)
    assert trained > 2 * still
    rewards = np.loadtxt(tmp_path / "training.csv", delimiter=",", skiprows=1)[:, 2]
    assert np.mean(rewards[-8:]) > np.mean(rewards[:8])  # and so does training's


def test_steps_to_reward_is_the_first_rollout_at_the_threshold(tmp_path):
    log = tmp_path / "training.csv"
    log.write_text("steps,wall_s,mean_reward\n512,2.0,0.5\n1024,4.1,0.91\n"
                   "1536,6.0,0.85\n2048,8.2,0.95\n")
    assert StepsToReward(log, 0.9) == (1024, 4.1)
    assert StepsToReward(log, 0.99) is None
