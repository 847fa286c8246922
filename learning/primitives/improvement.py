"""Policy improvement of a movement primitive on a task's rollouts: PI^BB, and
beside it, on the same parameters, the project's BoTorch proposals and CMA-ES.

The task is the strike (`diagrams.strike.strike`): the parameters are the primitive's
weights of the station's `improved_joints` (rad), starting at the imitated
demonstration's; the cost of a rollout is the landing error (m). Rollouts run
through the project's executor (one process per worker; `Strike` is built once
per worker). Every round's proposals and every rollout are appended to
`trials.jsonl` as they exist (`optimisation.trial_store`), so a killed run
resumes: the searches are deterministic given the seed and the costs, so the
resumed run proposes the same rounds again and runs only the rollouts missing.

The demonstration itself is rolled out once first (its landing error is
reported; that rollout is not in the budget). Files: `run.json` (settings),
`trials.jsonl`, `status.json` (partial until the summary is written, then
complete), `summary.json` (best landing error after each batch),
`learning_curve.png`, `best/dmp.json` (the improved primitive, readable by
`drakeloop dmp rollout`), `best_strike.html` (Meshcat, written by
`RecordBestStrike`).
"""

import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drakeloop.errors import InputError
from drakeloop.optimisation.trial_store import TrialStore
from drakeloop.run_status import MarkRun

METHODS = ("pibb", "bo", "cmaes")
FAILED_COST = 10.0  # m, the landing error given to a rollout the simulator refused
BO_BOX = 3.0  # BO searches θ₀ ± BO_BOX·σ₀


@dataclass(frozen=True)
class ImprovementSettings:
    method: str = "pibb"
    budget: int = 50  # rollouts
    batch: int = 10  # rollouts per update (PI^BB's K, CMA-ES's λ, BO's q)
    seed: int = 0

    def Check(self):
        if self.method not in METHODS:
            raise InputError(f"--method '{self.method}': use one of {list(METHODS)}")
        if self.batch < 2:
            raise InputError(f"--batch must be >= 2, got {self.batch}")
        if self.budget < 1:
            raise InputError(f"--budget must be >= 1, got {self.budget}")


_STRIKE = []  # the worker's task, built once by BuildWorker


def BuildWorker(station):
    """The executor's initializer: builds this worker's `Strike` once."""
    from drakeloop.diagrams.strike.strike import Strike
    _STRIKE[:] = [Strike(station)]


def Exploration(dmp, joints, exploration) -> np.ndarray:
    """σ₀ (len(joints)·m,): weight i's is `exploration` / cᵢ, its basis
    function's centre in phase. The forcing is x Σψw/Σψ, so a weight moves the
    target trajectory by about cᵢ·Δwᵢ near its time: this makes every weight
    move it by about `exploration` (rad). With one σ for all, the late weights,
    whose phase is 0.01–0.1, barely change the swing (measured on the strike:
    ±0.2 rad on a weight at phase 0.27 moved the landing by 2 cm, ±0.1/0.072
    on one at phase 0.072 by 13 cm)."""
    centers, _ = dmp.Basis()
    return np.tile(exploration / centers, len(joints))


def Weights(strike_dmp, joints, theta) -> np.ndarray:
    """The primitive's weights (n, m) with the rows of `joints` from θ."""
    weights = strike_dmp.weights.copy()
    weights[list(joints)] = np.asarray(theta).reshape(len(joints), -1)
    return weights


def _Rollout(theta) -> dict:
    strike = _STRIKE[0]
    started = time.perf_counter()
    try:
        landing = strike.Landing(Weights(strike.dmp, strike.station.improved_joints, theta))
    except RuntimeError as e:  # the simulator refused the motion
        return dict(status="failed", cost=FAILED_COST, reason=str(e).splitlines()[0],
                    duration=time.perf_counter() - started)
    return dict(status="ok", cost=landing.error, landing=landing.point.tolist(),
                hit=landing.hit, time=landing.time, duration=time.perf_counter() - started)


