"""Excitation programmes for a single-joint actuator test stand.

Each returns (t, q_des) sampled at `rate`: positions in rad about `offset`. The
seed collects 4 minutes at 400 Hz while "walking with a simple controller and
adding disturbance": `GaitLike` plus `DisturbancePulses` is that programme.
"""

import numpy as np

from drakeloop.errors import InputError


def _Time(duration, rate):
    return np.arange(0.0, duration, 1.0 / rate)


def Chirp(duration, rate, *, amplitude=0.4, f0=0.1, f1=5.0, offset=0.0):
    """A linear chirp from f0 to f1 Hz."""
    t = _Time(duration, rate)
    phase = 2 * np.pi * (f0 * t + 0.5 * (f1 - f0) / duration * t ** 2)
    return t, offset + amplitude * np.sin(phase)


def Multisine(duration, rate, rng, *, amplitude=0.4, frequencies=(0.3, 0.7, 1.3,
                                                                  2.9, 5.3),
              offset=0.0):
    """A sum of sines of random phases, peak at most `amplitude`."""
    t = _Time(duration, rate)
    q = np.zeros_like(t)
    for f in frequencies:
        q += np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi))
    return t, offset + amplitude * q / len(frequencies)


def RandomSteps(duration, rate, rng, *, amplitude=0.4, hold=(0.2, 1.0), offset=0.0):
    """Steps to random positions, held for random times."""
    t = _Time(duration, rate)
    q = np.empty_like(t)
    i = 0
    while i < len(t):
        n = int(rng.uniform(*hold) * rate)
        q[i:i + n] = offset + rng.uniform(-amplitude, amplitude)
        i += n
    return t, q


def GaitLike(duration, rate, rng, *, amplitude=0.35, period=0.8, offset=0.0):
    """A knee-like periodic pattern: a fast swing and a slow stance per stride,
    with stride-to-stride variation in period and amplitude."""
    t = _Time(duration, rate)
    q = np.empty_like(t)
    start = 0.0
    while start < duration:
        T = period * rng.uniform(0.85, 1.15)
        a = amplitude * rng.uniform(0.7, 1.2)
        s = (t >= start) & (t < start + T)
        phase = (t[s] - start) / T
        swing = np.where(phase < 0.4, np.sin(np.pi * phase / 0.4) ** 2, 0.0)
        q[s] = offset + a * (swing - 0.3 * np.sin(2 * np.pi * phase))
        start += T
    return t, q


def DisturbancePulses(t, rng, *, magnitude=5.0, rate_per_s=0.5, width=0.05):
    """External torque pulses (N·m) at random times: the seed's disturbances."""
    tau = np.zeros_like(t)
    count = rng.poisson(rate_per_s * (t[-1] - t[0]))
    for start in rng.uniform(t[0], t[-1], count):
        tau[(t >= start) & (t < start + width)] += rng.uniform(-magnitude, magnitude)
    return tau


PROGRAMMES = ("chirp", "multisine", "random_steps", "gait", "mixed")
SINGLE = PROGRAMMES[:4]


def Programme(name, duration, rate, rng, offset=0.0, amplitude=None):
    """`name`'s positions; `amplitude` (rad) replaces the programme's default."""
    scale = {} if amplitude is None else dict(amplitude=amplitude)
    if name == "chirp":
        return Chirp(duration, rate, offset=offset, **scale)
    if name == "multisine":
        return Multisine(duration, rate, rng, offset=offset, **scale)
    if name == "random_steps":
        return RandomSteps(duration, rate, rng, offset=offset, **scale)
    if name == "gait":
        return GaitLike(duration, rate, rng, offset=offset, **scale)
    if name == "mixed":
        return Mixed(duration, rate, rng, offset=offset, **scale)
    raise InputError(f"unknown programme '{name}'; known: {PROGRAMMES}")


def Mixed(duration, rate, rng, *, amplitude=0.4, offset=0.0, blocks=8):
    """`blocks` equal blocks, each one of the four programmes, in a random order
    (each programme twice for the default 8): a log whose contiguous tail still
    holds more than one kind of motion. The joins are steps, as in random_steps."""
    t = _Time(duration, rate)
    names = rng.permutation(np.repeat(SINGLE, -(-blocks // len(SINGLE))))[:blocks]
    edges = np.linspace(0, len(t), blocks + 1).astype(int)
    q = np.empty_like(t)
    for name, a, b in zip(names, edges[:-1], edges[1:]):
        _, piece = Programme(name, (b - a + 1) / rate, rate, rng, offset=offset,
                             amplitude=amplitude)
        q[a:b] = piece[:b - a]
    return t, q
