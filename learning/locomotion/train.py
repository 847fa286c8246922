"""A locomotion policy for ANYmal C, trained with Stable-Baselines3 (PPO) or
sb3-contrib (TRPO, the slides' algorithm) on `AnymalLocomotionEnv`, with the
ideal actuator or the actuator net in the loop; resumable from the latest
weights checkpoint, nothing pickled read.

The actor and critic are the slides' MLPs: two hidden layers of 256 and 128
tanh units. The curriculum factor k_c (k₀ 0.3, k_d 0.997, the slides') goes one
iteration on per rollout (`ROLLOUT_STEPS` steps of each environment), so a
resumed run continues it.

Files of `out`: `run.json` (the settings, which a resumed run keeps),
`status.json` (partial, then complete), `training.csv` (steps, wall s, mean
reward per step of the rollout, the rollout's mean episode length and k_c),
`checkpoints/<algorithm>_<steps>_steps.pt`, `curriculum.json`, and at the end
`policy.pt` (weights), `policy.json`, `policy.onnx` (the deterministic actor).
"""

import json
import time
from pathlib import Path

import numpy as np

from drakeloop.errors import InputError
from drakeloop.learning.common.curriculum import Curriculum
from drakeloop.learning.crawler.checkpoints import EarlierRun, LastWallTime
from drakeloop.learning.crawler.export import ExportOnnx
from drakeloop.learning.crawler.weights import (
    ResumeLatest,
    SaveAtomically,
    SaveCheckpoint,
    WithoutTempLogs,
)
from drakeloop.learning.locomotion.policy import (
    ALGORITHMS,
    NET_ARCH,
    POLICY_WEIGHTS,
    GaitOf,
    PolicyKwargs,
)
from drakeloop.run_status import MarkRun

# Per environment and rollout: 256 steps (1.3 s). With the default 8
# environments an update sees 2,048 steps of 8 episodes and commands; with one
# environment and 1,000-step rollouts (measured over 330 k steps) each update saw
# one command, and the mean reward did not rise.
ROLLOUT_STEPS = 256
ENVIRONMENTS = 8
# legged_gym's 0.99 at its 50 Hz looks 2 s ahead; at 200 Hz 0.99 looked 0.5 s
# ahead (the first runs'), 0.995 looks 1 s ahead: a step of the trot.
GAMMA = 0.995
PPO_SETTINGS = dict(learning_rate=3e-4, n_steps=ROLLOUT_STEPS, batch_size=512,
                    n_epochs=5, gamma=GAMMA, gae_lambda=0.95, clip_range=0.2,
                    ent_coef=0.0, max_grad_norm=1.0)
TRPO_SETTINGS = dict(learning_rate=1e-3, n_steps=ROLLOUT_STEPS, batch_size=512,
                     gamma=GAMMA, gae_lambda=0.95, target_kl=0.01)
ACTUATORS = {"ideal": "ideal", "net": "actuator_net"}
COMMAND_EVERY = 500  # steps (2.5 s): four commands an episode


def MakeEnv(actuator: str, actuator_model: str | None):
    from drakeloop.learning.locomotion.env import AnymalLocomotionEnv
    return AnymalLocomotionEnv(actuator=ACTUATORS[actuator], actuator_model=actuator_model,
                               command_every=COMMAND_EVERY)


