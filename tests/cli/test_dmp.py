"""`drakeloop dmp fit` and `rollout` as a user runs them: a logged demonstration
is imitated, and rolled out to a new goal and duration as a log."""

import json

import numpy as np
import pandas as pd

from drakeloop.cli import main
from drakeloop.logs import ColumnSpec, ReadLog, WriteLog


def _Demonstration(path):
    t = np.arange(0.0, 1.5005, 0.001)
    s = t / 1.5
    jerk = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    WriteLog(pd.DataFrame(dict(t=t, a=0.2 + 0.8 * jerk, b=-1.0 + 0.3 * jerk,
                               u=np.cos(t))), path,
             dict(a=ColumnSpec("shoulder/position", "rad", "measurement"),
                  b=ColumnSpec("elbow/position", "rad", "measurement"),
                  u=ColumnSpec("shoulder/effort", "N·m", "input")))
    return t, jerk


def test_a_logged_motion_is_imitated_and_rolled_out_to_a_new_goal(tmp_path, capsys):
    t, jerk = _Demonstration(tmp_path / "demo.csv")
    before = (tmp_path / "demo.csv").read_bytes()
    assert main(["dmp", "fit", "--log", str(tmp_path / "demo.csv"), "--weights", "25",
                 "--out", str(tmp_path / "fit")]) == 0
    fit = json.loads((tmp_path / "fit" / "fit.json").read_text())
    assert fit["signals"] == ["shoulder/position", "elbow/position"]  # not the effort
    assert max(fit["rmse"].values()) < 1e-3
    assert (tmp_path / "demo.csv").read_bytes() == before
    assert main(["dmp", "rollout", "--dmp", str(tmp_path / "fit"), "--goal", "1.2,-0.1",
                 "--tau", "3", "--out", str(tmp_path / "roll")]) == 0
    log = ReadLog(tmp_path / "roll" / "rollout.csv")
    position = log.Signal("shoulder/position_reference")
    # Twice as slow, scaled to the new amplitudes: 1.0 and 0.9 rad instead of 0.8 and 0.3.
    np.testing.assert_allclose(position[::2], 0.2 + 1.0 * jerk, atol=2e-3)
    np.testing.assert_allclose(log.Signal("elbow/position_reference")[::2],
                               -1.0 + 0.9 * jerk, atol=2e-3)
    assert log.columns[log.Column("shoulder/velocity_reference")].unit == "rad/s"
    assert (tmp_path / "roll" / "rollout.png").stat().st_size > 10_000
    assert "shoulder/position: reproduction RMSE" in capsys.readouterr().out


def _Lines(path):
    return path.read_text().splitlines()


def test_strike_improvement_lowers_the_landing_error_and_resumes_where_it_stopped(
        tmp_path, capsys):
    """PI^BB, batches of 3: the demonstration lands 23.8 cm from the target; the
    best of 6 rollouts, 8.1 cm (measured). Resumed to 9, the first run's records
    stay as they were and only the 3 missing rollouts run."""
    out = tmp_path / "improve"
    argv = ["dmp", "improve", "--task", "strike", "--batch", "3", "--no-recording",
            "--out", str(out)]
    assert main(argv + ["--budget", "6"]) == 0
    first = json.loads((out / "summary.json").read_text())
    assert first["best_error_m"] < 0.5 * first["demonstration_error_m"]
    assert first["demonstration_error_m"] > 0.2
    kept = _Lines(out / "trials.jsonl")
    assert main(argv + ["--budget", "9"]) == 2  # a folder that holds a run
    assert "--resume" in capsys.readouterr().err
    assert main(argv + ["--budget", "9", "--resume"]) == 0
    lines = _Lines(out / "trials.jsonl")
    assert lines[:len(kept)] == kept
    trials = [json.loads(line) for line in lines if '"kind": "trial"' in line]
    assert sorted((t["round"], t["candidate"]) for t in trials) == [
        (r, c) for r in range(3) for c in range(3)]
    again = json.loads((out / "summary.json").read_text())
    assert again["best_error_m"] <= first["best_error_m"]
    assert main(argv + ["--budget", "9", "--resume", "--seed", "1"]) == 2
    assert "other settings" in capsys.readouterr().err


def test_a_resumed_bo_improvement_takes_its_recorded_rounds_without_proposing_again(
        tmp_path, monkeypatch):
    """BO's proposals follow from the rollouts alone: resumed from 6 to 9
    rollouts, round 1 (a GP fit and an acquisition) is read from the store, and
    only round 2 is proposed."""
    from drakeloop.optimisation import bayes_tuner
    out = tmp_path / "bo"
    argv = ["dmp", "improve", "--task", "strike", "--method", "bo", "--batch", "3",
            "--no-recording", "--out", str(out)]
    assert main(argv + ["--budget", "6"]) == 0
    kept = _Lines(out / "trials.jsonl")
    proposed = []
    propose = bayes_tuner.ProposeBatch
    monkeypatch.setattr(bayes_tuner, "ProposeBatch",
                        lambda *a, **k: proposed.append(len(a[1])) or propose(*a, **k))
    assert main(argv + ["--budget", "9", "--resume"]) == 0
    assert proposed == [6]  # round 2 only, from the 6 rollouts done
    lines = _Lines(out / "trials.jsonl")
    assert lines[:len(kept)] == kept
    assert sum('"kind": "trial"' in line for line in lines) == 9
