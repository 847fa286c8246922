"""Tuning the contact experiment: failures, backends, and a short run that
beats the default gains."""

import json

import pytest

from drakeloop.optimisation.bayes_tuner import TunerSettings
from drakeloop.optimisation.contact_tuning import (
    Configure,
    DefaultGains,
    EvaluateContactTask,
    TuningScenario,
)
from drakeloop.optimisation.executor import MakeExecutor


def test_a_diverging_region_is_a_failed_trial_not_a_cost():
    scenario = TuningScenario(2.0)
    Configure(scenario, "impedance")
    gains = dict(DefaultGains(scenario, "impedance"), force_gain=[1.0] * 3 + [0.3] * 3)
    result = EvaluateContactTask(dict(gains=gains, seed=1))
    assert result["status"] == "failed" and result["cost"] is None
    assert "diverged at t =" in result["reason"]


def test_ray_backend_gives_the_same_costs_as_the_local_pool():
    pytest.importorskip("ray")
    from drakeloop.optimisation.executor import RayExecutor, _StartMethod
    scenario = TuningScenario(1.5)
    gains = DefaultGains(scenario, "impedance")
    tasks = [dict(gains=gains, seed=seed) for seed in (11, 12, 13)]
    local = MakeExecutor(2, initializer=Configure, initargs=(scenario, "impedance"))
    try:  # forked before Ray starts: a pool made while it runs is spawned (slower)
        a = [r["cost"] for r in local.map(EvaluateContactTask, tasks)]
    finally:
        local.close()
    ray = RayExecutor(None, Configure, (scenario, "impedance"), workers=2)
    try:
        # a pool made now must not fork Ray's threads (a SIGSEGV in CI)
        assert _StartMethod() == "spawn"
        b = [r["cost"] for r in ray.map(EvaluateContactTask, tasks)]
    finally:
        ray.close()
    assert a == b  # the same seeds, the same numbers, bit for bit
    assert len(set(a)) == 3  # and the seeds do matter: the sensor is noisy


def test_a_short_tuning_run_lowers_the_cost_of_the_default_gains(tmp_path):
    from drakeloop.optimisation.tuning_run import TuneContact
    summary = TuneContact(tmp_path, settings=TunerSettings(budget=12, initial=6),
                          duration=4.0, recheck=2, workers=2)
    # on the same fresh seeds, the best point beats the scenario's gains (measured:
    # 835 against 1275 at 4 s; at 3 s it did not)
    assert summary["recheck"]["mean"] < summary["default_gains"]["mean"]
    for name in ("best.yaml", "best_so_far.png", "best_forces.png", "table.md",
                 "summary.json", "trials.jsonl"):
        assert (tmp_path / name).exists(), name
    lines = (tmp_path / "trials.jsonl").read_text().splitlines()
    assert sum(json.loads(line)["kind"] == "trial" for line in lines) == 12


def test_randomised_tuning_compares_every_point_on_the_same_draws(tmp_path):
    from drakeloop.diagrams.contact.contact_experiment import ContactExperiment
    from drakeloop.diagrams.scenario import LoadScenario, WithOverrides
    from drakeloop.optimisation.tuning_run import TuneContact
    randomise = LoadScenario("contact_1d_randomised").randomise
    summary = TuneContact(tmp_path, settings=TunerSettings(budget=6, initial=3, repeats=2),
                          duration=1.5, recheck=2, randomise=randomise)
    trials = [json.loads(line) for line in
              (tmp_path / "trials.jsonl").read_text().splitlines()]
    trials = [t for t in trials if t["kind"] == "trial"]
    assert len(trials) == 6
    draws = {r: [t["draw"] for t in trials if t["repeat"] == r] for r in (0, 1)}
    # common random numbers: every point's repeat r at the same draw, two draws
    assert all(d == draws[r][0] for r in (0, 1) for d in draws[r])
    assert draws[0][0] != draws[1][0]
    rechecks = summary["recheck_draws"]
    assert len(rechecks) == 2 and not any(d in rechecks for d in (draws[0][0], draws[1][0]))
    for draw in [draws[0][0], draws[1][0], *rechecks]:  # the file's ranges
        assert 0.7e5 <= draw["contact.stiffness"] <= 1.3e5
        assert 5.0 <= draw["contact.dissipation"] <= 15.0
        assert 0.25 <= draw["contact.friction"] <= 0.6
    # a trial's cost is the run of its gains and seed on a surface built with its
    # draw's values, and the draw matters
    trial = trials[0]
    surface = WithOverrides(TuningScenario(1.5), trial["draw"])
    run = ContactExperiment(surface, "impedance").Run(trial["gains"], seed=trial["seed"])
    assert run.cost == pytest.approx(trial["cost"], rel=1e-12)
    nominal = ContactExperiment(TuningScenario(1.5), "impedance").Run(
        trial["gains"], seed=trial["seed"])
    assert abs(nominal.cost - trial["cost"]) > 1e-3 * trial["cost"]
    same_point = [t["cost"] for t in trials if t["candidate"] == trial["candidate"]
                  and t["round"] == trial["round"]]
    assert len(set(same_point)) == 2
