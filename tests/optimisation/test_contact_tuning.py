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
    from drakeloop.optimisation.executor import RayExecutor
    scenario = TuningScenario(1.5)
    gains = DefaultGains(scenario, "impedance")
    tasks = [dict(gains=gains, seed=seed) for seed in (11, 12, 13)]
    local = MakeExecutor(2, initializer=Configure, initargs=(scenario, "impedance"))
    ray = RayExecutor(None, Configure, (scenario, "impedance"), workers=2)
    try:
        a = [r["cost"] for r in local.map(EvaluateContactTask, tasks)]
        b = [r["cost"] for r in ray.map(EvaluateContactTask, tasks)]
    finally:
        local.close()
        ray.close()
    assert a == b  # the same seeds, the same numbers, bit for bit
    assert len(set(a)) == 3  # and the seeds do matter: the sensor is noisy


def test_a_short_tuning_run_lowers_the_cost_of_the_default_gains(tmp_path):
    from drakeloop.optimisation.tuning_run import TuneContact
    summary = TuneContact(tmp_path, settings=TunerSettings(budget=12, initial=6),
                          duration=5.0, recheck=2, workers=2)
    # on the same fresh seeds, the best point beats the scenario's gains
    assert summary["recheck"]["mean"] < summary["default_gains"]["mean"]
    for name in ("best.yaml", "best_so_far.png", "best_forces.png", "table.md",
                 "summary.json", "trials.jsonl"):
        assert (tmp_path / name).exists(), name
    lines = (tmp_path / "trials.jsonl").read_text().splitlines()
    assert sum(json.loads(line)["kind"] == "trial" for line in lines) == 12
