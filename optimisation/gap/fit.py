"""Fitting effect structures to an inverse problem, and choosing one.

For a structure (a list of effects) with its nonlinear parameters θ fixed, the
effort is linear in the remaining parameters β:

    C_θ(τ_measured) − τ_model(M_θ(motion)) = Φ_θ(motion) β + residual

(C: the command-stage effects applied to the measured command, M: the
motion-stage effects, Φ: the load-stage columns), so β comes from bounded linear
least squares (scipy `lsq_linear`; under linear matrix inequalities, such as a
body's pseudo-inertia, Drake's Clarabel) and θ from a coarse grid, then bounded
nonlinear least squares (scipy `least_squares`) over that projected residual.
Each joint's residual is divided by its measured effort's spread.

The structure is chosen by greedy forward selection on the held-out error of
contiguous time blocks (never random samples: neighbouring samples leak).
"""

import hashlib
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.optimize import least_squares, lsq_linear

from drakeloop.diagrams.effects_overlay import EffectConfig
from drakeloop.effects import Effect

PROFILE = 8  # points a one-parameter grid's best is refined with, between its neighbours


@dataclass
class StructureFit:
    """Effects with fitted values (and standard deviations) and their scores."""

    effects: list[Effect]
    values: list[dict[str, float]]
    std: list[dict[str, float]] = field(default_factory=list)
    cv_error: float = float("nan")
    # Squared held-out residual per fold (what the selection's significance and
    # ambiguity tests compare, fold by fold).
    fold_sse: tuple = ()
    # The same per compared signal: per fold, a tuple of each signal's squared
    # held-out residual; and each signal's own cross-validated relative error.
    signal_sse: tuple = ()
    signal_cv: tuple = ()
    # Relative cut of the cross-validated error when each effect was added.
    improvements: list[float] = field(default_factory=list)

    @property
    def keys(self) -> list[str]:
        return [e.key for e in self.effects]

    @property
    def num_parameters(self) -> int:
        return sum(len(e.parameters) for e in self.effects)


def Overlay(structure) -> list[EffectConfig]:
    """The structure's effects and fitted values as overlay entries."""
    return [EffectConfig(e.name, e.target, {k: float(v) for k, v in values.items()})
            for e, values in zip(structure.effects, structure.values)]


def _Apply(problem, effects, values, rows):
    """(target (R, m), columns (R, m, k), measured (R, m)) over the compared
    joints, scaled by spread; `values` must hold every nonlinear parameter.
    The problem's `known` effects (the scenario's own, with their values) are
    part of the model: they act at their stages like the fitted ones, their
    loads subtracted from the target, their values never fitted."""
    known = list(getattr(problem, "known", ()))
    staged = known + list(zip(effects, values))
    motion = problem.motion
    moved = False
    for effect, v in staged:
        if effect.stage == "motion":
            motion = effect.Motion(problem, v, motion)
            moved = True
    sub = motion.At(rows)
    model = problem.BaseEffort(rows) if not moved else problem.model.Effort(sub)
    measured = problem.effort
    commands = [(e, v) for e, v in staged if e.stage == "command"]
    if commands:
        changed = sorted({j for e, _ in commands for j in e.JointIndices(problem)})
        # Effects on the held command (a clip) act before the alignment, those on
        # the effort's time course (a delay, a lag) after it.
        commanded = problem.raw_effort
        for effect, v in commands:
            if effect.acts_on == "held":
                commanded = effect.Command(problem, v, commanded)
        commanded = problem.Align(commanded, changed)
        for effect, v in commands:
            if effect.acts_on == "aligned":
                commanded = effect.Command(problem, v, commanded)
        measured_rows = measured[rows].copy()
        measured_rows[:, changed] = problem.Smooth(commanded[:, changed])[rows]
    else:
        measured_rows = measured[rows]

    def Columns(effect, v):
        if effect.filtered_columns:
            # Parallel filtering: a nonlinear function of the velocity (dry
            # friction's sign, a Stribeck peak a few samples wide) is low-passed
            # like the measured effort it is compared with, so it is computed at
            # every sample, filtered, then sampled at the rows.
            return problem.SmoothedColumn(effect, v, motion, rows, moved)
        return effect.Columns(problem, v, sub)

    for effect, v in known:
        if effect.linear_names:
            beta = np.array([v[n] for n in effect.linear_names])
            model = model + Columns(effect, v) @ beta
    columns = [Columns(effect, v) for effect, v in zip(effects, values)
               if effect.linear_names]
    c = problem.compared
    scale = problem.spread[c]
    target = (measured_rows[:, c] - model[:, c]) / scale
    if columns:
        phi = np.concatenate(columns, axis=2)[:, c, :] / scale[None, :, None]
    else:
        phi = np.zeros((len(rows), len(c), 0))
    return target, phi, problem.effort[rows][:, c] / scale


