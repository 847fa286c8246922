"""Reading logs: formats, scaling, and a clear error for every kind of bad input.
Input files are never written."""

import hashlib
import re

import numpy as np
import pandas as pd
import pytest
import scipy.io
import yaml

from drakeloop import logs as dut
from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.optimisation.gap.workflow import GapSettings, RunGap

SIDECAR = dict(format="drakeloop-log/1", time="t", columns=dict(
    q=dict(signal="stand_joint/position", unit="rad", role="measurement"),
    tau=dict(signal="stand_joint/effort", unit="N·m", role="measurement")))


def _Write(folder, table, sidecar=SIDECAR, name="log.csv"):
    path = folder / name
    if path.suffix == ".csv":
        table.to_csv(path, index=False)
    else:
        table.to_parquet(path, index=False)
    dut.SidecarPath(path).write_text(yaml.safe_dump(sidecar))
    return path


def _Table(n=2000, h=0.001):
    t = np.arange(n) * h
    return pd.DataFrame(dict(t=t, q=0.3 * np.sin(2 * t), tau=np.cos(2 * t)))


def _Digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_csv_and_parquet_read_the_same(tmp_path):
    a = dut.ReadLog(_Write(tmp_path, _Table(), name="a.csv"))
    b = dut.ReadLog(_Write(tmp_path, _Table(), name="b.parquet"))
    np.testing.assert_allclose(a.Signal("stand_joint/position"),
                               b.Signal("stand_joint/position"))
    assert a.columns["tau"].unit == "N·m"


def test_mat_scale_by_a_stored_scalar(tmp_path):
    path = tmp_path / "run.mat"
    t = np.arange(10) * 0.01
    scipy.io.savemat(path, dict(t=t[:, None], vir=np.ones((10, 1)),
                                gtau=np.array([[35.0]])))
    (tmp_path / "run.yaml").write_text(yaml.safe_dump(dict(columns=dict(
        vir=dict(signal="cart_joint/effort", unit="N", role="measurement",
                 scale="gtau")))))
    log = dut.ReadLog(path)
    np.testing.assert_allclose(log.Signal("cart_joint/effort"), 35.0)


def test_npz_two_dimensional_arrays_become_indexed_columns(tmp_path):
    path = tmp_path / "run.npz"
    np.savez(path, times=np.arange(5) * 0.1, torques=np.arange(10.0).reshape(5, 2))
    (tmp_path / "run.yaml").write_text(yaml.safe_dump(dict(time="times", columns={
        "torques[1]": dict(signal="j/sensed_effort", unit="N m", role="measurement")})))
    log = dut.ReadLog(path)
    np.testing.assert_allclose(log.Signal("j/sensed_effort"), [1, 3, 5, 7, 9])
    assert log.columns["torques[1]"].unit == "N·m"


def test_misspelt_column_is_named_with_a_suggestion(tmp_path):
    table = _Table().rename(columns={"tau": "taus"})
    with pytest.raises(dut.LogError, match=r"column 'tau'.*did you mean 'taus'"):
        dut.ReadLog(_Write(tmp_path, table))


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_column_name_given_twice_is_refused_with_both_columns(tmp_path, suffix):
    table = _Table()
    table.insert(3, "q_again", table.q + 1.0)
    path = _Write(tmp_path, table, name=f"log{suffix}")
    if suffix == ".csv":  # as a lab's export writes it: the header says q twice
        text = path.read_text().splitlines()
        path.write_text("\n".join(["t,q,tau,q", *text[1:]]) + "\n")
    else:
        import pyarrow as pa
        import pyarrow.parquet as pq
        pq.write_table(pa.Table.from_arrays([pa.array(table[c]) for c in table],
                                            names=["t", "q", "tau", "q"]), path)
    message = f"log{suffix}: column name(s) given more than once: 'q' (columns 2, 4)"
    with pytest.raises(dut.LogError, match=re.escape(message)):
        dut.ReadLog(path)


def test_missing_sidecar_is_named(tmp_path):
    path = tmp_path / "x.csv"
    _Table().to_csv(path, index=False)
    with pytest.raises(dut.LogError, match="sidecar not found: .*x.yaml"):
        dut.ReadLog(path)


def test_bad_role_and_unknown_key_are_named(tmp_path):
    bad = yaml.safe_load(yaml.safe_dump(SIDECAR))
    bad["columns"]["q"]["role"] = "output"
    with pytest.raises(dut.LogError, match=r"columns.q.role must be one of"):
        dut.ReadLog(_Write(tmp_path, _Table(), bad))
    bad = yaml.safe_load(yaml.safe_dump(SIDECAR))
    bad["columns"]["q"]["units"] = "rad"
    with pytest.raises(dut.LogError, match=r"columns.q: unknown key\(s\) \['units'\]"):
        dut.ReadLog(_Write(tmp_path, _Table(), bad))


