"""Logs from a "true" machine: a scenario plus effects its model lacks, plus
sensor noise. What the hidden-effect tests and the demo feed the gap workflow."""

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from drakeloop.diagrams.joint.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    MultisineReference,
    SimulateJointLoop,
)
from drakeloop.diagrams.joint.joint_station import JointStation, WithEffects
from drakeloop.logs import WriteLog


@dataclass(frozen=True)
class SensorNoise:
    """Gaussian noise added to the logged signals (standard deviations)."""

    position: float = 0.0  # m or rad
    effort: float = 0.0  # N or N·m


PLANT_SUBSTEPS = 4  # plant steps per control period of the "true" machine


def SimulateLog(scenario: JointStation, hidden_effects=(), *,
                noise: SensorNoise = SensorNoise(), seed: int = 0,
                plant_substeps: int = PLANT_SUBSTEPS, velocity: bool = False):
    """Runs `scenario` with `hidden_effects` added; returns (table, columns).

    The true machine's plant steps `plant_substeps` times per control period
    (logged once per period): a discrete plant stepping at the controller's own
    period answers a held command half a sample early (its semi-implicit step
    puts the period's acceleration at the period's start), which no continuous
    machine does. Velocities are dropped from the log: like most drives' logs,
    it holds positions, references and efforts, and the workflow differentiates
    (`velocity` keeps them, noise-free: a drive that logs its velocity).
    """
    true = replace(WithEffects(scenario, hidden_effects),
                   time_step=scenario.controller_period / plant_substeps)
    loop = MakeJointLoop(true, log_period=scenario.controller_period)
    reference = MultisineReference(scenario, len(loop.joints))
    context = CreateLoopContext(loop, initial_position=reference.value(0.0).ravel())
    table, columns = SimulateJointLoop(loop, context, scenario.duration)
    rng = np.random.default_rng(seed)
    for name, spec in list(columns.items()):
        kind = spec.signal.split("/")[1]
        if (kind == "velocity" and not velocity) or kind == "controller_output":
            del table[name]
            del columns[name]
        elif kind == "position" and noise.position:
            table[name] = table[name] + rng.normal(0, noise.position, len(table))
        elif kind == "effort" and noise.effort:
            table[name] = table[name] + rng.normal(0, noise.effort, len(table))
    return table, columns


def WriteSyntheticLog(path: Path, scenario, hidden_effects=(), **kwargs) -> Path:
    table, columns = SimulateLog(scenario, hidden_effects, **kwargs)
    return WriteLog(table, path, columns)
