"""`RunGap`: compare a scenario with a measured log, find and fit what is missing.

1. Compare: `inverse` (the model's effort for the measured motion against the
   measured effort) or `replay` (simulate the scenario driven by the logged
   inputs, see `optimisation.gap.replay`).
2. Where: localise the nominal residual (`optimisation.gap.where`).
3. Which: greedy forward selection over the effect library, scored by the
   held-out error of contiguous time blocks; stop when no candidate improves it by
   `min_improvement`. Among candidates within `tie` of the best, the one with the
   fewest parameters wins (pure Coulomb before Stribeck on Coulomb data).
4. Report the gap before and after on the fitted part of the log, on its held-out
   tail and on any held-out logs.
"""

import copy
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import NamedTuple

import numpy as np

from drakeloop.diagrams.joint.joint_station import (
    CheckEffectTarget,
    EffectConfig,
    JointStation,
    RobotUrdf,
)
from drakeloop.effects import EFFECTS, CheckEffectValues, MakeEffect
from drakeloop.errors import InputError, LogError
from drakeloop.logs import (
    CheckSignals,
    Log,
)
from drakeloop.optimisation.gap import determinacy
from drakeloop.optimisation.gap import fit as gapfit
from drakeloop.optimisation.gap.determinacy import Undetermined
from drakeloop.optimisation.gap.inverse import (
    InverseDynamicsModel,
    InverseProblem,
    Motion,
    MotionFromPositions,
)
from drakeloop.optimisation.gap.selection import SelectEffects
from drakeloop.optimisation.gap.summary import EffectsReport, FormatSummary
from drakeloop.optimisation.gap.where import Conditions, Localise
from drakeloop.urdf import UnitsOf, UrdfJoints

MODES = ("inverse", "replay")
NO_EFFECT = "no missing effect found"


@dataclass(frozen=True)
class GapSettings:
    """How the workflow compares, splits, fits and stops.

    Attributes:
        mode: "inverse" or "replay".
        filter_cutoff: Hz, zero-phase low-pass of logged positions before
            differentiation (default: 20 Hz or a tenth of the sample rate if
            lower; robot excitation has a few Hz of bandwidth, and a higher cutoff
            lets encoder noise through twice differentiated).
        fit_rate: Hz, the rate the fit samples rows at (the log is decimated;
            five times the default filter cutoff).
        heldout_fraction: the tail of the log held out from fitting and selection.
        folds: contiguous blocks of the fitted part for cross-validation.
        min_improvement: a candidate must cut the held-out error by this fraction
        min_absolute: ... and by at least this much (relative error units): what a
            model already explains to within half a per cent is not improved.
            (A fewer-parameter fit ties with a better one only where the folds
            cannot tell them apart, `selection.Tied`; this margin only where the
            folds are not given.)
        tie: candidates within this fraction of the best count as equal.
        max_effects: at most this many effects are added.
        edge: s trimmed at both ends (filter transients; default four periods
            of the filter's cutoff).
        workers: candidate fits run in parallel on this many processes.
        fold_guard: s of rows left out of training either side of each
            held-out fold (the filters' reach).
        library: effect names to try (empty: the whole library).
        replay_budget: replays allowed to refine the chosen structure (replay).
        determinacy_step: a named effect's nonlinear parameter moved this much
            (relative) either way must worsen the held-out error significantly,
            or the report calls it undetermined (`determinacy`).
    """

    mode: str = "inverse"
    filter_cutoff: float | None = None
    fit_rate: float = 100.0
    heldout_fraction: float = 0.25
    folds: int = 4
    min_improvement: float = 0.03
    min_absolute: float = 0.005
    tie: float = 0.01
    max_effects: int = 8
    edge: float | None = None
    workers: int = 1
    fold_guard: float = 0.1
    library: tuple = ()
    replay_budget: int = 16
    determinacy_step: float = determinacy.STEP

    def __post_init__(self):
        if self.mode not in MODES:
            raise InputError(f"mode must be one of {MODES}, got '{self.mode}'")
        if not 0.0 < self.heldout_fraction < 0.9:
            raise InputError("heldout_fraction must be in (0, 0.9), got "
                             f"{self.heldout_fraction}")
        if self.folds < 2:
            raise InputError(f"folds must be >= 2, got {self.folds}")
        if not 0.0 < self.determinacy_step < 1.0:
            raise InputError("determinacy_step must be in (0, 1), got "
                             f"{self.determinacy_step}")
        if self.workers < 1:
            raise InputError(f"workers must be >= 1, got {self.workers}")
        if self.filter_cutoff is not None and not (
                math.isfinite(self.filter_cutoff) and self.filter_cutoff > 0):
            raise InputError(f"filter_cutoff must be a finite number > 0 (Hz), got "
                             f"{self.filter_cutoff}")
        unknown = set(self.library) - set(EFFECTS)
        if unknown:
            raise InputError(f"library: unknown effect(s) {sorted(unknown)}; "
                             f"known: {sorted(EFFECTS)}")


