"""The model-predictive policy: at each step the planner rolls sequences through
the learned model from the observation and the first action of the best plan
is taken (MBRL walking seed, section 2.5.3)."""

import functools

from drakeloop.learning.mbrl.env import ForwardVelocity


class MpcPolicy:
    """observation → action by `planner.Plan` over `model`, rewarded by eq. 8's
    forward velocity; `last_return` is the plan's predicted return."""

    def __init__(self, model, planner, control_period: float):
        self.model, self.planner = model, planner
        self._reward = functools.partial(_Reward, control_period=control_period)
        self.last_return = float("nan")

    def reset(self):
        self.planner.reset()

    def __call__(self, observation):
        action, self.last_return = self.planner.Plan(observation, self.model,
                                                     self._reward)
        return action


def _Reward(o, following, action, control_period):
    return ForwardVelocity(o, following, control_period)
