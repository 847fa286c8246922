"""The `replay` comparison: simulate the scenario driven by the logged inputs.

Closed loop when the log has a position reference for every joint and the
scenario a controller (the controller is driven by the logged reference); open
loop when it logs the efforts as inputs. The simulated measurements (positions and
efforts the log also holds) are compared with the logged ones, each scaled by its
measured spread.

Candidates are screened and first fitted on the inverse model of the measured
motion (cheap: no simulation). The chosen structure's parameters are then refined
by bounded nonlinear least squares over replays (scipy `least_squares`, at most
`GapSettings.replay_budget` replays), starting from those estimates: a replay is
what the repaired model must reproduce.
"""

import dataclasses

import numpy as np
from pydrake.trajectories import PiecewisePolynomial
from scipy.optimize import least_squares

from drakeloop.diagrams.joint.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    SimulateJointLoop,
)
from drakeloop.diagrams.joint.joint_station import RobotUrdf, WithEffects
from drakeloop.errors import LogError
from drakeloop.optimisation.gap.fit import Overlay
from drakeloop.urdf import UrdfJoints


class _Budget(Exception):
    pass


def ReplayInputs(scenario, log, joints):
    """(kind, trajectory) from the log: "closed" with the reference interpolated
    linearly, or "open" with the efforts held, each sample from its time stamp
    rounded to the sample grid (a held signal whose knots jitter around the
    controller's sample times would alternate between two samples)."""
    t = log.t - log.t[0]
    if scenario.controller.position_gain and all(
            log.Has(f"{j}/position_reference") for j in joints):
        values = np.stack([log.Signal(f"{j}/position_reference") for j in joints])
        return "closed", PiecewisePolynomial.FirstOrderHold(t, values)
    inputs = [f"{j}/effort" for j in joints]
    if all(log.Has(s) and log.columns[log.Column(s)].role == "input"
           for s in inputs):
        values = np.stack([log.Signal(s) for s in inputs])
        h = float(np.median(np.diff(t)))
        knots = np.round(t / h) * h - 1e-6 * h
        knots[0] = 0.0
        return "open", PiecewisePolynomial.ZeroOrderHold(knots, values)
    raise LogError(
        f"{log.path}: a replay needs '<joint>/position_reference' for every joint "
        "(closed loop, with a scenario controller) or '<joint>/effort' with role "
        f"input (open loop); joints: {joints}")


class Replayer:
    """One diagram per structure, built once; `Run(values)` replays the log."""

    def __init__(self, scenario, log, effects_configs):
        joints = [j for j, _ in UrdfJoints(RobotUrdf(scenario))]
        self.kind, trajectory = ReplayInputs(scenario, log, joints)
        self.scenario = dataclasses.replace(WithEffects(scenario, effects_configs),
                                            duration=float(log.t[-1] - log.t[0]))
        self.loop = MakeJointLoop(
            self.scenario, reference=trajectory if self.kind == "closed" else None,
            effort=trajectory if self.kind == "open" else None)
        self.t = log.t - log.t[0]
        self.q0 = [float(log.Signal(f"{j}/position")[0]) for j in joints]
        measured = log.Signals("measurement")
        efforts = [s for s in measured if s.split("/")[1] == "effort"]
        self.compared = efforts or [s for s in measured
                                    if s.split("/")[1] == "position"]
        self.reported = [s for s in measured
                         if s.split("/")[1] in ("position", "effort")]
        self.measured = np.stack([log.Signal(s) for s in self.reported], axis=1)
        self._compared = [self.reported.index(s) for s in self.compared]
        self.spread = np.maximum(self.measured.std(axis=0), 1e-12)
        self.count = 0

    def Run(self, values: dict[str, dict]) -> np.ndarray:
        """Simulated compared signals (N, m) on the log's time stamps."""
        self.count += 1
        context = CreateLoopContext(self.loop, initial_position=self.q0,
                                    values=values)
        table, _ = SimulateJointLoop(self.loop, context, float(self.t[-1]))
        return np.stack([np.interp(self.t, table["t"], table[s])
                         for s in self.reported], axis=1)

    def Scaled(self, simulated, mask):
        """Residual and measured of the compared signals on `mask`, each divided
        by its measured spread."""
        c = self._compared
        return ((simulated[:, c] - self.measured[:, c]) / self.spread[c])[mask], \
            (self.measured[:, c] / self.spread[c])[mask]

    def PerSignal(self, simulated, mask):
        r = simulated[mask] - self.measured[mask]
        return {s: float(np.linalg.norm(r[:, i])
                         / np.linalg.norm(self.measured[mask, i]))
                for i, s in enumerate(self.reported)}


