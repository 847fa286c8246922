"""The gap workflow on the Franka Emika Panda's exciting trajectory (../shared/data/
panda, read there), against Gaz et al., RA-L 2019: the nominal model carries their
identified inertial parameters and no friction; the friction they identified
(supplementary Table I) is what the workflow has to find."""

from pathlib import Path

import numpy as np
import pytest

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap import workflow as dut

PANDA = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "panda"
JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
LIBRARY = ("coulomb_friction", "viscous_friction", "stribeck_friction", "effort_offset")
# Table I: τ_f = ϕ1 / (1 + exp(−ϕ2 (q̇ + ϕ3))) − ϕ1 / (1 + exp(−ϕ2 ϕ3)), per joint.
PHI1 = np.array([0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489])
PHI2 = np.array([5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336])
PHI3 = np.array([0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047,
                 0.0035526])


def PublishedFriction(v):
    """(N, 7) N·m of the paper's sigmoid friction at joint velocities v (rad/s)."""
    return (PHI1 / (1 + np.exp(-PHI2 * (v + PHI3)))
            - PHI1 / (1 + np.exp(-PHI2 * PHI3)))


def NamedFriction(effects, joint, v):
    """(N,) N·m of the friction laws named on `joint`, from their reported values
    and the laws as the README's table states them."""
    out = np.zeros_like(v)
    for e in effects:
        if e["target"] != joint:
            continue
        p = {k: x["value"] for k, x in e["parameters"].items()}
        if e["name"] == "coulomb_friction":
            out += p["force"] * np.sign(v)
        elif e["name"] == "viscous_friction":
            out += p["coefficient"] * v
        elif e["name"] == "stribeck_friction":
            out += (p["coulomb"] + p["static_excess"]
                    * np.exp(-(v / p["stribeck_velocity"]) ** 2)) \
                    * np.tanh(v / (p["smoothing_ratio"] * p["stribeck_velocity"]))
    return out


def CoulombEquivalent(friction, v):
    """c of the least-squares fit friction ≈ c·sign(v) + offset along the
    velocities v: the one number that compares a sigmoid with a Coulomb law."""
    X = np.stack([np.sign(v), np.ones_like(v)], axis=1)
    return float(np.linalg.lstsq(X, friction, rcond=None)[0][0])


@pytest.fixture(scope="module")
def panda():
    if not PANDA.exists():
        pytest.skip(f"{PANDA} is not here (the shared data folder is missing)")
    log = ReadLog(PANDA, FindAsset("sidecars/panda.yaml"))
    # The friction laws and offsets only: 3 s here. The whole library (the mass
    # model's candidates too, 140 s on 2 workers) is benchmarks/gap_panda.py's run,
    # its table on the results page.
    return dut.RunGap(LoadSetup(FindAsset("scenarios/panda.yaml")), log,
                      dut.GapSettings(workers=2, library=LIBRARY))


def test_the_nominal_model_holds_the_arm_at_rest():
    """At the first sample the arm is at rest: the measured torque is gravity's
    (and whatever static friction holds), within 0.6 N·m on every joint."""
    import pinocchio
    if not PANDA.exists():
        pytest.skip(f"{PANDA} is not here")
    log = ReadLog(PANDA, FindAsset("sidecars/panda.yaml"))
    model = pinocchio.buildModelFromUrdf(str(FindAsset("panda/panda.urdf")))
    q = np.array([log.Signal(f"{j}/link_position")[0] for j in JOINTS])
    tau = np.array([log.Signal(f"{j}/sensed_effort")[0] for j in JOINTS])
    gravity = pinocchio.computeGeneralizedGravity(model, model.createData(), q)
    assert np.abs(gravity - tau).max() < 0.6
    assert abs(gravity[1]) > 10  # the check is not trivially met at small torques


def test_friction_is_named_where_the_paper_found_it(panda):
    report = panda.report
    frictional = ("coulomb_friction", "viscous_friction", "stribeck_friction")
    named = {e["target"] for e in report["effects"] if e["name"] in frictional}
    # Measured: every joint but the second, which carries most of the gravity
    # load (0.4 N·m of friction under 20 N·m RMS), and where the cross-validated
    # cut is below the selection's threshold.
    assert len(named) >= 6, report["result"]
    assert not [e for e in report["effects"]
                if e["name"] in ("joint_elasticity", "backlash")]  # link-side q
    v = panda.problem.motion.v[panda.fit_rows]
    ratios = {}
    for j, joint in enumerate(JOINTS):
        if joint in named:
            ours = CoulombEquivalent(NamedFriction(report["effects"], joint, v[:, j]),
                                     v[:, j])
            ratios[joint] = ours / CoulombEquivalent(PublishedFriction(v)[:, j],
                                                     v[:, j])
    # Measured 2026-12-25 with the friction laws and offsets (LIBRARY): within
    # 15 % on joints 3 to 7, joint 1 27 % over. With the whole library the workflow
    # also names a mass model, and joint 5 is 17.6 % under, joint 1 22 % over
    # (benchmarks/gap_panda.py).
    close = [j for j, r in ratios.items() if abs(r - 1) <= 0.15]
    assert len(close) >= 4, ratios
    assert all(abs(r - 1) <= 0.3 for r in ratios.values()), ratios


def test_the_heldout_torque_error_is_near_the_published_models(panda):
    """The published model (the same inertial parameters and the sigmoid) scored
    as the workflow scores: on the same filtered motion and effort, the same
    held-out tail, each joint scaled by its spread."""
    problem, rows = panda.problem, panda.heldout_rows
    predicted = problem.model.Effort(problem.Subset(rows)) + problem.Smooth(
        PublishedFriction(problem.motion.v))[rows]
    measured = problem.effort[rows]
    scale = problem.spread[problem.compared]
    published = np.linalg.norm((measured - predicted) / scale) / np.linalg.norm(
        measured / scale)
    e = panda.report["relative_error"]
    assert e["heldout_after"] < 0.4 * e["heldout_before"]
    assert e["heldout_after"] <= 1.5 * published, (e, published)
