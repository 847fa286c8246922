"""The ANYmal slides' experiment, from simulation to another simulation: a
policy trained with the ideal actuator and one trained with the actuator net,
each evaluated on its own training distribution and both on the machine
neither trained on (`assets/scenarios/anymal_unseen.yaml`: the net, inertial
draws outside the training ranges, 5 ms of sensing delay).

Prints one table (measured in this run): per policy and machine, the episodes
and falls, the mean speed and yaw-rate tracking errors over the grid of
held commands (forward 0–1.5 m/s × yaw rate ±1 rad/s, scored after 2 s, on
the episodes that did not fall), the same on forward commands ≤ 1.0 m/s (the
issue's target range), and the mean forward speed reached on the 1.5 m/s
command; writes `experiment.json` into --out.

    .venv/bin/python benchmarks/locomotion_experiment.py --ideal DIR --net DIR \\
        --actuator-model out/anymal-net --episodes 100 --out out/locomotion-experiment
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np

from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.learning.locomotion.evaluation import Evaluate, Summary
from drakeloop.learning.locomotion.policy import Policy


def _Row(episodes):
    summary = Summary(episodes)
    slow = [e for e in episodes if e.command[0] <= 1.0 and e.fell_at is None]
    fast = [e.mean_speed for e in episodes if e.command[0] == 1.5 and e.fell_at is None]
    return summary["all"] | dict(
        speed_error_to_1=float(np.mean([e.speed_error for e in slow])) if slow else None,
        yaw_rate_error_to_1=float(np.mean([e.yaw_rate_error for e in slow])) if slow
        else None,
        speed_at_1_5=float(np.mean(fast)) if fast else None)


def PlotTraining(folders: dict, path: Path) -> Path:
    """Each run's mean reward per step and falls per rollout against its steps
    (from its training.csv)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    for name, folder in folders.items():
        table = pd.read_csv(Path(folder) / "training.csv")
        smooth = table.rolling(20, min_periods=1).mean()
        left.plot(table["steps"], smooth["mean_reward"], label=name)
        right.plot(table["steps"], smooth["episodes_ended"], label=name)
    left.set(xlabel="environment steps", ylabel="mean reward a step (20 rollouts)")
    right.set(xlabel="environment steps",
              ylabel="episodes ended a rollout (20)\nfalls and 10 s time-outs")
    left.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _Text(value, digits=3):
    return "—" if value is None else f"{value:.{digits}g}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--ideal", type=Path, required=True)
    parser.add_argument("--net", type=Path, required=True)
    parser.add_argument("--actuator-model", type=Path, required=True)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--rows", default="ideal:own,ideal:unseen,net:own,net:unseen",
                        help="which policy:machine rows to run")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    model = f"actuator_model={args.actuator_model}"
    machines = {
        "ideal (its training)": LoadScenario("anymal").setup,
        "net (its training)": LoadScenario("anymal", overrides=[
            "actuator=actuator_net", model]).setup,
        "unseen": LoadScenario("anymal_unseen", overrides=[model]).setup,
    }
    folders = dict(ideal=args.ideal, net=args.net)
    args.out.mkdir(parents=True, exist_ok=True)
    PlotTraining(folders, args.out / "training.png")
    runs = []
    for row in args.rows.split(","):
        name, machine = row.split(":")
        runs.append((name, folders[name], f"{name} (its training)" if machine == "own"
                     else "unseen"))
    table = []
    for name, folder, machine in runs:
        policy = Policy(folder)
        start = time.perf_counter()
        episodes = Evaluate(policy, machines[machine], args.episodes, args.duration,
                            seed=1000)
        table.append(dict(policy=name, steps=policy.meta["steps"], machine=machine,
                          wall_s=time.perf_counter() - start) | _Row(episodes))
        print(f"{name} on {machine}: {time.perf_counter() - start:.0f} s", flush=True)
    print("\n| policy (steps) | machine | falls | speed error (m/s) | yaw-rate error (rad/s) "
          "| speed error, ≤ 1 m/s | yaw-rate error, ≤ 1 m/s | speed on 1.5 m/s |")
    print("|---|---|---|---|---|---|---|---|")
    for row in table:
        print(f"| {row['policy']} ({row['steps']}) | {row['machine']} | "
              f"{row['falls']} / {row['episodes']} | {_Text(row['speed_error'])} | "
              f"{_Text(row['yaw_rate_error'])} | {_Text(row['speed_error_to_1'])} | "
              f"{_Text(row['yaw_rate_error_to_1'])} | {_Text(row['speed_at_1_5'])} |")
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "experiment.json").write_text(json.dumps(table, indent=2) + "\n")
    print(f"episodes of {args.duration:g} s, seeds from 1000; written to {args.out}")


if __name__ == "__main__":
    main()
