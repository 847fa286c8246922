"""Episodes of the peg-in-hole insertion under the nominal insertion or a
trained residual policy, in the environment (`learning.insertion.env`), one
after another or in worker processes (`optimisation.executor`: a local pool or
Ray): what `drakeloop insertion eval` runs.

Episode i of an evaluation seeded S is drawn with S + i (`EvaluationSetups`),
so that two evaluations of the same seed pair episode by episode. Each worker
loads the policy once (`ConfigureWorker`) and runs the episodes it is given
(`EvaluateEpisode`); an episode's result does not depend on which worker ran it.

An evaluation's folder keeps each finished episode as it comes
(`KeepEpisode`: its row in `episodes.csv`, its log in `logs/`), beside
`run.json`, what it evaluates (`EvaluationRecord`); a stopped evaluation is
resumed from them (`StartEvaluation`) and runs only the episodes it lacks.
"""

import dataclasses
import hashlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd

from drakeloop.diagrams.insertion.hole_fixture import BelievedTop
from drakeloop.diagrams.insertion.insertion_loop import FrameHole
from drakeloop.diagrams.scenario import DrawSetup, WithOverrides
from drakeloop.errors import InputError
from drakeloop.learning.insertion.env import InsertionEnv
from drakeloop.run_status import WriteAtomically

OUTCOMES = ("success", "time", "peak_force", "step_peak_force", "depth", "reward",
            "stiffness_scale_x", "stiffness_scale_y", "stiffness_scale_z")
"""The columns of `RunEpisode`'s row; an episode's other columns are its draws."""

_WORKER = {}  # "policy" (its name) and "loaded" (its Policy): ConfigureWorker


class Policy(NamedTuple):
    """`act`: observation → action; `variable_impedance`: its action moves the
    stiffness too (`learning.insertion.env`)."""

    act: Callable
    variable_impedance: bool = False


def PolicyFunction(policy: str) -> Policy:
    """Zeros for 'nominal' (the nominal insertion alone), else the trained
    policy in the folder `policy`."""
    if policy == "nominal":
        return Policy(lambda observation: np.zeros(3, np.float32))
    from drakeloop.learning.insertion.train import LoadPolicy
    act, meta = LoadPolicy(policy)
    return Policy(act, meta["variable_impedance"])


def EvaluationSetups(scenario, episodes: int, seed: int, randomise: bool = True,
                     stiffness_scale: float = 1.0,
                     friction: float | None = None) -> list[tuple[object, dict]]:
    """Each episode's setup and the columns its row of episodes.csv records
    beside `OUTCOMES`: the draws (episode i drawn with `seed` + i, none if not
    `randomise`), then the fixture's hydroelastic modulus (Pa) scaled by
    `stiffness_scale` and, if given, its `friction`, both set over the draw."""
    setups = []
    for episode in range(episodes):
        setup, drawn = (DrawSetup(scenario, np.random.default_rng(seed + episode))
                        if randomise else (scenario.setup, {}))
        overrides = {"fixture.hydroelastic_modulus":
                     setup.fixture.hydroelastic_modulus * stiffness_scale}
        if friction is not None:
            overrides["fixture.friction"] = friction
        setups.append((WithOverrides(setup, overrides), {**drawn, **overrides}))
    return setups


POLICY_FILES = ("policy.json", "policy.pt")
"""The files of a trained policy that `EvaluationRecord` fingerprints."""


def EvaluationRecord(scenario, policy: str, seed: int, randomise: bool,
                     stiffness_scale: float, friction: float | None) -> dict:
    """What an evaluation's `run.json` records, and a resumed one must match:
    the policy ('nominal' or its folder, with the SHA-256 of its `POLICY_FILES`,
    so that a policy trained again in that folder is not mistaken for it), the
    draws' seed, the options and the scenario (as JSON). The number of
    episodes is not in it: a resume may ask for more."""
    fingerprint = None
    if policy != "nominal":
        digest = hashlib.sha256()
        for name in POLICY_FILES:
            digest.update((Path(policy) / name).read_bytes())
        fingerprint = digest.hexdigest()
    return json.loads(json.dumps(dict(
        policy=str(policy), policy_sha256=fingerprint, seed=int(seed),
        randomise=bool(randomise), stiffness_scale=float(stiffness_scale),
        friction=None if friction is None else float(friction),
        scenario=dataclasses.asdict(scenario)), default=str))


