"""A trained crawler policy (or IVK) as a function observation → action."""

import json
from pathlib import Path

import numpy as np

from drakeloop.errors import InputError
from drakeloop.learning.crawler.checkpoints import Checkpoints, CheckpointSteps
from drakeloop.systems.controllers.residual_step import IvkAction, ResidualAction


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
                        f"{[CheckpointSteps(p) for p in Checkpoints(Path(source))]}")
            self._model = PPO.load(weights, device="cpu")
        elif checkpoint is not None:
            raise InputError("a checkpoint of 'ivk': it has none")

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
