"""A locomotion policy as weights plus JSON: its architecture, and the trained
folder read back without pickle (`crawler.weights.ReadWeights`)."""

import dataclasses
import json
from pathlib import Path

import numpy as np

from drakeloop.errors import InputError

ALGORITHMS = ("ppo", "trpo")
NET_ARCH = [256, 128]  # the slides' actor and critic: 256 and 128 tanh units
POLICY_WEIGHTS = "policy.pt"
# Exploration starts at std e^−1 ≈ 0.37 of the action's unit (0.18 rad of
# target), not SB3's 1, which saturates the ±1 actions.
LOG_STD = -1.0
# The station's fields that belong to the policy's controller, not the machine.
GAIT_FIELDS = ("gait", "gait_frequency", "gait_lift", "gait_push")


def GaitOf(setup) -> dict:
    """The gait fields of a `QuadrupedStation`, as `policy.json` keeps them."""
    return {name: getattr(setup, name) for name in GAIT_FIELDS}


def PolicyKwargs() -> dict:
    import torch
    return dict(net_arch=list(NET_ARCH), activation_fn=torch.nn.Tanh, log_std_init=LOG_STD)


def _Spaces(gait: bool):
    import gymnasium as gym

    from drakeloop.learning.locomotion.env import OBSERVATION_BOUND
    from drakeloop.systems.sensors.locomotion_observation import ObservationSize
    return (gym.spaces.Box(-OBSERVATION_BOUND, OBSERVATION_BOUND, (ObservationSize(12, gait),),
                           dtype=np.float32),
            gym.spaces.Box(-1.0, 1.0, (12,), dtype=np.float32))


class Policy:
    """A trained folder (`locomotion train`): observation → action in [−1, 1]
    (the deterministic actor), and its `policy.json` as `meta` (a policy
    without `gait` there trained without one)."""

    def __init__(self, folder):
        import torch
        from stable_baselines3.common.policies import ActorCriticPolicy

        from drakeloop.learning.crawler.weights import ReadWeights
        torch.set_num_threads(1)
        folder = Path(folder)
        meta_file = folder / "policy.json"
        if not meta_file.is_file():
            raise FileNotFoundError(f"{meta_file} does not exist: not a policy trained "
                                    "by 'drakeloop locomotion train'")
        try:
            self.meta = json.loads(meta_file.read_text())
            self.meta["actuator"], self.meta["steps"]
            self.gait = dict(self.meta.get("gait", {"gait": "none"}))
            unknown = set(self.gait) - set(GAIT_FIELDS)
            if unknown or "gait" not in self.gait:
                raise KeyError(f"gait: {sorted(unknown) or 'no gait'}")
        except (json.JSONDecodeError, KeyError, TypeError) as e:
            raise InputError(f"{meta_file}: not a locomotion policy's metadata "
                             f"({e})") from None
        observation, action = _Spaces(self.gait["gait"] != "none")
        self._policy = ActorCriticPolicy(observation, action, lambda _: 0.0,
                                         **PolicyKwargs())
        state = ReadWeights(folder / POLICY_WEIGHTS)
        try:
            self._policy.load_state_dict(state)
        except (RuntimeError, KeyError, TypeError) as e:
            raise InputError(f"{folder / POLICY_WEIGHTS}: not this architecture's "
                             f"weights: {str(e).splitlines()[0]}") from None
        self._policy.eval()

    def OnMachine(self, setup):
        """`setup` (a `QuadrupedStation`: the machine) with this policy's gait,
        which is part of the controller it trained with."""
        return dataclasses.replace(setup, **self.gait)

    def __call__(self, observation) -> np.ndarray:
        return self._policy.predict(np.asarray(observation, np.float32),
                                    deterministic=True)[0]
