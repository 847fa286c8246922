"""Model-based RL with data aggregation (MBRL walking seed, Algorithm 2): random
episodes, then `iterations` rounds of (fit the model to all data so far; run
`episodes_per_iteration` episodes under the model's MPC; add them to the data).

A run's folder, every part written whole (temporary file, then renamed), so a
killed run resumes where its last finished part ended and nothing is repeated
or lost:

    run.json                 the settings (a resumed run must match them)
    status.json              partial / complete (`run_status`)
    random/episodes.npz      the random episodes (observations E × (T+1) × 16,
                             actions E × T × 8, rewards E × T)
    iteration_NN/model/      the model fitted to the data before iteration NN
                             (weights.npz + model.json)
    iteration_NN/episodes.npz, summary.json   its MPC episodes, rewards, times
    progress.csv             one row per finished iteration

Episodes run through the project's executor (local processes or Ray), each in a
worker that builds its environment once; each is seeded from the run's seed,
its iteration and its index, so a resumed run repeats exactly what an
uninterrupted one does.
"""

import csv
import dataclasses
import json
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.errors import InputError
from drakeloop.learning.mbrl.dynamics import MODELS, LoadModel, MakeModel
from drakeloop.learning.mbrl.env import ENV_IDS, MakeEnv
from drakeloop.learning.mbrl.mpc import MpcPolicy
from drakeloop.learning.mbrl.planners import PLANNERS, MakePlanner
from drakeloop.optimisation.executor import BACKENDS, MakeBackendExecutor
from drakeloop.run_status import MarkRun, WriteAtomically

RANDOM = "random"


@dataclass(frozen=True)
class MbrlSettings:
    """Defaults from the seed's table 4 (tuned column; 300 hidden units, 5000
    sequences, as its final runs), planner and model by name."""

    env: str = "drakeloop/SoftQuadruped-v0"
    iterations: int = 5  # N
    random_episodes: int = 10  # R
    episodes_per_iteration: int = 5  # K
    episode_steps: int = 300
    planner: str = "shooting"
    model: str = "mlp"
    sequences: int = 5000  # S
    horizon: int = 25  # χ
    hidden: tuple = (300,)
    epochs: int = 60
    particles: int = 5  # per sequence, for the ensemble's trajectory sampling
    # Train each iteration's model on from the last one's weights and normalisers
    # (Kahn et al.'s code) instead of a fresh model.
    warm_start: bool = False
    seed: int = 0
    workers: int = field(default=1, compare=False)
    backend: str = field(default="local", compare=False)
    address: str | None = field(default=None, compare=False)

    def Check(self):
        """InputError naming the option at fault."""
        if self.env not in ENV_IDS:
            raise InputError(f"--env '{self.env}': known are {sorted(ENV_IDS)}")
        if self.planner not in PLANNERS:
            raise InputError(f"--planner '{self.planner}': use one of {PLANNERS}")
        if self.model not in MODELS:
            raise InputError(f"--model '{self.model}': use one of {MODELS}")
        if self.backend not in BACKENDS:
            raise InputError(f"--backend '{self.backend}': use one of {BACKENDS}")
        for name in ("random_episodes", "episodes_per_iteration", "episode_steps",
                     "sequences", "horizon", "epochs", "particles", "workers"):
            if getattr(self, name) < 1:
                raise InputError(f"--{name.replace('_', '-')} must be >= 1, got "
                                 f"{getattr(self, name)}")
        if self.seed < 0:
            raise InputError(f"--seed must be >= 0, got {self.seed}")
        if self.iterations < 0:
            raise InputError(f"--iterations must be >= 0, got {self.iterations}")
        if not self.hidden or min(self.hidden) < 1:
            raise InputError(f"--hidden must be layer widths >= 1, got {self.hidden}")
        return self

    def Record(self):
        record = dataclasses.asdict(self)
        for name in ("workers", "backend", "address", "iterations"):
            record.pop(name)  # how it runs and how far: a resume may change them
        if not self.warm_start:
            record.pop("warm_start")  # recorded when on: runs from before it resume
        return record


def EpisodeSeed(seed, iteration, episode):
    """The seed of an episode (iteration −1: the random ones; episode −1: the
    iteration's model)."""
    return int(np.random.SeedSequence([seed, iteration + 1, episode + 1]
                                      ).generate_state(1)[0])


# --- episodes, in a worker -------------------------------------------------------
_WORKER = {}


def _BuildEnv(env_id, episode_steps, params):
    import torch
    torch.set_num_threads(1)
    _WORKER["env"] = MakeEnv(env_id, episode_steps=episode_steps, params=params)