class _Search:
    """The three methods behind one Ask/Tell over θ."""

    def __init__(self, settings: ImprovementSettings, theta0, sigma):
        self.settings, self.theta0, self.sigma = settings, np.asarray(theta0), sigma
        self._history = ([], [])  # θ, cost of every told rollout (BO's data)
        if settings.method == "pibb":
            from drakeloop.learning.primitives.pibb import Pibb
            self._pibb = Pibb(theta0, sigma, batch=settings.batch, seed=settings.seed)
        elif settings.method == "cmaes":
            try:
                import cma
            except ImportError:
                raise InputError("--method cmaes needs the cma package: pip install "
                                 "'drakeloop[benchmarks]'") from None
            scale = float(np.min(sigma))
            self._cma = cma.CMAEvolutionStrategy(
                list(theta0), scale, dict(seed=settings.seed + 1, popsize=settings.batch,
                                          CMA_stds=list(np.asarray(sigma) / scale),
                                          verbose=-9))

    @property
    def replays_recorded_rounds(self) -> bool:
        """BO's proposals follow from the rollouts told alone, so a resumed run
        takes a recorded round as it was instead of proposing it again (a GP fit
        and an acquisition: minutes at 50 points); PI^BB's and CMA-ES's asks
        advance their random state, so they ask again (cheap) and are checked."""
        return self.settings.method == "bo"

    def Ask(self, round_: int) -> np.ndarray:
        s = self.settings
        if s.method == "pibb":
            return self._pibb.Ask()
        if s.method == "cmaes":
            return np.array(self._cma.ask())
        low = self.theta0 - BO_BOX * self.sigma
        if round_ == 0:  # a scrambled Sobol design, the demonstration first
            import warnings

            from scipy.stats import qmc
            with warnings.catch_warnings():  # its balance wants 2ⁿ points; a batch is not
                warnings.simplefilter("ignore", UserWarning)
                unit = qmc.Sobol(len(self.theta0), seed=s.seed).random(s.batch)
            unit[0] = 0.5
        else:
            from drakeloop.optimisation.bayes_tuner import ProposeBatch, TunerSettings
            X, costs = (np.array(v) for v in self._history)
            unit = ProposeBatch((X - low) / (2 * BO_BOX * self.sigma), costs,
                                np.zeros((0, len(self.theta0))), s.batch,
                                TunerSettings(acquisition="qlognei"),
                                seed=s.seed * 1000 + round_)
        return low + 2 * BO_BOX * self.sigma * unit

    def Tell(self, samples, costs):
        self._history[0].extend(np.asarray(samples).tolist())
        self._history[1].extend(costs)
        if self.settings.method == "pibb":
            self._pibb.Tell(samples, costs)
        elif self.settings.method == "cmaes":
            self._cma.tell(list(samples), list(costs))


def Improve(station, out, *, settings=ImprovementSettings(), resume=False,
            executor=None, progress=None) -> dict:
    """Runs (or resumes) the improvement of the strike and writes its files;
    returns the summary. `executor`: from `MakeExecutor(workers,
    initializer=BuildWorker, initargs=(station,))` (default: one, here)."""
    from drakeloop.diagrams.strike.strike import Demonstration
    from drakeloop.optimisation.executor import MakeExecutor
    settings.Check()
    dmp = Demonstration(station)
    joints = list(station.improved_joints)
    theta0 = dmp.weights[joints].ravel()
    # Before any file is written: CMA-ES may be refused for want of `cma`.
    search = _Search(settings, theta0, Exploration(dmp, joints, station.exploration))
    out = Path(out)
    store = TrialStore(out, resume=resume)
    run = dict(task="strike", station=dataclasses.asdict(station),
               **{k: v for k, v in vars(settings).items()})
    _CheckRun(out, run, resume)
    MarkRun(out, "partial", rollouts=len(store.Trials()), budget=settings.budget)
    own = executor is None
    executor = executor or MakeExecutor(1, initializer=BuildWorker, initargs=(station,))
    rounds, trials = store.Rounds(), {(t["round"], t["candidate"]): t
                                      for t in store.Trials()}
    done, round_ = 0, 0
    try:
        demonstration = next((r for r in store.records if r["kind"] == "demonstration"),
                             None)
        if demonstration is None:  # the starting point's own error, not in the budget
            demonstration = dict(kind="demonstration", theta=theta0.tolist(),
                                 **executor.map(_Rollout, [theta0])[0])
            store.Append(demonstration)
        while done < settings.budget:
            if round_ in rounds and search.replays_recorded_rounds:
                proposals = np.asarray(rounds[round_], dtype=float)
            else:
                proposals = search.Ask(round_)
            if round_ in rounds:
                if not np.allclose(rounds[round_], proposals, rtol=0, atol=1e-12):
                    raise InputError(f"{store.path}: round {round_} holds other "
                                     "proposals than this run makes (another seed, "
                                     "method or task?)")
            else:
                store.Append(dict(kind="round", round=round_,
                                  candidates=proposals.tolist()))
            count = min(len(proposals), settings.budget - done)
            missing = [i for i in range(count) if (round_, i) not in trials]

            def Record(index, result, round_=round_, missing=missing, proposals=proposals):
                i = missing[index]
                trial = dict(kind="trial", round=round_, candidate=i,
                             theta=proposals[i].tolist(), **result)
                store.Append(trial)
                trials[(round_, i)] = trial
                if progress is not None:
                    progress(len(trials), settings.budget)
            executor.map(_Rollout, [proposals[i] for i in missing], on_result=Record)
            costs = [trials[(round_, i)]["cost"] for i in range(count)]
            if count == len(proposals):
                search.Tell(proposals, costs)
            done += count
            round_ += 1
    finally:
        if own:
            executor.close()
    ordered = [trials[k] for k in sorted(trials)][:settings.budget]
    summary = _Summarise(out, demonstration, ordered, dmp, joints, settings)
    MarkRun(out, "complete", rollouts=len(ordered), budget=settings.budget)
    return summary


