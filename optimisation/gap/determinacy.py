"""Whether a log determines each fitted nonlinear parameter.

A parameter is determined to ±`step` when moving it that far either way (its
effect's other nonlinear parameters refitted, every linear one re-projected)
makes the held-out error significantly worse over the folds
(`selection.Significant`, the test an effect must pass to be named): a profile
of the cross-validated error. The fit's standard deviations cannot tell: they
take the residual as white noise, and where the residual is the model's own
error (a noise-free log, a joint that passes its Stribeck regime in a few
samples) they gave a Stribeck velocity ±2.5 % that was 26 % off, and its static
excess ±0.3 % that was 53 % off.

Parameters with a default (a friction's smoothing) are not profiled: their
value matters only through the others, and only their range's ends
(`summary.AtBounds`) are reported.
"""

import numpy as np

from drakeloop.optimisation.gap import fit as gapfit
from drakeloop.optimisation.gap.selection import Significant

STEP = 0.1  # the default move, relative (`GapSettings.determinacy_step`)


def Undetermined(problem, structure, index, rows, folds, step) -> list[str]:
    """The nonlinear parameters (without a default) of `structure.effects[index]`
    that a move of `step` (relative) either way does not significantly worsen;
    a move past an end of the parameter's range stops at that end."""
    effects = structure.effects
    effect = effects[index]
    nonlinear = gapfit.NonlinearValues(effects, structure.values)
    bounds = effect.Bounds(problem)
    out = []
    for p in effect.parameters:
        if p.linear or p.default is not None:
            continue
        value = nonlinear[index][p.name]
        others = [(index, n) for n in effect.nonlinear_names if n != p.name]
        lo, hi = bounds[p.name]
        moves = (value / (1 + step), value * (1 + step)) if p.log_scale \
            else (value * (1 - step), value * (1 + step))
        for moved in {float(np.clip(x, lo, hi)) for x in moves} - {value}:
            trial = [dict(v) for v in nonlinear]
            trial[index][p.name] = moved
            if others:
                trial, _ = gapfit.RefitNonlinear(problem, effects, trial, rows,
                                                 others, max_nfev=10)
            worse = gapfit.CrossValidated(problem, effects, trial, rows, folds)
            if not Significant(worse, structure):
                out.append(p.name)
                break
    return out
