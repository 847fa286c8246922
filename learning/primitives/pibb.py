"""PI^BB: policy improvement by black-box reward-weighted averaging (Stulp and
Sigaud 2012, "Path integral policy improvement with covariance matrix
adaptation"; the episodic form of PI², Theodorou et al. 2010).

Each update draws a batch of parameter vectors θₖ ~ N(θ̄, diag σ²), runs them,
and moves θ̄ to their average weighted by Pₖ = exp(−h (Jₖ − min J)/(max J − min J))
(normalised), h the eliteness. The exploration is adapted the same way, σ² ←
Σ Pₖ (θₖ − θ̄)² per parameter (PI²-CMA's diagonal update), kept between
`floor` and 1 times its initial value so that the search neither freezes nor
grows past where it started. Written here: no kept library implements PI^BB
(dmpbbo's is C++ and Python 2-era; CMA-ES, its relative, is in `cma`).
"""

import math

import numpy as np

from drakeloop.errors import InputError


class Pibb:
    """Ask-and-tell PI^BB over a vector of parameters.

    Args:
        mean: θ̄₀ (d,), the initial parameters.
        sigma: σ₀, scalar or (d,), the initial exploration.
        batch: K, samples per update.
        eliteness: h.
        floor: the smallest σ as a fraction of σ₀.
        seed: of the samples (same seed, same costs: same run).
    """

    def __init__(self, mean, sigma, *, batch: int = 10, eliteness: float = 10.0,
                 floor: float = 0.2, seed: int = 0):
        self.mean = np.array(mean, dtype=float)
        self._sigma0 = np.broadcast_to(np.asarray(sigma, dtype=float), self.mean.shape).copy()
        if not np.all(self._sigma0 > 0) or not np.all(np.isfinite(self._sigma0)):
            raise InputError(f"sigma must be finite and > 0, got {sigma}")
        if batch < 2:
            raise InputError(f"batch must be >= 2, got {batch}")
        if not (math.isfinite(eliteness) and eliteness > 0):
            raise InputError(f"eliteness must be a finite number > 0, got {eliteness}")
        self.sigma = self._sigma0.copy()
        self.batch, self.eliteness, self.floor = batch, eliteness, floor
        self._rng = np.random.default_rng(seed)

    def Ask(self) -> np.ndarray:
        """K samples (K, d) around the mean."""
        return self.mean + self.sigma * self._rng.standard_normal((self.batch, self.mean.size))

    def Weights(self, costs) -> np.ndarray:
        """Pₖ (K,), summing to 1; equal costs weigh equally."""
        costs = np.asarray(costs, dtype=float)
        spread = costs.max() - costs.min()
        if spread <= 0:
            return np.full(len(costs), 1.0 / len(costs))
        p = np.exp(-self.eliteness * (costs - costs.min()) / spread)
        return p / p.sum()

    def Tell(self, samples, costs):
        """Updates the mean and the exploration from a batch and its costs."""
        samples = np.asarray(samples, dtype=float)
        p = self.Weights(costs)
        spread = p @ (samples - self.mean) ** 2
        self.mean = p @ samples
        self.sigma = np.clip(np.sqrt(spread), self.floor * self._sigma0, self._sigma0)
