"""Bayesian-optimisation tuning: known minima, determinism, failures, the store
and its resume, the parametrisation, bad input, and the contact experiment."""

import json

import numpy as np
import pytest

from drakeloop.optimisation.bayes_tuner import Tuner, TunerSettings
from drakeloop.optimisation.executor import MakeExecutor
from drakeloop.optimisation.parametrisation import (
    Dimension,
    ImpedanceSpace,
    ReducedSpace,
)
from drakeloop.optimisation.trial_store import TrialStore

BRANIN_MINIMUM = 0.397887  # at (−π, 12.275), (π, 2.275), (9.42478, 2.475)


def Branin(task):
    x1, x2 = task["theta"]
    f = ((x2 - 5.1 / (4 * np.pi ** 2) * x1 ** 2 + 5 / np.pi * x1 - 6) ** 2
         + 10 * (1 - 1 / (8 * np.pi)) * np.cos(x1) + 10)
    return dict(status="ok", cost=float(f), metrics={}, reason=None, duration=0.0)


CENTRE = np.array([0.3, -0.2, 0.55])


def ShiftedQuadratic(task):
    """Minimum 1.0 at CENTRE; fails (as a diverged run would) where x₀ > 0.8."""
    x = np.asarray(task["theta"])
    if x[0] > 0.8:
        return dict(status="failed", cost=None, metrics=None,
                    reason="simulation diverged at t = 0.1 s", duration=0.0)
    return dict(status="ok", cost=float(1.0 + np.sum((x - CENTRE) ** 2)), metrics={},
                reason=None, duration=0.0)


def _Space(*bounds):
    return ReducedSpace([Dimension(f"x{i}", lo, hi) for i, (lo, hi) in
                         enumerate(bounds)], lambda theta: {}, "test")


def _Tune(tmp_path, space, fn, executor=None, **settings):
    store = TrialStore(tmp_path, resume=False)
    Tuner(space, TunerSettings(**settings), executor or MakeExecutor(1), fn,
          store).Run()
    return store


def test_finds_the_branin_minimum_within_30_evaluations(tmp_path):
    store = _Tune(tmp_path, _Space((-5, 10), (0, 15)), Branin, budget=30, initial=8)
    costs = [t["cost"] for t in store.Trials()]
    assert len(costs) == 30
    assert min(costs) < BRANIN_MINIMUM + 0.1


def test_finds_a_shifted_quadratic_and_steers_away_from_failures(tmp_path):
    store = _Tune(tmp_path, _Space((-1, 1), (-1, 1), (-1, 1)), ShiftedQuadratic,
                  budget=25, initial=8, acquisition="qlognei", batch=2)
    trials = store.Trials()
    ok = [t for t in trials if t["status"] == "ok"]
    failed = [t for t in trials if t["status"] != "ok"]
    best = min(ok, key=lambda t: t["cost"])
    assert best["cost"] < 1.0 + 0.02
    np.testing.assert_allclose(best["theta"], CENTRE, atol=0.15)
    # failures are stored with their reason and no cost, and are rare after the
    # Sobol design
    assert all(t["cost"] is None and "diverged" in t["reason"] for t in failed)
    assert sum(t["round"] > 0 for t in failed) <= 2


def test_the_same_seed_gives_the_same_candidates(tmp_path):
    runs = [_Tune(tmp_path / str(i), _Space((-5, 10), (0, 15)), Branin, budget=14,
                  initial=6, seed=3) for i in range(2)]
    a, b = ([t["theta"] for t in r.Trials()] for r in runs)
    np.testing.assert_allclose(a, b, rtol=1e-9)


class _Killed(Exception):
    pass


class _KillAfter:
    """An executor that dies after `n` results, as a killed run would."""

    def __init__(self, n):
        self.left = n

    def map(self, fn, items, progress=None, on_result=None):
        for i, item in enumerate(items):
            if self.left == 0:
                raise _Killed()
            on_result(i, fn(item))
            self.left -= 1


def _Comparable(store):
    return sorted(json.dumps({k: v for k, v in r.items()
                               if k not in ("timestamp", "duration")},
                              sort_keys=True) for r in store.records)


