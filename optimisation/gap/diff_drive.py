"""The gap workflow for a differential-drive base (`kind: diff_drive` scenarios):
compare what the wheels did with how the base moved, and name what is missing.

A run's log gives the wheels' speeds (encoder or commanded; rad/s with a wheel
radius, or ground speeds in m/s) and any of:

- the base twist `base/linear_velocity`, `base/angular_velocity` (every row): the
  *twist* channel, the wheels' kinematics against it;
- the wheel efforts `left_wheel/effort`, `right_wheel/effort` with a dense pose
  `base/x, base/y, base/yaw`: the *drive* channel, the force along the heading
  the wheels push, (τ_l + τ_r)/r, against M (v̇ − g·ĥ);
- a pose only at some instants (the sidecar's `at:`): the *pose* channel, the
  kinematics integrated from the first fix to the others (a unicycle, the
  speeds held or taken over the preceding interval as the sidecar says).

Each channel's residual is scaled by its spread (the measured twist's and drive
force's standard deviations; the runs' RMS displacement and turn) and the
relative error is the RMS of those. Effects (`effects.mobile`) are
chosen as in the joint workflow: greedy forward selection by the cross-validated
error (contiguous blocks of the fitted part, or whole runs when the pose is only
fixed at instants), with the same improvement floors and the parsimony rule; a
held-out tail (or the last runs) scores the result. Parameters are fitted by
bounded nonlinear least squares (scipy), from every start an effect offers.
Written here: the joint workflow's inverse dynamics has no mobile base.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.optimize import least_squares

from drakeloop.effects.mobile import MobileEffect
from drakeloop.errors import LogError
from drakeloop.logs import (
    CheckSignals,
    Log,
)
from drakeloop.optimisation.gap.selection import Scored, SelectEffects
from drakeloop.optimisation.gap.summary import EffectsReport, FormatSummary
from drakeloop.optimisation.gap.workflow import NO_EFFECT, GapSettings

WHEELS = ("left_wheel", "right_wheel")
POSE = ("base/x", "base/y", "base/yaw")
TWIST = ("base/linear_velocity", "base/angular_velocity")


def ModelSignals(scenario) -> dict[str, str]:
    out = {f"{w}/ground_speed": "m/s" for w in WHEELS}
    if scenario.wheel_radius > 0:
        out |= {f"{w}/velocity": "rad/s" for w in WHEELS}
        out |= {f"{w}/effort": "N·m" for w in WHEELS}
    return out | {"base/x": "m", "base/y": "m", "base/yaw": "rad",
                  "base/linear_velocity": "m/s", "base/angular_velocity": "rad/s"}


@dataclass
class Run:
    """One run's arrays, N rows."""

    name: str
    t: np.ndarray
    wheels: np.ndarray  # (N, 2) ground speeds, m/s
    preceding: bool  # speed k is the mean over (t[k−1], t[k]]
    twist: np.ndarray | None  # (N, 2) measured [v, ω]
    drive: np.ndarray | None  # (N,) measured drive force, N
    pose: np.ndarray  # (N, 3), NaN where not measured
    fixes: np.ndarray  # rows with a pose fix
    repaired: list = ()  # times (s) of speed spikes merged away
    heading: np.ndarray | None = None  # (N, 2) unit, with a dense pose
    speed: np.ndarray | None = None  # (N,) m/s
    acceleration: np.ndarray | None = None  # (N,) m/s²


def _Derivative(t, x, cutoff=2.0):
    """dx/dt of a uniformly resampled, zero-phase low-passed x (Butterworth)."""
    from scipy.signal import butter, filtfilt
    h = float(np.median(np.diff(t)))
    if cutoff < 0.5 / h and len(x) > 30:
        b, a = butter(2, cutoff * 2 * h)
        x = filtfilt(b, a, x)
    return np.gradient(x, t)


GLITCH = 3.0  # speeds above this many times the scenario's limit are spikes


