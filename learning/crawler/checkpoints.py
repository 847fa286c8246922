"""The files of a training folder: weights checkpoints
`checkpoints/ppo_<steps>_steps.pt` (`weights.SaveCheckpoint`), the rollout
table `training.csv` (steps, wall_s, mean_reward) and the run's settings
`run.json`."""

import json
from pathlib import Path

from drakeloop.errors import InputError

_REQUIRED = object()


def EarlierRun(out: Path, run: dict, keys, missing=_REQUIRED) -> dict:
    """The settings in `out/run.json` if there is one (a resumed run keeps
    them), else `run`; the `keys` must match `run`'s (a key the file lacks
    reads as `missing`, or is an error if none is given).

    Raises:
        InputError: the file is not a run's settings, or other settings.
    """
    file = out / "run.json"
    if not file.is_file():
        return run
    try:
        earlier = json.loads(file.read_text())
        was = {k: (earlier[k] if missing is _REQUIRED else earlier.get(k, missing))
               for k in keys}
        changed = {k: (was[k], run[k]) for k in keys if was[k] != run[k]}
    except (json.JSONDecodeError, KeyError, TypeError) as e:
        raise InputError(f"{file}: not a training run's settings ({e})") from None
    if changed:
        raise InputError(f"--out {out}: resuming a run of other settings "
                         f"(was, asked): {changed}")
    return earlier


def CheckpointSteps(path: Path) -> int:
    """The steps of a checkpoint file `ppo_<steps>_steps.pt` (or SB3's `.zip`)."""
    return int(path.stem.split("_")[1])


def Checkpoints(out: Path, prefix: str = "ppo") -> list[Path]:
    return sorted((out / "checkpoints").glob(f"{prefix}_*_steps.pt"), key=CheckpointSteps)


def LastWallTime(file: Path) -> float:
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
