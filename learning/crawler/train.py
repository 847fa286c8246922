"""PPO velocity control of the crawler with Stable-Baselines3 (crawler seed,
section 4.4): training, resumable from the latest checkpoint.

Defaults from the seed's appendix B: an actor-critic MLP of [256, 256, 128] ReLU
units, GAE λ 0.95, learning rate 1e-3, clip 0.2, no entropy bonus, gradient norm
1.0, 8 epochs per update; the discount is ours (`GAMMA`). The seed's horizon of
32 steps suits its 1024 parallel actors; with a few CPU workers we collect 512
steps per worker per update. Observations are scaled to the units of their range
(`features.ScaledObservation`, inside the network).
"""

import json
import time
from pathlib import Path

import numpy as np

from drakeloop.errors import InputError
from drakeloop.learning.common.curriculum import Curriculum
from drakeloop.learning.crawler.checkpoints import EarlierRun, LastWallTime
from drakeloop.learning.crawler.export import ExportOnnx
from drakeloop.learning.crawler.residual import MakeEnv
from drakeloop.learning.crawler.weights import (
    POLICY_WEIGHTS,
    PolicyKwargs,
    ResumeLatest,
    SaveAtomically,
    SaveCheckpoint,
    WithoutTempLogs,
)
from drakeloop.run_status import MarkRun

# The discount (ours, not the seed's 0.99): an action moves the velocity
# within a few steps, and a 10-step horizon keeps the advantages' variance
# low. Measured, plain PPO in the ideal variant: mean rollout reward at 80k
# steps 0.29 at γ 0.9, 0.15 at 0.99.
GAMMA = 0.9
LEARNING_RATE = 1e-3
PPO_DEFAULTS = dict(learning_rate=LEARNING_RATE, n_steps=512, batch_size=256,
                    n_epochs=8, gamma=GAMMA, gae_lambda=0.95, clip_range=0.2,
                    ent_coef=0.0, max_grad_norm=1.0)
# The learning rate's schedules over a run. "linear" (the default) decays it to
# 0 at the run's last step; at the seed's constant 1e-3 plain PPO in the ideal
# variant tracked best at 100k steps of the checkpoints from 100k to 240k (its
# exploration std had shrunk to e^−2.6; e^−3.6 at 240k): the sum of the two
# RMSEs relative to IVK's on a 5 × 5 grid was 2.7 at 100k and 4.1–5.3 from 140k
# to 240k, where a linear decay over 160k steps ended at 2.07, its best.
LEARNING_RATE_SCHEDULES = ("linear", "constant")


def LinearDecay(initial: float):
    """An SB3 schedule: `initial` × the fraction of the run still to go (SB3's
    `LinearSchedule(initial, 0, 1)` up to rounding; written out so that the
    README's runs, made with this one, reproduce bit for bit)."""
    def Rate(progress_remaining: float) -> float:
        return progress_remaining * initial
    return Rate


