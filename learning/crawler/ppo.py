"""PPO velocity control of the crawler (Stable-Baselines3), its residual variant,
the evaluation over a grid of commands (crawler seed, sections 4.4, 5.3), and
the export of a trained actor to ONNX.

Defaults from the seed's appendix B: an actor-critic MLP of [256, 256, 128] ReLU
units, GAE λ 0.95, learning rate 1e-3, clip 0.2, no entropy bonus, gradient norm
1.0, 8 epochs per update; the discount is ours (`GAMMA`). The seed's horizon of
32 steps suits its 1024 parallel actors; with a few CPU workers we collect 512
steps per worker per update. Observations are scaled to the units of their range
(`features.ScaledObservation`, inside the network).

The residual policy acts through `ResidualIvk`: action = IVK(command) / 8 rad/s +
`RESIDUAL_SCALE` · r, where the correction r is the running sum of the policy's
outputs, r_t = clip(r_{t−1} + `RESIDUAL_INCREMENT` · a_t, r_lo, r_hi), and is
observed: [v̂, ω̂, v_cmd, ω_cmd, r_{t−1}]. It starts as IVK, and a policy whose
increment follows the velocity error is an integral controller — what the wall's
gravity, which depends on the unobserved heading, calls for (a memoryless
correction of the seed's observation tied IVK on linear tracking). The sum's
bounds keep r in [−1, 1] and the wheel action IVK + scale · r in [−1, 1], so r
never winds up past what the wheels can do (clamping anti-windup: without it,
the policy lost 16 % on angular tracking where the wheels saturate), and hold r
at 0 for a command IVK itself saturates: there no wheel speeds give the command,
and the seed's reward, which weighs a linear error ten times an angular one,
taught the policy to trade yaw rate for speed (a policy with only the clamp
tracked 13 % worse than IVK on angular RMSE over the grid's saturated border).
"""

import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from drakeloop.learning.crawler.env import WHEEL_SPEED, CrawlerEnv
from drakeloop.systems.controllers.inverse_velocity_kinematics import WheelSpeeds

RESIDUAL_SCALE = 0.25  # of the wheel range (2 rad/s) at r = ±1
RESIDUAL_INCREMENT = 0.1  # r's largest change per step: its range in 20 steps
# Exploration starts at std e^−1 ≈ 0.37 rather than SB3's 1, which saturates the
# ±1 wheel actions: measured over 20k steps in the ideal variant (γ 0.99, a
# constant learning rate), the deterministic policy's reward on five held
# commands rose from 0.04 (wheels still) to 0.18 at e^−1 and stayed at 0.03 at
# 1. For the residual that is 0.09 of the wheel range after its scale.
LOG_STD = -1.0
# The discount (ours, not the seed's 0.99): an action moves the velocity
# within a few steps, and a 10-step horizon keeps the advantages' variance
# low. Measured, plain PPO in the ideal variant: mean rollout reward at 80k
# steps 0.29 at γ 0.9, 0.15 at 0.99.
GAMMA = 0.9
LEARNING_RATE = 1e-3
PPO_DEFAULTS = dict(learning_rate=LEARNING_RATE, n_steps=512, batch_size=256,
                    n_epochs=8, gamma=GAMMA, gae_lambda=0.95, clip_range=0.2,
                    ent_coef=0.0, max_grad_norm=1.0)
# The learning rate's schedules over a run. "linear" (the default) decays it to
# 0 at the run's last step; at the seed's constant 1e-3 plain PPO in the ideal
# variant tracked best at 100k steps of the checkpoints from 100k to 240k (its
# exploration std had shrunk to e^−2.6; e^−3.6 at 240k): the sum of the two
# RMSEs relative to IVK's on a 5 × 5 grid was 2.7 at 100k and 4.1–5.3 from 140k
# to 240k, where a linear decay over 160k steps ended at 2.07, its best.
LEARNING_RATE_SCHEDULES = ("linear", "constant")


def LinearDecay(initial: float):
    """An SB3 schedule: `initial` × the fraction of the run still to go (SB3's
    `LinearSchedule(initial, 0, 1)` up to rounding; written out so that the
    README's runs, made with this one, reproduce bit for bit)."""
    def Rate(progress_remaining: float) -> float:
        return progress_remaining * initial
    return Rate


def IvkAction(observation) -> np.ndarray:
    """The IVK baseline as an action in [−1, 1] from an observation."""
    return np.clip(WheelSpeeds(observation[2], observation[3]) / WHEEL_SPEED, -1, 1)


