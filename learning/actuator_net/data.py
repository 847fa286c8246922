"""Actuator logs as the net sees them, and its input features.

An `ActuatorSeries` is one joint's uniformly sampled time series: commanded and
measured position, measured velocity and torque. Features at sample k are the
position error e = q_des − q and the velocity v at k − d for each history delay d
(seconds, converted with the log's sample period), in the order
[e(k − d₀), e(k − d₁), ..., v(k − d₀), v(k − d₁), ...].
"""

from pathlib import Path
from typing import NamedTuple

import numpy as np

from drakeloop.errors import LogError
from drakeloop.logs import (
    Log,
    SamplePeriod,
)

INPUTS = ("position_error", "velocity")  # order and sign: e = q_des − q, then v


class ActuatorSeries(NamedTuple):
    t: np.ndarray  # s
    q_des: np.ndarray  # rad
    q: np.ndarray  # rad
    v: np.ndarray  # rad/s
    tau: np.ndarray  # N·m
    source: str

    @property
    def period(self) -> float:
        return SamplePeriod(self.t)

    def Slice(self, start, stop):
        return ActuatorSeries(*(x[start:stop] for x in self[:5]),
                              f"{self.source}[{start}:{stop}]")


def SeriesFromLog(log: Log, joint: str | None = None) -> ActuatorSeries:
    """Reads `<joint>/position_command`, `position`, `velocity` and `effort` (or
    `sensed_effort`) from a log; the joint is found if the log has one."""
    joints = sorted({s.split("/")[0] for s in log.Signals()})
    if joint is None:
        if len(joints) != 1:
            raise LogError(f"{log.path}: name the joint, the log has {joints}")
        joint = joints[0]
    torque = f"{joint}/effort" if log.Has(f"{joint}/effort") else \
        f"{joint}/sensed_effort"
    needed = [f"{joint}/position_command", f"{joint}/position", f"{joint}/velocity",
              torque]
    missing = [s for s in needed if not log.Has(s)]
    if missing:
        raise LogError(f"{log.path}: an actuator log needs {missing}")
    for signal, unit in zip(needed, ("rad", "rad", "rad/s", "N·m")):
        got = log.columns[log.Column(signal)].unit
        if got != unit:
            raise LogError(f"{log.path}: {signal} is in '{got}', expected '{unit}'")
    t = log.t
    steps = np.diff(t)
    if np.max(np.abs(steps - np.median(steps))) > 1e-3 * np.median(steps):
        raise LogError(f"{log.path}: not uniformly sampled; the net's history is in "
                       "samples")
    return ActuatorSeries(t, *(log.Signal(s) for s in needed), f"{log.path}:{joint}")


def JointSeries(log: Log) -> list[ActuatorSeries]:
    """One series per joint of a log (a robot's log pools all its actuators, as
    the seed pooled ANYmal's legs)."""
    joints = sorted({s.split("/")[0] for s in log.Signals()
                     if s.endswith("/position_command")})
    if not joints:
        raise LogError(f"{log.path}: no '<joint>/position_command' column; an "
                       "actuator log needs the commanded position")
    return [SeriesFromLog(log, joint) for joint in joints]


def LoadAnymalWindows(folder) -> ActuatorSeries:
    """The ANYmal knee windows (`data_input0904.bin`, `data_target0904.bin`) back
    into a 400 Hz time series.

    Each row is 48 float64: 16 velocities, 16 position errors (command −
    position), 16 torques, oldest first; row i+1 is row i shifted by one sample.
    The series is row 0's 16 samples followed by the newest sample of every later
    row. There is no absolute position: q_des − q is what is stored, so `q_des`
    holds the error and `q` zeros.
    """
    folder = Path(folder)
    raw = np.fromfile(folder / "data_input0904.bin", dtype=np.float64)
    if raw.size % 48:
        raise LogError(f"{folder}/data_input0904.bin: {raw.size} values is not a "
                       "whole number of 48-value rows")
    rows = raw.reshape(-1, 48)
    target = np.fromfile(folder / "data_target0904.bin", dtype=np.float64)
    if len(target) != len(rows) or not np.allclose(target, rows[:, 47]):
        raise LogError(f"{folder}: targets do not match the windows' newest torque")
    if not np.allclose(rows[1:, :15], rows[:-1, 1:16]):
        raise LogError(f"{folder}: windows are not contiguous")

    def Series(block):
        return np.concatenate([rows[0, block][:16], rows[1:, block][:, -1]])

    v = Series(slice(0, 16))
    e = Series(slice(16, 32))
    tau = Series(slice(32, 48))
    t = np.arange(len(v)) / 400.0
    return ActuatorSeries(t, e, np.zeros_like(e), v, tau, str(folder))


def Features(series: ActuatorSeries, steps) -> tuple[np.ndarray, np.ndarray]:
    """(X (N', 2·len(steps)), y (N',)) for the samples with a full history."""
    e = series.q_des - series.q
    first = max(steps)
    index = np.arange(first, len(e))
    X = np.stack([e[index - d] for d in steps] + [series.v[index - d] for d in steps],
                 axis=1)
    return X, series.tau[index]
