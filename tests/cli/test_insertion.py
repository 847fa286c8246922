"""`drakeloop insertion eval` end to end: what it writes agrees with itself and
with the run."""

import json

import pandas as pd

from drakeloop.cli import main


def test_eval_writes_the_episodes_their_summary_and_a_plot(tmp_path, capsys):
    out = tmp_path / "eval"
    assert main(["insertion", "eval", "--episodes", "1", "--no-randomise",
                 "--friction", "0.25", "--out", str(out)]) == 0
    table = pd.read_csv(out / "episodes.csv")
    summary = json.loads((out / "summary.json").read_text())
    (row,) = table.to_dict("records")
    # the nominal setup: the hole where the arm believes it, a straight drop
    assert row["success"] and row["depth"] >= 0.02
    assert row["fixture.friction"] == 0.25
    assert row["fixture.hydroelastic_modulus"] == 1.0e9  # scale 1
    assert summary["successes"] == 1 and summary["success_rate"] == 1.0
    assert summary["time_median"] == row["time"]
    assert summary["peak_force_max"] == summary["peak_force_p99"] == row["peak_force"]
    assert json.loads((out / "status.json").read_text())["state"] == "complete"
    assert (out / "episodes.png").stat().st_size > 10_000
    # a recording of the success, none of a failure (there was none)
    assert "meshcat" in (out / "success.html").read_text()[:100_000].lower()
    assert not (out / "failure.html").exists()
    assert "1 of 1 episodes in (100 %)" in capsys.readouterr().out


def test_episodes_on_two_workers_are_the_episodes_run_here(tmp_path):
    import numpy as np

    from drakeloop.diagrams.scenario import DrawSetup, LoadScenario
    from drakeloop.learning.insertion.evaluation import PolicyFunction, RunEpisode
    out = tmp_path / "eval"
    assert main(["insertion", "eval", "--episodes", "2", "--workers", "2", "--seed", "5",
                 "--no-recordings", "--out", str(out)]) == 0
    table = pd.read_csv(out / "episodes.csv")
    assert list(table.episode) == [0, 1]
    # episode 1 draws with seed 5 + 1 (and a scale-1 stiffness)
    setup, drawn = DrawSetup(LoadScenario("insertion"), np.random.default_rng(6))
    assert table.loc[1, "hole.offset_x"] == drawn["hole.offset_x"]
    row, _ = RunEpisode(setup, PolicyFunction("nominal"))
    for name in ("success", "peak_force", "depth", "reward"):
        assert table.loc[1, name] == row[name], name


def test_a_stopped_eval_resumed_is_the_run_it_would_have_been(tmp_path, capsys):
    """An evaluation of 1 episode resumed to 3 writes what one of 3 writes;
    a resume of other settings or of a table whose draws were changed is
    refused, and the folder is left as it was."""
    whole, stopped = tmp_path / "whole", tmp_path / "stopped"
    options = ["insertion", "eval", "--seed", "3", "--no-recordings"]
    assert main(options + ["--episodes", "3", "--workers", "2", "--out", str(whole)]) == 0
    assert main(options + ["--episodes", "1", "--out", str(stopped)]) == 0
    capsys.readouterr()
    assert main(options + ["--episodes", "3", "--out", str(stopped), "--resume"]) == 0
    assert "resuming: 1 of 3 episodes done" in capsys.readouterr().out
    for name in ("episodes.csv", "summary.json", "logs/episode_0002.csv"):
        assert (stopped / name).read_text() == (whole / name).read_text(), name
    assert json.loads((stopped / "status.json").read_text())["state"] == "complete"
    table = (stopped / "episodes.csv").read_text()
    assert main(options + ["--episodes", "3", "--friction", "0.2", "--out",
                           str(stopped), "--resume"]) == 2
    assert "other settings: friction" in capsys.readouterr().err
    tampered = pd.read_csv(stopped / "episodes.csv")
    tampered.loc[1, "hole.offset_x"] += 1e-4
    tampered.to_csv(stopped / "episodes.csv", index=False)
    changed = (stopped / "episodes.csv").read_text()
    assert changed != table
    assert main(options + ["--episodes", "4", "--out", str(stopped), "--resume"]) == 2
    assert "episode 1: hole.offset_x is" in capsys.readouterr().err
    assert (stopped / "episodes.csv").read_text() == changed
    assert not (stopped / "logs" / "episode_0003.csv").exists()


def test_a_process_loads_its_policy_once(monkeypatch):
    """The serial executor's initializer runs in the process that loaded the
    policy to check it: it keeps that one."""
    from drakeloop.learning.insertion import evaluation as insertion_eval
    loads = []
    monkeypatch.setattr(insertion_eval, "_WORKER", {})
    monkeypatch.setattr(insertion_eval, "PolicyFunction",
                        lambda policy: loads.append(policy) or (lambda o: o))
    first = insertion_eval.ConfigureWorker("folder_a")
    assert insertion_eval.ConfigureWorker("folder_a") is first
    insertion_eval.ConfigureWorker("folder_b")
    assert loads == ["folder_a", "folder_b"]


def test_eval_of_a_variable_impedance_policy_reports_its_stiffness(tmp_path):
    from drakeloop.learning.insertion.train import Train
    policy, out = tmp_path / "policy", tmp_path / "eval"
    Train(policy, 48, randomise=False, variable_impedance=True, rollout_steps=48)
    assert main(["insertion", "eval", "--policy", str(policy), "--episodes", "1",
                 "--no-randomise", "--no-recordings", "--out", str(out)]) == 0
    (row,) = pd.read_csv(out / "episodes.csv").to_dict("records")
    summary = json.loads((out / "summary.json").read_text())
    factors = [row[f"stiffness_scale_{axis}"] for axis in "xyz"]
    assert summary["variable_impedance"] is True
    assert summary["stiffness_scale_median"] == factors
    # each a mean of 2^e with e in [−1, 1], moved from 1 by the policy
    assert all(0.5 <= f <= 2.0 for f in factors) and factors != [1.0] * 3
    assert (out / "episodes.png").stat().st_size > 10_000  # with the stiffness panel


def test_train_offers_the_library_s_schedules_penalties_and_demonstrators():
    """The CLI names its choices without importing the training modules at
    start-up; they must be the ones those modules take."""
    import argparse

    from drakeloop.cli import Parser
    from drakeloop.learning.insertion.demonstration import DEMONSTRATORS
    from drakeloop.learning.insertion.train import (
        CURRICULUM_PENALTIES,
        LEARNING_RATE_SCHEDULES,
    )

    def Sub(parser, name):
        (action,) = [a for a in parser._actions
                     if isinstance(a, argparse._SubParsersAction)]
        return action.choices[name]
    train = Sub(Sub(Parser(), "insertion"), "train")
    choices = {a.dest: set(a.choices) for a in train._actions if a.choices}
    assert choices["lr_schedule"] == set(LEARNING_RATE_SCHEDULES)
    assert choices["curriculum_penalties"] == set(CURRICULUM_PENALTIES)
    assert choices["demonstrator"] == set(DEMONSTRATORS)