def _RepairSpikes(log, t, wheels, preceding, limit):
    """Speeds differenced from encoder counts over a mis-stamped interval spike
    in pairs that cancel (the counts are right, the stamps are not). Each
    stretch of rows above `limit` and the row after it are replaced by their
    mean speed over the stretch, which keeps the distance each wheel rolled.
    Held speeds (commands) cannot spike: LogError naming the first."""
    bad = np.any(np.abs(wheels) > limit, axis=1)
    if not bad.any():
        return wheels, []
    first = int(np.argmax(bad))
    if not preceding:
        raise LogError(f"{log.path}: wheel speed {wheels[first]} m/s at t = "
                       f"{t[first]:.3f} s exceeds {limit:g} m/s ({GLITCH:g} × the "
                       "scenario's max_wheel_speed)")
    wheels, times, k = wheels.copy(), [], 0
    while k < len(t):
        if not bad[k] or k == 0:
            k += 1
            continue
        end = k
        while end < len(t) and bad[end]:
            end += 1
        if end == len(t):
            raise LogError(f"{log.path}: wheel speeds above {limit:g} m/s until the "
                           f"end (from t = {t[k]:.3f} s): nothing to merge them with")
        span = slice(k, end + 1)  # the spikes and the row after them
        dt = t[span] - t[k - 1:end]
        wheels[span] = (dt @ wheels[span]) / dt.sum()
        times.append(float(t[k]))
        k = end + 1
    return wheels, times


def _ReadRun(scenario, log: Log) -> Run:
    CheckSignals(log, ModelSignals(scenario))
    t = log.t - log.t[0]
    if all(log.Has(f"{w}/ground_speed") for w in WHEELS):
        kind, scale = "ground_speed", 1.0
    elif all(log.Has(f"{w}/velocity") for w in WHEELS):
        kind, scale = "velocity", scenario.wheel_radius
    else:
        raise LogError(f"{log.path}: needs '<wheel>/ground_speed' (m/s) or "
                       f"'<wheel>/velocity' (rad/s) for both of {WHEELS}")
    signals = [f"{w}/{kind}" for w in WHEELS]
    wheels = scale * np.stack([log.Signal(s) for s in signals], axis=1)
    overs = {log.columns[log.Column(s)].over for s in signals}
    if len(overs) > 1:
        raise LogError(f"{log.path}: {signals} must both be 'held' or both "
                       "'preceding' (the sidecar's 'over')")
    twist = None
    if all(log.Has(s) for s in TWIST):
        twist = np.stack([log.Signal(s) for s in TWIST], axis=1)
    present = [log.Has(s) for s in POSE]
    if any(present) and not all(present):
        raise LogError(f"{log.path}: a pose needs all of {POSE}")
    pose = (np.stack([log.Signal(s) for s in POSE], axis=1) if all(present)
            else np.full((len(t), 3), np.nan))
    fixes = np.flatnonzero(np.all(np.isfinite(pose), axis=1))
    drive = None
    if all(log.Has(f"{w}/effort") for w in WHEELS):
        if len(fixes) < len(t):
            raise LogError(f"{log.path}: the wheel efforts are compared through "
                           "the heading, which needs the pose at every row")
        drive = (log.Signal("left_wheel/effort")
                 + log.Signal("right_wheel/effort")) / scenario.wheel_radius
    preceding = overs == {"preceding"}
    repaired = []
    if scenario.max_wheel_speed > 0:
        wheels, repaired = _RepairSpikes(log, t, wheels, preceding,
                                         GLITCH * scenario.max_wheel_speed)
    run = Run(str(log.path), t, wheels, preceding, twist, drive, pose, fixes,
              repaired=repaired)
    if drive is not None:
        run.heading = np.stack([np.cos(pose[:, 2]), np.sin(pose[:, 2])], axis=1)
        run.speed = twist[:, 0] if twist is not None else wheels.mean(axis=1)
        run.acceleration = _Derivative(t, run.speed)
    return run