class GapResult(NamedTuple):
    report: dict
    overlay: list[EffectConfig]
    problem: InverseProblem
    fit_rows: np.ndarray
    heldout_rows: np.ndarray
    structure: gapfit.StructureFit
    replay: dict | None  # measured vs simulated tables of the replay mode

    def Format(self) -> str:
        """The summary `drakeloop gap` prints (`summary.FormatSummary`)."""
        return FormatSummary(self.report)


def ModelSignals(scenario: JointStation, joints, types) -> dict[str, str]:
    """The signals a joint scenario knows, with their units."""
    out = {}
    for joint, kind in zip(joints, types):
        p, e = UnitsOf(kind)
        out |= {f"{joint}/position": p, f"{joint}/velocity": f"{p}/s",
                f"{joint}/link_position": p, f"{joint}/link_velocity": f"{p}/s",
                f"{joint}/acceleration": f"{p}/s²", f"{joint}/effort": e,
                f"{joint}/sensed_effort": e,
                f"{joint}/position_reference": p,
                f"{joint}/controller_output": scenario.controller.output_unit}
    return out


class _Uniform(NamedTuple):
    t: np.ndarray
    get: Callable


def _Resample(log: Log) -> _Uniform:
    """The log on a uniform grid at its median period (jittered logs are
    interpolated linearly)."""
    t = log.t
    h = float(np.median(np.diff(t)))
    jitter = np.max(np.abs(np.diff(t) - h)) / h
    if jitter < 1e-3:
        return _Uniform(t - t[0], log.Signal)
    grid = np.arange(t[0], t[-1] + 0.5 * h, h)
    return _Uniform(grid - t[0], lambda s: np.interp(grid, t, log.Signal(s)))


def _Stack(uniform, log, joints, kinds):
    """(N, n) of each joint's signal of its kind; None unless every joint has it."""
    if not all(log.Has(f"{j}/{k}") for j, k in zip(joints, kinds)):
        return None
    return np.stack([uniform.get(f"{j}/{k}") for j, k in zip(joints, kinds)], axis=1)


def LinkMeasured(log: Log, joints) -> list[int]:
    """The joints whose position the log measures after the gear, on the link
    (`<joint>/link_position`: a link-side encoder, as the Panda's q), not at the
    drive; the gear's twist cannot show in their motion.

    Raises:
        LogError: a joint with neither kind of position, or with both.
    """
    both = [j for j in joints
            if log.Has(f"{j}/position") and log.Has(f"{j}/link_position")]
    if both:
        raise LogError(f"{log.path}: joint(s) {both} have both a 'position' (at the "
                       "drive) and a 'link_position' column; map one")
    missing = [f"{j}/position" for j in joints
               if not log.Has(f"{j}/position") and not log.Has(f"{j}/link_position")]
    if missing:
        raise LogError(f"{log.path}: the inverse comparison needs {missing} (or "
                       "'<joint>/link_position' where it is measured on the link)")
    return [i for i, j in enumerate(joints) if log.Has(f"{j}/link_position")]