class LinearTerms(NamedTuple):
    """What bounds and pulls the linear parameters β of a structure, in order:
    bounds, `ridge` (a pull towards 0 relative to each column's norm), `pull`
    (σ per parameter: a pull towards 0 of (β/σ)² per residual entry; inf: none)
    and `cones` ((F0, {index: F}): F0 + Σ β_index·F ⪰ 0, linear matrix
    inequalities such as a body's pseudo-inertia)."""

    lower: np.ndarray
    upper: np.ndarray
    ridge: np.ndarray
    pull: np.ndarray
    cones: tuple


def _LinearBounds(problem, effects) -> LinearTerms:
    """The `LinearTerms` of the structure's linear parameters."""
    lower, upper, ridge, pull, cones = [], [], [], [], []
    for effect in effects:
        bounds = effect.Bounds(problem)
        weights = effect.Ridge()
        sigmas = effect.Pull(problem)
        first = len(lower)
        for name in effect.linear_names:
            lower.append(bounds[name][0])
            upper.append(bounds[name][1])
            ridge.append(weights.get(name, 0.0))
            pull.append(sigmas.get(name, np.inf))
        for offset, terms in effect.Cones(problem):
            cones.append((offset, {first + k: F for k, F in terms.items()}))
    return LinearTerms(np.array(lower), np.array(upper), np.array(ridge),
                       np.array(pull), tuple(cones))


def _SolveLinear(target, phi, terms: LinearTerms):
    """Bounded least squares; a parameter with a `ridge` weight r is pulled
    towards 0 by an extra row √r·‖its column‖·β = 0 (a direction the data barely
    sees stays where the model had it), one with a `pull` σ by √(entries)·β/σ = 0.
    With `cones`, the same least squares under them, solved by Drake's Clarabel
    (a semidefinite program: scipy has no conic solver)."""
    if phi.shape[2] == 0:
        return np.zeros(0)
    A = phi.reshape(-1, phi.shape[2])
    b = target.ravel()
    seen = np.maximum(np.linalg.norm(A, axis=0), 1e-12)
    # the pulls' rows, each on one parameter: their squares on the Gram's diagonal
    pulls = np.where(terms.ridge > 0, terms.ridge * seen ** 2, 0.0) + np.where(
        np.isfinite(terms.pull), len(b) / terms.pull ** 2, 0.0)
    # each column scaled to norm 1 with its pull (a column the data does not see
    # is scaled by the pull that holds it)
    norms = np.maximum(np.sqrt(seen ** 2 + pulls), 1e-12)
    if terms.cones:
        return _SolveConic(A, b, pulls, terms, norms) / norms
    pulled = np.flatnonzero(pulls > 0)
    rows = np.zeros((len(pulled), A.shape[1]))
    rows[np.arange(len(pulled)), pulled] = np.sqrt(pulls[pulled])
    A = np.vstack([A, rows]) / norms
    b = np.concatenate([b, np.zeros(len(pulled))])
    result = lsq_linear(A, b, bounds=(terms.lower * norms, terms.upper * norms),
                        method="bvls" if A.shape[1] <= 30 else "trf")
    return result.x / norms


_CONE_GRAMS = {}  # hash of a block of columns → its Gram (the last few kept)