@pytest.mark.parametrize("kind", ["repeated", "decreasing"])
def test_time_that_does_not_increase_is_refused(tmp_path, kind):
    table = _Table()
    table.loc[500, "t"] = table.loc[499, "t"] if kind == "repeated" else 0.1
    with pytest.raises(dut.LogError, match=f"not strictly increasing: {kind} "
                                           "stamp at row 500"):
        dut.ReadLog(_Write(tmp_path, table))


def test_nan_gap_names_column_and_time(tmp_path):
    table = _Table()
    table.loc[700:720, "tau"] = np.nan
    with pytest.raises(dut.LogError,
                       match=r"column 'tau' has 21 NaN.*row 700 \(t = 0.7 s\)"):
        dut.ReadLog(_Write(tmp_path, table))


def test_unknown_signal_and_wrong_unit_against_the_model(tmp_path):
    scenario = LoadSetup(FindAsset("scenarios/test_stand.yaml"))
    bad = yaml.safe_load(yaml.safe_dump(SIDECAR))
    bad["columns"]["q"]["signal"] = "stand_jiont/position"
    log = dut.ReadLog(_Write(tmp_path, _Table(), bad))
    with pytest.raises(dut.LogError, match="'stand_jiont/position', which the model "
                                           "does not have.*'stand_joint/position'"):
        RunGap(scenario, log)
    bad = yaml.safe_load(yaml.safe_dump(SIDECAR))
    bad["columns"]["q"]["unit"] = "mm"  # a length, converted to m; the joint turns
    log = dut.ReadLog(_Write(tmp_path, _Table(), bad))
    with pytest.raises(dut.LogError, match=r"'q' \(stand_joint/position\) is in "
                                           "'m' but the model uses 'rad'"):
        RunGap(scenario, log)


def test_log_shorter_than_the_heldout_block_is_refused(tmp_path):
    scenario = LoadSetup(FindAsset("scenarios/test_stand.yaml"))
    log = dut.ReadLog(_Write(tmp_path, _Table(n=600)))
    with pytest.raises(dut.LogError, match="too short: the held-out block"):
        RunGap(scenario, log, GapSettings())


def test_reading_and_analysing_never_write_the_inputs(tmp_path):
    scenario = LoadSetup(FindAsset("scenarios/test_stand.yaml"))
    path = _Write(tmp_path, _Table(n=6000), name="log.parquet")
    before = {p.name: (_Digest(p), p.stat().st_mtime_ns) for p in tmp_path.iterdir()}
    RunGap(scenario, dut.ReadLog(path), GapSettings(library=("effort_offset",)))
    after = {p.name: (_Digest(p), p.stat().st_mtime_ns) for p in tmp_path.iterdir()}
    assert after == before


def _Runs(folder, runs, extra_columns=None):
    """A .mat struct array `runs` of (t, vl, vr, start pose, final pose) and its
    sidecar (record, at, over)."""
    dtype = [("tArray", object), ("vlArray", object), ("vrArray", object),
             ("startPose", object), ("finalPose", object)]
    array = np.empty((1, len(runs)), dtype=dtype)
    for k, run in enumerate(runs):
        array[0, k] = tuple(run)
    path = folder / "runs.mat"
    scipy.io.savemat(path, {"data": array})
    pose = {f"{end}Pose[{i}]": dict(signal=f"base/{n}", unit=u, role="measurement",
                                    at=at)
            for end, at in (("start", "first"), ("final", "last"))
            for i, (n, u) in enumerate((("x", "m"), ("y", "m"), ("yaw", "rad")))}
    columns = dict(
        vlArray=dict(signal="left_wheel/ground_speed", unit="m/s", role="measurement",
                     over="preceding"),
        vrArray=dict(signal="right_wheel/ground_speed", unit="m/s",
                     role="measurement", over="preceding"), **pose)
    sidecar = dict(format="drakeloop-log/1", record="data", time="tArray",
                   columns=columns | (extra_columns or {}))
    (folder / "runs.yaml").write_text(yaml.safe_dump(sidecar))
    return path