def BuildInverseProblem(scenario, logs, settings: GapSettings, *, split=True):
    """The inverse problem of one log or several (stacked in time, filtered one
    by one) and its fit and held-out rows (the held-out block is the tail of the
    last log).

    Raises:
        LogError: signals the model lacks or in the wrong unit, positions or
            efforts missing, logs of different sample rates, a log too short for
            the held-out block.
    """
    logs = [logs] if isinstance(logs, Log) else list(logs)
    urdf = RobotUrdf(scenario)
    joint_info = UrdfJoints(urdf)
    joints = [j for j, _ in joint_info]
    types = [k for _, k in joint_info]
    model = InverseDynamicsModel(urdf, scenario.gravity)
    if model.joints != joints:
        raise LogError(f"{urdf}: joint order differs between parsers")
    compared = link_measured = None
    pieces = []
    for log in logs:
        CheckSignals(log, ModelSignals(scenario, joints, types))
        link = LinkMeasured(log, joints)
        if link_measured is not None and link != link_measured:
            raise LogError(f"{log.path}: measures link-side positions on other "
                           f"joints than {logs[0].path}")
        link_measured = link
        both = [j for j in joints
                if log.Has(f"{j}/effort") and log.Has(f"{j}/sensed_effort")]
        if both:
            raise LogError(f"{log.path}: joint(s) {both} have both an 'effort' "
                           "(commanded) and a 'sensed_effort' column; map one")
        here = [i for i, j in enumerate(joints)
                if log.Has(f"{j}/effort") or log.Has(f"{j}/sensed_effort")]
        if not here:
            raise LogError(f"{log.path}: no '<joint>/effort' or "
                           "'<joint>/sensed_effort' signal to compare; the model's "
                           f"joints are {joints}")
        commanded = [i for i in here if log.Has(f"{joints[i]}/effort")]
        timing = ["sample"] * len(joints)
        for i in here:
            kind = "effort" if i in commanded else "sensed_effort"
            spec = log.columns[log.Column(f"{joints[i]}/{kind}")]
            timing[i] = ("preceding" if spec.over == "preceding"
                         else "held" if kind == "effort" else "sample")
        if compared is not None and here != compared:
            raise LogError(f"{log.path}: measures effort on other joints than "
                           f"{logs[0].path}")
        compared = here
        pieces.append((log, _Resample(log)))
    h = float(np.median(np.diff(pieces[0][1].t)))
    for log, uniform in pieces[1:]:
        other = float(np.median(np.diff(uniform.t)))
        if abs(other - h) > 1e-3 * h:
            raise LogError(f"{log.path}: sampled every {other:.6g} s, "
                           f"{logs[0].path} every {h:.6g} s")
    cutoff = settings.filter_cutoff or min(20.0, 0.1 / h)
    if cutoff >= 0.5 / h:
        raise InputError(f"filter_cutoff {cutoff:g} Hz is at or above the Nyquist "
                         f"frequency of the logs ({0.5 / h:g} Hz at {1 / h:g} Hz)")
    edge = settings.edge if settings.edge is not None else 4.0 / cutoff
    step = max(1, int(round(1.0 / (h * settings.fit_rate))))
    ts, motions, efforts, rows, segments = [], [], [], [], []
    offset, start = 0.0, 0
    for log, uniform in pieces:
        t = uniform.t
        link = ["link_" if i in link_measured else "" for i in range(len(joints))]
        q = _Stack(uniform, log, joints, [f"{k}position" for k in link])
        motions.append(MotionFromPositions(
            t, q, cutoff, v=_Stack(uniform, log, joints, [f"{k}velocity" for k in link]),
            a=_Stack(uniform, log, joints, ["acceleration"] * len(joints))))
        effort = np.zeros_like(q)
        for i in compared:
            kind = "effort" if i in commanded else "sensed_effort"
            effort[:, i] = uniform.get(f"{joints[i]}/{kind}")
        efforts.append(effort)
        valid = np.flatnonzero((t >= edge) & (t <= t[-1] - edge))
        rows.append(start + valid[::step])
        ts.append(offset + t)
        segments.append((start, start + len(t)))
        offset += t[-1] + h
        start += len(t)
    t = np.concatenate(ts)
    motion = Motion(*(np.concatenate([m[k] for m in motions]) for k in range(3)))
    effort = np.concatenate(efforts)
    rows = np.concatenate(rows)
    last = pieces[-1][1].t
    split_time = t[segments[-1][0]] + last[-1] * (1.0 - settings.heldout_fraction)
    fit_rows = rows[t[rows] < split_time] if split else rows
    heldout_rows = rows[t[rows] >= split_time] if split else rows[:0]
    minimum = 20 * settings.folds
    if len(fit_rows) < minimum or (split and len(heldout_rows) < 20):
        raise LogError(
            f"{logs[-1].path}: {last[-1]:.3g} s at {1 / h:.4g} Hz is too short: "
            f"the held-out block ({settings.heldout_fraction:.0%} of it) and "
            f"{settings.folds} folds need at least {minimum} fitted and 20 "
            f"held-out samples at {settings.fit_rate:g} Hz after trimming "
            f"{edge:.3g} s at each end")
    problem = InverseProblem(t, motion, effort, model, types, compared, cutoff,
                             np.concatenate([fit_rows, heldout_rows]), segments,
                             commanded=commanded, timing=timing,
                             link_measured=link_measured)
    problem.known = KnownEffects(scenario, problem)
    return problem, fit_rows, heldout_rows


