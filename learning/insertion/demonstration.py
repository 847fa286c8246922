"""Demonstrations for the residual insertion policy, and behaviour cloning of
them into PPO's actor-critic before it trains (a demonstration-initialised
residual).

`SlowLanding` is a hand-written residual action, a function of the observation
alone (so that a policy of the observation can clone it): the nominal
insertion drives the reference down at 10 mm/s to `press_depth` below the
believed top, and its 10 ms peak force is mostly the press as the peg lands
while the reference goes on down. From the first control period the tip is
within `NEAR` of the top, while the nominal's own reference (the observed
reference less the correction) is still above its press depth, the
correction rises in z at full action (+1) to `LIFT` (the descent halved; the
reference stops `LIFT` higher); once the nominal's reference is at its press
depth or below (the search or the push in), the correction is given back at
−½ (2.5 mm/s). Its settings: chosen on draws 1000–1007 of the insertion
scenario (`benchmarks/insertion_slow_landing.py`, which scores it).

`Demonstrate` runs it on randomised episodes of the training environment;
`CloneDemonstrations` fits the policy's mean action to the demonstrated
actions and its value to the demonstrated discounted returns (mean squared
error, Adam), the exploration std left as the policy has it. Ours: SB3 has no
behaviour cloning, and the `imitation` library's (not a dependency) fits the
actions' likelihood, std included, and not the value, which PPO's first
updates need.
"""

import numpy as np

from drakeloop.errors import InputError
from drakeloop.systems.controllers.insertion_observation import (
    CORRECTION_INCREMENT,
    CORRECTION_LIMIT,
    POSITION_SCALE,
)

NEAR = 0.004  # m above the believed top: the landing begins
LIFT = 0.002  # m: the correction's rise in z
GIVE_BACK = -0.5  # the action in z that returns it


def SlowLanding(observation, press_depth=0.004) -> np.ndarray:
    """The demonstrated action (3,) for one observation (`Observe`'s 12 or 15
    entries; the action has 3, the stiffness left alone); `press_depth` (m)
    the nominal insertion's (its scenario's `search.press_depth`)."""
    tip_z = observation[2] / POSITION_SCALE  # m about the believed top
    correction_z = observation[11] * CORRECTION_LIMIT
    nominal_z = observation[5] / POSITION_SCALE - correction_z
    action = np.zeros(3, np.float32)
    if nominal_z > -press_depth + 1e-6:
        if tip_z < NEAR and correction_z < LIFT - 1e-9:
            action[2] = 1.0
    elif correction_z > 1e-9:
        action[2] = max(GIVE_BACK, -observation[11] / CORRECTION_INCREMENT)
    return action


DEMONSTRATORS = {"slow-landing": SlowLanding}


def Demonstrate(vec_env, episodes: int, gamma: float, demonstrator=SlowLanding) -> dict:
    """`episodes` ended episodes of `demonstrator` (observation, the episode's
    press depth m → action (3,)) in `vec_env` (an SB3 VecEnv of
    `InsertionEnv`s, reset here; its environments' draws go on from there):
    {observations (N, n), actions (N, m), returns (N,): each step's discounted
    return (`gamma`) to its episode's end, successes: per episode}. An
    episode's end, truncated or not, has the environment's ±500: it is not
    bootstrapped."""
    m = vec_env.action_space.shape[0]
    observations = vec_env.reset()
    press = [setup.search.press_depth for setup in vec_env.get_attr("setup")]
    open_steps = [[] for _ in range(vec_env.num_envs)]  # (observation, action, reward)
    rows, successes = [], []
    while len(successes) < episodes:
        actions = np.zeros((vec_env.num_envs, m), np.float32)
        actions[:, :3] = [demonstrator(o, p) for o, p in zip(observations, press)]
        after, rewards, dones, infos = vec_env.step(actions)
        for i in range(vec_env.num_envs):
            open_steps[i].append((observations[i], actions[i], rewards[i]))
            if dones[i]:
                if len(successes) < episodes:
                    rows.append(_Returns(open_steps[i], gamma))
                    successes.append(bool(infos[i].get("success")))
                open_steps[i] = []
                press[i] = vec_env.get_attr("setup", [i])[0].search.press_depth
        observations = after
    observations, actions, returns = (np.concatenate(part) for part in zip(*rows))
    return dict(observations=observations, actions=actions, returns=returns,
                successes=successes)


def _Returns(steps, gamma):
    observations, actions, rewards = (np.array(part) for part in zip(*steps))
    returns = np.zeros(len(rewards))
    running = 0.0
    for t in range(len(rewards) - 1, -1, -1):
        running = rewards[t] + gamma * running
        returns[t] = running
    return observations, actions, returns


def CloneDemonstrations(policy, demonstrations: dict, *, epochs: int = 200,
                        batch_size: int = 256, learning_rate: float = 1e-3,
                        seed: int = 0) -> dict:
    """Fits `policy` (SB3's `ActorCriticPolicy`) to `demonstrations`
    (`Demonstrate`'s): its mean action to the actions, its value to the returns
    (each squared error over the demonstrations' variance, summed), `epochs`
    passes of Adam in minibatches of `batch_size`; returns {action_rmse,
    value_rmse} after, over all of them."""
    import torch
    if epochs < 1:
        raise InputError(f"demonstration epochs must be >= 1, got {epochs}")
    generator = torch.Generator().manual_seed(seed)
    obs = torch.as_tensor(demonstrations["observations"], dtype=torch.float32)
    act = torch.as_tensor(demonstrations["actions"], dtype=torch.float32)
    ret = torch.as_tensor(demonstrations["returns"], dtype=torch.float32)
    act_scale = max(float(act.var()), 1e-6)
    # the value is fitted to the standardised returns, its output layer scaled
    # back after (Adam's steps are about its rate: the returns are hundreds)
    ret_mean, ret_std = float(ret.mean()), max(float(ret.std()), 1e-3)
    standardised = (ret - ret_mean) / ret_std
    optimiser = torch.optim.Adam(
        [p for name, p in policy.named_parameters() if name != "log_std"],
        lr=learning_rate)

    def Errors(o, a, r):
        mean = policy.get_distribution(o).distribution.mean
        value = policy.predict_values(o).squeeze(-1)
        return ((mean - a) ** 2).mean(), ((value - r) ** 2).mean()

    policy.train()
    for _ in range(epochs):
        for batch in torch.randperm(len(obs), generator=generator).split(batch_size):
            action_error, value_error = Errors(obs[batch], act[batch],
                                               standardised[batch])
            loss = action_error / act_scale + value_error
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
    with torch.no_grad():
        policy.value_net.weight.mul_(ret_std)
        policy.value_net.bias.mul_(ret_std).add_(ret_mean)
        action_error, value_error = Errors(obs, act, ret)
    return dict(action_rmse=float(action_error.sqrt()), value_rmse=float(value_error.sqrt()))