def _SolveConic(A, b, pulls, terms: LinearTerms, norms) -> np.ndarray:
    """min ‖A·x/norms − b‖² + Σ pulls·(x/norms)² within the bounds (× `norms`)
    and the cones (on x/`norms`), as a quadratic in the k × k Gram, whatever the
    rows. The Gram of the cones' columns (an arm's mass model: 70 of them, the
    same in every fit of a selection round) is kept between calls."""
    from pydrake.solvers import ClarabelSolver, MathematicalProgram
    coned = sorted({i for _, parts in terms.cones for i in parts})
    rest = [i for i in range(A.shape[1]) if i not in set(coned)]
    block = np.ascontiguousarray(A[:, coned])
    key = hashlib.blake2b(block.tobytes(), digest_size=16).digest() + bytes(
        str(block.shape), "ascii")
    if key not in _CONE_GRAMS:
        if len(_CONE_GRAMS) >= 8:
            _CONE_GRAMS.pop(next(iter(_CONE_GRAMS)))
        _CONE_GRAMS[key] = block.T @ block
    gram = np.empty((A.shape[1], A.shape[1]))
    gram[np.ix_(coned, coned)] = _CONE_GRAMS[key]
    others = A[:, rest]
    gram[np.ix_(coned, rest)] = block.T @ others
    gram[np.ix_(rest, coned)] = gram[np.ix_(coned, rest)].T
    gram[np.ix_(rest, rest)] = others.T @ others
    gram[np.diag_indices_from(gram)] += pulls
    gram /= np.outer(norms, norms)
    prog = MathematicalProgram()
    x = prog.NewContinuousVariables(A.shape[1], "x")
    prog.AddQuadraticCost(2.0 * gram, -2.0 * (A.T @ b) / norms, x, is_convex=True)
    lower, upper = terms.lower * norms, terms.upper * norms
    bounded = np.flatnonzero(np.isfinite(lower) | np.isfinite(upper))
    if len(bounded):
        prog.AddBoundingBoxConstraint(lower[bounded], upper[bounded], x[bounded])
    for offset, parts in terms.cones:
        size = max(float(np.max(np.abs(offset))), 1e-12)  # each cone of order 1
        indices = sorted(parts)
        prog.AddLinearMatrixInequalityConstraint(
            [offset / size] + [parts[i] / (size * norms[i]) for i in indices],
            x[indices])
    result = ClarabelSolver().Solve(prog)
    if not result.is_success():
        raise ValueError(f"the conic least squares failed: "
                         f"{result.get_solution_result()}")
    return result.GetSolution(x)


def _Residual(target, phi, beta):
    return target - (phi @ beta if phi.shape[2] else 0.0)


def NonlinearValues(effects, values):
    """Per-effect dicts of nonlinear values only."""
    return [{n: v[n] for n in e.nonlinear_names} for e, v in zip(effects, values)]


def _WithLinear(problem, effects, nonlinear, beta):
    out, i = [], 0
    for effect, v in zip(effects, nonlinear):
        full = dict(v)
        for name in effect.linear_names:
            full[name] = float(beta[i])
            i += 1
        out.append(full)
    return out


def ProjectedFit(problem, effects, nonlinear, rows):
    """β for fixed θ on `rows`; returns (values with β, scaled residual)."""
    target, phi, _ = _Apply(problem, effects, nonlinear, rows)
    beta = _SolveLinear(target, phi, _LinearBounds(problem, effects))
    return _WithLinear(problem, effects, nonlinear, beta), _Residual(target, phi, beta)


def PredictionResidual(problem, effects, values, rows):
    """Scaled residual and scaled measured effort with every value given (no fit)."""
    target, phi, measured = _Apply(problem, effects,
                                   NonlinearValues(effects, values), rows)
    beta = np.array([v[n] for e, v in zip(effects, values) for n in e.linear_names])
    return _Residual(target, phi, beta), measured


def RelativeError(problem, effects, values, rows) -> float:
    """‖measured − model‖ / ‖measured‖ over the compared joints, each scaled by its
    spread."""
    residual, measured = PredictionResidual(problem, effects, values, rows)
    return float(np.linalg.norm(residual) / max(np.linalg.norm(measured), 1e-300))


def PerSignalError(problem, effects, values, rows) -> dict[str, float]:
    """Per compared joint `<joint>/effort`: RMS of measured − model over RMS of
    measured on `rows` (each joint's own scale cancels)."""
    residual, measured = PredictionResidual(problem, effects, values, rows)
    return {f"{problem.joints[j]}/effort": float(
        np.linalg.norm(residual[:, i]) / max(np.linalg.norm(measured[:, i]), 1e-300))
        for i, j in enumerate(problem.compared)}


def _Unpack(nonlinear, pairs, theta):
    """`nonlinear` with θ's entries at `pairs` ((effect index, name) each)."""
    out = [dict(v) for v in nonlinear]
    for (i, name), x in zip(pairs, theta):
        out[i][name] = float(x)
    return out


