"""The gap workflow on real recordings in ../shared/data (read there, never
copied): the EMPS axis and the KUKA LWR4+."""

from pathlib import Path

import numpy as np
import pytest
import scipy.io

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap import workflow as dut

DATA = Path(__file__).resolve().parents[3] / ".." / "shared" / "data"
EMPS = DATA / "emps"
KUKA = DATA / "kuka_lwr4"
# Janot, Gautier, Brunot (2019), IDIM-LS on DATA_EMPS.mat (data README).
PUBLISHED = dict(coulomb_friction=("force", 20.3935),
                 viscous_friction=("coefficient", 203.5034),
                 effort_offset=("offset", -3.1648))


def _Require(path):
    if not path.exists():
        pytest.skip(f"{path} is not here (the shared data folder is missing)")


def _EmpsLog(name):
    _Require(EMPS / name)
    return ReadLog(EMPS / name, FindAsset("sidecars/emps.yaml"))


def _Emps():
    return LoadSetup(FindAsset("scenarios/emps.yaml"))


def test_emps_scenario_controller_is_the_logged_one():
    _Require(EMPS / "DATA_EMPS.mat")
    mat = scipy.io.loadmat(EMPS / "DATA_EMPS.mat")
    c = _Emps().controller
    assert c.position_gain[0] == pytest.approx(mat["kp"].item())
    assert c.velocity_gain[0] == pytest.approx(mat["kv"].item())
    assert c.effort_gain[0] == pytest.approx(mat["gtau"].item())


@pytest.fixture(scope="module")
def emps_inverse():
    return dut.RunGap(_Emps(), _EmpsLog("DATA_EMPS.mat"),
                      heldout_logs=[_EmpsLog("DATA_EMPS_PULSES.mat")])


def test_emps_inverse_names_the_published_effects(emps_inverse):
    found = {e["name"]: e for e in emps_inverse.report["effects"]}
    assert set(PUBLISHED) <= set(found)
    for name, (param, value) in PUBLISHED.items():
        assert found[name]["parameters"][param]["value"] == pytest.approx(
            value, rel=0.05), name


def test_emps_inverse_closes_the_gap(emps_inverse):
    e = emps_inverse.report["relative_error"]
    assert 0.6 < e["before"] < 0.8
    assert e["after"] < 0.1
    (held,) = emps_inverse.report["heldout_logs"]
    assert held["log"].endswith("DATA_EMPS_PULSES.mat")
    assert held["after"] * 4 <= held["before"]


def test_emps_closed_loop_replay_closes_the_force_gap():
    """Four replays refine the inverse fit's values (25 s of log at 1 kHz, 6 s a
    replay here): the effort's error after them is 0.077, after eight 0.077
    as well."""
    result = dut.RunGap(_Emps(), _EmpsLog("DATA_EMPS.mat"),
                        dut.GapSettings(mode="replay", replay_budget=4))
    replay = result.report["replay"]
    assert replay["kind"] == "closed"
    assert replay["compared"] == ["cart_joint/effort"]
    force = replay["per_signal"]
    assert 0.6 < force["before"]["cart_joint/effort"] < 0.8
    assert force["after"]["cart_joint/effort"] < 0.1
    e = result.report["relative_error"]
    assert e["heldout_after"] < 0.1 < e["heldout_before"]


def test_kuka_inverse_finds_friction_or_offsets_that_hold_on_another_log():
    """Fitted on measurements_1 alone, scored on measurements_3, with the
    friction laws, offsets, the mass model's two forms and elasticity (36 s on 2
    workers; the whole library took 126 s and named the same kinds, held-out 0.48
    of the nominal error both ways; benchmarks/gap_lwr4.py runs it on both logs,
    its table on the results page)."""
    for i in (1, 3):
        _Require(KUKA / f"measurements_{i}.npz")
    sidecar = FindAsset("sidecars/kuka_lwr4.yaml")
    logs = [ReadLog(KUKA / f"measurements_{i}.npz", sidecar) for i in (1, 3)]
    scenario = LoadSetup(FindAsset("scenarios/kuka_lwr4.yaml"))
    library = ("coulomb_friction", "viscous_friction", "effort_offset", "gravity_error",
               "mass_model_error", "joint_elasticity")
    result = dut.RunGap(scenario, logs[0], dut.GapSettings(workers=2, library=library),
                        heldout_logs=[logs[1]])
    report = result.report
    frictional = [e for e in report["effects"] if e["name"] in (
        "coulomb_friction", "viscous_friction", "stribeck_friction",
        "effort_offset")]
    assert len(frictional) >= 2, report["result"]
    # The distal joints are where the nominal inverse dynamics misses most
    # (data README); friction or offsets must be found on at least one of them.
    assert {e["target"] for e in frictional} & {
        "lwr_4_joint", "lwr_5_joint", "lwr_6_joint"}
    (held,) = report["heldout_logs"]
    assert held["after"] < 0.6 * held["before"]
    assert np.isfinite(report["relative_error"]["after"])
    # The mass model is what the URDF has wrong (FloBaRoID's identified model
    # differs from it on every link): a physical correction, and no compliance
    # no gear of this arm could have (18 N·m/rad was named before gravity_error).
    names = [e["name"] for e in report["effects"]]
    assert {"gravity_error", "mass_model_error"} & set(names), names
    assert "joint_elasticity" not in names, names
    from drakeloop.effects.inertial import INERTIAL_NAMES, PseudoInertia
    from drakeloop.optimisation.gap.inverse import InverseDynamicsModel
    model = InverseDynamicsModel(KUKA / "kuka_lwr4.urdf")
    for effect in report["effects"]:
        values = {k: v["value"] for k, v in effect["parameters"].items()}
        if effect["name"] == "gravity_error":
            mass = model.JointInertia(effect["target"])[0]
            assert values["mass"] >= -0.5 * mass - 1e-9
        if effect["name"] == "mass_model_error":  # every body physical
            for body in effect["target"].split(","):
                theta = model.JointInertia(body) + np.array(
                    [values[f"{body}.{n}"] for n in INERTIAL_NAMES])
                assert np.min(np.linalg.eigvalsh(PseudoInertia(theta))) > -1e-6, body


NEATO = DATA / "neato_diffdrive" / "data_nov12_milli.mat"


@pytest.mark.parametrize("speeds", ["encoder", "commanded"])
def test_neato_slip_found_on_some_runs_shrinks_the_final_pose_error_of_the_others(
        speeds):
    """30 runs of a real Neato, pose fixed (motion capture) only at the start and
    the end: fitted on the first 22, scored on the last 8 (encoder speeds: the
    spike pairs of mis-stamped readings merged first)."""
    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import ReadRuns
    from drakeloop.optimisation.gap.diff_drive import RunDiffDriveGap
    _Require(NEATO)
    runs = ReadRuns(NEATO, FindAsset(f"sidecars/neato_{speeds}.yaml"))
    result = RunDiffDriveGap(LoadSetup(FindAsset("scenarios/neato.yaml")),
                             runs)
    report = result.report
    assert report["result"] == "wheel_slip@base"
    found = {k: v["value"] for k, v in report["effects"][0]["parameters"].items()}
    assert 0.98 < found["ratio"] < 1.0  # the ground a few tenths of % slower
    heldout = report["final_pose_error"]["heldout"]
    assert heldout["before"]["runs"] == 8
    assert heldout["after"]["position"] < 0.75 * heldout["before"]["position"]
    if speeds == "encoder":
        assert len(report["repaired_spikes"]) >= 10  # runs with spikes merged