class DiffDriveProblem:
    """The runs and the scenario's constants; which channels there are."""

    space = "base"  # the effects' targets: the base (`effects.mobile`), not joints

    def __init__(self, scenario, logs):
        self.scenario = scenario
        self.runs = [_ReadRun(scenario, log) for log in logs]
        self.track, self.mass = scenario.track, scenario.mass
        self.gravity = np.asarray(scenario.gravity, float)
        self.has_twist = all(r.twist is not None for r in self.runs)
        self.has_drive = all(r.drive is not None for r in self.runs) and self.mass > 0
        # the pose channel: a pose fixed only at a few instants
        self.has_pose = all(2 <= len(r.fixes) < 0.1 * len(r.t) for r in self.runs)
        if not (self.has_twist or self.has_drive or self.has_pose):
            raise LogError(f"{self.runs[0].name}: nothing to compare the wheels "
                           f"with: log the twist {TWIST}, or the wheel efforts and "
                           f"the pose, or the pose at some instants {POSE}")
        speeds = np.concatenate([np.abs(r.wheels.mean(axis=1)) for r in self.runs])
        self.reference_speed = float(np.median(speeds[speeds > 1e-3])) \
            if np.any(speeds > 1e-3) else 0.0
        self.spread = {}
        if self.has_twist:
            twist = np.concatenate([r.twist for r in self.runs])
            self.spread["twist"] = np.maximum(twist.std(axis=0), 1e-6)
        if self.has_drive:
            self.spread["drive"] = max(np.concatenate([r.drive for r in self.runs])
                                       .std(), 1e-6)
        if self.has_pose:
            moved = np.concatenate([_FixesFromFirst(r) for r in self.runs])
            self.spread["pose"] = np.array([
                max(np.sqrt(np.mean(np.sum(moved[:, :2] ** 2, axis=1))), 1e-3),
                max(np.sqrt(np.mean(moved[:, 2] ** 2)), 0.1)])

    def WheelTwist(self, run):
        u = run.wheels
        return 0.5 * (u[:, 0] + u[:, 1]), (u[:, 1] - u[:, 0]) / self.track


def _Wrap(angle):
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def _FixesFromFirst(run):
    """(k, 3): the pose fixes after the first, relative to it (yaw wrapped)."""
    first, later = run.pose[run.fixes[0]], run.pose[run.fixes[1:]]
    return np.column_stack([later[:, :2] - first[:2], _Wrap(later[:, 2] - first[2])])


def IntegratePose(run, v, w) -> np.ndarray:
    """(N, 3) poses from the run's first fix, each interval moved as a unicycle
    at the speeds held over it (midpoint heading)."""
    n = len(run.t)
    dt = np.diff(run.t)
    k = np.arange(1, n) if run.preceding else np.arange(n - 1)
    turn = w[k] * dt
    start = run.fixes[0]
    yaw = np.concatenate([[0.0], np.cumsum(turn)])
    mid = yaw[:-1] + 0.5 * turn
    step = np.column_stack([v[k] * dt * np.cos(mid), v[k] * dt * np.sin(mid)])
    xy = np.vstack([[0.0, 0.0], np.cumsum(step, axis=0)])
    # from the first fix: rotate into its heading, shift to its position
    xy -= xy[start]
    yaw -= yaw[start]
    x0, y0, yaw0 = run.pose[start]
    c, s = np.cos(yaw0), np.sin(yaw0)
    return np.column_stack([x0 + c * xy[:, 0] - s * xy[:, 1],
                            y0 + s * xy[:, 0] + c * xy[:, 1], yaw0 + yaw])


class Selection(NamedTuple):
    """Which rows of which runs a fit or a score uses: masks (N,) per run."""

    masks: list


def ModelTwist(problem, effects, values, run):
    """(v, ω) of the base, (N,) each: the wheels' kinematics through the effects."""
    v, w = problem.WheelTwist(run)
    for effect, value in zip(effects, values):
        v, w = effect.Twist(problem, value, v, w)
    return v, w


def ModelDrive(problem, effects, values, run) -> np.ndarray:
    """(N,) N: the drive force M (v̇ − g·ĥ) plus each load effect's."""
    model = problem.mass * (run.acceleration - run.heading @ problem.gravity)
    for effect, value in zip(effects, values):
        linear = [value[n] for n in effect.linear_names]
        if linear:
            model = model + effect.DriveColumns(problem, run, value) @ np.asarray(linear)
    return model


def _Residual(problem, effects, values, selection) -> np.ndarray:
    parts = []
    for run, mask in zip(problem.runs, selection.masks):
        if not mask.any():
            continue
        v, w = ModelTwist(problem, effects, values, run)
        if problem.has_twist:
            error = (np.column_stack([v, w]) - run.twist)[mask]
            parts.append((error / problem.spread["twist"]).ravel())
        if problem.has_drive:
            model = ModelDrive(problem, effects, values, run)
            parts.append(((model - run.drive)[mask]) / problem.spread["drive"])
        if problem.has_pose:
            fixes = run.fixes[1:][mask[run.fixes[1:]]]
            if len(fixes):
                pose = IntegratePose(run, v, w)
                error = np.column_stack([
                    np.linalg.norm(pose[fixes, :2] - run.pose[fixes, :2], axis=1),
                    _Wrap(pose[fixes, 2] - run.pose[fixes, 2])])
                parts.append((error / problem.spread["pose"]).ravel())
    return np.concatenate(parts) if parts else np.zeros(0)


