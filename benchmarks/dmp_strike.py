"""Strike improvement: PI^BB against BoTorch proposals and CMA-ES (issue 21).

The arm6_strike scenario: the imitated demonstration lands 23.8 cm from the
target. Each method improves the weights of the pan and wrist-3 joints (16
parameters) in batches of 10 rollouts, 100 rollouts, seeds 0–4. Prints, per
method, the median over seeds of the best landing error after 25, 50 and 100
rollouts, how many seeds were below 2 cm at 50, and the wall time. Each run
keeps its folder (`OUT/<method>_<seed>`), and a rerun resumes them.

    .venv/bin/pip install -e '.[benchmarks]'   # cma
    .venv/bin/python benchmarks/dmp_strike.py [OUT] [--workers 2] [--methods pibb,bo]
        [--budget 100] [--seeds 5]

A BO round (its GP and qLogNEI proposal of 10 points in 16 dimensions, one thread
per worker) costs minutes beside another worker, so BO may be run to a smaller
budget; the table says what each method ran.
"""

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

METHODS, SEEDS, BUDGET, BATCH = ("pibb", "bo", "cmaes"), range(5), 100, 10
CHECKPOINTS = (25, 50, 100)


def Run(job):
    method, seed, out, budget = job
    from threadpoolctl import threadpool_limits

    from drakeloop.diagrams.scenario import LoadScenario
    from drakeloop.learning.primitives.improvement import Improve, ImprovementSettings
    threadpool_limits(1)
    folder = Path(out) / f"{method}_{seed}"
    start = time.perf_counter()
    Improve(LoadScenario("arm6_strike").setup, folder, resume=folder.exists(),
            settings=ImprovementSettings(method=method, budget=budget, batch=BATCH,
                                         seed=seed))
    costs = [json.loads(line)["cost"] for line in (folder / "trials.jsonl").open()
             if '"kind": "trial"' in line][:budget]
    demonstration = json.loads((folder / "summary.json").read_text())[
        "demonstration_error_m"]
    return method, seed, np.minimum.accumulate(costs), demonstration, \
        time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out", nargs="?", default="/tmp/dmp_strike_benchmark")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--methods", default=",".join(METHODS))
    parser.add_argument("--budget", type=int, default=BUDGET)
    parser.add_argument("--seeds", type=int, default=len(SEEDS))
    args = parser.parse_args()
    methods, seeds = args.methods.split(","), range(args.seeds)
    jobs = [(m, s, args.out, args.budget) for m in methods for s in seeds]
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(Run, jobs))
    print(f"strike, {args.budget} rollouts in batches of {BATCH}, seeds {list(seeds)}; "
          f"demonstration {100 * results[0][3]:.1f} cm from the target")
    checkpoints = [n for n in CHECKPOINTS if n <= args.budget]
    print(f"{'method':8s} " + " ".join(f"{'median @' + str(n):>11s}" for n in checkpoints)
          + f" {'<2 cm @50':>10s} {'first <2 cm (median)':>21s} {'wall s':>7s}")
    for method in methods:
        rows = [r for r in results if r[0] == method]
        curves = np.array([r[2] for r in rows])
        below = [int(np.argmax(c < 0.02)) + 1 if np.any(c < 0.02) else None for c in curves]
        reached = sorted(b for b in below if b is not None)
        first = (f"{np.median(reached):.0f} ({len(reached)}/{len(rows)})" if reached
                 else "never")
        print(f"{method:8s} " + " ".join(
            f"{100 * np.median(curves[:, n - 1]):9.1f}cm" for n in checkpoints)
            + f" {sum(c[49] < 0.02 for c in curves):8d}/{len(rows)} {first:>21s}"
            + f" {sum(r[4] for r in rows):7.0f}")


if __name__ == "__main__":
    main()
