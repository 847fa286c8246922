"""The KUKA LWR4+ mass model's pull towards the URDF, scanned.

Every link's `mass_model_error` (each body held physical) with each joint's
Coulomb friction (at its default smoothing), viscous friction and offset, fitted
at once by the workflow's own fit (`fit.ProjectedFit`), nothing selected, at
`inertial.PULL` × 0.1, 1, 3 and 10. For each pull it prints the per-joint error
on measurements_3 of the fit on measurements 1–2 (RMS of measured − model over
RMS of measured), and the error of a fit on measurements_1 scored on _2 and of
one on _2 scored on _1 (over all joints, each scaled by its spread): what a
stronger pull would give on measurements_3, and whether anything but
measurements_3 would choose it.

    .venv/bin/python benchmarks/lwr4_pull.py   # a few seconds
"""

import time

from gap_lwr4 import KUKA

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.effects import MakeEffect, inertial
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap.fit import PerSignalError, ProjectedFit, RelativeError
from drakeloop.optimisation.gap.workflow import BuildInverseProblem, GapSettings

FACTORS = (0.1, 1.0, 3.0, 10.0)


def Effects(problem) -> list:
    """The mass model and every joint's friction and offset."""
    effects = [MakeEffect("mass_model_error", ",".join(problem.model.JointBodies()))]
    for joint in problem.joints:
        effects += [MakeEffect(name, joint) for name in
                    ("coulomb_friction", "viscous_friction", "effort_offset")]
    return effects


def Fit(problem, rows):
    """The values of `Effects` fitted on `rows` of `problem` (the nonlinear
    smoothing at its default)."""
    effects = Effects(problem)
    nonlinear = [{p.name: p.default for p in e.parameters if not p.linear} for e in effects]
    values, _ = ProjectedFit(problem, effects, nonlinear, rows)
    return effects, values


def main():
    sidecar = FindAsset("sidecars/kuka_lwr4.yaml")
    logs = [ReadLog(KUKA / f"measurements_{i}.npz", sidecar) for i in (1, 2, 3)]
    scenario = LoadSetup(FindAsset("scenarios/kuka_lwr4.yaml"))
    settings = GapSettings()
    one, two, three = (BuildInverseProblem(scenario, log, settings, split=False)[:2]
                       for log in logs)
    both = BuildInverseProblem(scenario, logs[:2], settings, split=False)[:2]
    nominal = inertial.PULL
    start = time.perf_counter()
    print("pull × PULL | held-out error % per joint on measurements_3 (fitted on 1–2) | "
          "1 → 2 | 2 → 1 (over all joints)")
    try:
        for factor in FACTORS:
            # MassModelError.Pull reads the module's PULL when it is fitted
            inertial.PULL = nominal * factor
            effects, values = Fit(*both)
            errors = PerSignalError(three[0], effects, values, three[1])
            crossed = [RelativeError(b[0], *Fit(*a), b[1]) for a, b in ((one, two), (two, one))]
            print(f"{factor:g} | " + ", ".join(f"{100 * e:.1f}" for e in errors.values())
                  + f" | {crossed[0]:.4f} | {crossed[1]:.4f}")
    finally:
        inertial.PULL = nominal
    print(f"{time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
