"""`drakeloop tune contact-1d`: a Bayesian-optimisation run of the contact
experiment's gains, its outputs and its re-check.

The output folder gets `trials.jsonl` (every proposal and evaluation, as they
happen), `run.json` (the settings; a resumed run must match them), `best.yaml`
(the best point's gains as scenario fields, for `drakeloop experiment --params`),
`status.json` (partial until the run's last output is written, then complete),
`summary.json` (best point, its re-check over fresh seeds, the default gains over
the same seeds), `best_so_far.png`, `best_forces.png` (the force traces of the
successive best-so-far points, as figure 3.5 of the thesis: the traces their
trials recorded, run again only for a resumed run's earlier trials) and `table.md`
(iteration, cost and the five metrics of those points, as table 3.2).

With `randomise` (a scenario's `randomise` entries, applied to the tuning
scenario), the cost tuned is the expected cost over the randomised scenarios:
`repeats` draws are made once for the run (seeded), repeat r of every point runs
at draw r, and the re-check runs the best and the default gains at `recheck`
fresh draws.
"""

import dataclasses
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import yaml

from drakeloop.diagrams.scenario import DrawSetup, Scenario, ValidateScenario
from drakeloop.errors import InputError
from drakeloop.optimisation.bayes_tuner import (
    BestPoint,
    EvaluationSeed,
    Tuner,
    TunerSettings,
)
from drakeloop.optimisation.contact_tuning import (
    Configure,
    DefaultGains,
    EvaluateContactTask,
    EvaluateContactTrial,
    GainsAsParams,
    TuningScenario,
)
from drakeloop.optimisation.executor import BACKENDS, MakeBackendExecutor
from drakeloop.optimisation.parametrisation import SPACES
from drakeloop.optimisation.trial_store import TrialStore
from drakeloop.run_status import MarkRun

RECHECK_STREAM = 2 ** 31 - 1  # the "round" of the re-check's seeds
DRAW_STREAM = 2 ** 31 - 2  # of the scenario draws
METRICS = ("peak_force", "settling_time", "contact_loss_time", "transient_quality",
           "settling_quality")


def _CheckRun(out: Path, run: dict, resume: bool):
    path = out / "run.json"
    if resume and path.exists():
        before = json.loads(path.read_text())
        changed = {k: (before.get(k), v) for k, v in run.items()
                   if k not in ("backend", "budget") and before.get(k) != v}
        if changed:
            raise InputError(f"{path}: --resume with other settings than the run "
                             f"had: {changed}")
    out.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(run, indent=2))


def TuneContact(out, *, controller="impedance", settings=TunerSettings(),
                backend="local", workers=1, address=None, duration=None,
                resume=False, recheck=5, randomise=None,
                progress: Callable[[dict], None] | None = None) -> dict:
    """Runs (or resumes) the tuning and writes its outputs; returns the summary.
    `randomise`: {field path: distribution} of the tuning scenario, or None."""
    out = Path(out)
    if controller not in SPACES:
        raise InputError(f"--controller '{controller}': use one of {sorted(SPACES)}")
    settings.Check()
    if recheck < 1:
        raise InputError(f"--recheck must be >= 1 (fresh seeds), got {recheck}")
    if backend not in BACKENDS:
        raise InputError(f"--backend '{backend}': use one of {BACKENDS}")
    scenario = TuningScenario(duration)
    draws = recheck_draws = None
    if randomise:
        if settings.repeats < 2:
            raise InputError("--randomise needs --repeats >= 2: each point's expected "
                             "cost is its mean over that many scenario draws")
        draws, recheck_draws = _Draws(scenario, randomise, settings.seed,
                                      (settings.repeats, recheck))
    space = SPACES[controller]()
    store = TrialStore(out, resume=resume)
    _CheckRun(out, dict(controller=controller, duration=scenario.duration,
                        backend=backend, **vars(settings),
                        randomise=_AsJson(randomise), draws=draws), resume)
    MarkRun(out, "partial", evaluations=len(store.Trials()), budget=settings.budget)
    executor = MakeBackendExecutor(backend, workers, address=address,
                                   initializer=Configure, initargs=(scenario, controller))
    try:
        tuner = Tuner(space, settings, executor, EvaluateContactTrial, store, progress,
                      draws=draws, unstored=("force",))
        tuner.Run()
        best = BestPoint(store.Trials(), settings.repeats)
        if best is None:
            raise RuntimeError(f"{store.path}: no point had all its repeats succeed")
        summary = _Summarise(out, store, best, space, settings, scenario, controller,
                             executor, recheck, recheck_draws, tuner.unstored)
        MarkRun(out, "complete", evaluations=summary["evaluations"],
                budget=settings.budget)
    finally:
        executor.close()
    return summary


def _Draws(scenario, randomise: dict, seed: int, counts) -> list[list[dict]]:
    """Lists of `counts` draws ({path: value}) of the randomised scenario, seeded
    by `seed`, each validated (an entry or a draw the setup refuses is named)."""
    nominal = ValidateScenario(Scenario(scenario, dict(randomise)))
    rng = np.random.default_rng([seed, DRAW_STREAM])
    return [[DrawSetup(nominal, rng)[1] for _ in range(n)] for n in counts]


def _AsJson(randomise) -> dict | None:
    if not randomise:
        return None
    return {path: dict(distribution=type(d).__name__, **dataclasses.asdict(d))
            for path, d in sorted(randomise.items())}


