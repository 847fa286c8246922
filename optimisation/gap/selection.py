"""The one forward selection of the gap workflow, for every kind of problem.

A problem (`GapProblem`: the joint-space inverse problem of `workflow`, the
wheeled base of `diff_drive`) says which candidate effects it can take and how
one structure is fitted and scored by cross-validation on its fitted rows; the
selection here adds, round by round, the candidate that cuts that error most,
with one tie-break rule (`_Preferred`) and one stopping rule (enough of a cut,
significant over the folds, of an effect the log can resolve), and reports the
rounds it could not decide (`ambiguous`). Candidate fits of a round run in
parallel on `settings.workers` processes (`optimisation.executor`).
"""

from typing import NamedTuple, Protocol

import numpy as np

from drakeloop.effects import EFFECTS, Effect
from drakeloop.optimisation.executor import MakeExecutor

SIGNIFICANCE = 2.0  # standard errors of the fold-by-fold difference
RIVAL_SHARE = 0.8  # of the chosen effect's cut a rival explanation must make
# An effect `indistinguishable_from` the best is its twin on this log where it
# makes this share of the best's cut (its remainder the fits' own: on the
# two-link arm with a drive gain of 1.12, 99.99 %; with a known mass added,
# where the two differ, 75 %).
TWIN_SHARE = 0.99


class Scored(NamedTuple):
    """A structure's effects, fitted values and cross-validated error (and the
    squared held-out residual per fold, where the problem gives it; and both per
    compared signal, where it has several)."""

    effects: list
    values: list
    cv_error: float
    fold_sse: tuple = ()
    signal_sse: tuple = ()  # per fold, per signal
    signal_cv: tuple = ()  # per signal


class GapProblem(Protocol):
    """What the selection needs of a problem (its data, its fitted rows and its
    folds are the problem's own)."""

    def Candidates(self, library: dict[str, type[Effect]]) -> list[Effect]:
        """Every effect of `library` on every target it can take here."""

    def Nominal(self) -> Scored:
        """The model without effects, scored."""

    def FitCandidate(self, current: Scored, candidate: Effect, start) -> Scored:
        """`current` plus `candidate`, fitted and scored; `start`: the
        candidate's nonlinear values from the previous round (or None)."""

    def Refit(self, chosen: Scored) -> Scored:
        """The chosen structure as the next round starts from it."""

    # Optional: a problem without them names what cuts the error enough.
    def Unresolved(self, fitted: Scored) -> str | None:
        """Why the last effect of `fitted` cannot be named from this log."""

    def PredictionGap(self, a: Scored, b: Scored) -> float:
        """How far apart two fits' predictions are, in noise floors."""


class SelectionResult(NamedTuple):
    structure: Scored  # the problem's own fit of the chosen effects
    table: list[dict]  # one row per candidate and round
    nominal_cv: float
    improvements: list[float]  # relative cut of the error as each was added
    # Per round where the chosen effect had rivals the log cannot tell from it:
    # dict(round, chosen, alternatives), each effect as dict(name, target,
    # parameters, cv_error).
    ambiguous: list[dict] = []
    stopped: str = ""  # why the selection stopped


def _FoldSse(s: Scored, signal: int | None):
    if signal is None:
        return s.fold_sse
    return tuple(fold[signal] for fold in s.signal_sse)


def _FoldDifference(a: Scored, b: Scored, signal: int | None = None):
    """(mean, standard error) over the folds of a's squared held-out residual
    less b's (all signals, or the one `signal`), relative to b's total; None
    where the folds are not given."""
    sa, sb = _FoldSse(a, signal), _FoldSse(b, signal)
    if not sa or not sb:
        return None
    d = np.subtract(sa, sb) / max(sum(sb), 1e-300)
    return float(np.mean(d)), float(np.std(d, ddof=1) / np.sqrt(len(d)))


def Significant(worse: Scored, better: Scored, signal: int | None = None) -> bool:
    """Whether `better` beats `worse` on the folds (all signals, or the one
    `signal`) by more than `SIGNIFICANCE` standard errors of the fold-by-fold
    difference (true where folds are not given)."""
    difference = _FoldDifference(worse, better, signal)
    if difference is None:
        return True
    mean, se = difference
    return mean > SIGNIFICANCE * se