def StartEvaluation(out, record: dict, setups, resume: bool) -> dict:
    """Writes `out/run.json` (`record`) and returns the episodes kept from an
    earlier run of it (episode → (row, log)): none unless `resume` finds one
    (an empty or new `out` starts afresh), and then every row of `episodes.csv`
    with its log, each row's draws checked against `setups`'
    (`EvaluationSetups`). A fresh start removes the logs an earlier run left in
    `out/logs`. Nothing is written before the checks pass.

    Raises:
        InputError: `resume` and `out` holds something other than an
            evaluation, one of other settings, an episode beyond `setups`, or a
            row whose draws or log are not the ones asked.
    """
    out = Path(out)
    run, table, logs = out / "run.json", out / "episodes.csv", out / "logs"
    kept = {}
    if resume and not run.is_file() and out.is_dir() and any(out.iterdir()):
        raise InputError(f"--resume: {run} does not exist; nothing to resume "
                         "(an evaluation from before --resume cannot be)")
    if resume and run.is_file():
        try:
            earlier = json.loads(run.read_text())
            changed = sorted(k for k in set(record) | set(earlier)
                             if record.get(k) != earlier.get(k))
        except (json.JSONDecodeError, AttributeError) as e:
            raise InputError(f"{run}: not an evaluation's settings ({e})") from None
        if changed:
            raise InputError(f"--resume: {run} was made with other settings: "
                             + ", ".join(changed))
        try:
            rows = (pd.read_csv(table).to_dict("records") if table.is_file() else [])
        except (pd.errors.ParserError, pd.errors.EmptyDataError) as e:
            raise InputError(f"--resume: {table}: {e}") from None
        for row in rows:
            episode = row.get("episode")
            if episode not in range(len(setups)):
                raise InputError(f"--resume: {table} holds episode {episode}, beyond "
                                 f"--episodes {len(setups)}")
            if episode in kept:
                raise InputError(f"--resume: {table} holds episode {episode} twice")
            episode = int(episode)
            for name, value in setups[episode][1].items():
                if not np.isclose(row.get(name, np.nan), value, rtol=1e-12, atol=0):
                    raise InputError(f"--resume: {table}, episode {episode}: "
                                     f"{name} is {row.get(name)}, not the draw's "
                                     f"{value}")
            log = _LogPath(out, episode)
            if not log.is_file():
                raise InputError(f"--resume: {log} does not exist (episode "
                                 f"{episode} of {table})")
            kept[episode] = (row, pd.read_csv(log))
    out.mkdir(parents=True, exist_ok=True)
    logs.mkdir(exist_ok=True)
    if not resume:
        for stale in logs.glob("episode_*.csv"):
            stale.unlink()
    run.write_text(json.dumps(record, indent=2) + "\n")
    return kept


def KeepEpisode(out, finished: dict, episode: int, row: dict, log: pd.DataFrame):
    """Adds the episode to `finished` (episode → (row, log)) and writes it:
    its log to `out/logs/episode_<i>.csv`, then `out/episodes.csv` whole, in
    episode order; each file through a temporary one, so that a kill leaves
    every row with its log."""
    finished[episode] = (row, log)
    WriteAtomically(_LogPath(out, episode), lambda path: log.to_csv(path, index=False))
    WriteAtomically(Path(out) / "episodes.csv", lambda path: pd.DataFrame(
        [finished[e][0] for e in sorted(finished)]).to_csv(path, index=False))


def _LogPath(out, episode: int) -> Path:
    return Path(out) / "logs" / f"episode_{episode:04d}.csv"


def RunEpisode(setup, policy: Policy, meshcat=None) -> tuple[dict, pd.DataFrame]:
    """One episode of `setup` (its draws made) under `policy`: (its row:
    success, time s (NaN if not in), peak force N over the force window and at
    one plant step, depth m, return, and with variable impedance the mean
    factor on the x, y, z stiffness; the tip (m) and the interaction force (N)
    every 0.1 s, and the stiffness' factors), recorded in `meshcat` if given."""
    env = InsertionEnv(setup=setup, randomise={}, meshcat=meshcat,
                       variable_impedance=policy.variable_impedance)
    observation, _ = env.reset(seed=0)
    if meshcat is not None:
        FrameHole(meshcat, setup)
        meshcat.StartRecording(set_visualizations_while_recording=False)
    samples, total = [], 0.0
    while True:
        observation, reward, terminated, truncated, info = env.step(
            policy.act(observation))
        total += reward
        samples.append((info["time"], *info["tip"], info["force"],
                        *info.get("stiffness_scale", ())))
        if terminated or truncated:
            break
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
    stiffness = [f"stiffness_scale_{axis}" for axis in "xyz"]
    log = pd.DataFrame(samples, columns=["t", "tip_x", "tip_y", "tip_z", "force"]
                       + (stiffness if policy.variable_impedance else []))
    row = dict(success=bool(info["success"]),
               time=info["time"] if info["success"] else np.nan,
               peak_force=info["peak_force"], step_peak_force=info["step_peak_force"],
               depth=float(BelievedTop(setup)[2] - log.tip_z.min()), reward=total)
    if policy.variable_impedance:
        row.update({name: float(log[name].mean()) for name in stiffness})
    return row, log


def ConfigureWorker(policy: str) -> Policy:
    """Loads the policy this process's episodes run (an executor's initializer)
    and returns it; a process that has loaded it already (the caller of a serial
    executor) keeps the one it has."""
    import torch
    torch.set_num_threads(1)
    if _WORKER.get("policy") != policy:
        _WORKER.update(policy=policy, loaded=PolicyFunction(policy))
    return _WORKER["loaded"]


def EvaluateEpisode(setup) -> tuple[dict, pd.DataFrame]:
    """`RunEpisode` of `setup` under this process's policy."""
    if "loaded" not in _WORKER:
        raise RuntimeError("ConfigureWorker(policy) first")
    return RunEpisode(setup, _WORKER["loaded"])
