"""PPO of a residual insertion policy with Stable-Baselines3, on
`learning.insertion.env`: training resumable from its latest checkpoint, the
randomisation widened by the curriculum, the policy written as weights plus
JSON and as ONNX (the crawler's files: `learning.crawler.weights`,
`learning.crawler.checkpoints`; SB3's zips are written for SB3 users and never
read).

Settings (ours; the thesis used PPO with its own): an actor-critic MLP of
[64, 64] tanh units, exploration std e^−2 by default (0.14 of the ±1 action: the
correction is the running sum of the actions, and at e^−1 its random walk
moves the reference by about 0.37 · 0.5 mm · √50 ≈ 1.3 mm in an episode's 50
steps, more than twice the clearance: the early policy would spoil the nominal
insertion it corrects), 256
steps per worker per update, 10 epochs, γ 0.99 (an episode is 40–120 steps:
the end's ±500 must reach the start), GAE λ 0.95, learning rate scheduled by
the success ratio of the last 100 episodes from 3e-4 down (`"success"`, the
thesis' 4.4.2: `learning.common.success_rate_schedule`; the default: over the full
randomisation, 16,384 steps gave 100 of 100 evaluation episodes with it, 71
with 3e-4 constant, README) or 3e-4 (`"constant"`). With a demonstrator
the policy and its value start as the clone of its episodes
(`learning.insertion.demonstration`), not at random.
"""

import json
import time
from pathlib import Path

import numpy as np

from drakeloop.diagrams.scenario import CheckExempt, LoadScenario
from drakeloop.errors import InputError, ScenarioError
from drakeloop.learning.common.curriculum import Curriculum
from drakeloop.learning.common.success_rate_schedule import SuccessRateSchedule
from drakeloop.learning.crawler.checkpoints import EarlierRun, LastWallTime
from drakeloop.learning.crawler.export import ExportOnnx
from drakeloop.learning.crawler.weights import (
    POLICY_WEIGHTS,
    ReadWeights,
    ResumeLatest,
    SaveAtomically,
    SaveCheckpoint,
    WithoutTempLogs,
)
from drakeloop.optimisation.executor import BACKENDS
from drakeloop.run_status import MarkRun

NET_ARCH = [64, 64]
PPO_SETTINGS = dict(learning_rate=3e-4, n_steps=256, batch_size=64, n_epochs=10,
                    gamma=0.99, gae_lambda=0.95, clip_range=0.2, ent_coef=0.0,
                    max_grad_norm=0.5)
ROWS = "steps,wall_s,mean_reward,episodes,successes,learning_rate"
LEARNING_RATE_SCHEDULES = ("constant", "success")
CURRICULUM_PENALTIES = ("scaled", "fixed")
DEMONSTRATION_EPISODES = 32
EXPLORATION_STD = float(np.exp(-2.0))  # of the ±1 action, at the start of PPO


def PolicyKwargs(exploration_std: float = EXPLORATION_STD) -> dict:
    import torch
    return dict(net_arch=list(NET_ARCH), activation_fn=torch.nn.Tanh,
                log_std_init=float(np.log(exploration_std)))


def _MakeEnv(randomise: bool, curriculum_exempt=(), variable_impedance=False,
             force_penalty=1.0, peak_force_penalty=0.0, scale_penalties=False,
             scenario="insertion"):
    from drakeloop.learning.insertion.env import InsertionEnv
    return InsertionEnv(scenario, randomise=None if randomise else {},
                        curriculum_exempt=curriculum_exempt,
                        variable_impedance=variable_impedance,
                        force_penalty=force_penalty,
                        peak_force_penalty=peak_force_penalty,
                        scale_penalties=scale_penalties)


def _CheckScenario(scenario):
    """The insertion scenario `scenario` (a name or file) names, loaded, else an
    InputError naming it."""
    from drakeloop.diagrams.insertion.insertion_station import InsertionStation
    try:
        loaded = LoadScenario(scenario)
    except ScenarioError as e:
        raise InputError(f"--scenario: {e}") from None
    if not isinstance(loaded.setup, InsertionStation):
        raise InputError(f"--scenario '{scenario}': a scenario of kind "
                         f"{type(loaded.setup).__name__}; insertion train needs an "
                         "InsertionStation")
    return loaded