@pytest.mark.parametrize("kill_after", [3, 11])  # inside round 0, inside round 2
def test_a_killed_run_resumes_to_the_same_store(tmp_path, kill_after):
    space = _Space((-1, 1), (-1, 1), (-1, 1))
    settings = dict(budget=16, initial=6, batch=2, repeats=2, seed=1)
    straight = _Tune(tmp_path / "straight", space, ShiftedQuadratic, **settings)
    store = TrialStore(tmp_path / "killed", resume=False)
    with pytest.raises(_Killed):
        Tuner(space, TunerSettings(**settings), _KillAfter(kill_after),
              ShiftedQuadratic, store).Run()
    assert len(store.Trials()) == kill_after
    with open(store.path, "a") as f:
        f.write('{"kind": "trial", "round": 0, "cand')  # torn by the kill
    resumed = TrialStore(tmp_path / "killed", resume=True)
    assert resumed.dropped == 1
    Tuner(space, TunerSettings(**settings), MakeExecutor(1), ShiftedQuadratic,
          resumed).Run()
    assert len(resumed.Trials()) == 16
    assert _Comparable(resumed) == _Comparable(straight)


def test_the_store_is_never_overwritten(tmp_path):
    _Tune(tmp_path, _Space((0, 1),), lambda task: Branin(
        dict(theta=[task["theta"][0], 2.0])), budget=2, initial=2)
    with pytest.raises(FileExistsError, match="--resume"):
        TrialStore(tmp_path, resume=False)


def test_impedance_mapping_by_hand():
    space = ImpedanceSpace()
    theta = [8000.0, 3000.0, 400.0, 50.0, 0.01, 40.0, 0.001]
    gains = space.Gains(theta)
    assert gains["stiffness"] == [8000.0] * 3 + [400.0] * 3
    assert gains["damping"] == [3000.0] * 3 + [50.0] * 3
    np.testing.assert_allclose(gains["force_gain"], [0.01] * 3 + [0.375] * 3)
    assert gains["brake_gain"] == [40.0] * 6
    assert gains["brake_release_factor"] == 0.001
    np.testing.assert_allclose(space.FromUnit(space.ToUnit(theta)), theta)
    # eq. 3.6's bounds where the extract is legible
    assert (space.lower[[0, 1, 6]] == [5000, 1000, 0.0005]).all()
    assert (space.upper[[0, 1, 6]] == [20000, 10000, 0.003]).all()


def test_bad_input_is_refused_with_its_name():
    with pytest.raises(ValueError, match="bounds of 'brake_gain'"):
        ImpedanceSpace().WithBounds({"brake_gain": (50.0, 50.0)})
    with pytest.raises(ValueError, match="unknown dimension"):
        ImpedanceSpace().WithBounds({"gain": (0.0, 1.0)})
    with pytest.raises(ValueError, match="smaller than the initial design"):
        TunerSettings(budget=9, initial=5, repeats=2).Check()
    from drakeloop.optimisation.tuning_run import TuneContact
    with pytest.raises(ValueError, match="--controller 'pid'"):
        TuneContact("/nonexistent", controller="pid")
    with pytest.raises(ValueError, match="--backend 'slurm'"):
        TuneContact("/nonexistent", backend="slurm")


def _WithTrace(task):
    """Branin's result with a bulky trace: the point's coordinates, ten times."""
    return Branin(task) | dict(trace=list(task["theta"]) * 10)


def test_unstored_results_stay_out_of_the_store_and_are_kept_by_trial(tmp_path):
    store = TrialStore(tmp_path, resume=False)
    tuner = Tuner(_Space((-5, 10), (0, 15)), TunerSettings(budget=6, initial=4),
                  MakeExecutor(1), _WithTrace, store, unstored=("trace",))
    tuner.Run()
    trials = store.Trials()
    assert len(trials) == 6 and not any("trace" in t for t in trials)
    assert "trace" not in (tmp_path / "trials.jsonl").read_text()
    assert sorted(tuner.unstored) == sorted(
        (t["round"], t["candidate"], t["repeat"]) for t in trials)
    for t in trials:  # each trial's own trace
        kept = tuner.unstored[(t["round"], t["candidate"], t["repeat"])]["trace"]
        assert kept == list(t["theta"]) * 10
