"""Metrics and cost of the 1-D contact experiment (cobot thesis, section 3.2, eq. 3.1)."""

import math
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from drakeloop.errors import InputError


@dataclass(frozen=True)
class ContactMetrics:
    """The five metrics of section 3.2, in SI units (N, s, N²)."""

    peak_force: float          # N, max |f_z|
    settling_time: float       # s, first contact → force stable to the end
    contact_loss_time: float   # s, time in the air after the first contact
    transient_quality: float   # N², mean rolling variance, contact → settled
    settling_quality: float    # N², mean rolling variance, settled → end

    def AsDict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class CostWeights:
    """Weights and scales of eq. 3.1; defaults are table 3.1 (simulation).

    The scales take the times in milliseconds and the qualities in N², as the
    seed's table 3.2 reports them.
    """

    w_peak_force: float = 0.5
    w_settling_time: float = 0.5
    w_contact_loss_time: float = 0.5
    w_transient_quality: float = 0.5
    w_settling_quality: float = 0.5
    scale_peak_force: float = 10.0          # per N
    scale_settling_time: float = 0.75       # per ms
    scale_contact_loss_time: float = 1.0    # per ms
    scale_transient_quality: float = 1.0    # per N²
    scale_settling_quality: float = 1000.0  # per N²

    def __post_init__(self):
        for name, value in asdict(self).items():
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f"CostWeights.{name} must be finite and >= 0, "
                                 f"got {value}")


@dataclass(frozen=True)
class MetricSettings:
    """How contact and stability are decided on the force signal."""

    contact_force: float = 2.0        # N, |f| above this is contact
    window: float = 0.1               # s, rolling-variance window
    stable_variance: float = 1.0      # N², rolling variance below this is stable


def ComputeContactMetrics(t, force, settings: MetricSettings = MetricSettings()
                          ) -> ContactMetrics:
    """The five metrics of a normal-force signal sampled uniformly.

    Args:
        t: (N,) s, increasing, uniformly spaced.
        force: (N,) N, the normal force (its sign does not matter).
        settings: thresholds and window.

    A run that never touches gets settling and contact-loss times equal to its
    whole length; one that never settles gets its settling time up to the end
    and, as settling quality, the rolling variance of its last window.
    """
    t = np.asarray(t, dtype=float)
    f = np.abs(np.asarray(force, dtype=float))
    if t.ndim != 1 or t.shape != f.shape or len(t) < 2:
        raise ValueError("t and force must be 1-D arrays of the same length >= 2")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(f))):
        raise ValueError("t and force must be finite")
    dt = float(np.mean(np.diff(t)))
    duration = t[-1] - t[0] + dt
    touching = f > settings.contact_force
    if not touching.any():
        return ContactMetrics(float(f.max()), duration, duration, 0.0, 0.0)
    k0 = int(np.argmax(touching))
    n_window = max(2, int(round(settings.window / dt)))
    variance = (pd.Series(f).rolling(n_window, min_periods=2).var(ddof=0)
                .fillna(0.0).to_numpy())
    unstable = np.nonzero(variance[k0:] >= settings.stable_variance)[0]
    if len(unstable) == 0:
        ks = k0
    else:
        ks = k0 + int(unstable[-1]) + 1   # first sample of the final stable run
    if ks >= len(t):
        settling_time = t[-1] - t[k0] + dt
        settling_quality = float(variance[-1])
    else:
        settling_time = t[ks] - t[k0]
        settling_quality = float(np.mean(variance[ks:]))
    transient = variance[k0:ks]
    return ContactMetrics(
        peak_force=float(f.max()),
        settling_time=float(settling_time),
        contact_loss_time=float(np.count_nonzero(~touching[k0:]) * dt),
        transient_quality=float(np.mean(transient)) if len(transient) else 0.0,
        settling_quality=settling_quality)


def ContactCost(metrics: ContactMetrics, weights: CostWeights = CostWeights()
                ) -> float:
    """Eq. 3.1: Σ w · SCALE · metric, with times in ms and qualities in N²."""
    return (
        weights.w_peak_force * weights.scale_peak_force * metrics.peak_force
        + weights.w_settling_time * weights.scale_settling_time
        * 1000.0 * metrics.settling_time
        + weights.w_contact_loss_time * weights.scale_contact_loss_time
        * 1000.0 * metrics.contact_loss_time
        + weights.w_transient_quality * weights.scale_transient_quality
        * metrics.transient_quality
        + weights.w_settling_quality * weights.scale_settling_quality
        * metrics.settling_quality)
