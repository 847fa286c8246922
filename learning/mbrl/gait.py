"""The open-loop benchmark gait (`diagrams.quadruped.soft_quadruped_loop.BENCHMARK_GAIT`) as
a policy for the environment: the same table the `ValveSequence` system plays,
indexed by the step."""

import numpy as np

from drakeloop.diagrams.quadruped.soft_quadruped_loop import BENCHMARK_GAIT


class GaitPolicy:
    """Step k of an episode gets patterns[k mod len(patterns)]; `reset()` starts
    an episode."""

    def __init__(self, patterns=BENCHMARK_GAIT):
        self._patterns = np.asarray(patterns, float)
        self.reset()

    def reset(self):
        self._step = 0

    def __call__(self, observation):
        pattern = self._patterns[self._step % len(self._patterns)]
        self._step += 1
        return pattern.copy()
