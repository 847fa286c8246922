"""The crawler policy's interface and the residual policy's step, in numbers.

What the environment (`learning.crawler.env`), the training wrapper
(`learning.crawler.residual`) and the policy in a diagram
(`diagrams.crawler.crawler_policy_loop`) share, so that none of them imports another:
the wheel action's scale, the observation's clip bound, and the residual step.

The residual policy acts as IVK(command) / `WHEEL_SPEED` + `RESIDUAL_SCALE` · r,
where the correction r is the running sum of the policy's outputs,
r_t = clip(r_{t−1} + `RESIDUAL_INCREMENT` · a_t, r_lo, r_hi) (`CorrectionBounds`).
"""

import numpy as np

from drakeloop.systems.controllers.inverse_velocity_kinematics import WheelSpeeds

WHEEL_SPEED = 8.0  # rad/s at action ±1 (0.2 m/s at r = 2.5 cm)
OBSERVATION_HIGH = np.array([1.0, 5.0, 0.2, 1.0])  # the observation is clipped to ±
RESIDUAL_SCALE = 0.25  # of the wheel range (2 rad/s) at r = ±1
RESIDUAL_INCREMENT = 0.1  # r's largest change per step: its range in 20 steps


def IvkAction(observation) -> np.ndarray:
    """The IVK baseline as an action in [−1, 1] from an observation."""
    return np.clip(WheelSpeeds(observation[2], observation[3]) / WHEEL_SPEED, -1, 1)


def CorrectionBounds(command) -> tuple[np.ndarray, np.ndarray]:
    """(r_lo, r_hi) for the command [v, ω]: 0 if IVK's wheel speeds b (in
    units of the limit) pass ±1, else r in [−1, 1] with b + scale · r in
    [−1, 1] (an interval that holds 0)."""
    ivk = WheelSpeeds(*command) / WHEEL_SPEED
    if np.any(np.abs(ivk) > 1.0):
        return np.zeros(2), np.zeros(2)
    return (np.maximum(-1.0, (-1.0 - ivk) / RESIDUAL_SCALE),
            np.minimum(1.0, (1.0 - ivk) / RESIDUAL_SCALE))


def Accumulate(correction, action, command) -> np.ndarray:
    """The residual's r_t from r_{t−1}, a_t (clipped to [−1, 1]) and the
    command [v, ω]."""
    return np.clip(correction + RESIDUAL_INCREMENT
                   * np.clip(np.asarray(action, float), -1.0, 1.0),
                   *CorrectionBounds(command))


def ResidualAction(correction, action, observation) -> tuple[np.ndarray, np.ndarray]:
    """(r_t, the wheel action IVK + scale · r_t) from r_{t−1}, the policy's a_t
    and the environment's observation."""
    correction = Accumulate(correction, action, observation[2:4])
    return correction, IvkAction(observation) + RESIDUAL_SCALE * correction