def KnownEffects(scenario: JointStation, problem) -> tuple:
    """(effect, values) of the scenario's own effects (its `effects` and
    overlay): part of the model the log is compared with, never fitted, so that
    a model repaired with a report's overlay is not told again what it has.

    Raises:
        ScenarioError: an effect on a joint or body the robot lacks.
    """
    known = []
    bodies = problem.model.Bodies()
    for i, config in enumerate(scenario.effects):
        CheckEffectValues(config.name, config.parameters, config.target)
        effect = MakeEffect(config.name, config.target)
        CheckEffectTarget(i, effect, problem.joints, bodies.__contains__, scenario.robot)
        known.append((effect, {p.name: config.parameters.get(p.name, p.default)
                               for p in effect.parameters}))
    return tuple(known)


class JointSelection:
    """The inverse problem's fitted rows as a `selection.GapProblem`: contiguous
    folds with a guard of `settings.fold_guard` s, the nonlinear grids searched
    on at most 1500 rows."""

    def __init__(self, problem: InverseProblem, fit_rows, settings: GapSettings):
        self.problem, self.rows = problem, fit_rows
        spacing = float(np.median(np.diff(problem.t[fit_rows])))
        self.folds = gapfit.Folds(settings.folds, len(fit_rows), guard=max(
            1, int(round(settings.fold_guard / spacing))))
        self.grid_rows = fit_rows[::max(1, len(fit_rows) // 1500)]

    def Candidates(self, library):
        return gapfit.CandidateEffects(self.problem, library)

    def Nominal(self):
        cv = gapfit.CrossValidated(self.problem, [], [], self.rows, self.folds)
        return gapfit.StructureFit([], [], [], cv.error, cv.fold_sse, cv.signal_sse,
                                   cv.signal_error)

    def FitCandidate(self, current, candidate, start):
        return gapfit.FitStructure(
            self.problem, [*current.effects, candidate], [*current.values, {}],
            self.rows, self.folds, new=len(current.effects),
            grid_rows=self.grid_rows, start=start)

    def Refit(self, chosen):
        return gapfit.FitStructure(self.problem, chosen.effects, chosen.values,
                                   self.rows, self.folds)

    def Unresolved(self, fitted):
        """Why the last effect of `fitted` cannot be named from this log, or
        None: a value the log cannot resolve (the effect's own rule), or an
        effort below the log's noise floor on every compared joint."""
        effect = fitted.effects[-1]
        reason = effect.Unresolved(self.problem, fitted.values[-1])
        if reason:
            return reason
        size = gapfit.Contribution(self.problem, fitted.effects, fitted.values,
                                   self.rows, len(fitted.effects) - 1)
        floor = self.problem.noise_floor[self.problem.compared]
        if np.all(size <= floor):
            return (f"its effort ({_Largest(size, self.problem)}) is below the noise "
                    f"floor ({_Largest(floor, self.problem)})")
        return None

    def PredictionGap(self, a, b) -> float:
        """How far apart two fitted structures' predictions are, in noise floors
        (the largest over the compared joints; inf on a noise-free log)."""
        gap = gapfit.PredictionGap(self.problem, a, b, self.rows)
        floor = self.problem.noise_floor[self.problem.compared]
        return float(np.max(gap / np.maximum(floor, 1e-12)))


def _Largest(scaled, problem):
    """The largest of per-compared-joint values in spread units, as effort."""
    c = problem.compared
    i = int(np.argmax(scaled))
    return f"{scaled[i] * problem.spread[c[i]]:.3g} RMS on {problem.joints[c[i]]}"


# The held-out residual, over the noise floor, above which the model is said
# to miss something (a model that explains the log leaves its noise, ratio ~1),
# where it is also at least UNEXPLAINED_SHARE of the joint's effort (RMS): an
# effect named right leaves a remainder of its approximations (a gear's
# elasticity, found within 2 %, leaves 0.1 % of the effort, 86× a low floor).
UNEXPLAINED_RATIO = 5.0
UNEXPLAINED_SHARE = 0.01
# Frequency bands (Hz) the remainder's power is shared over, up to the cutoff.
BANDS = (0.0, 0.5, 2.0, 8.0)


def _Where(problem, rows, effects=(), values=()):
    """Localisation of a model's residual (default the nominal model's)."""
    residual, _ = gapfit.PredictionResidual(problem, list(effects), list(values), rows)
    t = problem.t[rows]
    conditions = []
    for j in problem.compared:
        m = problem.motion
        conditions.append(Conditions(t, m.q[rows, j], m.v[rows, j], m.a[rows, j],
                                     problem.effort[rows, j]))
    signals = [f"{problem.joints[j]}/effort" for j in problem.compared]
    return Localise(t, residual, signals, conditions)


def Unexplained(problem, structure, rows) -> dict:
    """What the final model leaves of the log on `rows` (held out): per compared
    joint its RMS (effort units) and its ratio to the noise floor; the joint of
    the largest ratio, how its remainder's power shares out over frequency bands
    up to the comparison's cutoff, and the conditions where it concentrates.
    `missing` is True where a joint's ratio reaches UNEXPLAINED_RATIO and its
    remainder UNEXPLAINED_SHARE of its effort: the model still misses something,
    and `statement` says it in a sentence."""
    from scipy.signal import welch

    residual, measured = gapfit.PredictionResidual(problem, structure.effects,
                                                   structure.values, rows)
    c = problem.compared
    rms = np.sqrt(np.mean(residual ** 2, axis=0))
    share = rms / np.maximum(np.sqrt(np.mean(measured ** 2, axis=0)), 1e-300)
    floor = np.maximum(problem.noise_floor[c], 1e-12)
    ratio = rms / floor
    above = (ratio >= UNEXPLAINED_RATIO) & (share >= UNEXPLAINED_SHARE)
    i = int(np.argmax(np.where(above, ratio, -1.0))) if above.any() else \
        int(np.argmax(ratio))
    joint = problem.joints[c[i]]
    f, power = welch(residual[:, i] - residual[:, i].mean(), fs=1.0 / problem.h,
                     nperseg=min(len(rows), 4096))
    edges = [b for b in BANDS if b < problem.cutoff] + [problem.cutoff]
    total = float(power[f <= problem.cutoff].sum()) or 1.0
    bands = [dict(low_hz=lo, high_hz=hi, share=float(power[(f >= lo) & (f < hi)].sum())
                  / total) for lo, hi in zip(edges, edges[1:])]
    where = [w.AsDict() for w in _Where(problem, rows, structure.effects,
                                        structure.values)
             if w.condition != "all" and w.signal == f"{joint}/effort"][:3]
    missing = bool(above[i])
    band = max(bands, key=lambda b: b["share"])
    statement = (
        f"the model still misses something the library does not express: the held-out "
        f"remainder on {joint} is {ratio[i]:.3g}× its noise floor "
        f"({rms[i] * problem.spread[c[i]]:.3g} RMS, {share[i]:.1%} of its effort), "
        f"{band['share']:.0%} of it between "
        f"{band['low_hz']:g} and {band['high_hz']:g} Hz"
        + (f", most where {where[0]['condition']}" if where else "")
        if missing else
        f"nothing of size is left: the held-out remainder is at most {share[i]:.2%} of "
        f"the effort ({ratio[i]:.3g}× the noise floor, on {joint})")
    return dict(
        heldout_rms={problem.joints[j]: float(rms[k] * problem.spread[j])
                     for k, j in enumerate(c)},
        ratio_to_noise_floor={problem.joints[j]: float(ratio[k]) for k, j in enumerate(c)},
        share_of_effort={problem.joints[j]: float(share[k]) for k, j in enumerate(c)},
        joint=joint, bands=bands, where=where, missing=missing,
        threshold=dict(ratio=UNEXPLAINED_RATIO, share=UNEXPLAINED_SHARE),
        statement=statement)


def TimingOffset(problem, structure, rows) -> float | None:
    """The shift of the compared efforts, in samples within ±1 of the stamped
    convention (`AlignedEffort`), that fits the chosen structure best (its linear
    parameters refitted): 0 for a log that keeps the convention, −0.5 for one
    whose commands act at their stamps rather than over the period after them.
    Reported, not applied (a shift beyond the convention is a delay, and the
    selection decides on delays). None where the structure has command effects."""
    if any(e.stage == "command" for e in structure.effects):
        return None
    nonlinear = [{n: v[n] for n in e.nonlinear_names}
                 for e, v in zip(structure.effects, structure.values)]
    shifted = copy.copy(problem)
    costs = []
    shifts = np.linspace(-1.0, 1.0, 41)
    for shift in shifts:
        shifted.effort = problem.effort.copy()
        for j in problem.commanded:
            shifted.effort[:, j] = np.interp(problem.t - shift * problem.h, problem.t,
                                             problem.effort[:, j])
        _, residual = gapfit.ProjectedFit(shifted, structure.effects, nonlinear, rows)
        costs.append(float(np.sum(residual ** 2)))
    return float(shifts[int(np.argmin(costs))])


def _PerSignal(problem, effects, values, rows) -> dict:
    """signal → {before, after} (`fit.PerSignalError`, inverse model)."""
    before = gapfit.PerSignalError(problem, [], [], rows)
    after = gapfit.PerSignalError(problem, effects, values, rows)
    return {k: dict(before=before[k], after=after[k]) for k in before}


def _InverseErrors(problem, structure, fit_rows, heldout_rows):
    E, V = structure.effects, structure.values
    return dict(
        before=gapfit.RelativeError(problem, [], [], fit_rows),
        after=gapfit.RelativeError(problem, E, V, fit_rows),
        heldout_before=gapfit.RelativeError(problem, [], [], heldout_rows),
        heldout_after=gapfit.RelativeError(problem, E, V, heldout_rows))


def RunGap(scenario: JointStation, logs, settings: GapSettings = GapSettings(),
           *, heldout_logs=(), progress=None) -> GapResult:
    """The whole workflow on one log or several; `heldout_logs` are scored, never
    fitted."""
    logs = [logs] if isinstance(logs, Log) else list(logs)
    log = logs[-1]
    problem, fit_rows, heldout_rows = BuildInverseProblem(scenario, logs, settings)
    joint_selection = JointSelection(problem, fit_rows, settings)
    selection = SelectEffects(joint_selection, settings, progress=progress)
    structure, table, nominal_cv = selection.structure, selection.table, \
        selection.nominal_cv
    structure.improvements = selection.improvements
    undetermined = [Undetermined(problem, structure, i, fit_rows, joint_selection.folds,
                                 settings.determinacy_step)
                    for i in range(len(structure.effects))]
    # What the data cannot see, completed so that every effect is physical (an
    # inertial correction a body can have); the predictions are unchanged.
    structure.values = [effect.Physical(problem, values, fit_rows) or values
                        for effect, values in zip(structure.effects, structure.values)]
    inverse_error = _InverseErrors(problem, structure, fit_rows, heldout_rows)
    replay = None
    if settings.mode == "replay":
        if problem.link_measured:
            raise LogError(f"{log.path}: replay compares the drive's position; "
                           "'<joint>/link_position' is for the inverse comparison")
        from drakeloop.optimisation.gap.replay import ReplayComparison, ReplayErrors
        split = problem.t[heldout_rows[0]] - problem.t[problem.segments[-1][0]]
        replay = ReplayComparison(scenario, log, structure, problem, settings,
                                  heldout_split=split)
        for i, effect in enumerate(structure.effects):
            structure.values[i] = replay["values"][effect.key]
        error = replay["relative_error"]
    else:
        error = inverse_error
    E, V = structure.effects, structure.values
    others = []
    for other in heldout_logs:
        other_problem, rows, _ = BuildInverseProblem(scenario, other, settings,
                                                     split=False)
        fresh = [MakeEffect(e.name, e.target) for e in E]
        entry = dict(log=str(other.path), mode="inverse",
                     before=gapfit.RelativeError(other_problem, [], [], rows),
                     after=gapfit.RelativeError(other_problem, fresh, V, rows),
                     per_signal=_PerSignal(other_problem, fresh, V, rows))
        others.append(entry)
        if settings.mode == "replay":
            others.append(dict(log=str(other.path), mode="replay")
                          | ReplayErrors(scenario, other, gapfit.Overlay(structure)))
    where = _Where(problem, np.concatenate([fit_rows, heldout_rows]))
    report = dict(
        mode=settings.mode,
        logs=[str(x.path) for x in logs],
        # each log's columns converted to the model's units on reading
        unit_conversions={str(x.path): x.conversions for x in (*logs, *heldout_logs)
                          if x.conversions},
        result=NO_EFFECT if not E else ", ".join(e.key for e in E),
        # the scenario's own effects, part of the model compared (not fitted)
        known_effects=[dict(name=e.name, target=e.target, parameters=dict(v))
                       for e, v in problem.known],
        where=[w.AsDict() for w in where],
        effects=EffectsReport(problem, structure.effects, structure.values,
                              structure.improvements, structure.std, undetermined),
        ambiguous=selection.ambiguous,
        stopped=selection.stopped,
        unexplained=Unexplained(problem, structure, heldout_rows),
        noise_floor={problem.joints[j]: float(problem.noise_floor[j]
                                              * problem.spread[j])
                     for j in problem.compared},
        effort_timing={problem.joints[j]: problem.timing[j]
                       for j in problem.compared},
        timing_offset_samples=TimingOffset(problem, structure, fit_rows)
        if problem.commanded else None,
        candidates=table,
        relative_error=error,
        per_signal=dict(fitted=_PerSignal(problem, E, V, fit_rows),
                        heldout=_PerSignal(problem, E, V, heldout_rows)),
        inverse_relative_error=inverse_error,
        replay=None if replay is None else dict(
            kind=replay["kind"], compared=replay["compared"],
            per_signal=replay["per_signal"], replays=replay["replays"]),
        heldout_logs=others,
        cross_validated_error=dict(before=nominal_cv, after=structure.cv_error),
        settings=asdict(settings) | dict(filter_cutoff=problem.cutoff),
        fit_window=[float(problem.t[fit_rows[0]]), float(problem.t[fit_rows[-1]])],
        heldout_window=[float(problem.t[heldout_rows[0]]),
                        float(problem.t[heldout_rows[-1]])],
    )
    return GapResult(report, gapfit.Overlay(structure), problem, fit_rows, heldout_rows,
                     structure, replay)
