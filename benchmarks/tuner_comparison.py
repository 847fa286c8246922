"""Bayesian optimisation against random search, Optuna's TPE and CMA-ES on the
contact experiment's cost, with the same budget and seeds.

Prints the median (over seeds) best cost after 10, 30 and 60 evaluations (or
the budget) for each method, and checks the target: BO at 30 evaluations within
5 % of the best cost random search finds with `--random-budget` (300).

Random search, TPE and CMA-ES need a number for a failed run: they get 1.5 × the
worst cost seen so far (a stated penalty); BO keeps failures out of its GP (see
`optimisation/bayes_tuner.py`). Evaluations run on 2 local worker processes.

    .venv/bin/python benchmarks/tuner_comparison.py [--seeds 5] [--budget 60]
        [--random-budget 300] [--duration 15] [--bo-batch 1]

`--bo-batch 2` proposes two points per BO round (qUCB), so both workers run;
TPE asks for two per round and CMA-ES a population at a time.

Needs `optuna` and `cma` (pip install optuna cma).
"""

import argparse
import functools
import tempfile
import time

import numpy as np

from drakeloop.optimisation.bayes_tuner import Tuner, TunerSettings
from drakeloop.optimisation.contact_tuning import (
    Configure,
    EvaluateContactTask,
    TuningScenario,
)
from drakeloop.optimisation.executor import MakeExecutor
from drakeloop.optimisation.parametrisation import ImpedanceSpace
from drakeloop.optimisation.trial_store import TrialStore


class Evaluator:
    def __init__(self, executor, space):
        self.executor, self.space, self.worst = executor, space, None

    def Costs(self, units, seed):
        tasks = [dict(gains=self.space.Gains(self.space.FromUnit(u)),
                      seed=seed * 100000 + i) for i, u in enumerate(units)]
        results = self.executor.map(EvaluateContactTask, tasks)
        ok = [r["cost"] for r in results if r["status"] == "ok"]
        if ok:
            self.worst = max(ok + ([self.worst] if self.worst else []))
        penalty = 1.5 * (self.worst or 1e4)
        return [r["cost"] if r["status"] == "ok" else penalty for r in results]


def RandomSearch(evaluator, budget, seed):
    units = np.random.default_rng(seed).uniform(size=(budget, 7))
    return evaluator.Costs(units, seed)


def Tpe(evaluator, budget, seed):
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=seed))
    costs = []
    while len(costs) < budget:
        trials = [study.ask() for _ in range(min(2, budget - len(costs)))]
        units = [[t.suggest_float(f"u{i}", 0.0, 1.0) for i in range(7)]
                 for t in trials]
        for trial, cost in zip(trials, evaluator.Costs(units, seed + len(costs))):
            study.tell(trial, cost)
            costs.append(cost)
    return costs


def CmaEs(evaluator, budget, seed):
    import cma
    es = cma.CMAEvolutionStrategy(np.full(7, 0.5), 0.3, dict(
        bounds=[0.0, 1.0], seed=seed + 1, verbose=-9))
    costs = []
    while len(costs) < budget:
        units = es.ask()
        values = evaluator.Costs(units, seed + len(costs))
        es.tell(units, values)
        costs.extend(values)
    return costs[:budget]


def Bo(evaluator, budget, seed, batch):
    store = TrialStore(tempfile.mkdtemp(prefix="bo_"), resume=False)
    Tuner(evaluator.space, TunerSettings(budget=budget, initial=10, batch=batch,
                                         seed=seed),
          evaluator.executor, EvaluateContactTask, store).Run()
    return [t["cost"] if t["status"] == "ok" else np.inf for t in store.Trials()]


def BestAfter(costs, n):
    return float(np.min(costs[:n]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--budget", type=int, default=60)
    parser.add_argument("--random-budget", type=int, default=300)
    parser.add_argument("--duration", type=float, default=15.0)
    parser.add_argument("--bo-batch", type=int, default=1)
    args = parser.parse_args()
    scenario = TuningScenario(args.duration)
    Configure(scenario, "impedance")
    executor = MakeExecutor(2, initializer=Configure, initargs=(scenario, "impedance"))
    evaluator = Evaluator(executor, ImpedanceSpace())
    marks = [n for n in (10, 30, 60) if n <= args.budget]
    runs = {}
    bo = functools.partial(Bo, batch=args.bo_batch)
    for name, method, budget in (("bo", bo, args.budget),
                                 ("random", RandomSearch, args.random_budget),
                                 ("tpe", Tpe, args.budget),
                                 ("cma-es", CmaEs, args.budget)):
        runs[name] = []
        for seed in range(args.seeds):
            start = time.perf_counter()
            runs[name].append(method(evaluator, budget, seed))
            print(f"{name:7s} seed {seed}: best after " + ", ".join(
                f"{n}: {BestAfter(runs[name][-1], n):.1f}"
                for n in marks + ([budget] if budget not in marks else []))
                + f" ({time.perf_counter() - start:.0f} s)", flush=True)
        medians = [np.median([BestAfter(c, n) for c in runs[name]]) for n in marks]
        print(f"{name:7s} median best after " + ", ".join(
            f"{n}: {m:.1f}" for n, m in zip(marks, medians)), flush=True)
    executor.close()
    bo30 = np.median([BestAfter(c, 30) for c in runs["bo"]])
    random_all = np.median([BestAfter(c, args.random_budget) for c in runs["random"]])
    print(f"BO at 30: {bo30:.1f}; random search at {args.random_budget}: "
          f"{random_all:.1f}; BO / random = {bo30 / random_all:.3f} "
          f"(target <= 1.05)")


if __name__ == "__main__":
    main()
