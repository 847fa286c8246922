"""Primitives from logged demonstrations, and their rollouts as logs.

A demonstration is any log of the project's format; the signals to imitate are
named (default: every measured `…/position`). Files: `dmp.json` (the primitive,
discrete_dmp's format, plus the signals and units it was fitted to) and
`fit.json` (its reproduction error per signal).
"""

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from drakeloop.errors import DidYouMean, InputError, LogError
from drakeloop.logs import ColumnSpec, Log, WriteLog
from drakeloop.systems.primitives.discrete_dmp import DiscreteDmp, DmpFromJson, Imitate


@dataclass(frozen=True)
class FittedDmp:
    dmp: DiscreteDmp
    signals: tuple  # the signal names, in DoF order
    units: tuple
    fit: dict  # reproduction errors and settings, as fit.json holds them


def DemonstrationSignals(log: Log, signals=()) -> tuple:
    """The signals to imitate: `signals` (checked against the log, with a
    did-you-mean) or every measured `…/position`."""
    if not signals:
        signals = tuple(s for s in log.Signals("measurement") if s.endswith("/position"))
        if not signals:
            raise LogError(f"{log.path}: no measured '…/position' signal to imitate; "
                           f"name them with --signals (the log has {log.Signals()})")
    for s in signals:
        if not log.Has(s):
            raise LogError(f"{log.path}: no column holds signal '{s}'"
                           f"{DidYouMean(s, log.Signals())}; signals: {log.Signals()}")
    return tuple(signals)


def FitLog(log: Log, signals=(), num_weights: int = 30, method: str = "ridge",
           start_acceleration: bool = False) -> FittedDmp:
    """The discrete primitive of a logged demonstration (`Imitate`, held to its
    first acceleration if asked), and how well its rollout reproduces each
    signal at the log's own instants."""
    signals = DemonstrationSignals(log, signals)
    Y = np.stack([log.Signal(s) for s in signals], 1)
    if not np.all(np.isfinite(Y)):
        raise LogError(f"{log.path}: a demonstrated signal is not measured at every "
                       "row (sampled at instants only)")
    t = log.t - log.t[0]
    steps = np.diff(t)
    if np.ptp(steps) > 1e-6 * np.median(steps):
        raise LogError(f"{log.path}: time stamps are not uniformly spaced (steps "
                       f"{steps.min():.6g} to {steps.max():.6g} s); resample the log")
    dmp = Imitate(t, Y, num_weights, method=method, start_acceleration=start_acceleration)
    rollout = dmp.Rollout(np.arange(len(t)) * np.median(steps))
    error = rollout.position - Y
    units = tuple(log.columns[log.Column(s)].unit for s in signals)
    fit = dict(log=str(log.path), signals=list(signals), units=list(units),
               duration_s=dmp.duration, samples=len(t), num_weights=num_weights,
               method=method, start_acceleration=start_acceleration,
               rmse={s: float(np.sqrt(np.mean(e ** 2))) for s, e in zip(signals, error.T)},
               max_error={s: float(np.abs(e).max()) for s, e in zip(signals, error.T)},
               start_speed={s: float(abs(v)) for s, v in zip(
                   signals, (Y[1] - Y[0]) / steps[0])})
    return FittedDmp(dmp, signals, units, fit)


def WriteFitted(fitted: FittedDmp, out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    model = fitted.dmp.ToJson() | dict(signals=list(fitted.signals),
                                       units=list(fitted.units))
    (out / "dmp.json").write_text(json.dumps(model, indent=1))
    (out / "fit.json").write_text(json.dumps(fitted.fit, indent=1))
    return [out / "dmp.json", out / "fit.json"]


def ReadFitted(folder: Path) -> FittedDmp:
    """A folder written by `WriteFitted` (`drakeloop dmp fit`)."""
    path = Path(folder) / "dmp.json"
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: not a folder of 'drakeloop dmp fit'")
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not JSON ({e})") from None
    dmp = DmpFromJson(data, path)
    signals = data.get("signals", [f"dof{i}/position" for i in range(dmp.num_dofs)])
    units = data.get("units", [""] * dmp.num_dofs)
    if len(signals) != dmp.num_dofs or len(units) != dmp.num_dofs:
        raise InputError(f"{path}: signals and units must name the {dmp.num_dofs} DoFs")
    return FittedDmp(dmp, tuple(signals), tuple(units), {})


def WriteRollout(fitted: FittedDmp, out: Path, *, goal=None, duration=None,
                 span=None, period=0.001) -> list[Path]:
    """The primitive's motion (from its start, with the demonstration's start
    velocity scaled, towards `goal`, over τ = `duration`) for `span` s
    (default τ) as `rollout.csv` and its sidecar,
    and `rollout.png`."""
    import matplotlib.pyplot as plt
    dmp = fitted.dmp
    tau = dmp.duration if duration is None else duration
    times = np.arange(0.0, (span or tau) + period / 2, period)
    rollout = dmp.Rollout(times, goal=goal, duration=tau)
    table, columns = {"t": times}, {}
    for i, (signal, unit) in enumerate(zip(fitted.signals, fitted.units)):
        base = signal.rsplit("/", 1)[0]
        for kind, values, suffix in (("position", rollout.position, ""),
                                     ("velocity", rollout.velocity, "/s")):
            name = f"{base}_{kind}_reference".replace("/", "_")
            table[name] = values[:, i]
            columns[name] = ColumnSpec(f"{base}/{kind}_reference", unit + suffix, "input")
    out.mkdir(parents=True, exist_ok=True)
    log = WriteLog(pd.DataFrame(table), out / "rollout.csv", columns)
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5.5))
    for i, signal in enumerate(fitted.signals):
        axes[0].plot(times, rollout.position[:, i], label=signal)
        axes[1].plot(times, rollout.velocity[:, i])
    goal_values = dmp.goal if goal is None else np.asarray(goal)
    axes[0].scatter(np.full(dmp.num_dofs, tau), goal_values, marker="x", color="k",
                    label="goal at τ")
    axes[0].set_ylabel("position")
    axes[1].set_ylabel("velocity")
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"primitive rollout, τ = {tau:g} s")
    fig.tight_layout()
    fig.savefig(out / "rollout.png", dpi=110)
    plt.close(fig)
    return [log, log.with_suffix(".yaml"), out / "rollout.png"]
