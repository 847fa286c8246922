"""A crawler policy scored: its mean reward over random commands, over a
training's checkpoints, and its tracking RMSE over a grid of commands (crawler
seed, section 5.3)."""

import json
from pathlib import Path

import numpy as np

from drakeloop.learning.crawler.checkpoints import Checkpoints, CheckpointSteps
from drakeloop.learning.crawler.env import CrawlerEnv
from drakeloop.learning.crawler.policy import Policy


def MeanReward(policy: Policy, variant: str, *, steps=10_000, seed=0) -> float:
    """The mean reward per step of `policy` (deterministic) over `steps` steps
    of the environment's random commands (a new one every 250 steps) from a
    reset with `seed`: the training's rollout reward without its exploration."""
    env = CrawlerEnv(variant, episode_steps=steps)
    observation, _ = env.reset(seed=seed)
    policy.reset()
    total = 0.0
    for k in range(steps):
        observation, reward, terminated, _, info = env.step(policy(observation))
        if terminated:
            raise RuntimeError(f"step {k}: {info['failure']}")
        total += reward
    return total / steps


def RewardOverTraining(source, variant: str, *, steps=10_000, seed=0, progress=None):
    """A table (steps, wall_s, mean_reward) of `MeanReward` for each checkpoint
    of a trained folder and its final policy, each with the training's steps
    and wall time at it (`training.csv`'s first rollout to end there or
    later), in `StepsToReward`'s format."""
    import pandas as pd
    source = Path(source)
    training = pd.read_csv(source / "training.csv")
    final = json.loads((source / "policy.json").read_text())["steps"]
    points = [CheckpointSteps(p) for p in Checkpoints(source)]
    points = [(n, n) for n in points if n < final] + [(final, None)]
    rows = []
    for i, (n, checkpoint) in enumerate(points):
        reward = MeanReward(Policy(source, checkpoint),
                            variant, steps=steps, seed=seed)
        later = training[training["steps"] >= n]
        wall = later["wall_s"].iloc[0] if len(later) else training["wall_s"].iloc[-1]
        rows.append(dict(steps=n, wall_s=float(wall), mean_reward=reward))
        if progress is not None:
            progress(i + 1, len(points))
    return pd.DataFrame(rows)


def EvaluateGrid(policy: Policy, variant: str, *, grid=21, settle=50, steps=200,
                 seed=0, progress=None) -> dict:
    """For each of grid × grid commands (v ∈ [−0.2, 0.2] m/s, ω ∈ [−1, 1] rad/s),
    `settle` steps then `steps` scored: RMSE of the true base velocity to the
    command, and the mean velocities (the seed's section 5.3)."""
    env = CrawlerEnv(variant, episode_steps=settle + steps)
    vs, ws = np.linspace(-0.2, 0.2, grid), np.linspace(-1.0, 1.0, grid)
    shape = (grid, grid)
    result = {k: np.zeros(shape) for k in ("rmse_v", "rmse_w", "mean_v", "mean_w")}
    for i, v in enumerate(vs):
        for j, w in enumerate(ws):
            observation, _ = env.reset(seed=seed + i * grid + j,
                                       options=dict(command=[v, w]))
            policy.reset()
            true = []
            for k in range(settle + steps):
                observation, _, terminated, _, info = env.step(policy(observation))
                if terminated:
                    raise RuntimeError(f"command ({v}, {w}): {info['failure']}")
                if k >= settle:
                    true.append(info["velocity"])
            true = np.array(true)
            result["rmse_v"][i, j] = np.sqrt(np.mean((true[:, 0] - v) ** 2))
            result["rmse_w"][i, j] = np.sqrt(np.mean((true[:, 1] - w) ** 2))
            result["mean_v"][i, j], result["mean_w"][i, j] = true.mean(axis=0)
            if progress is not None:
                progress(i * grid + j + 1, grid * grid)
    return dict(v=vs, w=ws, **result)