def _CheckExempt(paths, scenario) -> list:
    """`paths` as a sorted list, each one of `scenario`'s randomise entries
    (else an InputError naming it)."""
    try:
        CheckExempt(scenario, paths)
    except ScenarioError as e:
        raise InputError(f"--curriculum-exempt: {e}") from None
    return sorted(set(paths))


def Train(out, steps: int, *, randomise=True, curriculum=False, curriculum_rate=None,
          curriculum_exempt=(), curriculum_penalties=None, force_penalty=1.0,
          peak_force_penalty=0.0, variable_impedance=False, workers=1, seed=0,
          checkpoint_every=2048, rollout_steps=PPO_SETTINGS["n_steps"],
          learning_rate="success", demonstrator=None, demonstration_episodes=None,
          exploration_std=None, backend="local", address=None,
          scenario="insertion", progress=None):
    """Trains (or resumes from the latest checkpoint in `out`, with its settings)
    to `steps` environment steps; writes `run.json`, `status.json` (partial until
    the policy is written), `training.csv` (per rollout: steps, wall s, mean
    step reward, episodes ended, how many succeeded, and the learning rate the
    update after it used), weights checkpoints
    every `checkpoint_every` steps, and at the end `policy.pt`, `policy.json`,
    `policy.onnx` and SB3's `policy.zip`. `randomise`: the scenario's
    randomisation at each reset (else its nominal values); `curriculum`: that
    randomisation narrowed by `learning.common.curriculum.Curriculum` at iteration
    steps // `rollout_steps`, set in every environment before each rollout and
    written to `curriculum.json` (a resumed run continues it), its rate
    `curriculum_rate` (default `Curriculum.rate`, the slides' 0.997; a resumed
    run keeps its own), leaving the randomise paths `curriculum_exempt` at their
    full range (the task's own uncertainty; a resumed run keeps its own), and
    with `curriculum_penalties` "scaled" (the default) the end's force penalties
    times the factor too ("fixed": not; a resumed run keeps its own, a run from
    before the choice "fixed"). `force_penalty`: the end's weight per N of the
    episode's mean force (default 1, the thesis'), `peak_force_penalty` per N
    of its peak (default 0); a resumed run keeps its own.
    `variable_impedance`: the policy moves the translational stiffness too
    (`learning.insertion.env`); a resumed run must ask for what it had.
    `rollout_steps` per worker per update (default 256; minibatches of a
    quarter of that).
    `learning_rate`: "success" (`SuccessRateSchedule`, its window of outcomes
    kept in each checkpoint) or "constant" (3e-4); a resumed run keeps its own.
    `demonstrator`: a name of `learning.insertion.demonstration.DEMONSTRATORS`
    (default none): before PPO, `demonstration_episodes` of it (default 32) in
    the training environments, cloned into the policy and its value
    (`CloneDemonstrations`), the fit written to `demonstrations.json` and the
    clone to the step-0 checkpoint; the success schedule starts from their
    outcomes (the policy starts as their clone); `steps` 0: the clone is the
    policy, no PPO. A resumed run must ask for what it had.
    `exploration_std`: PPO's initial std of each action (default e^−2; a
    clone's fine-tuning may want less), learned from there; a resumed run must
    ask for what it had.
    `backend`: the `workers` environments in local processes (one runs here) or
    in Ray actors (`learning.common.ray_vec_env`, on the cluster at `address`).
    `scenario`: the InsertionStation scenario trained on (a name or file; the
    peg's by default, `insertion_gear` the gear stage); a resumed run must ask
    for what it had."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env

    from drakeloop.learning.common.ray_vec_env import VecEnvKeywords

    if learning_rate not in LEARNING_RATE_SCHEDULES:
        raise InputError(f"learning_rate '{learning_rate}': known are "
                         f"{LEARNING_RATE_SCHEDULES}")
    if backend not in BACKENDS:
        raise InputError(f"--backend '{backend}': use one of {BACKENDS}")
    if curriculum_rate is not None:
        if not curriculum:
            raise InputError("--curriculum-rate: only with --curriculum")
        try:
            Curriculum(rate=curriculum_rate)
        except InputError as e:
            raise InputError(f"--curriculum-rate: {e}") from None
    if curriculum_exempt and not curriculum:
        raise InputError("--curriculum-exempt: only with --curriculum")
    if curriculum_penalties is not None and not curriculum:
        raise InputError("--curriculum-penalties: only with --curriculum")
    curriculum_penalties = curriculum_penalties or CURRICULUM_PENALTIES[0]
    if curriculum_penalties not in CURRICULUM_PENALTIES:
        raise InputError(f"--curriculum-penalties '{curriculum_penalties}': use one "
                         f"of {CURRICULUM_PENALTIES}")
    from drakeloop.learning.insertion.env import PenaltyWeight
    force_penalty = PenaltyWeight("--force-penalty", force_penalty)
    peak_force_penalty = PenaltyWeight("--peak-force-penalty", peak_force_penalty)
    exempt = _CheckExempt(curriculum_exempt, _CheckScenario(scenario))
    from drakeloop.learning.insertion.demonstration import DEMONSTRATORS
    if demonstrator is not None and demonstrator not in DEMONSTRATORS:
        raise InputError(f"--demonstrator '{demonstrator}': known are "
                         f"{sorted(DEMONSTRATORS)}")
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
        raise InputError(f"--steps must be an integer >= 0, got {steps!r}")
    if steps == 0 and demonstrator is None:
        raise InputError("--steps 0: only with --demonstrator (its clone is the policy)")
    if demonstrator is None and demonstration_episodes is not None:
        raise InputError("--demonstration-episodes: only with --demonstrator")
    if demonstration_episodes is None:
        demonstration_episodes = DEMONSTRATION_EPISODES
    if isinstance(demonstration_episodes, bool) or not isinstance(
            demonstration_episodes, int) or demonstration_episodes < 1:
        raise InputError(f"--demonstration-episodes must be an integer >= 1, got "
                         f"{demonstration_episodes!r}")
    if exploration_std is None:
        exploration_std = EXPLORATION_STD
    if isinstance(exploration_std, bool) or not (
            isinstance(exploration_std, (int, float))
            and 0.0 < exploration_std < float("inf")):
        raise InputError(f"--exploration-std must be a finite number > 0, got "
                         f"{exploration_std!r}")
    torch.set_num_threads(1)
    out = Path(out)
    asked = dict(randomise=bool(randomise), curriculum=bool(curriculum),
                 seed=int(seed), net_arch=NET_ARCH, rollout_steps=int(rollout_steps),
                 learning_rate=learning_rate,
                 variable_impedance=bool(variable_impedance),
                 force_penalty=force_penalty, peak_force_penalty=peak_force_penalty,
                 demonstrator=demonstrator, exploration_std=float(exploration_std),
                 scenario=str(scenario))
    if demonstrator is not None:
        asked["demonstration_episodes"] = demonstration_episodes
    if curriculum:
        asked["curriculum_rate"] = float(curriculum_rate or Curriculum.rate)
        asked["curriculum_exempt"] = exempt
        asked["curriculum_penalties"] = curriculum_penalties
    run = EarlierRun(out, asked, ("randomise", "curriculum", "rollout_steps"))
    run.setdefault("learning_rate", "constant")  # a run from before the choice
    # a run from before the choice had none
    EarlierRun(out, asked, ("variable_impedance",), missing=False)
    run.setdefault("variable_impedance", False)
    EarlierRun(out, asked, ("demonstrator",), missing=None)  # none before the choice
    run.setdefault("demonstrator", None)
    # e^−2 before the choice
    EarlierRun(out, asked, ("exploration_std",), missing=EXPLORATION_STD)
    run.setdefault("exploration_std", EXPLORATION_STD)
    EarlierRun(out, asked, ("scenario",), missing="insertion")  # the peg's before
    run.setdefault("scenario", "insertion")
    run.setdefault("force_penalty", 1.0)  # from before the choice
    run.setdefault("peak_force_penalty", 0.0)  # from before the choice
    if run["curriculum"]:
        run.setdefault("curriculum_rate", Curriculum.rate)  # from before the choice
        run.setdefault("curriculum_exempt", [])  # from before the choice
        run.setdefault("curriculum_penalties", "fixed")  # from before the choice
    out.mkdir(parents=True, exist_ok=True)
    (out / "run.json").write_text(json.dumps(run, indent=2))
    MarkRun(out, "partial", target_steps=steps)
    vectorised = VecEnvKeywords(backend, workers, address)
    vec = make_vec_env(_MakeEnv, n_envs=workers, seed=run["seed"],
                       env_kwargs=dict(scenario=run["scenario"],
                                       randomise=run["randomise"],
                                       curriculum_exempt=run.get("curriculum_exempt", []),
                                       variable_impedance=run["variable_impedance"],
                                       force_penalty=run["force_penalty"],
                                       peak_force_penalty=run["peak_force_penalty"],
                                       scale_penalties=run["curriculum"] and
                                       run["curriculum_penalties"] == "scaled"),
                       **vectorised)
    schedule = (SuccessRateSchedule(PPO_SETTINGS["learning_rate"])
                if run["learning_rate"] == "success" else None)
    settings = PPO_SETTINGS | dict(n_steps=run["rollout_steps"],
                                   batch_size=max(run["rollout_steps"] // 4, 1))
    if schedule is not None:
        settings["learning_rate"] = schedule
    model = WithoutTempLogs(PPO("MlpPolicy", vec, seed=run["seed"], verbose=0,
                                policy_kwargs=PolicyKwargs(run["exploration_std"]),
                                **settings))
    log = out / "training.csv"
    resumed = ResumeLatest(model, out)
    if schedule is not None and resumed is not None:
        where = "the latest checkpoint in " + str(out / "checkpoints")
        if "learning_rate_schedule" not in resumed:
            raise InputError(f"{where}: has no learning_rate_schedule to resume")
        state = SuccessRateSchedule.FromJson(resumed["learning_rate_schedule"], where)
        schedule.outcomes = state.outcomes
    if resumed is None and run["demonstrator"] is not None:
        _CloneDemonstrator(model, vec, run, out, schedule)

    class Progress(BaseCallback):
        def _on_training_start(self):
            self._SetCurriculum()
            if not log.exists():
                log.write_text(ROWS + "\n")
            header, *rows = log.read_text().splitlines()
            if header != ROWS:  # a run from before the learning-rate column
                log.write_text("\n".join([ROWS, *rows]) + "\n")
            self._wall0, self._start = LastWallTime(log), time.perf_counter()
            self._rewards, self._ended, self._successes = [], 0, 0

        def _on_step(self):
            self._rewards.append(float(np.mean(self.locals["rewards"])))
            for done, info in zip(self.locals["dones"], self.locals["infos"]):
                if done:
                    self._ended += 1
                    self._successes += bool(info.get("success"))
                    if schedule is not None:
                        schedule.Add(bool(info.get("success")))
            if self.num_timesteps % checkpoint_every < workers:
                state = ({} if schedule is None
                         else dict(learning_rate_schedule=schedule.ToJson()))
                SaveCheckpoint(self.model, out / "checkpoints" /
                               f"ppo_{self.num_timesteps}_steps.pt", **state)
            if progress is not None:
                progress(self.num_timesteps)
            return True

        def _on_rollout_end(self):
            wall = self._wall0 + time.perf_counter() - self._start
            with log.open("a") as f:
                f.write(f"{self.num_timesteps},{wall:.1f},{np.mean(self._rewards):.4f},"
                        f"{self._ended},{self._successes},"
                        f"{self.model.lr_schedule(1.0):.4g}\n")  # the next update's
            self._rewards, self._ended, self._successes = [], 0, 0
            self._SetCurriculum()

        def _SetCurriculum(self):
            _SetCurriculum(self.training_env, run, out, self.num_timesteps)

    if steps > model.num_timesteps:
        model.learn(steps - model.num_timesteps, reset_num_timesteps=False,
                    callback=Progress())
    vec.close()
    SaveAtomically(model.policy.state_dict(), out / POLICY_WEIGHTS)
    model.save(out / "policy.zip")  # for SB3 users; never read here
    (out / "policy.json").write_text(json.dumps(dict(
        task="insertion", steps=int(model.num_timesteps), net_arch=NET_ARCH,
        randomise=run["randomise"], curriculum=run["curriculum"], seed=run["seed"],
        learning_rate=run["learning_rate"],
        variable_impedance=run["variable_impedance"], force_penalty=run["force_penalty"],
        peak_force_penalty=run["peak_force_penalty"], demonstrator=run["demonstrator"],
        exploration_std=run["exploration_std"], scenario=run["scenario"])
        | ({"demonstration_episodes": run["demonstration_episodes"]}
           if run["demonstrator"] is not None else {})
        | ({k: run[k] for k in ("curriculum_rate", "curriculum_exempt",
                                "curriculum_penalties")}
           if run["curriculum"] else {}),
        indent=2))
    ExportOnnx(model, out / "policy.onnx")
    MarkRun(out, "complete", steps=int(model.num_timesteps))
    return model


def _SetCurriculum(vec, run, out, steps):
    """With a curriculum, its factor at `steps` into every environment of `vec`
    and into `curriculum.json`."""
    if not run["curriculum"]:
        return
    stage = Curriculum(rate=run["curriculum_rate"], iteration=steps // run["rollout_steps"])
    vec.env_method("set_wrapper_attr", "curriculum", stage.factor)
    (out / "curriculum.json").write_text(json.dumps(stage.ToJson(), indent=2))


def _CloneDemonstrator(model, vec, run, out, schedule):
    """The run's demonstrations cloned into `model`'s policy before PPO:
    `demonstrations.json`, the step-0 checkpoint, `schedule` (if any) seeded
    with their outcomes."""
    from drakeloop.learning.insertion.demonstration import (
        DEMONSTRATORS,
        CloneDemonstrations,
        Demonstrate,
    )
    start = time.perf_counter()
    _SetCurriculum(vec, run, out, 0)
    shown = Demonstrate(vec, run["demonstration_episodes"], model.gamma,
                        DEMONSTRATORS[run["demonstrator"]])
    fit = CloneDemonstrations(model.policy, shown, seed=run["seed"])
    if schedule is not None:
        for success in shown["successes"]:
            schedule.Add(success)
    (out / "demonstrations.json").write_text(json.dumps(dict(
        demonstrator=run["demonstrator"], episodes=len(shown["successes"]),
        successes=int(sum(shown["successes"])), steps=len(shown["returns"]),
        mean_return=float(np.mean(shown["returns"])), **fit,
        wall_s=round(time.perf_counter() - start, 1)), indent=2))
    state = {} if schedule is None else dict(learning_rate_schedule=schedule.ToJson())
    SaveCheckpoint(model, out / "checkpoints" / "ppo_0_steps.pt", **state)


def LoadPolicy(folder):
    """The trained policy of `folder` (`policy.json` and `policy.pt`, read without
    unpickling): (a function observation → action, the deterministic mean
    clipped to [−1, 1]; `policy.json`'s settings, `variable_impedance` False in
    a policy from before the choice)."""
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    from drakeloop.learning.insertion.env import InsertionEnv
    folder = Path(folder)
    meta_file = folder / "policy.json"
    try:
        meta = json.loads(meta_file.read_text())
        if meta.get("task") != "insertion":
            raise KeyError("task")
    except FileNotFoundError:
        raise InputError(f"{meta_file} does not exist: not a policy trained by "
                         "'drakeloop insertion train'") from None
    except (json.JSONDecodeError, KeyError, TypeError) as e:
        raise InputError(f"{meta_file}: not an insertion policy's metadata "
                         f"({e})") from None
    meta.setdefault("variable_impedance", False)
    spaces = InsertionEnv.Spaces(meta["variable_impedance"])
    policy = ActorCriticPolicy(*spaces, lambda _: 0.0, **PolicyKwargs())
    state = ReadWeights(folder / POLICY_WEIGHTS)
    try:
        policy.load_state_dict(state)
    except (RuntimeError, KeyError, TypeError) as e:
        raise InputError(f"{folder / POLICY_WEIGHTS}: not this architecture's weights: "
                         f"{str(e).splitlines()[0]}") from None
    policy.eval()

    def Act(observation):
        with torch.no_grad():
            action, _, _ = policy(torch.as_tensor(observation, dtype=torch.float32)[None],
                                  deterministic=True)
        return np.clip(action.numpy()[0], -1.0, 1.0)
    return Act, meta

