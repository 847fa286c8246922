"""The gap workflow's diff-drive mode: the unicycle by hand, spikes of
mis-stamped encoder readings, a hidden slip in runs fixed only at their ends, a
hidden tether on the crawler's wall, and a clean log left alone."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from drakeloop.assets import FindAsset
from drakeloop.cli import main
from drakeloop.diagrams.crawler.crawler_log import DriveCrawler
from drakeloop.diagrams.effects_overlay import LoadEffectsOverlay
from drakeloop.diagrams.mobile.diff_drive_base import DiffDriveBase
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.effects import EFFECTS
from drakeloop.effects.mobile import MobileEffect
from drakeloop.errors import LogError
from drakeloop.learning.crawler.env import VARIANTS
from drakeloop.logs import (
    ColumnSpec,
    Log,
    ReadLog,
    WriteLog,
)
from drakeloop.optimisation.gap import diff_drive as dut
from drakeloop.optimisation.gap.workflow import NO_EFFECT

NEATO = DiffDriveBase(name="test", track=0.235, max_wheel_speed=0.3)


def _Run(t, left, right, start, end, over="held", name="run"):
    """A Log of ground speeds with a pose fixed at the first and last rows."""
    table = {"t": t, "vl": left, "vr": right}
    columns = {"vl": ColumnSpec("left_wheel/ground_speed", "m/s", "measurement",
                                over=over),
               "vr": ColumnSpec("right_wheel/ground_speed", "m/s", "measurement",
                                over=over)}
    for i, signal in enumerate(dut.POSE):
        for label, pose, at in (("start", start, "first"), ("end", end, "last")):
            column = np.full(len(t), np.nan)
            column[0 if at == "first" else -1] = pose[i]
            table[f"{label}{i}"] = column
            columns[f"{label}{i}"] = ColumnSpec(signal, "m" if i < 2 else "rad",
                                                "measurement", at=at)
    return Log(pd.DataFrame(table), columns, Path(name))


def test_a_constant_twist_integrates_to_the_arc_by_hand():
    t = np.arange(201) * 0.01  # 2 s
    v, w = 0.1, 0.5
    run = dut._ReadRun(NEATO, _Run(t, np.full(201, v - w * 0.235 / 2),
                                   np.full(201, v + w * 0.235 / 2), [1.0, 2.0, 0.0],
                                   [0, 0, 0]))
    pose = dut.IntegratePose(run, *dut.DiffDriveProblem(NEATO, [_Run(
        t, run.wheels[:, 0], run.wheels[:, 1], [1.0, 2.0, 0.0], [0, 0, 0])]
    ).WheelTwist(run))
    # the arc of radius v/ω through ωT = 1 rad
    np.testing.assert_allclose(pose[-1], [1.0 + 0.2 * np.sin(1.0),
                                          2.0 + 0.2 * (1 - np.cos(1.0)), 1.0],
                               atol=1e-5)


def test_spikes_of_mis_stamped_encoder_readings_are_merged_keeping_the_distance():
    """The wheels roll at 0.1 m/s; reading 20 is stamped 49 ms early, so its
    speed, differenced over 1 ms, is 5 m/s and the next one's 0.05 m/s."""
    true = np.arange(40) * 0.05
    t = true.copy()
    t[20] -= 0.049
    counts = 0.1 * true  # m rolled, right at every reading
    speed = np.concatenate([[0.1], np.diff(counts) / np.diff(t)])
    assert speed[20] == pytest.approx(5.0) and speed[21] == pytest.approx(0.0505, abs=1e-4)
    run = dut._ReadRun(NEATO, _Run(t, speed, speed, [0, 0, 0], [0, 0, 0],
                                   over="preceding"))
    assert run.repaired == [pytest.approx(t[20])]
    np.testing.assert_allclose(run.wheels, 0.1)  # merged over (t[19], t[21]]
    with pytest.raises(LogError, match=r"wheel speed \[5. 5.\] m/s at t = 0.951 s "
                                       r"exceeds 0.9 m/s"):
        dut._ReadRun(NEATO, _Run(t, speed, speed, [0, 0, 0], [0, 0, 0]))  # held


def _SlipRuns(count, ratio=0.92, yaw_bias=0.03, seed=0):
    """Runs whose ground moves at `ratio` of the wheels and turns with a bias;
    the pose fixed at the start and the end only."""
    rng = np.random.default_rng(seed)
    runs = []
    for k in range(count):
        t = np.arange(400) * 0.05
        v = 0.08 + 0.04 * np.sin(2 * np.pi * t / rng.uniform(5, 15))
        w = rng.uniform(-0.3, 0.3) * np.sin(2 * np.pi * t / rng.uniform(6, 20))
        left, right = v - w * 0.235 / 2, v + w * 0.235 / 2
        start = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3)])
        log = _Run(t, left, right, start, start, name=f"run{k}")
        truth = dut._ReadRun(NEATO, log)
        end = dut.IntegratePose(truth, ratio * v, ratio * w + yaw_bias)[-1]
        runs.append(_Run(t, left, right, start, end, name=f"run{k}"))
    return runs