def _RunEpisode(job):
    """job: (settings record, iteration, episode, model folder or None)."""
    record, iteration, episode, model_folder = job
    env = _WORKER["env"]
    seed = EpisodeSeed(record["seed"], iteration, episode)
    rng = np.random.default_rng(seed)
    if model_folder is None:  # the random policy: valves open with p = 0.5
        def Act(observation):
            u = rng.random(env.action_space.shape)
            return u if env.continuous else (u < 0.5).astype(float)
    else:
        planner = MakePlanner(record["planner"], env.action_space.shape[0],
                              binary=not env.continuous, horizon=record["horizon"],
                              sequences=record["sequences"],
                              particles=record["particles"] if record["model"] ==
                              "ensemble" else 1, seed=seed)
        Act = MpcPolicy(LoadModel(model_folder), planner, env.control_period)
        Act.reset()
    return RolloutEpisode(env, Act, seed)


def RolloutEpisode(env, act, seed):
    """One episode of `act` (observation → action) from `env.reset(seed=seed)`:
    observations, actions, rewards, and the seconds spent simulating and
    choosing actions."""
    observation, _ = env.reset(seed=seed)
    observations, actions, rewards = [observation], [], []
    simulate_s = plan_s = 0.0
    done = False
    while not done:
        start = time.perf_counter()
        action = np.asarray(act(observation), float)
        middle = time.perf_counter()
        observation, reward, terminated, truncated, info = env.step(action)
        simulate_s += time.perf_counter() - middle
        plan_s += middle - start
        if "failure" in info:
            raise RuntimeError(f"episode seed {seed}: {info['failure']}")
        observations.append(observation)
        actions.append(action)
        rewards.append(reward)
        done = terminated or truncated
    return dict(observations=np.array(observations, np.float32),
                actions=np.array(actions, np.float32),
                rewards=np.array(rewards, np.float64), simulate_s=simulate_s,
                plan_s=plan_s)


# --- the run ------------------------------------------------------------------
def _SaveEpisodes(path, episodes):
    def Write(partial):
        with open(partial, "wb") as f:
            np.savez(f, observations=np.stack([e["observations"] for e in episodes]),
                     actions=np.stack([e["actions"] for e in episodes]),
                     rewards=np.stack([e["rewards"] for e in episodes]))
    WriteAtomically(path, Write)


def LoadEpisodes(path):
    """observations (E × (T+1) × 16), actions (E × T × n), rewards (E × T)."""
    with np.load(path, allow_pickle=False) as data:
        return data["observations"], data["actions"], data["rewards"]


def Transitions(paths):
    """(o_t, a_t, o_{t+1}) rows of every episode in `paths`."""
    os_, as_, ns_ = [], [], []
    for path in paths:
        observations, actions, _ = LoadEpisodes(path)
        os_.append(observations[:, :-1].reshape(-1, observations.shape[-1]))
        ns_.append(observations[:, 1:].reshape(-1, observations.shape[-1]))
        as_.append(actions.reshape(-1, actions.shape[-1]))
    return np.concatenate(os_), np.concatenate(as_), np.concatenate(ns_)


def _Folder(out, iteration):
    return Path(out) / (RANDOM if iteration < 0 else f"iteration_{iteration:02d}")


def CheckRun(out, settings: MbrlSettings, params, resume: bool) -> dict:
    """Before any work: the settings, and that `out` holds no run unless
    `resume`, and then one made with the same settings and scenario; returns
    the run's record. InputError names the option or the file at fault."""
    settings.Check()
    record = dict(settings.Record(), scenario=dataclasses.asdict(params))
    out = Path(out)
    path = out / "run.json"
    if path.exists():
        if not resume:
            raise InputError(f"{out} holds a run; pass --resume to continue it")
        try:
            recorded = json.loads(path.read_text())
        except json.JSONDecodeError as e:
            raise InputError(f"{path}: not a run record: {e}") from None
        if not isinstance(recorded, dict):
            raise InputError(f"{path}: not a run record (a mapping)")
        mine = json.loads(json.dumps(record))
        changed = sorted(k for k in set(mine) | set(recorded)
                         if mine.get(k) != recorded.get(k))
        if changed:
            raise InputError(f"{path}: the run was made with other settings ("
                             + ", ".join(f"{k}: {recorded.get(k)} there, "
                                         f"{mine.get(k)} here" for k in changed) + ")")
    elif resume and out.exists() and any(out.iterdir()):
        raise InputError(f"{out}: no run.json, nothing to resume")
    return record


