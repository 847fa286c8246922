"""The tuning objective: the 1-D contact experiment's cost (eq. 3.1).

Each worker process builds the experiment's diagram once (`ContactExperiment`,
DESIGN.md rule 2) and every trial only changes gains and the noise seed in its
Context; a trial at a draw of a randomised scenario (`task["draw"]`) runs that
draw's experiment, built the first time the worker meets the draw and kept. The
tuning scenario is the contact experiment with a noisy force sensor
(`SENSOR_NOISE`) read through the One Euro filter, so that repeats of a point
differ as runs on a robot do and the GP has noise to learn.
"""

import copy
import json
import math
import time

from drakeloop.diagrams.contact.contact_experiment import ContactExperiment
from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.scenario import LoadSetup, WithOverrides
from drakeloop.errors import SimulationDiverged

SENSOR_NOISE = [0.5, 0.5, 0.5, 0.01, 0.01, 0.01]  # N, N·m standard deviation
_EXPERIMENT = {}  # "current": this process's ContactExperiment (Configure); and
# one per scenario draw met (`_Experiment`), keyed by the draw


def TuningScenario(duration: float | None = None) -> ContactStation:
    overrides = {"sensor.noise_std": list(SENSOR_NOISE), "filter.bypass": False}
    if duration is not None:
        overrides["duration"] = duration
    return WithOverrides(LoadSetup("contact_1d"), overrides)


def Configure(scenario: ContactStation, controller: str):
    """Builds the experiment that `EvaluateContactTask` runs in this process (an
    executor's initializer: each worker builds its diagram once, before its first
    trial, and keeps it)."""
    _EXPERIMENT.clear()
    _EXPERIMENT["current"] = ContactExperiment(copy.deepcopy(scenario), controller)


def _Experiment(draw: dict | None) -> ContactExperiment:
    base = _EXPERIMENT["current"]
    if not draw:
        return base
    key = json.dumps(sorted(draw.items()))
    if key not in _EXPERIMENT:
        _EXPERIMENT[key] = ContactExperiment(WithOverrides(base.scenario, draw),
                                             base.controller)
    return _EXPERIMENT[key]


def EvaluateContactTask(task: dict) -> dict:
    """{status, cost, metrics, reason, duration} of one run with task["gains"]
    and task["seed"] (at task["draw"], {field path: value}, if given); a
    diverged or failed simulation is status "failed" with its reason, never a
    cost."""
    if "current" not in _EXPERIMENT:
        raise RuntimeError("Configure(scenario, controller) first")
    start = time.perf_counter()
    try:
        run = _Experiment(task.get("draw")).Run(task["gains"], seed=task["seed"])
    except (SimulationDiverged, RuntimeError) as e:
        return dict(status="failed", cost=None, metrics=None, reason=str(e),
                    duration=time.perf_counter() - start)
    if not math.isfinite(run.cost):
        return dict(status="failed", cost=None, metrics=run.metrics.AsDict(),
                    reason=f"cost is {run.cost}", duration=time.perf_counter() - start)
    result = dict(status="ok", cost=float(run.cost), metrics=run.metrics.AsDict(),
                  reason=None, duration=time.perf_counter() - start)
    if task.get("keep_force"):  # for plots: the normal force trace
        result["force"] = [run.log["t"].tolist(), run.log["normal_force"].tolist()]
    return result


def EvaluateContactTrial(task: dict) -> dict:
    """`EvaluateContactTask` with the normal force trace kept (a tuning run's
    trials: the summary plots the best points' traces without running them
    again)."""
    return EvaluateContactTask(task | dict(keep_force=True))


def DefaultGains(scenario: ContactStation, controller: str) -> dict:
    """The scenario's own gains, as `ContactExperiment.SetGains` takes them."""
    g = scenario.impedance
    if controller == "impedance":
        return dict(stiffness=g.stiffness, damping=g.damping, force_gain=g.force_gain,
                    brake_gain=g.brake_gain, brake_release_factor=g.brake_release_factor)
    return dict(stiffness=g.stiffness, damping=g.damping,
                virtual_mass=scenario.qp.virtual_mass)


def GainsAsParams(gains: dict, controller: str) -> dict:
    """Gains as a scenario-fields file (`drakeloop experiment --params`)."""
    gains = {k: (list(map(float, v)) if isinstance(v, (list, tuple)) else float(v))
             for k, v in gains.items()}
    if controller == "impedance":
        return dict(impedance=gains)
    return dict(impedance=dict(stiffness=gains["stiffness"], damping=gains["damping"]),
                qp=dict(virtual_mass=gains["virtual_mass"]))
