"""Bayesian-optimisation tuning over noisy, possibly failing evaluations (BoTorch).

Minimises a cost over a `ReducedSpace`. A run is rounds: round 0 is a scrambled
Sobol design of `initial` points; every later round fits a `SingleTaskGP` to all
successful evaluations (inputs in [0, 1]ᵈ, outputs standardised; every repeat is
its own observation at the same point, so the GP learns the noise, section 3.4.1)
and proposes `batch` points by the acquisition: UCB with a settable β (eq. 3.5;
qUCB for batches) or qLogNoisyExpectedImprovement. Each point is evaluated
`repeats` times with different seeds; with `draws` (a randomised scenario's),
repeat r of every point also runs at draw r, so that all points are compared
on the same scenarios (common random numbers) and a point's mean is its
expected cost over them.

Failed evaluations (diverged, simulator error) are stored with their reason and
kept out of the GP's regression; they steer the search away by a stated penalty
on the acquisition: `FAILURE_PENALTY` · exp(−‖x − x_f‖² / (2 · FAILURE_RADIUS²))
summed over the failed points x_f (unit-cube distances), subtracted from the
acquisition value.

Every proposal and every evaluation is appended to the `TrialStore` the moment
it exists. Proposals depend only on the seed and on earlier rounds' results, so
`resume` re-runs exactly the evaluations a killed run had not finished.
"""

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from drakeloop.errors import InputError
from drakeloop.optimisation.parametrisation import ReducedSpace
from drakeloop.optimisation.trial_store import TrialStore

FAILURE_PENALTY = 10.0  # in units of the acquisition value
FAILURE_RADIUS = 0.1  # unit-cube distance


