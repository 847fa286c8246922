"""The one forward selection on a toy problem whose errors are set by hand: the
order effects are added in, the tie-break, the stopping rule, and the same
result on two worker processes as on one."""

import pytest

from drakeloop.effects import MakeEffect
from drakeloop.optimisation.gap import selection as dut
from drakeloop.optimisation.gap.workflow import GapSettings


class ToyProblem:
    """CV error = the product of (1 − cut) over the chosen effects, each cut set
    by hand per key: adding an effect cuts the error by its own fraction."""

    def __init__(self, cuts):
        self.cuts = cuts

    def Candidates(self, library):
        return [MakeEffect(*key.split("@")) for key in self.cuts
                if key.split("@")[0] in library]

    def _Score(self, effects):
        error = 1.0
        for e in effects:
            error *= 1.0 - self.cuts[e.key]
        return dut.Scored(effects, [{p.name: 1.0 for p in e.parameters}
                                    for e in effects], error)

    def Nominal(self):
        return self._Score([])

    def FitCandidate(self, current, candidate, start):
        return self._Score([*current.effects, candidate])

    def Refit(self, chosen):
        return chosen


CUTS = {"viscous_friction@j": 0.5, "coulomb_friction@j": 0.3,
        "stribeck_friction@j": 0.301, "effort_offset@j": 0.001}


def _Keys(result):
    return [e.key for e in result.structure.effects]


def test_effects_are_added_by_their_cut_until_the_cut_is_too_small():
    result = dut.SelectEffects(ToyProblem(CUTS), GapSettings(
        min_improvement=0.03, min_absolute=0.0, tie=0.01))
    # round 1: viscous, error 0.5; round 2: coulomb 0.35 and stribeck 0.3495 are
    # within 1 % of each other, and coulomb has one parameter to stribeck's
    # three; round 3: stribeck (error 0.2447); round 4: the offset's cut of
    # 0.1 % is under min_improvement's 3 %: the selection stops
    assert _Keys(result) == ["viscous_friction@j", "coulomb_friction@j",
                             "stribeck_friction@j"]
    assert result.nominal_cv == 1.0
    assert result.structure.cv_error == pytest.approx(0.5 * 0.7 * 0.699, rel=1e-12)
    assert result.improvements == pytest.approx([0.5, 0.3, 0.301], rel=1e-12)
    rounds = {row["round"] for row in result.table}
    assert rounds == {1, 2, 3, 4}


def test_the_library_limits_the_candidates():
    result = dut.SelectEffects(ToyProblem(CUTS), GapSettings(
        library=("coulomb_friction",)))
    assert _Keys(result) == ["coulomb_friction@j"]
    assert {row["name"] for row in result.table} == {"coulomb_friction"}


def test_two_workers_select_as_one():
    one = dut.SelectEffects(ToyProblem(CUTS), GapSettings(workers=1))
    two = dut.SelectEffects(ToyProblem(CUTS), GapSettings(workers=2))
    assert _Keys(one) == _Keys(two) and one.table == two.table


class FoldProblem(ToyProblem):
    """Each key's squared held-out residual per fold is set by hand (the nominal
    model's is 1 on each of four folds); `gaps` are the prediction gaps, in noise
    floors, between two keys' fits; `unresolved` keys have a reason."""

    def __init__(self, folds, gaps=None, unresolved=None):
        self.folds, self.gaps, self.unresolved = folds, gaps or {}, unresolved or {}

    def _Score(self, effects):
        # Only the first effect counts: nothing after it helps.
        sse = self.folds[effects[0].key] if effects else (1.0,) * 4
        return dut.Scored(effects, [{p.name: 1.0 for p in e.parameters}
                                    for e in effects], sum(sse) ** 0.5 / 2, sse)

    def Candidates(self, library):
        return [MakeEffect(*key.split("@")) for key in self.folds]

    def Unresolved(self, fitted):
        return self.unresolved.get(fitted.effects[-1].key)

    def PredictionGap(self, a, b):
        return self.gaps.get(frozenset((a.effects[-1].key, b.effects[-1].key)), 0.0)


def test_a_cut_that_the_folds_do_not_agree_on_is_not_named():
    """Mean squared residual 0.55 of the nominal's 1, but one fold is worse than
    the nominal's: the fold-by-fold difference (mean 0.1125, standard error
    0.085 of the total) is not two standard errors."""
    result = dut.SelectEffects(FoldProblem({"viscous_friction@j": (0.1, 0.1, 0.1, 1.9)}),
                               GapSettings(min_absolute=0.0))
    assert _Keys(result) == []
    assert "not significantly" in result.stopped


def test_rivals_the_folds_cannot_separate_are_reported_as_ambiguous():
    folds = {"actuator_delay@j": (0.10, 0.11, 0.09, 0.10),
             "actuator_lag@j": (0.11, 0.10, 0.10, 0.09),
             "coulomb_friction@j": (0.5, 0.5, 0.5, 0.5)}
    gaps = {frozenset(("actuator_delay@j", "actuator_lag@j")): 3.0}
    result = dut.SelectEffects(FoldProblem(folds, gaps), GapSettings(min_absolute=0.0))
    # Equal parameter counts and errors: the library's order puts the delay first.
    assert _Keys(result) == ["actuator_delay@j"]
    entry, = result.ambiguous
    assert entry["chosen"]["name"] == "actuator_delay"
    assert [a["name"] for a in entry["alternatives"]] == ["actuator_lag"]


