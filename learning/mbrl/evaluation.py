"""What a trained MBRL run is worth: its policy's returns against the open-loop
benchmark gait's on the same seeds, and its model's open-loop prediction error
against the number of steps predicted (MBRL walking seed, eq. 14)."""

import json
from pathlib import Path

import numpy as np
import torch

from drakeloop.errors import InputError
from drakeloop.learning.mbrl.dynamics import LoadModel
from drakeloop.learning.mbrl.env import MakeEnv, X
from drakeloop.learning.mbrl.gait import GaitPolicy
from drakeloop.learning.mbrl.mpc import MpcPolicy
from drakeloop.learning.mbrl.planners import MakePlanner
from drakeloop.learning.mbrl.train import RolloutEpisode


def PredictionError(model, observations, actions, horizon: int) -> dict:
    """Open-loop predictions from every step of every episode (E × (T+1) × 16
    observations, E × T × n actions), `horizon` steps on with the logged actions:
    per number of steps h = 1..horizon the mean of eq. 14's ½‖o − ô‖² and the
    RMS error of the forward position (m). An ensemble predicts the mean of its
    members' mean trajectories."""
    members = getattr(model, "members", 1)
    episodes, steps = actions.shape[:2]
    horizon = min(horizon, steps)
    starts = steps - horizon + 1
    o = torch.from_numpy(observations[:, :starts].reshape(-1, observations.shape[-1]))
    o = o.repeat_interleave(members, dim=0)
    eq14, forward = [], []
    for h in range(horizon):
        a = torch.from_numpy(actions[:, h:h + starts].reshape(-1, actions.shape[-1]))
        o = model.Step(o, a.repeat_interleave(members, dim=0))
        predicted = o.view(-1, members, o.shape[-1]).mean(dim=1).numpy()
        truth = observations[:, h + 1:h + 1 + starts].reshape(-1, observations.shape[-1])
        eq14.append(float(np.mean(0.5 * np.sum((truth - predicted) ** 2, axis=-1))))
        forward.append(float(np.sqrt(np.mean((truth[:, X] - predicted[:, X]) ** 2))))
    return dict(steps=list(range(1, horizon + 1)), eq14=eq14, forward_rms_m=forward)


def LatestModel(run: Path) -> Path:
    """The model of a run's last fitted iteration (or `run` itself if it is a
    model folder)."""
    run = Path(run)
    if (run / "model.json").exists():
        return run
    models = sorted(run.glob("iteration_*/model/model.json"))
    if not models:
        raise InputError(f"--model {run}: neither a model folder (model.json) nor a "
                         "run of 'drakeloop mbrl train' with a fitted model")
    return models[-1].parent


def Evaluate(model_folder, env_id, *, episodes, episode_steps, planner, sequences,
             horizon, particles, seed=0, params=None, progress=None) -> dict:
    """`episodes` episodes of the model's MPC and of the benchmark gait from the
    same seeds, on the robot of `params` (None: the `soft_quadruped` scenario's):
    their returns, means, COVs and the ratio of the means; the first episode's
    valve commands of each."""
    model = LoadModel(model_folder)
    env = MakeEnv(env_id, episode_steps=episode_steps, params=params)
    result = dict(model=str(model_folder), env=env_id, planner=planner,
                  sequences=sequences, horizon=horizon, episode_steps=episode_steps)
    for name in ("mpc", "gait"):
        returns, valves = [], None
        for k in range(episodes):
            episode_seed = seed + k
            if name == "gait":
                policy = GaitPolicy()
            else:
                policy = MpcPolicy(model, MakePlanner(
                    planner, env.action_space.shape[0], binary=not env.continuous,
                    horizon=horizon, sequences=sequences,
                    particles=particles if model.kind == "ensemble" else 1,
                    seed=episode_seed), env.control_period)
            policy.reset()
            episode = RolloutEpisode(env, policy, episode_seed)
            returns.append(float(episode["rewards"].sum()))
            if valves is None:
                valves = episode["actions"]
            if progress is not None:
                progress(f"{name} episode {k + 1}/{episodes}: return {returns[-1]:.1f}")
        mean = float(np.mean(returns))
        result[name] = dict(returns=returns, mean=mean, std=float(np.std(returns)),
                            cov=float(np.std(returns) / abs(mean)) if mean else None)
        result[f"{name}_valves"] = valves.tolist()
    gait = result["gait"]["mean"]
    result["mpc_over_gait"] = result["mpc"]["mean"] / gait if gait else None
    return result


def WriteEvaluation(result: dict, out, control_period: float) -> list[Path]:
    """evaluation.json and valves.png (the MPC's and the gait's valve patterns)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = {k: v for k, v in result.items() if not k.endswith("_valves")}
    (out / "evaluation.json").write_text(json.dumps(summary, indent=1) + "\n")
    PlotValves({"MPC": np.asarray(result["mpc_valves"]),
                "benchmark gait": np.asarray(result["gait_valves"])}, control_period,
               out / "valves.png")
    return [out / "evaluation.json", out / "valves.png"]


def PlotValves(patterns: dict, control_period: float, path: Path, steps=60):
    """The valve patterns (name → T × 8) of the first `steps` steps over time."""
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(patterns), 1, figsize=(9, 2.3 * len(patterns)),
                             squeeze=False)
    for ax, (name, actions) in zip(axes[:, 0], patterns.items()):
        shown = actions[:steps]
        ax.imshow(shown.T, aspect="auto", cmap="Greys", vmin=0, vmax=1,
                  interpolation="nearest",
                  extent=[0, len(shown) * control_period, 7.5, -0.5])
        ax.set_yticks(range(8))
        ax.set_yticklabels([f"{leg} {c}" for leg in ("FL", "BL", "BR", "FR")
                            for c in "ab"], fontsize=7)
        ax.set_title(f"{name}: valves open (black)")
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def PlotRewards(rows: list[dict], path: Path, gait_mean=None):
    """Mean return per iteration with ±1 std (iteration −1: random), as the
    seed's fig. 14, and the benchmark gait's mean if given."""
    import matplotlib.pyplot as plt
    it = np.array([r["iteration"] for r in rows])
    mean = np.array([r["mean"] for r in rows])
    std = np.array([r["std"] for r in rows])
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.plot(it, mean, "o-", label="MPC (iteration −1: random)")
    ax.fill_between(it, mean - std, mean + std, alpha=0.25, label="±1 std")
    if gait_mean is not None:
        ax.axhline(gait_mean, color="k", ls="--", label="benchmark gait")
    ax.set_xlabel("iteration")
    ax.set_ylabel("episode return (Σ forward mm/s)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def PlotPredictionError(error: dict, path: Path):
    """Eq. 14 and the forward position's RMS error against steps predicted."""
    import matplotlib.pyplot as plt
    fig, left = plt.subplots(figsize=(6.5, 4))
    left.semilogy(error["steps"], error["eq14"], "o-", label="eq. 14, ½‖o − ô‖²")
    left.set_xlabel("steps predicted open-loop")
    left.set_ylabel("eq. 14 (mean over starts)")
    right = left.twinx()
    right.plot(error["steps"], 1000 * np.asarray(error["forward_rms_m"]), "s-",
               color="C1", label="forward position RMS (mm)")
    right.set_ylabel("forward position RMS error (mm)")
    left.legend(loc="upper left")
    right.legend(loc="lower right")
    left.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
