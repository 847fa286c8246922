"""
One step of model-based RL: learn the soft quadruped's dynamics, walk by MPC
============================================================================

The PneuNet soft quadruped behind its eight valves (the MBRL walking seed). Random
valve patterns give transitions; a network learns the change of observation a valve
pattern causes; a random-shooting planner then walks the robot through the learned
model, one replanned action per control step. ``drakeloop mbrl train`` repeats this
with data aggregation; here, one round.
"""

# %%
# The environment, made the gymnasium way (the id's module registers it).
import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from drakeloop.learning.mbrl.dynamics import MakeModel
from drakeloop.learning.mbrl.env import X
from drakeloop.learning.mbrl.mpc import MpcPolicy
from drakeloop.learning.mbrl.planners import RandomShooting
from drakeloop.learning.mbrl.train import RolloutEpisode

env = gym.make("drakeloop.learning.environments:drakeloop/SoftQuadruped-v0",
               episode_steps=60).unwrapped
rng = np.random.default_rng(0)
random = [RolloutEpisode(env, lambda o: rng.integers(0, 2, 8), seed) for seed in range(6)]

# %%
# Fit f(o, a) → Δo on every random transition (eq. 12's mean squared error).
observations = np.concatenate([e["observations"][:-1] for e in random])
following = np.concatenate([e["observations"][1:] for e in random])
actions = np.concatenate([e["actions"] for e in random])
model = MakeModel("mlp", observations.shape[1], actions.shape[1], hidden=(200,))
losses = model.Fit(observations, actions, following, epochs=40)
print(f"{len(actions)} transitions; loss {losses[0]:.3f} → {losses[-1]:.3f}")

# %%
# Walk by MPC through the model, from a seed no random episode used, and compare
# the forward distance (mm) with the random episodes'.
policy = MpcPolicy(model, RandomShooting(8, sequences=1000, horizon=10, seed=0),
                   env.control_period)
walked = RolloutEpisode(env, policy, seed=100)


def Distance(episode):  # mm forward, the observation's planar position being in m
    return 1e3 * (episode["observations"][-1, X] - episode["observations"][0, X])


distance = {"random (mean of 6)": np.mean([Distance(e) for e in random]),
            "MPC on the learned model": Distance(walked)}
print({k: f"{v:.1f} mm" for k, v in distance.items()})
figure, axis = plt.subplots(figsize=(7, 3.5))
for e in random:
    axis.plot(1e3 * e["observations"][:, X], color="grey", lw=0.8)
axis.plot(1e3 * walked["observations"][:, X], color="tab:green", lw=2, label="MPC")
axis.set(xlabel="control step", ylabel="forward position (mm)",
         title="random valve patterns (grey) and MPC through the learned model")
axis.legend()
figure.tight_layout()
