"""A trained crawler policy (or IVK) as a function observation → action."""

from pathlib import Path

import numpy as np

from drakeloop.errors import InputError
from drakeloop.learning.crawler.checkpoints import Checkpoints, CheckpointSteps
from drakeloop.learning.crawler.weights import POLICY_WEIGHTS, LoadPolicy
from drakeloop.systems.controllers.residual_step import IvkAction, ResidualAction


class Policy:
    """A trained policy folder, or "ivk": the environment's observation → action
    in [−1, 1]. A residual policy keeps its correction r between calls: `reset`
    it when the environment is reset. `checkpoint`: the steps of one of the
    folder's checkpoints, to act with instead of its final policy. Weights are
    read without pickle (`weights.LoadPolicy`)."""

    def __init__(self, source, checkpoint: int | None = None):
        self.residual, self.variant = False, None  # variant: trained on
        self._model, self._correction = None, np.zeros(2)
        if str(source) != "ivk":
            import torch
            torch.set_num_threads(1)  # one observation at a time: 0.7 ms, not 3
            weights = Path(source) / POLICY_WEIGHTS
            if checkpoint is not None:
                weights = Path(source) / "checkpoints" / f"ppo_{checkpoint}_steps.pt"
                if not weights.is_file():
                    raise FileNotFoundError(
                        f"{weights} does not exist; the checkpoints are "
                        f"{[CheckpointSteps(p) for p in Checkpoints(Path(source))]}")
            self._model, meta = LoadPolicy(Path(source), weights)
            self.residual, self.variant = bool(meta["residual"]), meta.get("variant")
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
