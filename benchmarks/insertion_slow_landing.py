"""What the residual's action space can buy on the peak force: the scripted
slow landing (`learning.insertion.demonstration.SlowLanding`, the residual's
action written by hand, not learned: over the last 4 mm above the top the
correction rises 2 mm, the descent halved, and is given back once the nominal
reference has reached its press depth), against the nominal insertion, on the
same draws as `drakeloop insertion eval --seed S` (`EvaluationSetups`).
Its settings were chosen on draws 1000–1007 (8 of the default 100). Prints the
paired comparison `drakeloop insertion compare` prints (`ComparisonLines`) and
the ratio of the median peaks; with `--out DIR`, each run's episodes.csv as
`insertion eval` writes it (DIR/nominal, DIR/slow-landing), for `insertion
compare` against other evaluations of the same draws.

    .venv/bin/python benchmarks/insertion_slow_landing.py [--episodes 100] \
        [--seed 1000] [--workers 2] [--out DIR]
"""

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd

from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.learning.insertion.comparison import ComparePeakForces, ComparisonLines
from drakeloop.learning.insertion.demonstration import SlowLanding
from drakeloop.learning.insertion.evaluation import EvaluationSetups, Policy, RunEpisode
from drakeloop.optimisation.executor import MakeExecutor


def _Episode(item):
    setup, scripted = item
    press_depth = setup.search.press_depth
    act = ((lambda observation: SlowLanding(observation, press_depth)) if scripted
           else (lambda observation: np.zeros(3, np.float32)))
    return RunEpisode(setup, Policy(act))[0]


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, help="a new folder for the two tables")
    args = parser.parse_args(argv)
    if args.out is not None and args.out.exists():
        parser.error(f"--out {args.out} exists")
    draws = EvaluationSetups(LoadScenario("insertion"), args.episodes, args.seed)
    setups = [setup for setup, _ in draws]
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
    if args.out is not None:
        for name, table in (("nominal", nominal), ("slow-landing", scripted)):
            (args.out / name).mkdir(parents=True)
            pd.DataFrame([dict(episode=i, **row, **drawn) for i, (row, (_, drawn))
                          in enumerate(zip(table.to_dict("records"), draws))]).to_csv(
                args.out / name / "episodes.csv", index=False)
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