def _Summarise(out, store, best, space, settings, scenario, controller, executor,
               recheck, recheck_draws=None, kept=None):
    """Writes best.yaml, summary.json, the plots and the table. `kept`: the
    force traces of the trials this process ran ((round, candidate, repeat) →
    {"force": ...}); the best points' others (a resumed run's earlier trials)
    are run again."""
    round_, candidate, mean, group = best
    gains = group[0]["gains"]
    (out / "best.yaml").write_text(yaml.safe_dump(
        GainsAsParams(gains, controller), sort_keys=False, default_flow_style=None))
    default = DefaultGains(scenario, controller)
    # fresh seeds (and draws): a stream no round uses; the same for the best and
    # the defaults
    tasks = [dict(gains=g, seed=EvaluationSeed(settings.seed, RECHECK_STREAM, 0, r))
             | ({} if recheck_draws is None else dict(draw=recheck_draws[r]))
             for g in (gains, default) for r in range(recheck)]
    results = executor.map(EvaluateContactTask, tasks)

    def Stats(part):
        costs = [r["cost"] for r in part if r["status"] == "ok"]
        return dict(mean=float(np.mean(costs)) if costs else None,
                    std=float(np.std(costs)) if costs else None,
                    succeeded=len(costs), runs=len(part))

    trials = store.Trials()
    summary = dict(
        controller=controller, evaluations=len(trials),
        failed=sum(t["status"] != "ok" for t in trials),
        best=dict(round=round_, candidate=candidate, mean_cost=mean,
                  theta=dict(zip(space.names, group[0]["theta"])), gains=gains),
        recheck=Stats(results[:recheck]), default_gains=Stats(results[recheck:]),
        recheck_draws=recheck_draws)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    history = BestSoFar(trials, settings.repeats)
    kept = kept or {}
    again = [h for h in history if h["trial"] not in kept]
    rerun = dict(zip([h["trial"] for h in again], executor.map(EvaluateContactTask, [
        dict(gains=h["gains"], seed=h["seed"], keep_force=True)
        | ({"draw": h["draw"]} if h["draw"] else {}) for h in again])))
    forces = [dict(status="ok") | kept[h["trial"]] if h["trial"] in kept
              else rerun[h["trial"]] for h in history]
    _PlotBestSoFar(out / "best_so_far.png", trials, history,
                   summary["default_gains"]["mean"])
    _PlotForces(out / "best_forces.png", history, forces)
    (out / "table.md").write_text(_Table(history))
    return summary


def BestSoFar(trials: list[dict], repeats: int) -> list[dict]:
    """The points that became the best (lowest mean over all their repeats), in
    order: evaluation count when they did, mean cost and metrics, gains, seed
    and draw of one of their trials, and that trial's (round, candidate,
    repeat)."""
    groups, history, best = {}, [], None
    for count, t in enumerate(trials, start=1):
        key = (t["round"], t["candidate"])
        groups.setdefault(key, []).append(t)
        group = groups[key]
        if len(group) < repeats or any(g["status"] != "ok" for g in group):
            continue
        mean = float(np.mean([g["cost"] for g in group]))
        if best is None or mean < best:
            best = mean
            metrics = {m: float(np.mean([g["metrics"][m] for g in group]))
                       for m in METRICS}
            history.append(dict(iteration=count, cost=mean, metrics=metrics,
                                gains=group[0]["gains"], seed=group[0]["seed"],
                                draw=group[0].get("draw"),
                                trial=(*key, group[0]["repeat"])))
    return history


def _Table(history) -> str:
    lines = ["| iteration | cost | PF (N) | ST (ms) | LCT (ms) | QC (N²) | QS (N²) |",
             "|---|---|---|---|---|---|---|"]
    for h in history:
        m = h["metrics"]
        lines.append(f"| {h['iteration']} | {h['cost']:.1f} | {m['peak_force']:.1f} | "
                     f"{1e3 * m['settling_time']:.0f} | "
                     f"{1e3 * m['contact_loss_time']:.0f} | "
                     f"{m['transient_quality']:.2f} | {m['settling_quality']:.4f} |")
    return "\n".join(lines) + "\n"


def _PlotBestSoFar(path, trials, history, default_cost):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    ok = [(i, t["cost"]) for i, t in enumerate(trials, start=1) if t["status"] == "ok"]
    failed = [i for i, t in enumerate(trials, start=1) if t["status"] != "ok"]
    if ok:
        ax.plot(*zip(*ok), "o", ms=3, color="0.6", label="evaluations")
    steps = [(h["iteration"], h["cost"]) for h in history]
    x = [s[0] for s in steps] + [len(trials)]
    y = [s[1] for s in steps] + [steps[-1][1]]
    ax.step(x, y, where="post", color="tab:blue", label="best so far (mean)")
    if default_cost is not None:
        ax.axhline(default_cost, color="k", ls="--", lw=0.8,
                   label="default gains (re-check seeds)")
    if failed:
        top = max(c for _, c in ok) if ok else 1.0
        ax.plot(failed, [top] * len(failed), "x", color="tab:red", label="failed")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("cost (eq. 3.1)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _PlotForces(path, history, forces):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(history), 1, figsize=(8, 1.6 * len(history) + 0.6),
                             sharex=True, squeeze=False)
    for ax, h, f in zip(axes[:, 0], history, forces):
        if f["status"] == "ok":
            ax.plot(*f["force"], lw=0.8)
        ax.set_ylabel("N")
        ax.set_title(f"evaluation {h['iteration']}: cost {h['cost']:.0f}", fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
