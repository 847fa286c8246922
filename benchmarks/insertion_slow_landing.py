"""What the residual's action space can buy on the peak force: a scripted
correction that slows the landing, against the nominal insertion, on the same
draws as `drakeloop insertion eval --seed S` (episode i drawn with S + i).

The nominal approach drives the reference down at 10 mm/s to 4 mm below the
top; in most episodes the 10 ms peak force is the press as the peg lands and
the reference goes on down at that speed (2.1–2.5 s). `SlowLanding` is the
residual environment's action written by hand, not learned: from the first
control period the tip is within `NEAR` of the believed top, +1 in z for `UP`
periods (the descent halved: the correction rises at 5 mm/s, 2 mm in all),
`HOLD` periods of nothing, then −½ for 2·`UP` periods (the 2 mm given back at
2.5 mm/s), then nothing. Its settings were chosen on draws 1000–1007 (8 of the
default 100). Prints the paired comparison `drakeloop insertion compare` prints
(`ComparisonLines`) and the ratio of the median peaks.

    .venv/bin/python benchmarks/insertion_slow_landing.py [--episodes 100] \
        [--seed 1000] [--workers 2]
"""

import argparse
import time

import numpy as np
import pandas as pd

from drakeloop.diagrams.scenario import DrawSetup, LoadScenario
from drakeloop.learning.insertion_comparison import ComparePeakForces, ComparisonLines
from drakeloop.learning.insertion_eval import Policy, RunEpisode
from drakeloop.optimisation.executor import MakeExecutor
from drakeloop.systems.controllers.insertion_observation import POSITION_SCALE

NEAR = 0.004  # m above the believed top
UP, HOLD = 4, 3  # control periods


class SlowLanding:
    """One episode's scripted action (3,) from the observation (its tip height,
    `Observe`'s third entry, cm); a new one for each episode."""

    def __init__(self):
        self._periods = None  # since the tip first came within NEAR

    def __call__(self, observation):
        if self._periods is None and observation[2] < NEAR * POSITION_SCALE:
            self._periods = 0
        action = np.zeros(3, np.float32)
        if self._periods is not None:
            n = self._periods
            if n < UP:
                action[2] = 1.0
            elif UP + HOLD <= n < 3 * UP + HOLD:
                action[2] = -0.5
            self._periods += 1
        return action


def _Episode(item):
    setup, scripted = item
    act = SlowLanding() if scripted else (lambda observation: np.zeros(3, np.float32))
    return RunEpisode(setup, Policy(act))[0]


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    scenario = LoadScenario("insertion")
    setups = [DrawSetup(scenario, np.random.default_rng(args.seed + i))[0]
              for i in range(args.episodes)]
    executor = MakeExecutor(args.workers)
    start = time.perf_counter()
    try:
        rows = executor.map(_Episode, [(s, scripted) for scripted in (False, True)
                                       for s in setups])
    finally:
        executor.close()
    wall = time.perf_counter() - start
    nominal, scripted = (pd.DataFrame(rows[i * args.episodes:(i + 1) * args.episodes])
                         for i in range(2))
    result = ComparePeakForces(nominal, scripted)
    print(f"{args.episodes} draws (seeds {args.seed}–{args.seed + args.episodes - 1}), "
          f"both runs in {wall / 60:.1f} min on {args.workers} workers; baseline: the "
          "nominal, candidate: the slow landing")
    print("\n".join(ComparisonLines(result)))
    peak = result["peak_force"]
    print(f"median peak ratio slow landing / nominal: "
          f"{peak['candidate']['median'] / peak['baseline']['median']:.2f}")
    return result


if __name__ == "__main__":
    main()