class ResidualIvk(gym.Wrapper):
    """IVK plus the running sum r of the policy's actions (module docstring);
    r, in [−1, 1]², is appended to the observation and is 0 at reset."""

    def __init__(self, env):
        super().__init__(env)
        low, high = env.observation_space.low, env.observation_space.high
        self.observation_space = gym.spaces.Box(
            np.append(low, [-1.0, -1.0]).astype(np.float32),
            np.append(high, [1.0, 1.0]).astype(np.float32), dtype=np.float32)
        self._observation, self._correction = None, np.zeros(2)

    def _Observed(self):
        return np.append(self._observation, self._correction).astype(np.float32)

    def reset(self, **kwargs):
        self._observation, info = self.env.reset(**kwargs)
        self._correction = np.zeros(2)
        return self._Observed(), info

    def step(self, action):
        self._correction, total = ResidualAction(self._correction, action,
                                                 self._observation)
        self._observation, *rest = self.env.step(total)
        return (self._Observed(), *rest)


def CorrectionBounds(command) -> tuple[np.ndarray, np.ndarray]:
    """(r_lo, r_hi) for the command [v, ω]: 0 if IVK's wheel speeds b (in
    units of the limit) pass ±1, else r in [−1, 1] with b + scale · r in
    [−1, 1] (an interval that holds 0)."""
    ivk = WheelSpeeds(*command) / WHEEL_SPEED
    if np.any(np.abs(ivk) > 1.0):
        return np.zeros(2), np.zeros(2)
    return (np.maximum(-1.0, (-1.0 - ivk) / RESIDUAL_SCALE),
            np.minimum(1.0, (1.0 - ivk) / RESIDUAL_SCALE))


def Accumulate(correction, action, command) -> np.ndarray:
    """The residual's r_t from r_{t−1}, a_t (clipped to [−1, 1]) and the
    command [v, ω]."""
    return np.clip(correction + RESIDUAL_INCREMENT
                   * np.clip(np.asarray(action, float), -1.0, 1.0),
                   *CorrectionBounds(command))


def ResidualAction(correction, action, observation) -> tuple[np.ndarray, np.ndarray]:
    """(r_t, the wheel action IVK + scale · r_t) from r_{t−1}, the policy's a_t
    and the environment's observation."""
    correction = Accumulate(correction, action, observation[2:4])
    return correction, IvkAction(observation) + RESIDUAL_SCALE * correction


def MakeEnv(variant: str, residual: bool, **kwargs):
    env = CrawlerEnv(variant, **kwargs)
    return ResidualIvk(env) if residual else env


def _CheckpointSteps(path: Path) -> int:
    """The steps of a checkpoint file `ppo_<steps>_steps.zip`."""
    return int(path.stem.split("_")[1])


def _Checkpoints(out: Path) -> list[Path]:
    return sorted((out / "checkpoints").glob("ppo_*_steps.zip"), key=_CheckpointSteps)


def _LastWallTime(file: Path) -> float:
    """The wall time a resumed run starts from (the last row of training.csv)."""
    rows = file.read_text().strip().splitlines()
    return float(rows[-1].split(",")[1]) if len(rows) > 1 else 0.0


def StepsToReward(file, threshold=0.9):
    """(steps, wall s) of the first rollout in `training.csv` whose mean reward
    reaches `threshold`, or None."""
    import pandas as pd
    table = pd.read_csv(file)
    reached = table[table["mean_reward"] >= threshold]
    if reached.empty:
        return None
    return int(reached["steps"].iloc[0]), float(reached["wall_s"].iloc[0])


