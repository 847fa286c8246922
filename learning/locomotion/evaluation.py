"""A locomotion policy walked through a grid of held commands on a machine:
per episode the speed and yaw-rate tracking errors, whether and when it fell,
its torque and mechanical power; a plot, and Meshcat recordings of the best
and the worst episode (replayed from their seeds)."""

import json
from pathlib import Path
from typing import NamedTuple

import numpy as np

# The command grid (forward speed m/s × yaw rate rad/s, no lateral speed): the
# issue's targets' ranges, 0–1.0 m/s and ±1 rad/s, and the run-forward 1.5 m/s.
FORWARD = (0.0, 0.5, 1.0, 1.5)
YAW_RATE = (-1.0, -0.5, 0.0, 0.5, 1.0)
SETTLE = 2.0  # s walked before the errors are scored


def CommandGrid(episodes: int) -> np.ndarray:
    """(episodes, 3) commands [v_x, v_y, ω]: the grid in order, repeated."""
    grid = [(v, 0.0, w) for v in FORWARD for w in YAW_RATE]
    return np.array([grid[i % len(grid)] for i in range(episodes)])


class Episode(NamedTuple):
    command: np.ndarray  # [v_x, v_y, ω] held
    seed: int
    speed_error: float  # m/s, mean |v_xy − v_cmd| after SETTLE (NaN if it fell first)
    yaw_rate_error: float  # rad/s, mean |ω_z − ω_cmd| after SETTLE
    mean_speed: float  # m/s, mean forward speed after SETTLE
    fell_at: float | None  # s, or None
    torque_rms: float  # N·m, over all joints and the episode
    power: float  # W, mean positive mechanical power of the twelve joints


def RunEpisode(env, policy, command, seed: int, duration: float) -> Episode:
    """One episode of `policy` (observation → action) holding `command` in
    `env` (an `AnymalLocomotionEnv`)."""
    observation, _ = env.reset(seed=seed, options={"command": command})
    steps = int(round(duration / env.setup.control_period))
    settle = int(round(SETTLE / env.setup.control_period))
    speed, yaw, forward, torque, power, fell_at = [], [], [], [], [], None
    for k in range(steps):
        observation, _, terminated, truncated, info = env.step(policy(observation))
        if terminated:
            fell_at = (k + 1) * env.setup.control_period
            break
        velocity = info["velocity"]
        torque.append(info["torque"])
        power.append(info["power"])
        if k >= settle:
            speed.append(np.linalg.norm(velocity[:2] - command[:2]))
            yaw.append(abs(velocity[2] - command[2]))
            forward.append(velocity[0])
    scored = bool(speed) and fell_at is None
    return Episode(np.asarray(command, float), seed,
                   float(np.mean(speed)) if scored else float("nan"),
                   float(np.mean(yaw)) if scored else float("nan"),
                   float(np.mean(forward)) if scored else float("nan"), fell_at,
                   float(np.sqrt(np.mean(np.square(torque)))) if torque else float("nan"),
                   float(np.mean(power)) if power else float("nan"))


def Evaluate(policy, setup, episodes: int, duration: float, seed: int = 0,
             progress=None) -> list[Episode]:
    """`episodes` episodes over `CommandGrid`, episode i seeded `seed + i` (its
    machine drawn from `setup`'s spreads, its heading), with the policy's gait."""
    from drakeloop.learning.locomotion.env import AnymalLocomotionEnv
    env = AnymalLocomotionEnv(policy.OnMachine(setup), episode_steps=10 ** 9)
    results = []
    for i, command in enumerate(CommandGrid(episodes)):
        results.append(RunEpisode(env, policy, command, seed + i, duration))
        if progress is not None:
            progress(i + 1)
    return results


def Summary(episodes: list[Episode]) -> dict:
    """The whole evaluation's numbers, and per forward speed of the grid."""
    def Numbers(rows):
        walked = [e for e in rows if e.fell_at is None]
        return dict(episodes=len(rows), falls=len(rows) - len(walked),
                    speed_error=_Mean([e.speed_error for e in walked]),
                    yaw_rate_error=_Mean([e.yaw_rate_error for e in walked]),
                    mean_speed=_Mean([e.mean_speed for e in walked]),
                    torque_rms=_Mean([e.torque_rms for e in rows]),
                    power=_Mean([e.power for e in rows]))
    by_speed = {f"{v:g}": Numbers([e for e in episodes if e.command[0] == v])
                for v in sorted({float(e.command[0]) for e in episodes})}
    return dict(all=Numbers(episodes), by_forward_command=by_speed)


def _Mean(values):
    values = [v for v in values if np.isfinite(v)]
    return float(np.mean(values)) if values else None


def BestAndWorst(episodes: list[Episode]) -> tuple[Episode, Episode]:
    """The episode of least speed error, and the worst: the earliest fall, or
    the greatest speed error if none fell."""
    walked = [e for e in episodes if e.fell_at is None]
    fallen = sorted((e for e in episodes if e.fell_at is not None), key=lambda e: e.fell_at)
    best = min(walked, key=lambda e: e.speed_error) if walked else fallen[-1]
    worst = fallen[0] if fallen else max(walked, key=lambda e: e.speed_error)
    return best, worst


def Record(policy, setup, episode: Episode, duration: float, path: Path) -> Path:
    """Replays `episode` (same seed, same command) drawn in Meshcat; writes the
    recording as a self-contained html."""
    from pydrake.geometry import Meshcat, MeshcatParams

    from drakeloop.learning.locomotion.env import AnymalLocomotionEnv
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    env = AnymalLocomotionEnv(policy.OnMachine(setup), episode_steps=10 ** 9,
                              meshcat=meshcat)
    meshcat.StartRecording(frames_per_second=32.0)
    RunEpisode(env, policy, episode.command, episode.seed, duration)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    path.write_text(meshcat.StaticHtml())
    return path


def WriteEvaluation(episodes: list[Episode], out: Path, title: str) -> list[Path]:
    """episodes.csv, summary.json and tracking.png in `out`."""
    import matplotlib.pyplot as plt
    import pandas as pd
    out.mkdir(parents=True, exist_ok=True)
    table = pd.DataFrame([dict(v_x=e.command[0], v_y=e.command[1], yaw_rate=e.command[2],
                               seed=e.seed, speed_error=e.speed_error,
                               yaw_rate_error=e.yaw_rate_error, mean_speed=e.mean_speed,
                               fell_at=e.fell_at, torque_rms=e.torque_rms, power=e.power)
                          for e in episodes])
    table.to_csv(out / "episodes.csv", index=False)
    (out / "summary.json").write_text(json.dumps(Summary(episodes), indent=2) + "\n")
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    walked = table[table["fell_at"].isna()]
    fallen = table[table["fell_at"].notna()]
    left.plot([0, 1.5], [0, 1.5], "k:", lw=1, label="commanded")
    left.scatter(walked["v_x"], walked["mean_speed"], label="walked")
    left.scatter(fallen["v_x"], np.zeros(len(fallen)), marker="x", color="C3",
                 label=f"fell ({len(fallen)})")
    left.set(xlabel="forward command (m/s)", ylabel="mean forward speed (m/s)")
    left.legend()
    right.scatter(walked["yaw_rate"], walked["yaw_rate_error"], label="walked")
    right.set(xlabel="yaw-rate command (rad/s)", ylabel="mean |yaw-rate error| (rad/s)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out / "tracking.png", dpi=110)
    plt.close(fig)
    return [out / "episodes.csv", out / "summary.json", out / "tracking.png"]