def _Relative(replayer, simulated, mask):
    r, m = replayer.Scaled(simulated, mask)
    return float(np.linalg.norm(r) / np.linalg.norm(m))


def ReplayComparison(scenario, log, structure, problem, settings, *, heldout_split):
    """Replays the nominal and the repaired model; refines the structure's
    parameters over replays. Returns the errors, the refined values and the
    traces."""
    nominal = Replayer(scenario, log, [])
    fit = nominal.t < heldout_split
    held = ~fit
    before = nominal.Run({})
    out = dict(kind=nominal.kind, compared=nominal.compared,
               signals=nominal.reported, t=nominal.t, measured=nominal.measured,
               before=before)
    errors = dict(before=_Relative(nominal, before, fit),
                  heldout_before=_Relative(nominal, before, held))
    configs = Overlay(structure)
    if not configs:
        errors |= dict(after=errors["before"], heldout_after=errors["heldout_before"])
        per_signal = dict(before=nominal.PerSignal(before, fit))
        per_signal["after"] = per_signal["before"]
        return out | dict(relative_error=errors, after=before, values={},
                          per_signal=per_signal, replays=1)
    repaired = Replayer(scenario, log, configs)
    keys = [e.key for e in structure.effects]
    names = [(i, p.name) for i, e in enumerate(structure.effects) for p in e.parameters]
    x0 = np.array([structure.values[i][n] for i, n in names])
    scale = np.maximum(np.abs(x0), 1e-6)
    bounds = np.array([structure.effects[i].Bounds(problem)[name]
                       for i, name in names]) / scale[:, None]
    bounds.sort(axis=1)  # a negative start flips the scaled bounds
    rows = np.flatnonzero(fit)[::max(1, int(round(len(fit) / 4000)))]
    start = np.sign(x0) + (x0 == 0)  # the inverse estimates, scaled to ±1
    best = dict(cost=np.inf, x=start, simulated=None)

    def Values(x):
        values = {key: {} for key in keys}
        for (i, name), value in zip(names, x * scale):
            values[keys[i]][name] = float(value)
        return values

    def F(x):
        if repaired.count >= settings.replay_budget:
            raise _Budget
        simulated = repaired.Run(Values(x))
        r, _ = repaired.Scaled(simulated, rows)
        cost = float(np.sum(r ** 2))
        if cost < best["cost"]:
            best.update(cost=cost, x=np.array(x), simulated=simulated)
        return r.ravel()

    try:
        least_squares(F, start, diff_step=1e-2, method="trf",
                      bounds=(bounds[:, 0], bounds[:, 1]), x_scale=1.0,
                      max_nfev=settings.replay_budget)
    except _Budget:
        pass
    values = Values(best["x"])
    after = best["simulated"]  # the best replay, not run again
    errors |= dict(after=_Relative(repaired, after, fit),
                   heldout_after=_Relative(repaired, after, held))
    per_signal = dict(before=nominal.PerSignal(before, fit),
                      after=repaired.PerSignal(after, fit))
    return out | dict(relative_error=errors, after=after, values=values,
                      per_signal=per_signal, replays=nominal.count + repaired.count)


def ReplayErrors(scenario, log, configs) -> dict:
    """Relative errors of the nominal and of the repaired model replaying a whole
    log (a held-out log: no fitting)."""
    nominal = Replayer(scenario, log, [])
    repaired = Replayer(scenario, log, configs)
    everything = np.ones(len(nominal.t), bool)
    return dict(before=_Relative(nominal, nominal.Run({}), everything),
                after=_Relative(repaired, repaired.Run({}), everything))
