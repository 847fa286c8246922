"""Strike improvement: PI^BB against BoTorch proposals and CMA-ES (issue 21).

The arm6_strike scenario: the imitated demonstration lands 23.8 cm from the
target. Each method improves the weights of the pan and wrist-3 joints (16
parameters) in batches of 10 rollouts, 100 rollouts, seeds 0–4. Prints, per
method, the median over seeds of the best landing error after 25, 50 and 100
rollouts, how many seeds were below 2 cm at 50, and the wall time. Each run
keeps its folder (`OUT/<method>_<seed>`), and a rerun resumes them.

    .venv/bin/pip install -e '.[benchmarks]'   # cma
    .venv/bin/python benchmarks/dmp_strike.py [OUT] [--workers 2]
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
    method, seed, out = job
    from threadpoolctl import threadpool_limits

    from drakeloop.diagrams.scenario import LoadScenario
    from drakeloop.learning.primitives.improvement import Improve, ImprovementSettings
    threadpool_limits(1)
    folder = Path(out) / f"{method}_{seed}"
    start = time.perf_counter()
    Improve(LoadScenario("arm6_strike").setup, folder, resume=folder.exists(),
            settings=ImprovementSettings(method=method, budget=BUDGET, batch=BATCH,
                                         seed=seed))
    costs = [json.loads(line)["cost"] for line in (folder / "trials.jsonl").open()
             if '"kind": "trial"' in line]
    demonstration = json.loads((folder / "summary.json").read_text())[
        "demonstration_error_m"]
    return method, seed, np.minimum.accumulate(costs), demonstration, \
        time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out", nargs="?", default="/tmp/dmp_strike_benchmark")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    jobs = [(m, s, args.out) for m in METHODS for s in SEEDS]
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(Run, jobs))
    print(f"strike, {BUDGET} rollouts in batches of {BATCH}, seeds {list(SEEDS)}; "
          f"demonstration {100 * results[0][3]:.1f} cm from the target")
    print(f"{'method':8s} " + " ".join(f"{'median @' + str(n):>11s}" for n in CHECKPOINTS)
          + f" {'<2 cm @50':>10s} {'first <2 cm (median)':>21s} {'wall s':>7s}")
    for method in METHODS:
        rows = [r for r in results if r[0] == method]
        curves = np.array([r[2] for r in rows])
        below = [int(np.argmax(c < 0.02)) + 1 if np.any(c < 0.02) else None for c in curves]
        reached = sorted(b for b in below if b is not None)
        first = f"{np.median(reached):.0f} ({len(reached)}/5)" if reached else "never"
        print(f"{method:8s} " + " ".join(
            f"{100 * np.median(curves[:, n - 1]):9.1f}cm" for n in CHECKPOINTS)
            + f" {sum(c[49] < 0.02 for c in curves):8d}/5 {first:>21s}"
            + f" {sum(r[4] for r in rows):7.0f}")


if __name__ == "__main__":
    main()