def test_struct_array_runs_with_a_pose_at_two_instants(tmp_path):
    t = np.linspace(0.0, 2.0, 21)
    runs = [(t + 100 * k, np.full(21, 0.1 * k), np.full(21, 0.2), np.array([k, 0, 0.5]),
             np.array([k + 1.0, 2.0, 1.5])) for k in range(3)]
    path = _Runs(tmp_path, runs)
    before = _Digest(path)
    logs = dut.ReadRuns(path)
    assert len(logs) == 3 and str(logs[2].path).endswith("runs.mat[2]")
    x = logs[2].Signal("base/x")
    assert x[0] == 2.0 and x[-1] == 3.0 and np.isnan(x[1:-1]).all()
    np.testing.assert_array_equal(logs[1].Instants("base/yaw"), [0, 20])
    np.testing.assert_allclose(logs[1].Signal("left_wheel/ground_speed"), 0.1)
    assert logs[0].columns["vlArray"].over == "preceding"
    assert _Digest(path) == before  # never written
    with pytest.raises(dut.LogError, match="holds several runs; read them with "
                                           "ReadRuns"):
        dut.ReadLog(path)


def test_bad_instant_and_interval_keys_are_named(tmp_path):
    t = np.linspace(0.0, 2.0, 21)
    run = (t, np.zeros(21), np.zeros(21), np.zeros(3), np.ones(3))
    path = _Runs(tmp_path, [run], dict(
        tArray=dict(signal="base/stamp", unit="s", role="measurement", at="middle")))
    with pytest.raises(dut.LogError, match=r"columns.tArray.at must be one of "
                                           r"\('first', 'last'\), got 'middle'"):
        dut.ReadRuns(path)
    path = _Runs(tmp_path, [run], dict(
        vlArray=dict(signal="left_wheel/ground_speed", unit="m/s",
                     role="measurement", at="first")))
    with pytest.raises(dut.LogError, match=r"columns.vlArray \(at: first\) must name "
                                           "one element"):
        dut.ReadRuns(path)


def _TextFolder(folder, n=5):
    """A folder like the Panda's: time, and two joints' positions one value a line,
    joint 0 first in each sample."""
    folder.mkdir()
    t = 0.001 * np.arange(n) ** 1.1  # jittered, increasing
    (folder / "time.txt").write_text("\n".join(f"{x:.9g}" for x in t) + "\n")
    q = np.stack([np.arange(n) * 0.1, -np.arange(n) * 0.2], axis=1)
    (folder / "q.txt").write_text("\n".join(f"{x:.9g}" for x in q.ravel()) + "\n")
    sidecar = folder.parent / "text.yaml"
    sidecar.write_text(yaml.safe_dump(dict(
        format="drakeloop-log/1", time="time",
        text=dict(time=dict(file="time.txt"), q=dict(file="q.txt", per_sample=2)),
        columns={"q[0]": dict(signal="a/position", unit="rad", role="measurement"),
                 "q[1]": dict(signal="b/position", unit="rad", role="measurement")})))
    return folder, sidecar, t


def test_a_folder_of_text_files_reads_sample_by_sample(tmp_path):
    folder, sidecar, t = _TextFolder(tmp_path / "run")
    log = dut.ReadLog(folder, sidecar)
    np.testing.assert_allclose(log.t, t, rtol=1e-8)
    np.testing.assert_allclose(log.Signal("a/position"), [0, 0.1, 0.2, 0.3, 0.4])
    np.testing.assert_allclose(log.Signal("b/position"), [0, -0.2, -0.4, -0.6, -0.8])


def test_bad_text_folders_are_named(tmp_path):
    folder, sidecar, _ = _TextFolder(tmp_path / "run")
    with pytest.raises(dut.LogError, match="is not a folder"):
        dut.ReadLog(folder / "q.txt", sidecar)
    (folder / "q.txt").write_text("0\n1\n2\n")
    with pytest.raises(dut.LogError, match=r"q.txt: 3 values are not a whole number "
                       r"of samples of 2 \(text.q.per_sample\)"):
        dut.ReadLog(folder, sidecar)
    (folder / "q.txt").write_text("0\n1\nlots\n3\n")
    with pytest.raises(dut.LogError, match=r"q.txt: .*'lots'"):
        dut.ReadLog(folder, sidecar)
    (folder / "q.txt").write_text("0\n1\n")
    with pytest.raises(dut.LogError, match=r"time.txt: 5 samples, but q.txt has 1"):
        dut.ReadLog(folder, sidecar)
    (folder / "q.txt").unlink()
    with pytest.raises(dut.LogError, match=r"run/q.txt: not found \(named by "
                       r"text.yaml's text.q\)"):
        dut.ReadLog(folder, sidecar)
    doc = yaml.safe_load(sidecar.read_text())
    doc["text"]["q"] = dict(file="q.txt", per_sample=0)
    sidecar.write_text(yaml.safe_dump(doc))
    with pytest.raises(dut.LogError, match=r"text.q.per_sample must be an integer"):
        dut.ReadLog(folder, sidecar)
    doc["text"]["q"] = dict(file="../q.txt", per_sample=2)
    sidecar.write_text(yaml.safe_dump(doc))
    with pytest.raises(dut.LogError, match=r"text.q.file must be a file name"):
        dut.ReadLog(folder, sidecar)


