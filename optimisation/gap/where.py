"""Where a residual lives: per signal, per time window, per operating condition.

Each condition is a mask over samples of one joint (near velocity reversals, at
high speed, at high acceleration, at high effort or effort rate, in contact, by
position range, by direction of motion). Its `share` is the part of that signal's
residual energy (Σr²) falling inside it, `fraction` the part of the time it holds,
and `lift` = share / fraction: a condition that holds 10 % of the time and 40 % of
the residual (lift 4) is where the model is wrong.
"""

from typing import NamedTuple

import numpy as np

HIGH_QUANTILE = 0.75  # "high" speed, acceleration, effort: the top quarter
REVERSAL_WINDOW = 0.05  # s either side of a change of the direction of motion


class Location(NamedTuple):
    signal: str
    condition: str
    t_start: float
    t_end: float
    share: float
    fraction: float
    lift: float

    def AsDict(self):
        return self._asdict()


def Conditions(t, q, v, a, effort, contact=None) -> dict[str, np.ndarray]:
    """Masks (N,) of the operating conditions of one joint."""
    speed = np.abs(v)
    moving = speed > 0.02 * np.quantile(speed, 0.99)
    direction = np.sign(v) * moving
    reversal = np.zeros(len(t), bool)
    signs = direction[moving]
    idx = np.flatnonzero(moving)
    flips = idx[1:][signs[1:] != signs[:-1]]
    for k in flips:
        reversal |= np.abs(t - t[k]) <= REVERSAL_WINDOW
    rate = np.abs(np.gradient(effort, t))
    out = {
        "near_velocity_reversal": reversal,
        "high_speed": speed >= np.quantile(speed, HIGH_QUANTILE),
        "high_acceleration": np.abs(a) >= np.quantile(np.abs(a), HIGH_QUANTILE),
        "high_effort": np.abs(effort) >= np.quantile(np.abs(effort), HIGH_QUANTILE),
        "high_effort_rate": rate >= np.quantile(rate, HIGH_QUANTILE),
        "moving_positive": direction > 0,
        "moving_negative": direction < 0,
        "everywhere": np.ones(len(t), bool),
    }
    edges = np.quantile(q, [0.0, 0.25, 0.5, 0.75, 1.0])
    for lo, hi in zip(edges[:-1], edges[1:]):
        out[f"position_range[{lo:.4g}, {hi:.4g}]"] = (q >= lo) & (q <= hi)
    if contact is not None:
        out["in_contact"] = contact.astype(bool)
    return out


def _Span(t, mask):
    idx = np.flatnonzero(mask)
    return (float(t[idx[0]]), float(t[idx[-1]])) if len(idx) else (np.nan, np.nan)


def Localise(t, residual, signals, conditions, *, windows=20, top=12) -> list[Location]:
    """The conditions and time windows that hold most of the residual energy.

    Args:
        t: (N,) s.
        residual: (N, m) scaled residual of the m compared signals.
        signals: m signal names.
        conditions: per signal, the masks of `Conditions`.

    Returns the conditions (lift > 1, share ≥ 10 %) and the worst time windows,
    by share weighted by log lift, then the per-signal totals ("all", share of
    the whole residual, lift 1).
    """
    energy = residual ** 2
    total = float(energy.sum()) or 1.0
    out = []
    for i, signal in enumerate(signals):
        out.append(Location(signal, "all", float(t[0]), float(t[-1]),
                            float(energy[:, i].sum()) / total, 1.0, 1.0))
    found = []
    for i, signal in enumerate(signals):
        e = energy[:, i]
        e_total = float(e.sum()) or 1.0
        for name, mask in conditions[i].items():
            if name == "everywhere" or not mask.any():
                continue
            share = float(e[mask].sum()) / e_total
            fraction = float(mask.mean())
            lift = share / fraction
            if lift > 1.0 and share >= 0.1:
                found.append(Location(signal, name, *_Span(t, mask), share,
                                      fraction, lift))
        bounds = np.linspace(t[0], t[-1], windows + 1)
        for lo, hi in zip(bounds[:-1], bounds[1:]):
            mask = (t >= lo) & (t < hi)
            share = float(e[mask].sum()) / e_total
            fraction = float(mask.mean())
            if fraction and share / fraction > 2.0:
                found.append(Location(signal, "time_window", float(lo), float(hi),
                                      share, fraction, share / fraction))
    found.sort(key=lambda x: (x.share * np.log(max(x.lift, 1.0))), reverse=True)
    return found[:top] + out