def Train(actuator: str, out, steps: int, *, actuator_model=None, algorithm="ppo",
          envs=ENVIRONMENTS, workers=1, seed=0, checkpoint_every=50_000,
          backend="local", address=None, progress=None):
    """Trains (or resumes, with the settings of `out/run.json`) to `steps` total
    environment steps; returns the SB3 model. `actuator`: "ideal" or "net"
    (then `actuator_model`, a trained net's folder, is required). `envs`
    environments, all in this process (`workers` 1) or one per worker process
    (`workers` = `envs`: subprocesses, or Ray actors with `backend` "ray")."""
    import torch
    from sb3_contrib import TRPO
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env

    from drakeloop.learning.common.ray_vec_env import VecEnvKeywords

    if actuator not in ACTUATORS:
        raise InputError(f"--actuator '{actuator}': known are {sorted(ACTUATORS)}")
    if algorithm not in ALGORITHMS:
        raise InputError(f"--algorithm '{algorithm}': known are {list(ALGORITHMS)}")
    if workers not in (1, envs):
        raise InputError(f"--workers {workers}: give 1 (the {envs} environments in this "
                         f"process) or {envs} (one per process, --envs)")
    if actuator == "net" and actuator_model is None:
        raise InputError("--actuator net needs --actuator-model DIR (a net trained by "
                         "'drakeloop actuator-net train --anymal ...')")
    torch.set_num_threads(1)  # the network is small; the simulator is the cost
    out = Path(out)
    run = dict(actuator=actuator, algorithm=algorithm, seed=seed, envs=envs,
               actuator_model=None if actuator_model is None else
               str(Path(actuator_model).resolve()))
    run = EarlierRun(out, run, ("actuator", "algorithm", "envs"))
    probe = MakeEnv(actuator, run["actuator_model"])  # a bad setup fails here, once
    gait = GaitOf(probe.setup)
    probe.close()
    out.mkdir(parents=True, exist_ok=True)
    (out / "run.json").write_text(json.dumps(run, indent=2))
    MarkRun(out, "partial", target_steps=steps)
    vectorised = VecEnvKeywords(backend, workers, address)
    vec = make_vec_env(MakeEnv, n_envs=envs, seed=run["seed"],
                       env_kwargs=dict(actuator=actuator,
                                       actuator_model=run["actuator_model"]), **vectorised)
    Algorithm, settings = ((PPO, PPO_SETTINGS) if algorithm == "ppo"
                           else (TRPO, TRPO_SETTINGS))
    model = WithoutTempLogs(Algorithm("MlpPolicy", vec, seed=run["seed"], verbose=0,
                                      policy_kwargs=PolicyKwargs(), **settings))
    ResumeLatest(model, out, prefix=algorithm)

    class Progress(BaseCallback):
        """k_c set in every worker before each rollout; one row of
        `training.csv` after it."""

        def _on_training_start(self):
            self._SetCurriculum()
            self._rewards, self._ends, self._start = [], 0, time.perf_counter()
            self._file = out / "training.csv"
            if not self._file.exists():
                self._file.write_text("steps,wall_s,mean_reward,episodes_ended,"
                                      "curriculum\n")
            self._wall0 = LastWallTime(self._file)

        def _on_step(self):
            self._rewards.append(float(np.mean(self.locals["rewards"])))
            self._ends += int(np.sum(self.locals["dones"]))
            if progress is not None:
                progress(self.num_timesteps)
            return True

        def _on_rollout_end(self):
            wall = self._wall0 + time.perf_counter() - self._start
            with self._file.open("a") as f:
                f.write(f"{self.num_timesteps},{wall:.1f},{np.mean(self._rewards):.6f},"
                        f"{self._ends},{self._stage.factor:.4f}\n")
            self._rewards, self._ends = [], 0
            self._SetCurriculum()

        def _SetCurriculum(self):
            self._stage = Curriculum(iteration=self.num_timesteps
                                     // (ROLLOUT_STEPS * self.training_env.num_envs))
            self.training_env.env_method("set_wrapper_attr", "curriculum",
                                         self._stage.factor)
            (out / "curriculum.json").write_text(json.dumps(self._stage.ToJson(), indent=2))

    class Checkpoint(BaseCallback):
        def _on_step(self):
            if self.n_calls % max(checkpoint_every // envs, 1) == 0:
                SaveCheckpoint(self.model, out / "checkpoints" /
                               f"{algorithm}_{self.num_timesteps}_steps.pt")
            return True

    done = model.num_timesteps
    if steps > done:
        model.learn(steps - done, reset_num_timesteps=False,
                    callback=[Checkpoint(), Progress()])
    vec.close()
    SaveAtomically(model.policy.state_dict(), out / POLICY_WEIGHTS)
    (out / "policy.json").write_text(json.dumps(dict(
        actuator=actuator, algorithm=algorithm, steps=int(model.num_timesteps),
        net_arch=NET_ARCH, seed=run["seed"], gait=gait), indent=2))
    ExportOnnx(model, out / "policy.onnx")
    MarkRun(out, "complete", steps=int(model.num_timesteps))
    return model