def test_units_as_labs_log_them_are_converted_to_the_model_s(tmp_path):
    table = _Table()
    plain = dut.ReadLog(_Write(tmp_path, table, name="plain.csv"))
    sidecar = dict(SIDECAR, columns=dict(
        q=dict(signal="stand_joint/position", unit="deg", role="measurement"),
        v=dict(signal="stand_joint/velocity", unit="rpm", role="measurement"),
        tau=dict(signal="stand_joint/effort", unit="N·mm", role="measurement")))
    logged = table.assign(q=np.degrees(table.q), v=60 / (2 * np.pi) * np.cos(table.t),
                          tau=1e3 * table.tau)
    converted = dut.ReadLog(_Write(tmp_path, logged, sidecar, name="lab.csv"))
    np.testing.assert_allclose(converted.Signal("stand_joint/position"),
                               plain.Signal("stand_joint/position"), rtol=1e-12)
    np.testing.assert_allclose(converted.Signal("stand_joint/velocity"),
                               np.cos(table.t), rtol=1e-12)  # 1 rpm = 2π/60 rad/s
    np.testing.assert_allclose(converted.Signal("stand_joint/effort"),
                               plain.Signal("stand_joint/effort"), rtol=1e-12)
    assert {c: s.unit for c, s in converted.columns.items()} == {
        "q": "rad", "v": "rad/s", "tau": "N·m"}
    assert converted.conversions["q"] == f"deg → rad, × {np.pi / 180:.6g}"
    assert plain.conversions == {}


@pytest.mark.parametrize("unit, message", [
    ("N", r"columns\.q: unit 'N' is not of stand_joint/position's dimension: it is "
          r"in rad or m"),
    ("furlongs_per_fortnight_squared", r"columns\.q: unit .* is not a unit pint knows"),
    ("percent", r"columns\.q: unit 'percent' is not of stand_joint/position's")])
def test_a_unit_of_another_dimension_is_refused_with_the_column(tmp_path, unit, message):
    sidecar = dict(SIDECAR, columns=dict(SIDECAR["columns"], q=dict(
        signal="stand_joint/position", unit=unit, role="measurement")))
    with pytest.raises(dut.LogError, match=message):
        dut.ReadLog(_Write(tmp_path, _Table(), sidecar))


def test_the_gap_report_records_a_conversion_and_finds_what_it_finds_in_si(tmp_path):
    from drakeloop.diagrams.joint.joint_station import EffectConfig
    from drakeloop.diagrams.joint.synthetic_log import SimulateLog
    stand = LoadSetup("test_stand", overrides=["duration=8"])
    table, columns = SimulateLog(stand, [EffectConfig("effort_offset", "stand_joint",
                                                      {"offset": 0.8})])
    si = dut.ReadLog(dut.WriteLog(table, tmp_path / "si.parquet", columns))
    lab = table.assign(**{"stand_joint/position": np.degrees(table["stand_joint/position"]),
                          "stand_joint/effort": 1e3 * table["stand_joint/effort"]})
    columns = dict(columns)
    columns["stand_joint/position"] = dut.ColumnSpec("stand_joint/position", "deg",
                                                     "measurement")
    columns["stand_joint/effort"] = dut.ColumnSpec("stand_joint/effort", "mN·m",
                                                   "measurement")
    lab_log = dut.ReadLog(dut.WriteLog(lab, tmp_path / "lab.parquet", columns))
    a, b = RunGap(stand, si).report, RunGap(stand, lab_log).report
    assert a["result"] == b["result"] == "effort_offset@stand_joint"
    assert b["effects"][0]["parameters"]["offset"]["value"] == pytest.approx(
        a["effects"][0]["parameters"]["offset"]["value"], rel=1e-6)
    assert b["unit_conversions"] == {str(tmp_path / "lab.parquet"): {
        "stand_joint/position": f"deg → rad, × {np.pi / 180:.6g}",
        "stand_joint/effort": "mN·m → N·m, × 0.001"}}
    assert a["unit_conversions"] == {}
