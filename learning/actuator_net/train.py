"""Training an actuator net (torch) and its honest evaluation.

The seed's network by default: inputs e and v at t, t − 10 ms, t − 20 ms; three
hidden layers of 32, softsign; torque out. Inputs and output are standardised
with the training set's statistics. Each log is split in time: its last
`validation_fraction` is the validation block (neighbouring samples leak, so never
random samples); training stops early when the validation RMS has not improved
for `patience` epochs and keeps the best weights. Seeded: the same seed gives the
same weights.
"""

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from drakeloop.errors import InputError
from drakeloop.learning.actuator_net.data import ActuatorSeries, Features
from drakeloop.systems.actuators.actuator_net_model import (
    ActuatorNetModel,
    HistorySteps,
)


@dataclass(frozen=True)
class TrainSettings:
    history: tuple = (0.0, 0.01, 0.02)  # s
    hidden: tuple = (32, 32, 32)
    validation_fraction: float = 0.2
    epochs: int = 400
    patience: int = 40
    batch_size: int = 256
    learning_rate: float = 1e-3
    seed: int = 0
    effort_limit: float | None = None  # N·m; default 1.2 × the largest logged torque

    def __post_init__(self):
        if not 0.0 < self.validation_fraction < 1.0:
            raise InputError("validation_fraction must be in (0, 1), got "
                             f"{self.validation_fraction}")
        if not self.history or any(d < 0 for d in self.history):
            raise InputError(f"history must be delays >= 0 s, got {self.history}")


class Split(NamedTuple):
    X_train: np.ndarray
    y_train: np.ndarray
    X_val: np.ndarray
    y_val: np.ndarray


def SplitInTime(series_list, settings) -> tuple[Split, float]:
    """Features of every log, each split into its head (train) and tail
    (validation); returns the split and the common sample period."""
    periods = {round(s.period, 9) for s in series_list}
    if len(periods) != 1:
        raise InputError(f"logs sampled at different periods {sorted(periods)} s")
    period = periods.pop()
    steps = HistorySteps(settings.history, period)
    parts = [[], [], [], []]
    for series in series_list:
        cut = int(len(series.t) * (1 - settings.validation_fraction))
        for i, piece in enumerate((series.Slice(0, cut), series.Slice(cut, None))):
            X, y = Features(piece, steps)  # the tail's history starts inside it
            parts[2 * i].append(X)
            parts[2 * i + 1].append(y)
    return Split(*(np.concatenate(p) for p in parts)), period


def Rms(a, b) -> float:
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


def Train(series_list: list[ActuatorSeries], settings: TrainSettings = TrainSettings(),
          *, progress: Callable[[int, float, float], None] | None = None
          ) -> ActuatorNetModel:
    """Trains the net; `progress(epoch, train_rms, validation_rms)` per epoch."""
    import torch

    split, period = SplitInTime(series_list, settings)
    torch.manual_seed(settings.seed)
    rng = np.random.default_rng(settings.seed)
    mean_x, std_x = split.X_train.mean(0), split.X_train.std(0) + 1e-9
    mean_y, std_y = float(split.y_train.mean()), float(split.y_train.std() + 1e-9)

    def Scaled(X, y):
        return (torch.as_tensor((X - mean_x) / std_x, dtype=torch.float64),
                torch.as_tensor((y - mean_y) / std_y, dtype=torch.float64))

    X_train, y_train = Scaled(split.X_train, split.y_train)
    X_val, y_val = Scaled(split.X_val, split.y_val)
    sizes = [X_train.shape[1], *settings.hidden, 1]
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(torch.nn.Linear(sizes[i], sizes[i + 1], dtype=torch.float64))
        if i < len(sizes) - 2:
            layers.append(torch.nn.Softsign())
    net = torch.nn.Sequential(*layers)
    optimiser = torch.optim.Adam(net.parameters(), lr=settings.learning_rate)
    best = (float("inf"), None, 0)
    stale = 0
    for epoch in range(1, settings.epochs + 1):
        order = rng.permutation(len(X_train))  # within the training block only
        net.train()
        for start in range(0, len(order), settings.batch_size):
            batch = torch.as_tensor(order[start:start + settings.batch_size])
            optimiser.zero_grad()
            loss = torch.mean((net(X_train[batch])[:, 0] - y_train[batch]) ** 2)
            loss.backward()
            optimiser.step()
        net.eval()
        with torch.no_grad():
            train_rms = float(torch.sqrt(torch.mean(
                (net(X_train)[:, 0] - y_train) ** 2))) * std_y
            val_rms = float(torch.sqrt(torch.mean(
                (net(X_val)[:, 0] - y_val) ** 2))) * std_y
        if progress is not None:
            progress(epoch, train_rms, val_rms)
        if val_rms < best[0]:
            state = [p.detach().numpy().copy() for p in net.parameters()]
            best = (val_rms, state, epoch)
            stale = 0
        else:
            stale += 1
            if stale >= settings.patience:
                break
    limit = settings.effort_limit or 1.2 * float(np.max(np.abs(
        np.concatenate([split.y_train, split.y_val]))))
    model = ActuatorNetModel(
        period, list(settings.history), best[1], mean_x, std_x, mean_y, std_y,
        limit, seed=settings.seed, epochs=best[2],
        logs=[s.source for s in series_list])
    model.train_rms = Rms(model.Predict(split.X_train), split.y_train)
    model.validation_rms = Rms(model.Predict(split.X_val), split.y_val)
    return model


class Evaluation(NamedTuple):
    t: np.ndarray
    measured: np.ndarray
    net: np.ndarray
    linear_pd: np.ndarray
    nominal_pd: np.ndarray | None
    rms: dict


def FitLinearPd(series_list, settings) -> np.ndarray:
    """τ = a·e(t) + b·v(t) + c by least squares on the training blocks."""
    rows, targets = [], []
    for series in series_list:
        cut = int(len(series.t) * (1 - settings.validation_fraction))
        head = series.Slice(0, cut)
        rows.append(np.stack([head.q_des - head.q, head.v, np.ones(cut)], axis=1))
        targets.append(head.tau)
    return np.linalg.lstsq(np.concatenate(rows), np.concatenate(targets),
                           rcond=None)[0]


def Evaluate(model: ActuatorNetModel, series: ActuatorSeries, *, linear_pd,
             nominal_gains=None) -> Evaluation:
    """RMS of the net, the best-fit linear PD and (if gains given) the ideal PD
    with the nominal gains τ = Kp·e − Kd·v, on a whole series."""
    if abs(series.period - model.sample_period) > 1e-6 * model.sample_period:
        raise InputError(f"{series.source}: sampled every {series.period:g} s, the "
                         f"net was trained at {model.sample_period:g} s")
    steps = HistorySteps(model.history, model.sample_period)
    X, y = Features(series, steps)
    first = max(steps)
    e = (series.q_des - series.q)[first:]
    v = series.v[first:]
    net = model.Predict(X)
    linear = linear_pd[0] * e + linear_pd[1] * v + linear_pd[2]
    nominal = None if nominal_gains is None else \
        nominal_gains[0] * e - nominal_gains[1] * v
    rms = dict(net=Rms(net, y), linear_pd=Rms(linear, y), torque_std=float(np.std(y)))
    if nominal is not None:
        rms["nominal_pd"] = Rms(nominal, y)
    return Evaluation(series.t[first:], y, net, linear, nominal, rms)