def RelativeError(problem, effects, values, selection) -> float:
    r = _Residual(problem, effects, values, selection)
    return float(np.sqrt(np.mean(r ** 2))) if len(r) else float("nan")


def _Pack(effects, values):
    return np.array([v[p.name] for e, v in zip(effects, values) for p in e.parameters])


def _Unpack(effects, theta):
    out, i = [], 0
    for e in effects:
        out.append({p.name: float(theta[i + k]) for k, p in enumerate(e.parameters)})
        i += len(e.parameters)
    return out


def _Bounds(effects):
    lower = [p.lower for e in effects for p in e.parameters]
    upper = [p.upper for e in effects for p in e.parameters]
    return np.array(lower), np.array(upper)


def Fit(problem, effects, selection, starts=None, previous=()) -> list[dict]:
    """Bounded least squares of all the structure's parameters on `selection`,
    from every start (default: the effects already fitted at their `previous`
    values, the others at their `Start`, the newest also from each of its
    `Starts`); the best wins."""
    if not effects:
        return []
    if starts is None:
        base = [*previous, *(e.Start(problem) for e in effects[len(previous):])]
        starts = [[*base[:-1], base[-1] | extra]
                  for extra in effects[-1].Starts(problem)]
    lower, upper = _Bounds(effects)
    best, best_cost = None, np.inf
    for start in starts:
        x0 = np.clip(_Pack(effects, start), lower, upper)
        result = least_squares(
            lambda x: _Residual(problem, effects, _Unpack(effects, x), selection),
            x0, bounds=(lower, upper), x_scale="jac", max_nfev=200)
        if result.cost < best_cost:
            best, best_cost = result.x, result.cost
    return _Unpack(effects, best)


def _Split(problem, settings):
    """(fit, held-out) selections: the last runs held out when the pose is only
    fixed at instants, else the tail of the last run."""
    runs = problem.runs
    if problem.has_pose:
        held = max(1, int(round(settings.heldout_fraction * len(runs))))
        if len(runs) - held < settings.folds:
            raise LogError(f"{len(runs)} run(s): the pose is fixed only at some "
                           f"instants, so runs are held out and folded whole; "
                           f"{settings.folds} folds and {held} held out need at "
                           f"least {settings.folds + held}")
        fit = [np.full(len(r.t), i < len(runs) - held) for i, r in enumerate(runs)]
        return Selection(fit), Selection([~m for m in fit])
    fit, heldout = [], []
    for i, run in enumerate(runs):
        last = i == len(runs) - 1
        split = run.t[-1] * (1 - settings.heldout_fraction) if last else np.inf
        fit.append(run.t < split)
        heldout.append(run.t >= split)
    if sum(m.sum() for m in heldout) < 20 or sum(m.sum() for m in fit) < 20 * settings.folds:
        raise LogError(f"{runs[-1].name}: too short for a held-out tail of "
                       f"{settings.heldout_fraction:.0%} and {settings.folds} folds")
    return Selection(fit), Selection(heldout)


def _Folds(problem, fit: Selection, count):
    """(train, test) selections: whole runs (pose fixes), else contiguous blocks
    of the fitted rows."""
    if problem.has_pose:
        runs = [i for i, m in enumerate(fit.masks) if m.any()]
        groups = np.array_split(np.array(runs), count)
        out = []
        for group in groups:
            test = [m & (i in group) for i, m in enumerate(fit.masks)]
            train = [m & (i not in group) for i, m in enumerate(fit.masks)]
            out.append((Selection(train), Selection(test)))
        return out
    rows = [(i, k) for i, m in enumerate(fit.masks) for k in np.flatnonzero(m)]
    blocks = np.array_split(np.arange(len(rows)), count)
    out = []
    for block in blocks:
        test = [np.zeros_like(m) for m in fit.masks]
        for j in block:
            i, k = rows[j]
            test[i][k] = True
        out.append((Selection([m & ~s for m, s in zip(fit.masks, test)]),
                    Selection(test)))
    return out


