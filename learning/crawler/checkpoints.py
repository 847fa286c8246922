"""The files of a training folder: weights checkpoints
`checkpoints/ppo_<steps>_steps.pt` (`weights.SaveCheckpoint`) and the rollout
table `training.csv` (steps, wall_s, mean_reward)."""

from pathlib import Path


def CheckpointSteps(path: Path) -> int:
    """The steps of a checkpoint file `ppo_<steps>_steps.pt` (or SB3's `.zip`)."""
    return int(path.stem.split("_")[1])


def Checkpoints(out: Path) -> list[Path]:
    return sorted((out / "checkpoints").glob("ppo_*_steps.pt"), key=CheckpointSteps)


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
