"""The residual crawler policy's environment: IVK plus a learned running-sum
correction (crawler seed, sections 4.4 and 5.3; the step is
`systems.controllers.residual_step`).

The residual policy acts through `ResidualIvk`: action = IVK(command) / 8 rad/s +
`RESIDUAL_SCALE` · r, where the correction r is the running sum of the policy's
outputs, r_t = clip(r_{t−1} + `RESIDUAL_INCREMENT` · a_t, r_lo, r_hi), and is
observed: [v̂, ω̂, v_cmd, ω_cmd, r_{t−1}]. It starts as IVK, and a policy whose
increment follows the velocity error is an integral controller — what the wall's
gravity, which depends on the unobserved heading, calls for (a memoryless
correction of the seed's observation tied IVK on linear tracking). The sum's
bounds keep r in [−1, 1] and the wheel action IVK + scale · r in [−1, 1], so r
never winds up past what the wheels can do (clamping anti-windup: without it,
the policy lost 16 % on angular tracking where the wheels saturate), and hold r
at 0 for a command IVK itself saturates: there no wheel speeds give the command,
and the seed's reward, which weighs a linear error ten times an angular one,
taught the policy to trade yaw rate for speed (a policy with only the clamp
tracked 13 % worse than IVK on angular RMSE over the grid's saturated border).
"""

import gymnasium as gym
import numpy as np

from drakeloop.learning.crawler.env import CrawlerEnv
from drakeloop.systems.controllers.residual_step import ResidualAction


class ResidualIvk(gym.Wrapper):
    """IVK plus the running sum r of the policy's actions (module docstring);
    r, in [−1, 1]², is appended to the observation and is 0 at reset."""

    def __init__(self, env):
        super().__init__(env)
        low, high = env.observation_space.low, env.observation_space.high
        self.observation_space = gym.spaces.Box(
            np.append(low, [-1.0, -1.0]).astype(np.float32),
            np.append(high, [1.0, 1.0]).astype(np.float32), dtype=np.float32)
        self._observation, self._correction = None, np.zeros(2)

    def _Observed(self):
        return np.append(self._observation, self._correction).astype(np.float32)

    def reset(self, **kwargs):
        self._observation, info = self.env.reset(**kwargs)
        self._correction = np.zeros(2)
        return self._Observed(), info

    def step(self, action):
        self._correction, total = ResidualAction(self._correction, action,
                                                 self._observation)
        self._observation, *rest = self.env.step(total)
        return (self._Observed(), *rest)


def MakeEnv(variant: str, residual: bool, **kwargs):
    env = CrawlerEnv(variant, **kwargs)
    return ResidualIvk(env) if residual else env
