"""The one forward selection of the gap workflow, for every kind of problem.

A problem (`GapProblem`: the joint-space inverse problem of `workflow`, the
wheeled base of `diff_drive`) says which candidate effects it can take and how
one structure is fitted and scored by cross-validation on its fitted rows; the
selection here adds, round by round, the candidate that cuts that error most,
with one tie-break rule (`_Preferred`) and one stopping rule. Candidate fits of
a round run in parallel on `settings.workers` processes (`optimisation.executor`).
"""

from typing import NamedTuple, Protocol

import numpy as np

from drakeloop.effects import EFFECTS, Effect
from drakeloop.optimisation.executor import MakeExecutor


class Scored(NamedTuple):
    """A structure's effects, fitted values and cross-validated error."""

    effects: list
    values: list
    cv_error: float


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


class SelectionResult(NamedTuple):
    structure: Scored  # the problem's own fit of the chosen effects
    table: list[dict]  # one row per candidate and round
    nominal_cv: float
    improvements: list[float]  # relative cut of the error as each was added


_STATE = {}  # per worker process: the problem


def _SetProblem(problem):
    _STATE["problem"] = problem


def _FitCandidate(item):
    current, candidate, start = item
    try:
        return _STATE["problem"].FitCandidate(current, candidate, start)
    except (np.linalg.LinAlgError, ValueError) as e:
        return str(e)


def _Preferred(scored, tie: float):
    """Of the fits within `tie` (relative) of the lowest error, the one with the
    fewest parameters, then the one first in the library, then the lowest error."""
    order = {name: i for i, name in enumerate(EFFECTS)}
    best_error = min(result.cv_error for result, _ in scored)
    close = [(r, c) for r, c in scored if r.cv_error <= best_error * (1 + tie)]
    close.sort(key=lambda rc: (len(rc[1].parameters), order[rc[1].name],
                               rc[0].cv_error))
    return close[0][0]


def SelectEffects(problem: GapProblem, settings, *, progress=None) -> SelectionResult:
    """Greedy forward selection over `settings.library` (all when empty) for at
    most `settings.max_effects` rounds; a round's best is kept if it cuts the
    cross-validated error by `settings.min_improvement` (relative) and
    `settings.min_absolute`."""
    library = {k: v for k, v in EFFECTS.items()
               if not settings.library or k in settings.library}
    candidates = problem.Candidates(library)
    current = problem.Nominal()
    nominal_cv = current.cv_error
    table, warm, improvements, done = [], {}, [], 0
    executor = MakeExecutor(settings.workers, initializer=_SetProblem,
                            initargs=(problem,))
    try:
        for round_index in range(settings.max_effects):
            chosen = {e.key for e in current.effects}
            remaining = [c for c in candidates if c.key not in chosen]
            if not remaining:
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
            if not scored:
                break
            best = _Preferred(scored, settings.tie)
            gain = (current.cv_error - best.cv_error) / current.cv_error
            if (gain < settings.min_improvement
                    or current.cv_error - best.cv_error < settings.min_absolute):
                break
            current = problem.Refit(best)
            improvements.append(gain)
    finally:
        executor.close()
    return SelectionResult(current, table, nominal_cv, improvements)
