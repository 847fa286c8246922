"""Planners over a learned model: random shooting (MBRL walking seed, Algorithm
3) and the cross-entropy method, each returning the first action of its plan.

A planner's `Plan(observation, model, reward)` rolls candidate action sequences
(horizon × 8) through `model.Step` from the observation, `model.step_rows` rows a
call, sums `reward(o_t, o_{t+1}, a_t)` (the seed's eq. 8 signature, on batches of
rows) over the horizon (averaged over `particles` per sequence, for an ensemble's
trajectory sampling) and returns (first action, predicted return).
Actions are binary (0/1 valves) or duty cycles in [0, 1].

Ours: the few lines of the seed's algorithm over any `Step`. mbrl-lib, which has
CEM and MPPI optimisers, is a peer to compare with, not a core dependency.
"""

import numpy as np
import torch

from drakeloop.errors import InputError
from drakeloop.learning.mbrl.dynamics import TORCH_STEP_ROWS

PLANNERS = ("shooting", "cem")


def _Returns(observation, sequences, model, reward, particles, generator):
    """(S,) mean predicted return of each (S × H × n) sequence, rolled in chunks
    of the model's `step_rows` (TORCH_STEP_ROWS for a model that has none)."""
    count, horizon, _ = sequences.shape
    rows = getattr(model, "step_rows", TORCH_STEP_ROWS)
    start = torch.as_tensor(observation, dtype=torch.float32)
    actions = sequences.repeat_interleave(particles, dim=0) if particles > 1 \
        else sequences
    total = torch.zeros(count * particles)
    for first in range(0, len(actions), rows):
        chunk = actions[first:first + rows].transpose(0, 1).contiguous()  # H × rows × n
        o = start.expand(chunk.shape[1], -1).contiguous()
        for t in range(horizon):
            following = model.Step(o, chunk[t], generator)
            total[first:first + chunk.shape[1]] += reward(o, following, chunk[t])
            o = following
    return total.view(count, particles).mean(dim=1)


class RandomShooting:
    """S sequences drawn uniformly (binary: each valve open with probability
    0.5); the best one's first action (eq. 13)."""

    def __init__(self, action_size, sequences=5000, horizon=25, binary=True,
                 particles=1, seed=0):
        self.action_size, self.sequences, self.horizon = action_size, sequences, horizon
        self.binary, self.particles = binary, particles
        self._generator = torch.Generator().manual_seed(seed)

    def reset(self):
        pass

    def Plan(self, observation, model, reward):
        shape = (self.sequences, self.horizon, self.action_size)
        sequences = torch.rand(shape, generator=self._generator)
        if self.binary:
            sequences = (sequences < 0.5).float()
        returns = _Returns(observation, sequences, model, reward, self.particles,
                           self._generator)
        best = int(torch.argmax(returns))
        return sequences[best, 0].numpy().astype(float), float(returns[best])


class Cem:
    """The cross-entropy method: `iterations` rounds of `population` sequences
    from a distribution over each step's actions (Bernoulli for binary valves,
    a Gaussian clipped to [0, 1] for duty cycles), refitted to the `elites`
    best with smoothing `alpha` (the old distribution's weight). The action is
    the first step of the final distribution's mean (rounded for valves), and the
    plan, shifted one step, warm-starts the next call."""

    def __init__(self, action_size, population=500, elites=50, iterations=5, horizon=25,
                 binary=True, alpha=0.1, particles=1, seed=0):
        if not 0 < elites <= population:
            raise InputError(f"elites must be in [1, population], got {elites}")
        self.action_size, self.population, self.elites = action_size, population, elites
        self.iterations, self.horizon, self.binary = iterations, horizon, binary
        self.alpha, self.particles = alpha, particles
        self._generator = torch.Generator().manual_seed(seed)
        self.reset()

    def reset(self):
        shape = (self.horizon, self.action_size)
        self._mean = torch.full(shape, 0.5)
        self._std = torch.full(shape, 0.5)  # duty cycles only

    def _Sample(self):
        shape = (self.population, self.horizon, self.action_size)
        if self.binary:
            return (torch.rand(shape, generator=self._generator) < self._mean).float()
        noise = torch.randn(shape, generator=self._generator)
        return (self._mean + self._std * noise).clamp(0.0, 1.0)

    def Plan(self, observation, model, reward):
        best = -np.inf
        for _ in range(self.iterations):
            sequences = self._Sample()
            returns = _Returns(observation, sequences, model, reward, self.particles,
                               self._generator)
            top = torch.topk(returns, self.elites).indices
            elite = sequences[top]
            best = max(best, float(returns[top[0]]))
            a = self.alpha
            self._mean = a * self._mean + (1 - a) * elite.mean(dim=0)
            if not self.binary:
                self._std = a * self._std + (1 - a) * elite.std(dim=0)
        first = self._mean[0].numpy().astype(float)
        if self.binary:
            first = np.round(first)
        # warm start: the plan moves one step on, a fresh step at its end
        self._mean = torch.cat([self._mean[1:], torch.full((1, self.action_size), 0.5)])
        self._std = torch.cat([self._std[1:], torch.full((1, self.action_size), 0.5)])
        return first, best


def MakePlanner(kind, action_size, *, binary, horizon, sequences, particles=1, seed=0):
    """A planner of `kind` (one of PLANNERS) with `sequences` model rollouts of
    `horizon` steps per plan: for CEM, 5 iterations of sequences / 5 each, 10 %
    elites (equal evaluations)."""
    if kind == "shooting":
        return RandomShooting(action_size, sequences, horizon, binary, particles, seed)
    if kind == "cem":
        population = max(sequences // 5, 10)
        return Cem(action_size, population, max(population // 10, 1), 5, horizon,
                   binary, particles=particles, seed=seed)
    raise InputError(f"--planner '{kind}': use one of {PLANNERS}")
