"""A crawler policy as weights plus JSON: what training writes and evaluation,
export and resuming read. Weights are read with `torch.load(weights_only=True)`,
so no code in a file runs; Stable-Baselines3's own zips (`policy.zip`, the
checkpoints' `.zip`), which unpickle on load, are written beside them for SB3
users and never read by drakeloop.

Files of a training folder: `run.json` (the run's settings), `policy.pt` (the
final policy's state dict), `checkpoints/ppo_<steps>_steps.pt` (the policy's and
the optimizer's state dicts and the step count), `policy.json` (what was trained).
"""

import json
import os
from pathlib import Path

import numpy as np

from drakeloop.errors import InputError
from drakeloop.systems.controllers.residual_step import OBSERVATION_HIGH

# Exploration starts at std e^−1 ≈ 0.37 rather than SB3's 1, which saturates the
# ±1 wheel actions: measured over 20k steps in the ideal variant (γ 0.99, a
# constant learning rate), the deterministic policy's reward on five held
# commands rose from 0.04 (wheels still) to 0.18 at e^−1 and stayed at 0.03 at
# 1. For the residual that is 0.09 of the wheel range after its scale.
LOG_STD = -1.0
POLICY_WEIGHTS = "policy.pt"


NET_ARCH = [256, 256, 128]  # the seed's appendix B


def PolicyKwargs(net_arch=NET_ARCH) -> dict:
    """The actor-critic: ReLU units (`net_arch`, default the seed's), the
    observations scaled inside the network."""
    import torch

    from drakeloop.learning.crawler.features import ScaledObservation
    return dict(net_arch=list(net_arch), activation_fn=torch.nn.ReLU,
                features_extractor_class=ScaledObservation, log_std_init=LOG_STD)


def Spaces(residual: bool):
    """(observation, action) spaces of the environment, or of its residual
    wrapper (the correction r appended)."""
    import gymnasium as gym
    high = np.append(OBSERVATION_HIGH, [1.0, 1.0] if residual else []).astype(np.float32)
    return (gym.spaces.Box(-high, high, dtype=np.float32),
            gym.spaces.Box(-1.0, 1.0, (2,), dtype=np.float32))


def MakePolicy(residual: bool, net_arch=NET_ARCH):
    """An untrained SB3 `ActorCriticPolicy` of the crawler's architecture (on
    the CPU), ready for `load_state_dict`."""
    from stable_baselines3.common.policies import ActorCriticPolicy
    observation, action = Spaces(residual)
    return ActorCriticPolicy(observation, action, lambda _: 0.0,
                             **PolicyKwargs(net_arch))


def ReadWeights(path: Path) -> dict:
    """The dict saved at `path` by `torch.save`, read without unpickling."""
    import torch
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist")
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # the file's fault: torch refuses a pickle (Unpickling-
        # Error) and a damaged file (RuntimeError, EOFError, ValueError, ...)
        raise InputError(f"{path}: not a weights file (only tensors and plain "
                         f"values are read, never code): "
                         f"{str(e).splitlines()[0]}") from None


def LoadPolicy(folder: Path, weights: Path):
    """(the policy, its policy.json) of a trained folder, from `weights` (a
    `.pt` of the folder)."""
    meta_file = Path(folder) / "policy.json"
    if not meta_file.is_file():
        raise FileNotFoundError(f"{meta_file} does not exist: not a policy trained "
                                "by 'drakeloop crawler train'")
    try:
        meta = json.loads(meta_file.read_text())
        residual = bool(meta["residual"])
        net_arch = [int(n) for n in meta.get("net_arch", NET_ARCH)]
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as e:
        raise InputError(f"{meta_file}: not a policy's metadata ({e})") from None
    if not weights.is_file():
        raise InputError(f"{weights} does not exist; SB3's zips are never read (they "
                         "unpickle, and a pickle can run any code it holds): a folder "
                         "trained before weights files were written must be trained "
                         "again")
    state = ReadWeights(weights)
    policy = MakePolicy(residual, net_arch)
    try:
        policy.load_state_dict(state["policy"] if "policy" in state else state)
    except (RuntimeError, KeyError, TypeError) as e:
        raise InputError(f"{weights}: not this architecture's weights: "
                         f"{str(e).splitlines()[0]}") from None
    return policy.eval(), meta


def SaveAtomically(value, path: Path):
    """`torch.save` to a temporary file, then renamed: a run killed while it
    writes leaves the previous file (or none), never a file cut short."""
    import torch
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".partial")
    torch.save(value, partial)
    os.replace(partial, path)


def SaveCheckpoint(model, path: Path, **extra):
    """The policy's and the optimizer's state dicts, the step count, and `extra`
    (plain values: a schedule's state)."""
    SaveAtomically(dict(policy=model.policy.state_dict(),
                        optimizer=model.policy.optimizer.state_dict(),
                        num_timesteps=int(model.num_timesteps), **extra), path)


def WithoutTempLogs(model):
    """`model` with a logger that writes nothing: SB3's default makes an empty
    `SB3-<date>` folder in the temporary directory at every `learn` call, and the
    trainings here write their own `training.csv`."""
    from stable_baselines3.common.logger import Logger
    model.set_logger(Logger(None, []))
    return model


def ResumeLatest(model, out: Path, prefix: str = "ppo") -> dict | None:
    """Loads the latest weights checkpoint of the training folder `out` (if any)
    into the SB3 `model` (its policy, optimizer and step count), drops the
    rows of `out/training.csv` past it (those rollouts are run again), and
    returns the checkpoint (None if there is none). `prefix`: the checkpoints'
    file names' (`<prefix>_<steps>_steps.pt`)."""
    from drakeloop.learning.crawler.checkpoints import Checkpoints
    checkpoints = Checkpoints(Path(out), prefix)
    if not checkpoints:
        return None
    state = ReadWeights(checkpoints[-1])
    model.policy.load_state_dict(state["policy"])
    model.policy.optimizer.load_state_dict(state["optimizer"])
    model.num_timesteps = int(state["num_timesteps"])
    log = Path(out) / "training.csv"
    if log.exists():
        rows = log.read_text().strip().splitlines()
        kept = [r for r in rows[1:] if int(r.split(",")[0]) <= model.num_timesteps]
        log.write_text("\n".join([rows[0], *kept]) + "\n")
    return state