def test_a_hidden_slip_is_found_from_the_run_ends_and_shrinks_held_out_errors():
    result = dut.RunDiffDriveGap(NEATO, _SlipRuns(16))
    report = result.report
    assert report["channels"] == ["pose"]
    assert report["result"] == "wheel_slip@base"
    found = {k: v["value"] for k, v in report["effects"][0]["parameters"].items()}
    assert found["ratio"] == pytest.approx(0.92, abs=0.005)
    assert found["yaw_bias"] == pytest.approx(0.03, abs=0.002)
    heldout = report["final_pose_error"]["heldout"]
    assert heldout["before"]["runs"] == 4  # the last quarter of the runs
    assert heldout["after"]["position"] < 0.05 * heldout["before"]["position"]


@pytest.fixture(scope="module")
def crawler_logs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("crawler")
    return {variant: DriveCrawler(VARIANTS[variant], folder / f"{variant}.csv",
                                  duration=60.0, seed=1)
            for variant in ("tether-constant", "wall-noisy")}


def test_a_hidden_tether_on_the_wall_is_named_by_the_cli(crawler_logs, tmp_path):
    """The tether-constant crawler: 20 N towards the wall's foot (0, 0)."""
    assert main(["gap", "--scenario", "crawler_wall", "--log",
                 str(crawler_logs["tether-constant"]), "--out", str(tmp_path)]) == 0
    report = json.loads((tmp_path / "gap_report.json").read_text())
    assert report["channels"] == ["twist", "drive"]
    assert report["result"] == "tether_force@base"
    found = {k: v["value"] for k, v in report["effects"][0]["parameters"].items()}
    assert found["force"] == pytest.approx(20.0, rel=0.15)
    assert np.hypot(found["anchor_1"], found["anchor_2"]) < 0.3
    e = report["relative_error"]
    assert e["heldout_after"] < e["heldout_before"] / 1.4
    for name in ("report.html", "fit.png", "candidates.png"):
        assert (tmp_path / name).stat().st_size > 5000
    (overlay,) = LoadEffectsOverlay(tmp_path / "effects_overlay.yaml")
    assert (overlay.name, overlay.target) == ("tether_force", "base")


def test_a_clean_wall_log_gives_no_effect(crawler_logs):
    scenario = LoadSetup(FindAsset("scenarios/crawler_wall.yaml"))
    result = dut.RunDiffDriveGap(scenario, [ReadLog(crawler_logs["wall-noisy"])])
    assert result.report["result"] == NO_EFFECT


# Each diff-drive effect hidden in a log: wheel_slip (synthetic runs, above),
# tether_force (the simulated tether, above), and these two added to the wheel
# torques of the clean wall drive: c against the motion (its sign, smoothed as
# the effect's model is), or Δm (v̇ − g·ĥ) of a mass the model lacks.
HIDDEN_IN_TORQUES = {
    "rolling_resistance": ("force", 8.0,
                           lambda log, v, a, heading: np.tanh(v / 0.005)),
    "base_payload": ("mass", 1.5,
                     lambda log, v, a, heading: a + 9.81 * np.cos(heading)),
}


def test_every_diff_drive_effect_has_a_hidden_case():
    mobile = {name for name, cls in EFFECTS.items() if issubclass(cls, MobileEffect)}
    assert mobile == {"wheel_slip", "tether_force", *HIDDEN_IN_TORQUES}


@pytest.mark.parametrize("name", sorted(HIDDEN_IN_TORQUES))
def test_a_load_hidden_in_the_wheel_torques_is_named(crawler_logs, tmp_path, name):
    parameter, value, column = HIDDEN_IN_TORQUES[name]
    log = ReadLog(crawler_logs["wall-noisy"])
    table = log.table.copy()
    v = log.Signal("base/linear_velocity")
    a = dut._Derivative(log.t, v)
    force = value * column(log, v, a, log.Signal("base/yaw"))  # N along the heading
    for wheel in ("left_torque", "right_torque"):
        table[wheel] += 0.025 * force / 2  # each wheel pushes half, r = 2.5 cm
    path = WriteLog(table, tmp_path / "hidden.csv", log.columns)
    scenario = LoadSetup(FindAsset("scenarios/crawler_wall.yaml"))
    report = dut.RunDiffDriveGap(scenario, [ReadLog(path)]).report
    assert report["result"] == f"{name}@base"
    found = report["effects"][0]["parameters"][parameter]["value"]
    assert found == pytest.approx(value, rel=0.1)