def _Cuts(current: Scored, result: Scored, settings) -> list[int | None]:
    """Where `result` cuts `current`'s cross-validated error enough: None for the
    error over all signals, an index for one signal's own (an effect on one
    joint of a seven-joint arm is judged on that joint as well as on the whole,
    where it is diluted seven times); each by `settings.min_improvement`
    (relative) and `settings.min_absolute`."""
    pairs = [(None, current.cv_error, result.cv_error)]
    if len(current.signal_cv) > 1 and len(result.signal_cv) == len(current.signal_cv):
        pairs += list(zip(range(len(current.signal_cv)), current.signal_cv,
                          result.signal_cv))
    return [where for where, before, after in pairs
            if before - after >= settings.min_absolute
            and (before - after) >= settings.min_improvement * before]


def Tied(result: Scored, best: Scored, settings) -> bool:
    """Whether the folds cannot tell `result` from `best` (the lowest error):
    its fold-by-fold excess is within `SIGNIFICANCE` standard errors. Where the
    folds are not given, within `settings.min_absolute`."""
    difference = _FoldDifference(result, best)
    if difference is None:
        return result.cv_error - best.cv_error < settings.min_absolute
    mean, se = difference
    return mean <= SIGNIFICANCE * se


_STATE = {}  # per worker process: the problem


def _SetProblem(problem):
    _STATE["problem"] = problem


def _FitCandidate(item):
    current, candidate, start = item
    try:
        return _STATE["problem"].FitCandidate(current, candidate, start)
    except (np.linalg.LinAlgError, ValueError) as e:
        return str(e)


def _Count(effect) -> int:
    """Parameters counted by the tie-break: not those with a default (a dry
    friction's smoothing: the shape of its law at a reversal, not its size)."""
    return sum(p.default is None for p in effect.parameters)


def _Twin(best_effect, effect, current, best, result) -> bool:
    """Whether `effect` (fit `result`) is `best_effect`'s twin on this log: an
    effect it is `indistinguishable_from` that makes `TWIN_SHARE` of its cut of
    `current`'s error."""
    return (effect.name in best_effect.indistinguishable_from
            and current.cv_error - result.cv_error
            >= TWIN_SHARE * (current.cv_error - best.cv_error))


def _Preferred(scored, settings, current):
    """Of the fits tied with the lowest error, the one with the fewest
    parameters, then the one first in the library, then the lowest error. Tied:
    within `settings.tie` (relative), or, for a fit with fewer parameters than
    the lowest error's, where the folds cannot tell it from that one (`Tied`): a
    richer law is not preferred for a cut the log's own spread does not show;
    and its twin (`_Twin`: what separates their fits is the fit's, not the
    machine's)."""
    order = {name: i for i, name in enumerate(EFFECTS)}
    best, best_effect = min(scored, key=lambda rc: rc[0].cv_error)
    close = [(r, c) for r, c in scored
             if r.cv_error <= best.cv_error * (1 + settings.tie)
             or (_Count(c) < _Count(best_effect) and Tied(r, best, settings))
             or _Twin(best_effect, c, current, best, r)]
    close.sort(key=lambda rc: (_Count(rc[1]), order[rc[1].name], rc[0].cv_error))
    return close[0]