def _CheckRun(out: Path, run: dict, resume: bool):
    path = out / "run.json"
    if resume and path.exists():
        before = json.loads(path.read_text())
        changed = {k: (before.get(k), v) for k, v in run.items()
                   if k != "budget" and before.get(k) != v}
        if changed:
            raise InputError(f"{path}: --resume with other settings than the run "
                             f"had: {sorted(changed)}")
    out.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(run, indent=2))


def BestSoFar(costs) -> np.ndarray:
    return np.minimum.accumulate(np.asarray(costs, dtype=float))


def _Summarise(out, demonstration, trials, dmp, joints, settings) -> dict:
    costs = [t["cost"] for t in trials]
    best = int(np.argmin(costs))
    curve = BestSoFar(costs)
    batches = list(range(settings.batch, len(costs), settings.batch)) + [len(costs)]
    summary = dict(
        method=settings.method, rollouts=len(costs),
        demonstration_error_m=demonstration["cost"],
        best_error_m=float(costs[best]), best_rollout=best + 1,
        best_landing=trials[best].get("landing"),
        failed=sum(t["status"] != "ok" for t in trials),
        after_batches=[dict(rollouts=n, best_error_m=float(curve[n - 1]))
                       for n in batches],
        first_below_2cm=next((i + 1 for i, c in enumerate(curve) if c < 0.02), None))
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    improved = dataclasses.replace(dmp, weights=Weights(dmp, joints, trials[best]["theta"]))
    (out / "best").mkdir(exist_ok=True)
    (out / "best" / "dmp.json").write_text(json.dumps(
        improved.ToJson() | dict(signals=[f"joint{i}/position" for i in range(6)],
                                 units=["rad"] * 6), indent=1))
    _PlotCurve(out / "learning_curve.png", costs, curve, settings, demonstration["cost"])
    return summary


def _PlotCurve(path, costs, curve, settings, demonstration):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    n = np.arange(1, len(costs) + 1)
    ax.semilogy(n, costs, ".", color="0.6", label="rollout")
    ax.semilogy(n, curve, "-", label="best so far")
    ax.axhline(0.02, color="k", linestyle=":", label="2 cm")
    ax.axhline(demonstration, color="C3", linestyle="--", label="demonstration")
    ax.set_xlabel("rollout")
    ax.set_ylabel("landing error (m)")
    ax.set_title(f"strike, {settings.method} (batches of {settings.batch}, seed "
                 f"{settings.seed})")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def RecordBestStrike(station, out: Path) -> Path:
    """best_strike.html: a Meshcat recording of the best rollout."""
    from pydrake.geometry import Meshcat, MeshcatParams

    from drakeloop.diagrams.strike.strike import Strike
    from drakeloop.systems.primitives.discrete_dmp import LoadDmp
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    strike = Strike(station, meshcat=meshcat)
    strike.Landing(LoadDmp(out / "best" / "dmp.json").weights, meshcat=meshcat)
    path = out / "best_strike.html"
    path.write_text(meshcat.StaticHtml())
    return path