def test_a_rival_that_predicts_the_same_is_not_an_alternative():
    folds = {"coulomb_friction@j": (0.10, 0.10, 0.10, 0.10),
             "stribeck_friction@j": (0.10, 0.10, 0.10, 0.0999)}
    result = dut.SelectEffects(FoldProblem(folds), GapSettings(min_absolute=0.0))
    assert _Keys(result) == ["coulomb_friction@j"]
    assert result.ambiguous == []


def test_an_effect_the_log_cannot_resolve_is_passed_over():
    folds = {"actuator_delay@j": (0.01,) * 4, "viscous_friction@j": (0.2,) * 4}
    result = dut.SelectEffects(FoldProblem(folds, unresolved={
        "actuator_delay@j": "under one sample"}), GapSettings(min_absolute=0.0))
    assert _Keys(result) == ["viscous_friction@j"]
    row, = [r for r in result.table
            if r["name"] == "actuator_delay" and r["round"] == 1]
    assert row["unresolved"] == "under one sample"


def test_when_the_best_cut_is_not_significant_the_best_significant_one_is_named():
    """Viscous friction cuts more (error 0.74 of 1) but one fold disagrees;
    Coulomb friction cuts less (0.89) on every fold alike."""
    folds = {"viscous_friction@j": (0.1, 0.1, 0.1, 1.9),
             "coulomb_friction@j": (0.8, 0.8, 0.8, 0.8)}
    result = dut.SelectEffects(FoldProblem(folds), GapSettings(min_absolute=0.0))
    assert _Keys(result) == ["coulomb_friction@j"]


class SignalProblem(ToyProblem):
    """Two compared signals (two joints), each key's squared held-out residual per
    fold and signal set by hand; the nominal's is 1 on the first signal and 0.01
    on the second, per fold, and each signal's measured total is 4 (so their
    cross-validated errors are 1 and 0.1, and 0.71 over both)."""

    NOMINAL = ((1.0, 0.01),) * 4

    def __init__(self, folds, per_signal=True):
        self.folds, self.per_signal = folds, per_signal

    def Candidates(self, library):
        return [MakeEffect(*key.split("@")) for key in self.folds]

    def _Score(self, effects):
        per = self.folds[effects[0].key] if effects else self.NOMINAL
        sse = tuple(sum(f) for f in per)
        error = (sum(sse) / 8) ** 0.5
        if not self.per_signal:
            return dut.Scored(effects, [{}] * len(effects), error, sse)
        signal = tuple((sum(f[i] for f in per) / 4) ** 0.5 for i in range(2))
        return dut.Scored(effects, [{}] * len(effects), error, sse, per, signal)


def test_an_effect_on_one_joint_is_judged_on_that_joints_signal_too():
    """Viscous friction on the second joint cuts its error from 0.1 to 0.06 (by
    40 %, 0.04 absolute), on every fold, but the error over both signals by 0.3 %
    only: named on the second joint's own cut, not without it."""
    folds = {"viscous_friction@j2": tuple((1.0, x) for x in
                                          (0.0030, 0.0036, 0.0040, 0.0038))}
    settings = GapSettings(min_improvement=0.03, min_absolute=0.005)
    result = dut.SelectEffects(SignalProblem(folds), settings)
    assert _Keys(result) == ["viscous_friction@j2"]
    assert result.improvements[0] == pytest.approx(1 - (4.0144 / 4.04) ** 0.5,
                                                   rel=1e-6)
    blind = dut.SelectEffects(SignalProblem(folds, per_signal=False), settings)
    assert _Keys(blind) == []


def test_a_richer_law_needs_a_cut_of_min_absolute_over_a_simpler_one():
    """From the nominal's 1, Coulomb friction leaves 0.1, Stribeck friction
    0.0952: 4.8 % lower, beyond the 1 % tie, but only 0.0048 lower, under
    min_absolute (0.005), and Stribeck has three counted parameters to Coulomb's
    one (its smoothing, a parameter with a default, is not counted): Coulomb.
    A delay and a lag have one parameter each: 0.0048 lower is enough there."""
    settings = GapSettings(min_improvement=0.03, min_absolute=0.005, tie=0.01,
                           max_effects=1)
    cuts = {"coulomb_friction@j": 0.9, "stribeck_friction@j": 0.9048}
    assert _Keys(dut.SelectEffects(ToyProblem(cuts), settings)) == [
        "coulomb_friction@j"]
    cuts = {"actuator_delay@j": 0.9, "actuator_lag@j": 0.9048}
    assert _Keys(dut.SelectEffects(ToyProblem(cuts), settings)) == ["actuator_lag@j"]


def test_a_body_a_named_effect_sets_is_not_set_again():
    """After a `mass_model_error` on bodies a and b, a `gravity_error` on b (whose
    parameters are the mass model's own, without its physical bound) is not
    tried, though it would cut the error; one on c is."""
    cuts = {"mass_model_error@a,b": 0.5, "gravity_error@b": 0.4, "gravity_error@c": 0.2}
    result = dut.SelectEffects(ToyProblem(cuts), GapSettings(
        min_improvement=0.03, min_absolute=0.0))
    assert _Keys(result) == ["mass_model_error@a,b", "gravity_error@c"]
    tried = [(row["round"], row["name"], row["target"]) for row in result.table]
    assert (2, "gravity_error", "b") not in tried
    assert (1, "gravity_error", "b") in tried and (2, "gravity_error", "c") in tried
    assert result.stopped == "every candidate is named or sets a named one's body"