def SelectEffects(problem: GapProblem, settings, *, progress=None) -> SelectionResult:
    """Greedy forward selection over `settings.library` (all when empty) for at
    most `settings.max_effects` rounds; a round's best is kept if it cuts the
    cross-validated error (over all signals, or one signal's own: `_Cuts`) by
    `settings.min_improvement` (relative) and `settings.min_absolute`,
    significantly over the folds (`Significant`), and the log can resolve it
    (`GapProblem.Unresolved`): the preferred of those that do; rivals it cannot
    be told from are recorded as `ambiguous` (`_Rivals`). A candidate that sets
    the inertia of a body a named effect sets already (`Effect.InertiaBodies`:
    a `gravity_error` on a body of a named `mass_model_error`) is not tried."""
    library = {k: v for k, v in EFFECTS.items()
               if not settings.library or k in settings.library}
    candidates = problem.Candidates(library)
    current = problem.Nominal()
    nominal_cv = current.cv_error
    table, warm, improvements, done = [], {}, [], 0
    ambiguous, stopped = [], "the most effects allowed are named"
    executor = MakeExecutor(settings.workers, initializer=_SetProblem,
                            initargs=(problem,))
    try:
        for round_index in range(settings.max_effects):
            chosen = {e.key for e in current.effects}
            held = {b for e in current.effects for b in e.InertiaBodies()}
            remaining = [c for c in candidates if c.key not in chosen
                         and not held.intersection(c.InertiaBodies())]
            if not remaining:
                stopped = "every candidate is named or sets a named one's body"
                break
            base = done

            def Report(count, base=base, round_index=round_index):
                if progress is not None:
                    progress(base + count, len(candidates) * (round_index + 1),
                             f"round {round_index + 1}")

            fits = executor.map(_FitCandidate, [
                (current, c, warm.get(c.key)) for c in remaining], progress=Report)
            done += len(remaining)
            scored = []
            for candidate, result in zip(remaining, fits):
                row = dict(round=round_index + 1, name=candidate.name,
                           target=candidate.target)
                if isinstance(result, str):
                    table.append(row | dict(score=None, improvement=None,
                                            error=result))
                    continue
                table.append(row | dict(
                    score=result.cv_error,
                    improvement=(current.cv_error - result.cv_error) / current.cv_error,
                    parameters=result.values[-1]))
                scored.append((result, candidate))
                warm[candidate.key] = {n: result.values[-1][n]
                                       for n in candidate.nonlinear_names}
            scored = [(r, c) for r, c in scored if _Cuts(current, r, settings)]
            if not scored:
                stopped = "no candidate cuts the held-out error enough"
                break
            significant = [(r, c) for r, c in scored if any(
                Significant(current, r, where)
                for where in _Cuts(current, r, settings))]
            if not significant:
                best_effect = _Preferred(scored, settings, current)[1]
                stopped = (f"{best_effect.key} cuts the held-out error, but not "
                           "significantly over the folds (nor does any other)")
                break
            # Only what would be named, or be a rival, is checked for
            # resolvability (the check can cost more than the fit).
            rows = table[-len(remaining):]
            significant = _Resolvable(problem, significant, rows)
            if not significant:
                stopped = "no candidate that cuts the held-out error enough " \
                          "significantly can be resolved from the log"
                break
            best, best_effect = _Preferred(significant, settings, current)
            rivals = _Rivals(problem, current, best, _Resolvable(problem, [
                (r, c) for r, c in scored if r is not best
                and (_MayRival(current, best, r)
                     or _Twin(best_effect, c, current, best, r))], rows), best_effect)
            if rivals:
                ambiguous.append(dict(
                    round=round_index + 1, chosen=_Entry(best_effect, best),
                    alternatives=[_Entry(c, r) for r, c in rivals]))
            gain = (current.cv_error - best.cv_error) / current.cv_error
            current = problem.Refit(best)
            improvements.append(gain)
    finally:
        executor.close()
    # A rival that a later round named too explains something else, not the same.
    named = {e.key for e in current.effects}
    for entry in ambiguous:
        entry["alternatives"] = [a for a in entry["alternatives"]
                                 if f"{a['name']}@{a['target']}" not in named]
    ambiguous = [entry for entry in ambiguous if entry["alternatives"]]
    return SelectionResult(current, table, nominal_cv, improvements, ambiguous,
                           stopped)


def _Resolvable(problem, scored, rows):
    """The fits whose new effect the log can resolve; the reason is written into
    the candidate's table row for the others."""
    check = getattr(problem, "Unresolved", None)
    if check is None:
        return scored
    keep = []
    by_key = {(row["name"], row["target"]): row for row in rows}
    for result, candidate in scored:
        reason = check(result)
        if reason:
            by_key[(candidate.name, candidate.target)]["unresolved"] = reason
        else:
            keep.append((result, candidate))
    return keep


MAX_RIVALS = 3


def _MayRival(current, best, result) -> bool:
    """Whether `result` explains at least `RIVAL_SHARE` of what `best` explains
    (its cut of `current`'s error) and the folds cannot tell it from `best`
    (not significantly worse)."""
    cut = current.cv_error - best.cv_error
    return (current.cv_error - result.cv_error >= RIVAL_SHARE * cut
            and not Significant(result, best))


def _Rivals(problem, current, best, others, best_effect=None):
    """Fits that may rival `best` (`_MayRival`) and whose predictions differ
    from its by more than the noise floor: other explanations of the same
    data, not the same one (a Stribeck friction whose peak fits to nothing
    predicts what Coulomb friction does). `best_effect`'s twin (`_Twin`) is a
    rival whatever the folds and its predictions say: the same efforts for
    every motion, yet another machine. The `MAX_RIVALS` closest to `best`."""
    gap = getattr(problem, "PredictionGap", None)
    rivals = []
    for result, candidate in others:
        if best_effect is not None and _Twin(best_effect, candidate, current, best, result):
            rivals.append((result, candidate))
            continue
        if not _MayRival(current, best, result):
            continue
        if gap is not None and gap(best, result) <= 1.0:
            continue
        rivals.append((result, candidate))
    rivals.sort(key=lambda rc: rc[0].cv_error)
    return rivals[:MAX_RIVALS]


def _Entry(effect, result):
    return dict(name=effect.name, target=effect.target,
                parameters={k: float(v) for k, v in result.values[-1].items()},
                cv_error=float(result.cv_error))