def OptimiseNonlinear(problem, effects, nonlinear, rows, which, *, grid_rows=None,
                      max_nfev=30, start=None):
    """θ of the effects `which` (indices), the others fixed: grid on `grid_rows`
    (the candidate's own grid, and `start` beside it, when `which` is one
    effect; a one-parameter grid's best point refined by PROFILE more between
    its neighbours), then bounded least squares on `rows` from the best point."""
    which = [i for i in which if effects[i].nonlinear_names]
    if not which:
        return nonlinear, None
    if len(which) == 1:
        i = which[0]

        def Cost(point):
            trial = [dict(v) for v in nonlinear]
            trial[i] = point
            _, r = ProjectedFit(problem, effects, trial,
                                rows if grid_rows is None else grid_rows)
            return float(np.sum(r ** 2)), trial

        grid = ([dict(start)] if start else []) + effects[i].Grid(problem)
        scored = [Cost(point) for point in grid]
        best = int(np.argmin([c for c, _ in scored]))
        if len(effects[i].nonlinear_names) == 1 and len(grid) > 2:
            # Profile a single parameter between the best point's neighbours:
            # its cost may have plateaus and cliffs (a backlash's contact events
            # move by whole samples) that a local search from a coarse grid
            # point cannot cross.
            (name,) = effects[i].nonlinear_names
            values = sorted(point[name] for point in grid)
            k = values.index(grid[best][name])
            lo, hi = values[max(k - 1, 0)], values[min(k + 1, len(values) - 1)]
            log = next(p.log_scale for p in effects[i].parameters if p.name == name)
            between = (np.geomspace(lo, hi, PROFILE + 2) if log and lo > 0
                       else np.linspace(lo, hi, PROFILE + 2))[1:-1]
            scored += [Cost({name: float(x)}) for x in between]
        nonlinear = min(scored, key=lambda s: s[0])[1]
    return RefitNonlinear(problem, effects, nonlinear, rows, [
        (i, name) for i in which for name in effects[i].nonlinear_names], max_nfev)


def RefitNonlinear(problem, effects, nonlinear, rows, pairs, max_nfev=30):
    """Bounded least squares on `rows` over the nonlinear parameters at `pairs`
    ((effect index, name) each), from their values in `nonlinear`, every other
    one held and the linear ones projected; returns (θ, (result, scale, pairs))."""
    bounds = [effects[i].Bounds(problem)[name] for i, name in pairs]
    lower, upper = np.array(bounds, float).reshape(-1, 2).T
    theta0 = np.clip([nonlinear[i][name] for i, name in pairs], lower, upper)
    scale = np.maximum(upper - lower, 1e-12)

    def F(x):
        trial = _Unpack(nonlinear, pairs, lower + x * scale)
        return ProjectedFit(problem, effects, trial, rows)[1].ravel()

    x0 = (theta0 - lower) / scale
    result = least_squares(F, x0, bounds=(0.0, 1.0), diff_step=1e-3,
                           max_nfev=max_nfev, x_scale=1.0)
    theta = lower + result.x * scale
    return _Unpack(nonlinear, pairs, theta), (result, scale, pairs)


def _Std(problem, effects, values, rows, nonlinear_result):
    """Standard deviations: linear from (ΦᵀΦ)⁻¹σ², nonlinear from the Jacobian,
    σ² inflated by the residual's correlation: it is low-passed at the cutoff, so
    rows closer than 1/(2·cutoff) are not independent."""
    target, phi, _ = _Apply(problem, effects, NonlinearValues(effects, values),
                            rows)
    beta = np.array([v[n] for e, v in zip(effects, values) for n in e.linear_names])
    r = _Residual(target, phi, beta).ravel()
    dof = max(len(r) - len(beta), 1)
    spacing = float(np.median(np.diff(problem.t[rows]))) if len(rows) > 1 else 1.0
    correlated = max(1.0, 1.0 / (2.0 * problem.cutoff * spacing))
    sigma2 = float(r @ r) / dof * correlated
    std = [dict.fromkeys([p.name for p in e.parameters], np.nan) for e in effects]
    if len(beta):
        A = phi.reshape(-1, phi.shape[2])
        cov = sigma2 * np.linalg.pinv(A.T @ A)
        k = 0
        for i, effect in enumerate(effects):
            for name in effect.linear_names:
                std[i][name] = float(np.sqrt(max(cov[k, k], 0.0)))
                k += 1
    if nonlinear_result is not None:
        result, scale, pairs = nonlinear_result
        J = result.jac / scale[None, :]  # dr/dθ; x = (θ − lower) / scale
        cov = sigma2 * np.linalg.pinv(J.T @ J)
        for k, (i, name) in enumerate(pairs):
            std[i][name] = float(np.sqrt(max(cov[k, k], 0.0)))
    return std