def Train(variant: str, out, steps: int, *, residual=False, workers=1, seed=0,
          gamma=None, learning_rate="linear", checkpoint_every=10_000, progress=None):
    """Trains (or resumes from the latest checkpoint in `out`, with its
    settings) to `steps` total environment steps (`gamma` None: `GAMMA`;
    `learning_rate`: one of `LEARNING_RATE_SCHEDULES`, the linear one over
    `steps`, so a run resumed with more steps goes on at a higher rate);
    writes `policy.zip`, `policy.json`, `policy.onnx` and, row by row,
    `training.csv` (steps, wall time, mean reward per rollout).
    Resuming drops the rows past the checkpoint it resumes from (those
    rollouts are run again)."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from drakeloop.learning.crawler.features import ScaledObservation
    if learning_rate not in LEARNING_RATE_SCHEDULES:
        raise ValueError(f"learning_rate '{learning_rate}': known are "
                         f"{LEARNING_RATE_SCHEDULES}")
    torch.set_num_threads(1)  # the network is small; the simulator is the cost
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    vec = make_vec_env(MakeEnv, n_envs=workers, seed=seed,
                       env_kwargs=dict(variant=variant, residual=residual),
                       vec_env_cls=SubprocVecEnv if workers > 1 else DummyVecEnv)
    checkpoints = _Checkpoints(out)
    if checkpoints:
        model = PPO.load(checkpoints[-1], env=vec)
        log = out / "training.csv"
        if log.exists():
            rows = log.read_text().strip().splitlines()
            kept = [r for r in rows[1:] if int(r.split(",")[0]) <= model.num_timesteps]
            log.write_text("\n".join([rows[0], *kept]) + "\n")
    else:
        settings = PPO_DEFAULTS | ({} if gamma is None else dict(gamma=gamma))
        if learning_rate == "linear":
            settings["learning_rate"] = LinearDecay(LEARNING_RATE)
        model = PPO("MlpPolicy", vec, seed=seed, verbose=0, policy_kwargs=dict(
            net_arch=[256, 256, 128], activation_fn=torch.nn.ReLU,
            features_extractor_class=ScaledObservation,
            log_std_init=LOG_STD), **settings)

    class Progress(BaseCallback):
        """Reports the step count, and appends one row per rollout to
        `training.csv`: total steps, wall seconds, the rollout's mean reward."""

        def _on_training_start(self):
            self._rewards, self._start = [], time.perf_counter()
            self._file = out / "training.csv"
            if not self._file.exists():
                self._file.write_text("steps,wall_s,mean_reward\n")
            self._wall0 = _LastWallTime(self._file)

        def _on_step(self):
            self._rewards.append(float(np.mean(self.locals["rewards"])))
            if progress is not None:
                progress(self.num_timesteps)
            return True

        def _on_rollout_end(self):
            wall = self._wall0 + time.perf_counter() - self._start
            with self._file.open("a") as f:
                f.write(f"{self.num_timesteps},{wall:.1f},"
                        f"{np.mean(self._rewards):.5f}\n")
            self._rewards = []

    done = model.num_timesteps
    if steps > done:
        model.learn(steps - done, reset_num_timesteps=False, callback=[
            CheckpointCallback(max(checkpoint_every // workers, 1),
                               str(out / "checkpoints"), name_prefix="ppo"),
            Progress()])
    vec.close()
    model.save(out / "policy.zip")
    (out / "policy.json").write_text(json.dumps(dict(
        variant=variant, residual=residual, steps=int(model.num_timesteps),
        seed=seed, gamma=model.gamma,
        learning_rate="linear" if callable(model.learning_rate) else "constant"),
        indent=2))
    ExportOnnx(model, out / "policy.onnx")
    return model


def ExportOnnx(source, path=None) -> Path:
    """Writes the deterministic actor of a trained policy folder (or a PPO model)
    as ONNX: observation (batch, 4; a residual's 6, with r) float32 → the action
    mean (batch, 2), before the clip to [−1, 1] and, for a residual policy,
    before it is summed into r and IVK is added (all done by
    `diagrams.crawler_policy_loop`, as `Policy` does them). Default
    path: `policy.onnx` in the folder."""
    import torch
    from stable_baselines3 import PPO
    model = source if isinstance(source, PPO) else PPO.load(
        Path(source) / "policy.zip", device="cpu")
    if path is None:
        path = Path(source) / "policy.onnx"
    policy = model.policy
    actor = torch.nn.Sequential(policy.features_extractor, policy.mlp_extractor.policy_net,
                                policy.action_net).eval()
    example = torch.zeros(1, policy.observation_space.shape[0])
    torch.onnx.export(actor, (example,), str(path), input_names=["observation"],
                      output_names=["action"], dynamo=True, external_data=False,
                      verbose=False)
    return Path(path)


class Policy:
    """A trained policy folder, or "ivk": the environment's observation → action
    in [−1, 1]. A residual policy keeps its correction r between calls: `reset`
    it when the environment is reset. `checkpoint`: the steps of one of the
    folder's checkpoints, to act with instead of its final policy."""

    def __init__(self, source, checkpoint: int | None = None):
        self.residual, self.variant = False, None  # variant: trained on
        self._model, self._correction = None, np.zeros(2)
        if str(source) != "ivk":
            import torch
            from stable_baselines3 import PPO
            torch.set_num_threads(1)  # one observation at a time: 0.7 ms, not 3
            meta_file = Path(source) / "policy.json"
            if not meta_file.is_file():
                raise FileNotFoundError(f"{meta_file} does not exist: not a policy "
                                        "trained by 'drakeloop crawler train'")
            meta = json.loads(meta_file.read_text())
            self.residual, self.variant = meta["residual"], meta.get("variant")
            weights = Path(source) / "policy.zip"
            if checkpoint is not None:
                weights = Path(source) / "checkpoints" / f"ppo_{checkpoint}_steps.zip"
                if not weights.is_file():
                    raise FileNotFoundError(
                        f"{weights} does not exist; the checkpoints are "
                        f"{[_CheckpointSteps(p) for p in _Checkpoints(Path(source))]}")
            self._model = PPO.load(weights, device="cpu")
        elif checkpoint is not None:
            raise ValueError("a checkpoint of 'ivk': it has none")

    def reset(self):
        self._correction = np.zeros(2)

    def __call__(self, observation) -> np.ndarray:
        if self._model is None:
            return IvkAction(observation)
        if not self.residual:
            return self._model.predict(observation, deterministic=True)[0]
        action, _ = self._model.predict(
            np.append(observation, self._correction).astype(np.float32),
            deterministic=True)
        self._correction, total = ResidualAction(self._correction, action, observation)
        return total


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
    points = [_CheckpointSteps(p) for p in _Checkpoints(source)]
    points = [(n, n) for n in points if n < final] + [(final, None)]
    rows = []
    for i, (n, checkpoint) in enumerate(points):
        reward = MeanReward(Policy(source, checkpoint), variant, steps=steps, seed=seed)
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


def WriteEvaluation(result: dict, out, title: str, about=None) -> list[Path]:
    """evaluation.json (`about`, the grid RMSEs and every cell) and heatmaps.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = dict(title=title, **(about or {}), rmse_v=float(np.sqrt(np.mean(result["rmse_v"] ** 2))),
                   rmse_w=float(np.sqrt(np.mean(result["rmse_w"] ** 2))),
                   grid={k: np.asarray(v).tolist() for k, v in result.items()})
    (out / "evaluation.json").write_text(json.dumps(summary, indent=2))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    extent = [result["w"][0], result["w"][-1], result["v"][0], result["v"][-1]]
    for ax, key, label in ((axes[0], "rmse_v", "linear RMSE (m/s)"),
                           (axes[1], "rmse_w", "angular RMSE (rad/s)")):
        image = ax.imshow(result[key], origin="lower", extent=extent, aspect="auto")
        fig.colorbar(image, ax=ax, label=label)
        ax.set_xlabel("commanded ω (rad/s)")
        ax.set_ylabel("commanded v (m/s)")
        ax.set_title(f"{title}: {label.split()[0]} {summary[key]:.3g}")
    fig.tight_layout()
    fig.savefig(out / "heatmaps.png", dpi=110)
    plt.close(fig)
    return [out / "evaluation.json", out / "heatmaps.png"]


def WriteComparison(evaluations: list[dict], out) -> Path:
    """comparison.png: the RMSE heat maps of several `evaluation.json` contents,
    one row each, on shared colour scales."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = (("rmse_v", "linear RMSE (m/s)"), ("rmse_w", "angular RMSE (rad/s)"))
    top = {k: max(np.max(e["grid"][k]) for e in evaluations) for k, _ in keys}
    fig, axes = plt.subplots(len(evaluations), 2, figsize=(10, 3.9 * len(evaluations)),
                             squeeze=False)
    for row, e in zip(axes, evaluations):
        g = e["grid"]
        extent = [g["w"][0], g["w"][-1], g["v"][0], g["v"][-1]]
        for ax, (key, label) in zip(row, keys):
            image = ax.imshow(np.asarray(g[key]), origin="lower", extent=extent,
                              aspect="auto", vmin=0.0, vmax=top[key])
            fig.colorbar(image, ax=ax, label=label)
            ax.set_xlabel("commanded ω (rad/s)")
            ax.set_ylabel("commanded v (m/s)")
            ax.set_title(f"{e['title']}: {e[key]:.4g}", fontsize=9)
    fig.tight_layout()
    path = Path(out) / "comparison.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
