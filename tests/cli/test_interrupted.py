"""Runs killed at a random moment (SIGKILL: no clean-up) and resumed: nothing
lost, nothing repeated."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from drakeloop.cli import main

ENTRY = "import sys; from drakeloop.cli import main; sys.exit(main())"


def _KillWhen(argv, ready, timeout=300.0):
    """Starts `drakeloop argv` and SIGKILLs it once `ready()` holds."""
    process = subprocess.Popen([sys.executable, "-c", ENTRY, *argv],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    start = time.monotonic()
    try:
        while not ready():
            if process.poll() is not None:
                pytest.fail(f"the run ended (exit {process.returncode}) before it "
                            "could be killed")
            if time.monotonic() - start > timeout:
                pytest.fail("the run never got far enough to be killed")
            time.sleep(0.05)
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait()


def _State(out):
    return json.loads((out / "status.json").read_text())["state"]


def _Records(path):
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines()
            if line.endswith("}")]


@pytest.mark.parametrize("after", [1, 3])
def test_tuning_killed_after_some_evaluations_resumes_without_repeats(tmp_path, after):
    out = tmp_path / "tune"
    argv = ["tune", "contact-1d", "--budget", "6", "--initial", "4", "--duration",
            "1.0", "--recheck", "1", "--seed", "3", "--out", str(out)]
    store = out / "trials.jsonl"
    _KillWhen(argv, lambda: sum(r.get("kind") == "trial"
                                for r in _Records(store)) >= after)
    killed = [r for r in _Records(store) if r.get("kind") == "trial"]
    assert len(killed) < 6  # it did stop early
    assert _State(out) == "partial"
    assert main([*argv, "--resume"]) == 0
    assert _State(out) == "complete"
    trials = [r for r in _Records(store) if r["kind"] == "trial"]
    keys = [(t["round"], t["candidate"], t["repeat"]) for t in trials]
    assert len(trials) == 6 and len(set(keys)) == 6  # none lost, none repeated
    assert trials[:len(killed)] == killed  # what was done was kept as it was
    assert json.loads((out / "summary.json").read_text())["evaluations"] == 6
    # the best points' force traces: kept from the trials the resumed process ran,
    # the same as when a run with nothing to do runs every one of them again
    plotted = (out / "best_forces.png").read_bytes()
    assert main([*argv, "--resume"]) == 0
    assert (out / "best_forces.png").read_bytes() == plotted


def test_crawler_training_killed_after_a_checkpoint_resumes_from_it(tmp_path):
    out = tmp_path / "ppo"
    argv = ["crawler", "train", "--env", "ideal", "--steps", "1024",
            "--checkpoint-every", "512", "--lr-schedule", "constant", "--out", str(out)]
    # checkpoints on the 512-step rollouts' ends, so the resumed run ends at 1024
    checkpoints = out / "checkpoints"
    _KillWhen(argv, lambda: len(list(checkpoints.glob("ppo_*_steps.pt"))) >= 1)
    assert not (out / "policy.json").exists()  # killed before the end
    assert _State(out) == "partial"
    assert main(argv) == 0
    assert _State(out) == "complete"
    meta = json.loads((out / "policy.json").read_text())
    assert meta["steps"] == 1024
    rows = (out / "training.csv").read_text().strip().splitlines()[1:]
    steps = [int(r.split(",")[0]) for r in rows]
    assert steps == sorted(set(steps)) and steps[-1] == 1024  # no rollout twice
    assert os.path.getsize(out / "policy.pt") > 0


@pytest.mark.parametrize("after", [1, 4])
def test_strike_improvement_killed_mid_batch_resumes_without_repeats(tmp_path, after):
    out = tmp_path / "strike"
    argv = ["dmp", "improve", "--task", "strike", "--budget", "6", "--batch", "3",
            "--no-recording", "--out", str(out)]
    store = out / "trials.jsonl"
    _KillWhen(argv, lambda: sum(r.get("kind") == "trial"
                                for r in _Records(store)) >= after)
    killed = [r for r in _Records(store) if r.get("kind") == "trial"]
    assert len(killed) < 6 and _State(out) == "partial"
    assert not (out / "summary.json").exists()
    assert main([*argv, "--resume"]) == 0
    trials = [r for r in _Records(store) if r["kind"] == "trial"]
    keys = [(t["round"], t["candidate"]) for t in trials]
    assert len(trials) == 6 and len(set(keys)) == 6  # none lost, none repeated
    assert trials[:len(killed)] == killed
    assert _State(out) == "complete"
    assert json.loads((out / "summary.json").read_text())["rollouts"] == 6
