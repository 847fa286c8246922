"""What a tuning run costs: parallel evaluations and the tuner's own overhead.

Prints, measured in this one run on the tuning scenario (the contact experiment
with a noisy sensor, 15 s per run): the time of one evaluation; the wall time of
a batch of 8 evaluations on 1 and 2 local workers and on Ray (a local cluster of
2 CPUs) in 3 rounds that take turns, each executor started afresh in each round
and warm (its workers built their diagram in their initializer, before the
batch); the speed-up of 2 local workers over 1 and Ray's time over the local
pool's, fastest rounds and median; where a tick of one evaluation goes
(`tick_profile.TickProfile`); and the tuner's overhead per round (GP fit and
acquisition, q = 1 and q = 2 after 20 evaluations) relative to one evaluation.

    .venv/bin/python benchmarks/tuning_cost.py
"""

import time

import numpy as np
from cost_ratio import CostRatio
from tick_profile import TickProfile

from drakeloop.optimisation.bayes_tuner import ProposeBatch, TunerSettings
from drakeloop.optimisation.contact_tuning import (
    Configure,
    DefaultGains,
    EvaluateContactTask,
    TuningScenario,
)
from drakeloop.optimisation.executor import MakeExecutor, RayExecutor

BATCH = 8


def main(rounds: int = 3) -> list[CostRatio]:
    """Prints the measurements; returns the two parallel ratios over `rounds`
    rounds (each round runs the batch once on each executor, in turn)."""
    scenario = TuningScenario()
    gains = DefaultGains(scenario, "impedance")
    Configure(scenario, "impedance")
    EvaluateContactTask(dict(gains=gains, seed=0))  # imports, first-run caches
    start = time.perf_counter()
    EvaluateContactTask(dict(gains=gains, seed=1))
    one = time.perf_counter() - start
    print(f"one evaluation: {one:.2f} s")
    tasks = [dict(gains=gains, seed=seed) for seed in range(2, 2 + BATCH)]
    initargs = (scenario, "impedance")
    executors = (
        ("1 local worker", lambda: MakeExecutor(1, initializer=Configure,
                                                initargs=initargs)),
        ("2 local workers", lambda: MakeExecutor(2, initializer=Configure,
                                                 initargs=initargs)),
        ("Ray, 2 CPUs", lambda: RayExecutor(None, Configure, initargs, 2)))
    walls = {name: [] for name, _ in executors}
    for round_ in range(rounds):
        for name, make in executors:
            # Each round starts each executor afresh (none idles beside another's
            # batch) and warms it before the clock starts.
            executor = make()
            executor.map(EvaluateContactTask, tasks[:2])  # every worker started
            start = time.perf_counter()
            executor.map(EvaluateContactTask, tasks)
            walls[name].append(time.perf_counter() - start)
            executor.close()
            print(f"round {round_ + 1}, batch of {BATCH}, {name}: "
                  f"{walls[name][-1]:.1f} s ({walls[name][-1] / BATCH:.2f} s per "
                  "evaluation)", flush=True)
    ratios = [CostRatio.FromRounds(
                  f"tuning batch of {BATCH}, 2 local workers over 1",
                  walls["1 local worker"], walls["2 local workers"], 1.8,
                  higher_is_better=True),
              CostRatio.FromRounds(
                  f"tuning batch of {BATCH}, Ray / 2 local workers",
                  walls["Ray, 2 CPUs"], walls["2 local workers"], 1.1)]
    for ratio in ratios:
        print(ratio.Line())
    ticks = round(scenario.duration / scenario.controller_period)
    ratios[0].profile = TickProfile(
        lambda: EvaluateContactTask(dict(gains=gains, seed=1)), ticks)
    print("where a controller tick of one evaluation goes (in this process, under "
          "cProfile):")
    print("\n".join(ratios[0].profile))
    rng = np.random.default_rng(0)
    X = rng.uniform(size=(20, 7))
    costs = 1000 + 500 * np.sum((X - 0.4) ** 2, axis=1) + rng.normal(0, 30, 20)
    ProposeBatch(X, costs, np.zeros((0, 7)), 1, TunerSettings(), seed=1)  # imports
    for q in (1, 2):
        start = time.perf_counter()
        ProposeBatch(X, costs, np.zeros((0, 7)), q, TunerSettings(), seed=0)
        overhead = time.perf_counter() - start
        print(f"tuner round (GP fit + acquisition, q = {q}, 20 points): "
              f"{overhead:.2f} s = {overhead / one:.2f} evaluations")
    return ratios


if __name__ == "__main__":
    main()