def Train(variant: str, out, steps: int, *, residual=False, workers=1, seed=0,
          gamma=None, learning_rate="linear", checkpoint_every=10_000,
          curriculum=False, progress=None):
    """Trains (or resumes from the latest checkpoint in `out`, with its
    settings) to `steps` total environment steps (`gamma` None: `GAMMA`;
    `learning_rate`: one of `LEARNING_RATE_SCHEDULES`, the linear one over
    `steps`, so a run resumed with more steps goes on at a higher rate);
    writes `run.json` (the settings, which a resumed run keeps), `status.json`
    (partial until the policy is exported, then complete), `policy.pt`
    (weights, `weights`), `policy.json`, `policy.onnx`, SB3's `policy.zip` and,
    row by row, `training.csv` (steps, wall time, mean reward per rollout);
    every `checkpoint_every` steps a weights checkpoint (and SB3's zip).
    `curriculum`: the variant's randomisation is narrowed by the factor of
    `learning.common.curriculum.Curriculum` at iteration steps done // 512 (a rollout
    of one worker; the steps come with the checkpoint, so a resumed run, on
    any number of workers, continues it), set in every environment before each
    rollout and written to `curriculum.json`. It widens the randomisation only:
    the crawler's reward has no penalty terms to scale.
    Resuming drops the rows past the checkpoint it resumes from (those
    rollouts are run again); it reads no pickle."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    if learning_rate not in LEARNING_RATE_SCHEDULES:
        raise InputError(f"learning_rate '{learning_rate}': known are "
                         f"{LEARNING_RATE_SCHEDULES}")
    torch.set_num_threads(1)  # the network is small; the simulator is the cost
    out = Path(out)
    run = dict(variant=variant, residual=residual, seed=seed,
               gamma=GAMMA if gamma is None else gamma, learning_rate=learning_rate,
               curriculum=bool(curriculum))
    run = _EarlierRun(out, run)
    out.mkdir(parents=True, exist_ok=True)
    (out / "run.json").write_text(json.dumps(run, indent=2))
    MarkRun(out, "partial", target_steps=steps)
    vec = make_vec_env(MakeEnv, n_envs=workers, seed=run["seed"],
                       env_kwargs=dict(variant=variant, residual=residual),
                       vec_env_cls=SubprocVecEnv if workers > 1 else DummyVecEnv)
    settings = PPO_DEFAULTS | dict(gamma=run["gamma"])
    # The curriculum's iteration: one per n_steps environment steps (a rollout
    # of one worker), whatever the workers, so a resume on more keeps its place.
    curriculum_steps = settings["n_steps"]
    if run["learning_rate"] == "linear":
        settings["learning_rate"] = LinearDecay(LEARNING_RATE)
    model = WithoutTempLogs(PPO("MlpPolicy", vec, seed=run["seed"], verbose=0,
                                policy_kwargs=PolicyKwargs(), **settings))
    ResumeLatest(model, out)

    class Progress(BaseCallback):
        """Reports the step count, and appends one row per rollout to
        `training.csv`: total steps, wall seconds, the rollout's mean reward."""

        def _on_training_start(self):
            self._SetCurriculum()
            self._rewards, self._start = [], time.perf_counter()
            self._file = out / "training.csv"
            if not self._file.exists():
                self._file.write_text("steps,wall_s,mean_reward\n")
            self._wall0 = LastWallTime(self._file)

        def _on_step(self):
            self._rewards.append(float(np.mean(self.locals["rewards"])))
            if progress is not None:
                progress(self.num_timesteps)
            return True

        def _on_rollout_end(self):
            wall = self._wall0 + time.perf_counter() - self._start
            with self._file.open("a") as f:
                f.write(f"{self.num_timesteps},{wall:.1f},"
                        f"{np.mean(self._rewards):.5f}\n")
            self._rewards = []
            self._SetCurriculum()

        def _SetCurriculum(self):
            if not run.get("curriculum"):
                return
            stage = Curriculum(iteration=self.num_timesteps // curriculum_steps)
            self.training_env.env_method("set_wrapper_attr", "curriculum",
                                         stage.factor)
            (out / "curriculum.json").write_text(json.dumps(stage.ToJson(), indent=2))

    class Checkpoint(BaseCallback):
        """The weights checkpoint beside SB3's, at the same calls."""

        def _on_step(self):
            if self.n_calls % max(checkpoint_every // workers, 1) == 0:
                SaveCheckpoint(self.model, out / "checkpoints" /
                               f"ppo_{self.num_timesteps}_steps.pt")
            return True

    done = model.num_timesteps
    if steps > done:
        model.learn(steps - done, reset_num_timesteps=False, callback=[
            CheckpointCallback(max(checkpoint_every // workers, 1),
                               str(out / "checkpoints"), name_prefix="ppo"),
            Checkpoint(), Progress()])
    vec.close()
    SaveAtomically(model.policy.state_dict(), out / POLICY_WEIGHTS)
    model.save(out / "policy.zip")  # for SB3 users; never read here
    (out / "policy.json").write_text(json.dumps(dict(
        variant=variant, residual=residual, steps=int(model.num_timesteps),
        net_arch=PolicyKwargs()["net_arch"],
        seed=seed, gamma=model.gamma,
        learning_rate="linear" if callable(model.learning_rate) else "constant"),
        indent=2))
    ExportOnnx(model, out / "policy.onnx")
    MarkRun(out, "complete", steps=int(model.num_timesteps))
    return model


def _EarlierRun(out: Path, run: dict) -> dict:
    """The settings of the run in `out` if there is one (a resumed run keeps
    them; it must train the same variant the same way), else `run`."""
    if not (out / "run.json").is_file() and list(
            (out / "checkpoints").glob("ppo_*_steps.zip")):
        raise InputError(f"--out {out} holds SB3 checkpoints without weights "
                         "files (a run of an earlier version): they are read only "
                         "with pickle; train into a new folder")
    return EarlierRun(out, run, ("variant", "residual", "curriculum"), missing=False)