def TrainMbrl(out, settings: MbrlSettings, params=None, *, resume=False,
              progress=None) -> dict:
    """Runs (or resumes) Algorithm 2 into `out` on the robot of `params` (a
    `SoftQuadrupedStation`; None: the `soft_quadruped` scenario's, which
    run.json records with the settings); returns the summary (also
    `summary.json`): per iteration the episodes' rewards, their mean and spread,
    and the wall time spent fitting, simulating and planning. `progress(text)`
    is told each finished part."""
    if params is None:
        params = LoadScenario("soft_quadruped").setup
    record = CheckRun(out, settings, params, resume)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if not (out / "run.json").exists():
        WriteAtomically(out / "run.json",
                        lambda p: p.write_text(json.dumps(record, indent=1) + "\n"))
    MarkRun(out, "partial", iterations_done=0)
    say = progress or (lambda text: None)
    executor = MakeBackendExecutor(settings.backend, settings.workers,
                                   address=settings.address, initializer=_BuildEnv,
                                   initargs=(settings.env, settings.episode_steps, params))
    try:
        rows = []
        for iteration in range(-1, settings.iterations):
            rows.append(_Iteration(out, settings, record, iteration, executor, say))
            MarkRun(out, "partial", iterations_done=iteration + 1)
    finally:
        executor.close()
    summary = dict(settings=record, iterations=rows)
    WriteAtomically(out / "summary.json",
                    lambda p: p.write_text(json.dumps(summary, indent=1) + "\n"))
    _WriteProgress(out, rows)
    MarkRun(out, "complete", iterations_done=settings.iterations)
    return summary


def _Iteration(out, settings, record, iteration, executor, say):
    folder = _Folder(out, iteration)
    summary_path = folder / "summary.json"
    if summary_path.exists():  # finished before a resume
        return json.loads(summary_path.read_text())
    folder.mkdir(exist_ok=True)
    fit_s, model_folder = 0.0, None
    if iteration >= 0:
        model_folder = folder / "model"
        fit_path = folder / "fit.json"
        if not fit_path.exists():
            start = time.perf_counter()
            o, a, n = Transitions([_Folder(out, i) / "episodes.npz"
                                   for i in range(-1, iteration)])
            warm = settings.warm_start and iteration > 0
            if warm:
                model = LoadModel(_Folder(out, iteration - 1) / "model")
            else:
                model = MakeModel(settings.model, o.shape[1], a.shape[1], settings.hidden,
                                  seed=EpisodeSeed(settings.seed, iteration, -1) % 2**31)
            losses = model.Fit(o, a, n, epochs=settings.epochs, keep_normalisers=warm)
            partial = folder / "model.tmp"
            for stale in (partial, model_folder):  # of a run killed here before
                shutil.rmtree(stale, ignore_errors=True)
            model.Save(partial)
            partial.replace(model_folder)
            fit = dict(fit_s=time.perf_counter() - start, transitions=len(o),
                       final_loss=losses[-1])
            WriteAtomically(fit_path, lambda p: p.write_text(json.dumps(fit) + "\n"))
            say(f"iteration {iteration}: model fitted to {len(o)} transitions in "
                f"{fit['fit_s']:.0f} s (loss {losses[-1]:.3f})")
        fit_s = json.loads(fit_path.read_text())["fit_s"]
    count = settings.random_episodes if iteration < 0 else settings.episodes_per_iteration
    jobs = [(record, iteration, k, None if model_folder is None else str(model_folder))
            for k in range(count)]
    start = time.perf_counter()
    episodes = executor.map(_RunEpisode, jobs)
    wall_s = time.perf_counter() - start
    _SaveEpisodes(folder / "episodes.npz", episodes)
    returns = [float(e["rewards"].sum()) for e in episodes]
    row = dict(iteration=iteration, episodes=count,
               steps=int(sum(len(e["rewards"]) for e in episodes)),
               returns=returns, mean=float(np.mean(returns)), std=float(np.std(returns)),
               fit_s=fit_s, episodes_wall_s=wall_s,
               simulate_s=float(sum(e["simulate_s"] for e in episodes)),
               plan_s=float(sum(e["plan_s"] for e in episodes)))
    WriteAtomically(summary_path, lambda p: p.write_text(json.dumps(row, indent=1) + "\n"))
    say(f"{'random episodes' if iteration < 0 else f'iteration {iteration}'}: mean "
        f"return {row['mean']:.1f} (std {row['std']:.1f}) over {count} episodes, "
        f"fit {fit_s:.0f} s, episodes {wall_s:.0f} s")
    return row


def _WriteProgress(out, rows):
    def Write(partial):
        with open(partial, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["iteration", "environment_steps", "mean_return", "std_return",
                             "fit_s", "episodes_wall_s", "simulate_s", "plan_s"])
            steps = 0
            for row in rows:
                steps += row["steps"]
                writer.writerow([row["iteration"], steps, f"{row['mean']:.4f}",
                                 f"{row['std']:.4f}", f"{row['fit_s']:.2f}",
                                 f"{row['episodes_wall_s']:.2f}",
                                 f"{row['simulate_s']:.2f}", f"{row['plan_s']:.2f}"])
    WriteAtomically(Path(out) / "progress.csv", Write)