def CrossValidatedError(problem, effects, values, fit, folds) -> float:
    """RMS over the folds of the error on each fold, fitted on the others
    (from `values`, the fit on all of them)."""
    errors = []
    for train, test in folds:
        fold_values = Fit(problem, effects, train, starts=[values]) if effects else []
        r = _Residual(problem, effects, fold_values, test)
        errors.append(np.mean(r ** 2))
    return float(np.sqrt(np.mean(errors)))


class DiffDriveResult(NamedTuple):
    report: dict
    problem: DiffDriveProblem
    effects: list
    values: list
    fit: Selection
    heldout: Selection

    def Format(self) -> str:
        """The summary `drakeloop gap` prints (`summary.FormatSummary`)."""
        return FormatSummary(self.report)


class DiffDriveSelection:
    """The base's fitted rows as a `selection.GapProblem`: the mobile effects
    only, folds of whole runs (pose fixes) or of contiguous rows."""

    def __init__(self, problem: DiffDriveProblem, fit: Selection, settings):
        self.problem, self.fit = problem, fit
        self.folds = _Folds(problem, fit, settings.folds)

    def Candidates(self, library):
        return [cls(target) for cls in library.values()
                if issubclass(cls, MobileEffect) for target in cls.Targets(self.problem)]

    def Nominal(self):
        return Scored([], [], CrossValidatedError(self.problem, [], [], self.fit,
                                                  self.folds))

    def FitCandidate(self, current, candidate, start):
        effects = [*current.effects, candidate]
        values = Fit(self.problem, effects, self.fit, previous=current.values)
        return Scored(effects, values, CrossValidatedError(
            self.problem, effects, values, self.fit, self.folds))

    def Refit(self, chosen):
        return chosen


def _PoseErrors(problem, effects, values, selection):
    """Mean final-position (m) and final-yaw (rad) error over the selected runs'
    last fixes (pose channel only)."""
    position, yaw = [], []
    for run, mask in zip(problem.runs, selection.masks):
        if not mask.any():
            continue
        pose = IntegratePose(run, *ModelTwist(problem, effects, values, run))
        last = run.fixes[-1]
        position.append(np.linalg.norm(pose[last, :2] - run.pose[last, :2]))
        yaw.append(abs(_Wrap(pose[last, 2] - run.pose[last, 2])))
    return dict(position=float(np.mean(position)), yaw=float(np.mean(yaw)),
                runs=len(position))


def RunDiffDriveGap(scenario, logs, settings: GapSettings = GapSettings(), *,
                    progress=None) -> DiffDriveResult:
    problem = DiffDriveProblem(scenario, logs)
    fit, heldout = _Split(problem, settings)
    selection = SelectEffects(DiffDriveSelection(problem, fit, settings), settings,
                              progress=progress)
    effects, values = selection.structure.effects, selection.structure.values
    table, nominal, cv = selection.table, selection.nominal_cv, \
        selection.structure.cv_error
    error = dict(before=RelativeError(problem, [], [], fit),
                 after=RelativeError(problem, effects, values, fit),
                 heldout_before=RelativeError(problem, [], [], heldout),
                 heldout_after=RelativeError(problem, effects, values, heldout))
    channels = [c for c, on in (("twist", problem.has_twist),
                                ("drive", problem.has_drive),
                                ("pose", problem.has_pose)) if on]
    report = dict(
        mode="diff_drive", scenario=scenario.name,
        logs=[r.name for r in problem.runs], channels=channels,
        result=NO_EFFECT if not effects else ", ".join(e.key for e in effects),
        effects=EffectsReport(problem, effects, values, selection.improvements),
        candidates=table, relative_error=error,
        cross_validated_error=dict(before=nominal, after=cv),
        reference_speed=problem.reference_speed,
        repaired_spikes=[dict(log=r.name, times=list(r.repaired))
                         for r in problem.runs if r.repaired])
    if problem.has_pose:
        report["final_pose_error"] = dict(
            fitted=dict(before=_PoseErrors(problem, [], [], fit),
                        after=_PoseErrors(problem, effects, values, fit)),
            heldout=dict(before=_PoseErrors(problem, [], [], heldout),
                         after=_PoseErrors(problem, effects, values, heldout)))
    return DiffDriveResult(report, problem, effects, values, fit, heldout)