@dataclass(frozen=True)
class TunerSettings:
    budget: int = 30  # evaluations (points × repeats)
    initial: int = 10  # Sobol points in round 0
    batch: int = 1  # points per later round
    repeats: int = 1  # evaluations per point, seeded differently
    acquisition: str = "ucb"  # or "qlognei"
    beta: float = 2.0  # UCB's β
    seed: int = 0

    def Check(self):
        if self.acquisition not in ("ucb", "qlognei"):
            raise InputError(f"acquisition '{self.acquisition}': use ucb or qlognei")
        for name in ("initial", "batch", "repeats"):
            if getattr(self, name) < 1:
                raise InputError(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.budget < self.initial * self.repeats:
            raise InputError(
                f"budget {self.budget} is smaller than the initial design "
                f"({self.initial} points × {self.repeats} repeats)")
        if not (math.isfinite(self.beta) and self.beta > 0):
            raise InputError(f"beta must be a finite number > 0, got {self.beta}")


def EvaluationSeed(seed: int, round_: int, candidate: int, repeat: int) -> int:
    return int(np.random.SeedSequence([seed, round_, candidate, repeat])
               .generate_state(1)[0])


class Tuner:
    """Bayesian optimisation of a cost over `space`, round by round, every
    proposal and evaluation kept in `store`.

    Args:
        space: what is searched.
        evaluate: executor-style `map(fn, tasks, on_result)` runs `task_fn` on
            task dicts {theta, gains, seed, ...} and calls `on_result(i, result)`
            as each finishes; a result is {status, cost, metrics, reason}.
        task_fn: the picklable function the executor runs on each task.
        store: where everything goes.
        draws: None, or one scenario draw ({field path: value}) per repeat,
            given to repeat r's task as `draw` and stored with its trial.
        unstored: result keys kept out of the store (bulky traces), kept instead
            in `self.unstored[(round, candidate, repeat)]` for the trials this
            process evaluated.
    """

    def __init__(self, space: ReducedSpace, settings: TunerSettings, executor,
                 task_fn: Callable[[dict], dict], store: TrialStore,
                 progress: Callable[[dict], None] | None = None, draws=None,
                 unstored: tuple[str, ...] = ()):
        settings.Check()
        if draws is not None and len(draws) != settings.repeats:
            raise InputError(f"{len(draws)} scenario draws for {settings.repeats} "
                             "repeats: give one per repeat")
        self.space, self.settings = space, settings
        self._executor, self._task_fn, self.store = executor, task_fn, store
        self._progress, self._draws = progress, draws
        self._unstored, self.unstored = unstored, {}

    def Run(self):
        """Proposes and evaluates until the budget is spent (or resumes)."""
        s = self.settings
        round_ = 0
        while True:
            proposals = self.store.Rounds()
            if round_ not in proposals:
                left = s.budget - self._Planned(proposals)
                count = s.initial if round_ == 0 else min(s.batch, left // s.repeats)
                if count < 1:
                    return
                candidates = self._Propose(round_, count)
                self.store.Append(dict(kind="round", round=round_,
                                       candidates=candidates.tolist()))
                proposals = self.store.Rounds()
            self._EvaluateRound(round_, np.asarray(proposals[round_]))
            round_ += 1

    def _Planned(self, proposals) -> int:
        return sum(len(c) for c in proposals.values()) * self.settings.repeats

    def _EvaluateRound(self, round_, candidates):
        s = self.settings
        finished = {(t["candidate"], t["repeat"]) for t in self.store.Trials()
                    if t["round"] == round_}
        tasks = []
        for i, u in enumerate(candidates):
            theta = self.space.FromUnit(u)
            for r in range(s.repeats):
                if (i, r) in finished:
                    continue
                tasks.append(dict(round=round_, candidate=i, repeat=r,
                                  unit=u.tolist(), theta=theta.tolist(),
                                  gains=self.space.Gains(theta),
                                  seed=EvaluationSeed(s.seed, round_, i, r)))
                if self._draws is not None:
                    tasks[-1]["draw"] = self._draws[r]

        def OnResult(index, result):
            task = tasks[index]
            kept = {k: result[k] for k in self._unstored if k in result}
            record = dict(kind="trial", **{k: task[k] for k in (
                "round", "candidate", "repeat", "unit", "theta", "gains", "seed",
                "draw") if k in task}, **{k: v for k, v in result.items()
                                          if k not in kept}, timestamp=time.time())
            self.store.Append(record)
            if kept:
                self.unstored[(round_, task["candidate"], task["repeat"])] = kept
            if self._progress is not None:
                self._progress(record)

        if tasks:
            self._executor.map(self._task_fn, tasks, on_result=OnResult)

    def _Propose(self, round_, count) -> np.ndarray:
        import torch
        from torch.quasirandom import SobolEngine
        d = len(self.space.dimensions)
        if round_ == 0:
            sobol = SobolEngine(d, scramble=True, seed=self.settings.seed)
            return sobol.draw(count, dtype=torch.float64).numpy()
        # in a fixed order, whatever order parallel evaluations finished in, so
        # that a resumed run proposes exactly what an uninterrupted one did
        trials = sorted(self.store.Trials(),
                        key=lambda t: (t["round"], t["candidate"], t["repeat"]))
        ok = [t for t in trials if t["status"] == "ok"]
        failed = [t for t in trials if t["status"] != "ok"]
        if len(ok) < 2:  # nothing to model yet: more of the Sobol sequence
            sobol = SobolEngine(d, scramble=True, seed=self.settings.seed)
            sobol.fast_forward(self._Planned(self.store.Rounds())
                               // self.settings.repeats)
            return sobol.draw(count, dtype=torch.float64).numpy()
        return ProposeBatch(
            np.array([t["unit"] for t in ok]), np.array([t["cost"] for t in ok]),
            np.array([t["unit"] for t in failed]).reshape(-1, d), count,
            self.settings, seed=self.settings.seed * 1000 + round_)


def ProposeBatch(X, costs, failed, count, settings: TunerSettings, *, seed: int):
    """`count` unit-cube points from a GP on (X, costs) (minimised)."""
    import torch
    from botorch.acquisition import qLogNoisyExpectedImprovement, qUpperConfidenceBound
    from botorch.fit import fit_gpytorch_mll
    from botorch.models import SingleTaskGP
    from botorch.models.transforms.outcome import Standardize
    from botorch.optim import optimize_acqf
    from botorch.sampling import SobolQMCNormalSampler
    from gpytorch.mlls import ExactMarginalLogLikelihood

    torch.manual_seed(seed)
    d = X.shape[1]
    train_X = torch.as_tensor(X, dtype=torch.float64)
    train_Y = -torch.as_tensor(costs, dtype=torch.float64).reshape(-1, 1)  # maximise
    model = SingleTaskGP(train_X, train_Y, outcome_transform=Standardize(m=1))
    fit_gpytorch_mll(ExactMarginalLogLikelihood(model.likelihood, model))
    sampler = SobolQMCNormalSampler(sample_shape=torch.Size([256]), seed=seed)
    if settings.acquisition == "ucb":
        acquisition = qUpperConfidenceBound(model, beta=settings.beta, sampler=sampler)
    else:
        acquisition = qLogNoisyExpectedImprovement(model, X_baseline=train_X,
                                                  sampler=sampler)
    if len(failed):
        acquisition = _AvoidFailures(acquisition, torch.as_tensor(
            failed, dtype=torch.float64))
    bounds = torch.stack([torch.zeros(d, dtype=torch.float64),
                          torch.ones(d, dtype=torch.float64)])
    candidates, _ = optimize_acqf(acquisition, bounds=bounds, q=count,
                                  num_restarts=8, raw_samples=256,
                                  options=dict(seed=seed))
    return candidates.detach().numpy()


def _AvoidFailures(acquisition, failed):
    from botorch.acquisition import AcquisitionFunction

    class AvoidFailures(AcquisitionFunction):
        def __init__(self):
            super().__init__(model=acquisition.model)
            self.base = acquisition

        def forward(self, X):  # X: (b, q, d)
            distance2 = ((X.unsqueeze(-2) - failed) ** 2).sum(-1)  # (b, q, f)
            penalty = FAILURE_PENALTY * (-distance2 / (2 * FAILURE_RADIUS ** 2)).exp()
            return self.base(X) - penalty.sum(dim=(-1, -2))

    return AvoidFailures()


def BestPoint(trials: list[dict], repeats: int):
    """(round, candidate, mean cost, trials) of the point with the lowest mean
    cost over all its repeats, among points whose repeats all succeeded."""
    groups = {}
    for t in trials:
        groups.setdefault((t["round"], t["candidate"]), []).append(t)
    best = None
    for key, group in groups.items():
        if len(group) < repeats or any(t["status"] != "ok" for t in group):
            continue
        mean = float(np.mean([t["cost"] for t in group]))
        if best is None or mean < best[2]:
            best = (*key, mean, group)
    return best
