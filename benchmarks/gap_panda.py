"""The gap workflow on the Panda's exciting trajectory beside Gaz et al.'s model.

Runs `RunGap` on ../shared/data/panda (the nominal model: the paper's inertial
parameters p̂, no friction) and prints, per joint, the held-out torque error (RMS
of measured − model over RMS of measured, on the last 25 % of the log) of the
nominal model, of the published model (p̂ and the sigmoid friction of the
supplementary Table I) and of ours; and each joint's Coulomb-equivalent friction
(c of the least-squares fit τ_f ≈ c·sign(q̇) + o along the logged velocities) of
the published sigmoid and of what the workflow named. Both models are scored on
the workflow's own filtered motion and effort, so the comparison is like for like.
Beside them, every link's gravity with each joint's friction and offset fitted
at once on the same rows (joint_least_squares.py), with its Coulomb-equivalent.
And the paper's own sigmoid refitted to this log: its shape (ϕ2, ϕ3) kept, its
amplitude and an offset fitted per joint to what the nominal model misses, on
the fitted rows and on the held-out rows apart (`SigmoidScale`): how far this
log's friction is from the paper's in the paper's own law and inertial model.

    .venv/bin/python benchmarks/gap_panda.py [--max-effects 8]
"""

import argparse
import time
from pathlib import Path

import numpy as np
from joint_least_squares import JointFriction, JointLeastSquares, JointRepaired

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap.workflow import GapSettings, RunGap

PANDA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "panda"
# Supplementary Table I: τ_f = ϕ1 / (1 + exp(−ϕ2 (q̇ + ϕ3))) − ϕ1 / (1 + exp(−ϕ2 ϕ3)).
PHI = np.array([[0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489],
                [5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336],
                [0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047,
                 0.0035526]])
FRICTION = ("coulomb_friction", "viscous_friction", "stribeck_friction")


def Published(v):
    a, k, s = PHI
    return a / (1 + np.exp(-k * (v + s))) - a / (1 + np.exp(-k * s))


def Named(effects, joint, v):
    """The friction laws named on `joint` at velocities v (N·m)."""
    out = np.zeros_like(v)
    for effect in effects:
        if effect["target"] != joint or effect["name"] not in FRICTION:
            continue
        p = {k: x["value"] for k, x in effect["parameters"].items()}
        if effect["name"] == "coulomb_friction":
            out += p["force"] * np.sign(v)
        elif effect["name"] == "viscous_friction":
            out += p["coefficient"] * v
        else:
            out += (p["coulomb"] + p["static_excess"]
                    * np.exp(-(v / p["stribeck_velocity"]) ** 2)) \
                    * np.tanh(v / (p["smoothing_ratio"] * p["stribeck_velocity"]))
    return out


def CoulombEquivalent(friction, v):
    X = np.stack([np.sign(v), np.ones_like(v)], axis=1)
    return float(np.linalg.lstsq(X, friction, rcond=None)[0][0])


def SigmoidScale(problem, rows, j) -> float:
    """a of the least-squares fit measured − nominal ≈ a·sigmoid + o on joint j
    at `rows`, the sigmoid the paper's (low-passed like the effort): 1 where
    this log's friction is the paper's."""
    motion = problem.Subset(rows)
    missed = problem.effort[rows, j] - problem.model.Effort(motion)[:, j]
    shape = problem.Smooth(Published(problem.motion.v))[rows, j]
    X = np.stack([shape, np.ones(len(rows))], axis=1)
    return float(np.linalg.lstsq(X, missed, rcond=None)[0][0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-effects", type=int, default=GapSettings.max_effects)
    args = parser.parse_args()
    log = ReadLog(PANDA, FindAsset("sidecars/panda.yaml"))
    start = time.perf_counter()
    result = RunGap(LoadSetup(FindAsset("scenarios/panda.yaml")), log,
                    GapSettings(workers=2, max_effects=args.max_effects))
    wall = time.perf_counter() - start
    problem, report = result.problem, result.report
    rows, fit = result.heldout_rows, result.fit_rows
    measured = problem.effort[rows]
    published = problem.model.Effort(problem.Subset(rows)) + problem.Smooth(
        Published(problem.motion.v))[rows]
    scale = problem.spread[problem.compared]
    total = np.linalg.norm((measured - published) / scale) / np.linalg.norm(
        measured / scale)
    per = report["per_signal"]["heldout"]
    v = problem.motion.v[fit]
    together = JointLeastSquares([(problem, fit)])
    joint = JointRepaired(problem, rows, together)
    print(f"RunGap on the Panda (at most {args.max_effects} effects): {wall:.0f} s on 2 "
          f"workers; named: {report['result']}; stopped: {report['stopped']}")
    print("joint | held-out error % nominal | published | ours | all at once | "
          "Coulomb-equivalent N·m published | ours | all at once | "
          "paper's sigmoid refitted, ÷ paper's: fitted rows, held out")
    for j, name in enumerate(problem.joints):
        err = per[f"{name}/effort"]
        own = np.sqrt(np.mean((measured[:, j] - published[:, j]) ** 2)) / np.sqrt(
            np.mean(measured[:, j] ** 2))
        ours = Named(report["effects"], name, v[:, j])
        named = any(x["target"] == name and x["name"] in FRICTION
                    for x in report["effects"])
        at_once = np.linalg.norm(measured[:, j] - joint[:, j]) / np.linalg.norm(
            measured[:, j])
        jointly = JointFriction(together, len(problem.joints), j, v[:, j])
        print(f"{name} | {100 * err['before']:.1f} | {100 * own:.1f} | "
              f"{100 * err['after']:.1f} | {100 * at_once:.1f} | "
              f"{CoulombEquivalent(Published(v)[:, j], v[:, j]):.3f} | "
              + (f"{CoulombEquivalent(ours, v[:, j]):.3f}" if named else "none named")
              + f" | {CoulombEquivalent(jointly, v[:, j]):.3f}"
              f" | {SigmoidScale(problem, fit, j):.2f}, {SigmoidScale(problem, rows, j):.2f}")
    e = report["relative_error"]
    print(f"all joints (each scaled by its spread), held out: nominal "
          f"{e['heldout_before']:.3f}, published {total:.3f}, ours "
          f"{e['heldout_after']:.3f} ({e['heldout_after'] / total:.2f}× published)")


if __name__ == "__main__":
    main()