def Folds(count: int, size: int, guard: int) -> list[tuple]:
    """Contiguous blocks of `size` rows as (train, test) positions; `guard` rows
    either side of each test block are left out of its training set."""
    blocks = np.array_split(np.arange(size), count)
    folds = []
    for block in blocks:
        keep = np.ones(size, bool)
        keep[max(block[0] - guard, 0):block[-1] + guard + 1] = False
        folds.append((np.flatnonzero(keep), block))
    return folds


class CrossValidation(NamedTuple):
    error: float  # held-out relative error over the folds, all compared signals
    fold_sse: tuple  # squared held-out residual per fold
    signal_sse: tuple  # per fold, each compared signal's squared residual
    signal_error: tuple  # each compared signal's held-out relative error


def CrossValidated(problem, effects, nonlinear, rows, folds) -> CrossValidation:
    """The held-out errors over the folds; `folds` are positions into `rows`, θ
    fixed, β refitted per fold."""
    per_fold, den = [], 0.0
    terms = _LinearBounds(problem, effects)
    target, phi, measured = _Apply(problem, effects, nonlinear, rows)
    for train, test in folds:
        beta = _SolveLinear(target[train], phi[train], terms)
        r = _Residual(target[test], phi[test], beta)
        per_fold.append(np.sum(r ** 2, axis=0))
        den = den + np.sum(measured[test] ** 2, axis=0)
    total = np.sum(per_fold, axis=0)
    return CrossValidation(
        float(np.sqrt(total.sum() / max(np.sum(den), 1e-300))),
        tuple(float(x.sum()) for x in per_fold),
        tuple(tuple(float(v) for v in x) for x in per_fold),
        tuple(float(v) for v in np.sqrt(total / np.maximum(den, 1e-300))))


def CrossValidatedError(problem, effects, nonlinear, rows, folds) -> float:
    """The held-out relative error of `CrossValidated`."""
    return CrossValidated(problem, effects, nonlinear, rows, folds).error


def Contribution(problem, effects, values, rows, index) -> np.ndarray:
    """(m,) RMS over `rows` of the effort effect `index` adds to the structure's
    prediction, per compared joint, in units of each joint's spread."""
    with_it, _ = PredictionResidual(problem, effects, values, rows)
    others = [i for i in range(len(effects)) if i != index]
    without, _ = PredictionResidual(problem, [effects[i] for i in others],
                                    [values[i] for i in others], rows)
    return np.sqrt(np.mean((with_it - without) ** 2, axis=0))


def PredictionGap(problem, a, b, rows) -> np.ndarray:
    """(m,) RMS over `rows` of the difference between the efforts two fitted
    structures predict, per compared joint, in units of each joint's spread."""
    ra, _ = PredictionResidual(problem, a.effects, a.values, rows)
    rb, _ = PredictionResidual(problem, b.effects, b.values, rows)
    return np.sqrt(np.mean((ra - rb) ** 2, axis=0))


def FitStructure(problem, effects, nonlinear, rows, folds, *, new=None,
                 grid_rows=None, start=None) -> StructureFit:
    """Fits θ (of the effect at index `new` only, or of all when None), then β,
    scores by cross-validation, and returns the fit on all `rows`. `start`: θ of
    the new effect to try beside its grid (a warm start)."""
    nonlinear = [({n: v[n] for n in e.nonlinear_names} if v else {})
                 for e, v in zip(effects, nonlinear)]
    which = [new] if new is not None else list(range(len(effects)))
    for i in which:
        if not nonlinear[i] and effects[i].nonlinear_names:
            nonlinear[i] = effects[i].Grid(problem)[0]
    # A warm start (the candidate's θ of the round before) is scored beside the
    # grid, not instead of it: with another effect named since, the best θ may
    # lie in another basin (a friction's smoothing, once a payload is named).
    nonlinear, result = OptimiseNonlinear(
        problem, effects, nonlinear, rows, which, grid_rows=grid_rows,
        start=start if new is not None else None, max_nfev=30 if not start else 10)
    values, _ = ProjectedFit(problem, effects, nonlinear, rows)
    std = _Std(problem, effects, values, rows, result)
    cv = CrossValidated(problem, effects, nonlinear, rows, folds)
    return StructureFit(list(effects), values, std, cv.error, cv.fold_sse,
                        cv.signal_sse, cv.signal_error)


def CandidateEffects(problem, library) -> list[Effect]:
    """Every effect of `library` on every target it can take in `problem`."""
    out = []
    for cls in library.values():
        for target in cls.Targets(problem):
            out.append(cls(target))
    return out
