"""The rhythmic dynamic movement primitive as numbers: a learnable limit cycle
(Schaal's slide 29; Ijspeert et al. 2013, section 2.2).

For each DoF, on one phase φ (rad) shared by all DoFs, with z = τẏ:

    τ φ̇ = 1                                        (phase oscillator, period 2πτ)
    τ ż = α_z (β_z (G(φ) − y) − z),   τ ẏ = z        (transformation system)
    G(φ) = g + r f(φ),   f(φ) = Σ ψᵢ(φ) wᵢ / Σ ψᵢ(φ)

with von Mises basis functions ψᵢ(φ) = exp(h (cos(φ − cᵢ) − 1)) evenly spaced
over the period. In phase, dz/dφ = α_z (β_z (G − y) − z) does not depend on τ,
so the limit cycle is the same path at every frequency; and the system is
linear in G − g, so the amplitude r scales the oscillation about the anchor g
exactly. Weights are in the units of the position.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from drakeloop.errors import InputError
from drakeloop.systems.primitives._transformation import Respond
from drakeloop.systems.primitives.discrete_dmp import (
    FORMAT,
    DemonstrationArrays,
    DmpGains,
    RidgeWeights,
    Trajectory,
)


def VonMisesBasis(num_weights: int, overlap: float):
    """(centers cᵢ, concentration h) of `num_weights` von Mises functions over
    [0, 2π); neighbours cross at height `overlap`."""
    if num_weights < 2:
        raise InputError(f"a primitive needs at least 2 weights per DoF, got {num_weights}")
    centers = 2 * np.pi * np.arange(num_weights) / num_weights
    return centers, np.log(overlap) / (np.cos(np.pi / num_weights) - 1.0)


def PeriodicBasis(phi, centers, h) -> np.ndarray:
    """ψᵢ(φ)/Σψ (…, m)."""
    psi = np.exp(h * (np.cos(np.asarray(phi, dtype=float)[..., None] - centers) - 1.0))
    return psi / psi.sum(axis=-1, keepdims=True)


@dataclass(frozen=True)
class RhythmicDmp:
    """A multi-DoF rhythmic primitive (n DoF, m weights each, one phase).

    Args:
        weights: (n, m), units of the position.
        anchor: g (n,), the centre the oscillation is about.
        period: s, of the demonstration (2πτ).
        gains: DmpGains (alpha_x is not used: the phase never decays).
    """
    weights: np.ndarray
    anchor: np.ndarray
    period: float
    gains: DmpGains = field(default_factory=DmpGains)

    def __post_init__(self):
        w = np.asarray(self.weights, dtype=float)
        if w.ndim != 2 or not np.all(np.isfinite(w)):
            raise InputError(f"weights must be finite (DoF, weights), got shape {w.shape}")
        anchor = np.asarray(self.anchor, dtype=float)
        if anchor.shape != (w.shape[0],) or not np.all(np.isfinite(anchor)):
            raise InputError(f"anchor must be {w.shape[0]} finite values, got {anchor}")
        if not (math.isfinite(self.period) and self.period > 0):
            raise InputError(f"period must be a finite number > 0 s, got {self.period}")
        object.__setattr__(self, "weights", w)
        object.__setattr__(self, "anchor", anchor)

    @property
    def num_dofs(self) -> int:
        return self.weights.shape[0]

    def Basis(self):
        return VonMisesBasis(self.weights.shape[1], self.gains.overlap)

    def Target(self, phi, amplitude=1.0, anchor=None) -> np.ndarray:
        """G(φ) (…, n)."""
        anchor = self.anchor if anchor is None else np.asarray(anchor, dtype=float)
        return anchor + amplitude * (PeriodicBasis(phi, *self.Basis()) @ self.weights.T)

    def LimitCycle(self, samples: int = 1000):
        """[y; z] (2, n) on the limit cycle at φ = 0, at amplitude 1: the state
        one period of the steady response returns to (the periodic solution of
        the transformation system, found by running it until it repeats)."""
        phi = np.linspace(0.0, 2 * np.pi, samples + 1)
        target = self.Target(phi) - self.anchor
        g = self.gains
        state = np.zeros((2, self.num_dofs))
        for _ in range(3):  # the spring forgets in ~0.3 rad; three periods are plenty
            y, z = Respond(g.alpha_z, g.beta_z, 1.0, phi[1], target, state)
            state = np.stack([y[-1], z[-1]])
        return state + np.stack([self.anchor, np.zeros(self.num_dofs)])

    def Rollout(self, times, *, period=None, amplitude=1.0, initial=None) -> Trajectory:
        """The motion over uniformly spaced `times` (s, from 0) at a held period
        and amplitude, from `initial` [y; ẏ] (2, n) (default the limit cycle
        at φ = 0); exact for a target linear between samples."""
        times = np.asarray(times, dtype=float)
        steps = np.diff(times)
        if times.ndim != 1 or len(times) < 2 or times[0] != 0 or np.ptp(steps) > 1e-9:
            raise InputError("times must be uniformly spaced from 0, at least 2 samples")
        tau = (self.period if period is None else float(period)) / (2 * np.pi)
        g = self.gains
        if initial is None:
            cycle = self.LimitCycle()
            state = np.stack([amplitude * (cycle[0] - self.anchor), amplitude * cycle[1]])
        else:
            initial = np.asarray(initial, dtype=float)
            state = np.stack([initial[0] - self.anchor, tau * initial[1]])
        target = self.Target(times / tau, amplitude) - self.anchor
        y, z = Respond(g.alpha_z, g.beta_z, tau, steps[0], target, state)
        acceleration = g.alpha_z * (g.beta_z * (target - y) - z) / tau ** 2
        return Trajectory(times, y + self.anchor, z / tau, acceleration)

    def ToJson(self) -> dict:
        return dict(format=FORMAT, kind="rhythmic", weights=self.weights.tolist(),
                    anchor=self.anchor.tolist(), period=self.period,
                    gains=vars(self.gains).copy())


def ImitatePeriod(times, positions, num_weights: int, *, gains: DmpGains = DmpGains(),
                  regularization: float = 1e-10) -> RhythmicDmp:
    """The rhythmic primitive of one period of a demonstration, in one shot.

    `times` (N,) s sample one period [0, T) uniformly (the sample at T left
    out); `positions` (N, n) or (N,). Velocity and acceleration are spectral
    derivatives (exact for a periodic demonstration); the anchor g is the mean
    position; the weights fit the target G by ridge regression.
    """
    times, Y = DemonstrationArrays(times, positions, 4, "a period")
    h = np.diff(times)
    if np.any(h <= 0) or np.ptp(h) > 1e-6 * h[0]:
        raise InputError("a period needs uniformly spaced times")
    N = len(times)
    period = N * h[0]
    tau = period / (2 * np.pi)
    omega = 2 * np.pi * np.fft.rfftfreq(N, h[0])
    spectrum = np.fft.rfft(Y, axis=0)
    velocity = np.fft.irfft(1j * omega[:, None] * spectrum, N, axis=0)
    acceleration = np.fft.irfft(-(omega ** 2)[:, None] * spectrum, N, axis=0)
    anchor = Y.mean(axis=0)
    a, b = gains.alpha_z, gains.beta_z
    target = Y + (tau ** 2 * acceleration + a * tau * velocity) / (a * b)
    centers, concentration = VonMisesBasis(num_weights, gains.overlap)
    Phi = PeriodicBasis((times - times[0]) / tau, centers, concentration)
    weights = RidgeWeights(Phi, target - anchor, regularization)
    return RhythmicDmp(weights, anchor, period, gains)
