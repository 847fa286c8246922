"""mbrl-lib's PETS on the soft quadruped (anchor c of the MBRL issue): Facebook
Research's implementation (`mbrl` 0.2.0: its probabilistic ensemble, trainer,
trajectory-sampling model environment and CEM agent), on the project's
`drakeloop/SoftQuadrupedContinuous-v0` (valve duty cycles in [0, 1]), with the
steps of `benchmarks/mbrl_soft_quadruped.py`'s defaults: `--random-episodes`
random episodes, then `--iterations` × `--episodes` planned ones.

Settings are those of mbrl-lib's own PETS example notebook (a 3-layer, 200-unit
Gaussian MLP ensemble of 5, fixed-model propagation, learned at 1e-3 with weight
decay 5e-5 on 95 % of the data, CEM of 500 × 5 iterations, 10 % elites, α 0.1),
except the horizon, 10 steps as the project's benchmark plans, and 5 particles
(`--particles`; the notebook's 20 took 5.6 s a planning step on this machine, 5
took 1.3 s, both beside another run; the project's own ensemble planner uses 5).
The model is refitted on all the data before every planned episode (PETS'
`freq_train_model` = the episode's length); rewards are learned (the model
predicts eq. 8's forward speed with the next observation: mbrl-lib's reward
functions see only the next observation, and eq. 8 needs the last one too).

Prints each iteration's mean ± std return, the fitting and planning seconds,
the steps at which an iteration's mean first reaches the benchmark gait's
return (the gait on seeds 1000…, as in `mbrl_soft_quadruped.py`), and the final
model's MPC on those seeds against the gait's.

mbrl 0.2.0 pins gymnasium 0.26.3 and hydra-core 1.0.3, which this project's
environment cannot have; it runs here with newer ones (hydra 1.1 and later
instantiate nested configurations unless told not to: `_recursive_: false`,
hydra 1.0's behaviour, which mbrl-lib expects). Its wheel also installs a
top-level `tests` package, which in site-packages shadows the project's own
`tests` (Ray's workers then fail to import the test modules), so it goes into
a folder of its own, `MBRL_LIB` under the environment, put at the end of
`sys.path` by this script only:

    .venv/bin/pip install --no-deps --target .venv/mbrl-lib mbrl==0.2.0
    .venv/bin/pip install "hydra-core>=1.1" termcolor
    .venv/bin/python benchmarks/mbrl_lib_pets_quadruped.py [--out DIR]
"""

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from drakeloop.learning.mbrl.env import MakeEnv
from drakeloop.learning.mbrl.gait import GaitPolicy
from drakeloop.learning.mbrl.train import RolloutEpisode

ENV_ID = "drakeloop/SoftQuadrupedContinuous-v0"
MBRL_LIB = Path(sys.prefix) / "mbrl-lib"  # `pip install --target` of mbrl 0.2.0


def Config(args, steps):
    import omegaconf
    return omegaconf.OmegaConf.create(dict(
        dynamics_model=dict(
            _target_="mbrl.models.GaussianMLP", _recursive_=False, device="cpu",
            num_layers=3,
            ensemble_size=5, hid_size=200, in_size="???", out_size="???",
            deterministic=False, propagation_method="fixed_model",
            activation_fn_cfg={"_target_": "torch.nn.LeakyReLU", "negative_slope": 0.01}),
        algorithm=dict(learned_rewards=True, target_is_delta=True, normalize=True),
        overrides=dict(trial_length=args.episode_steps, num_steps=steps,
                       model_batch_size=32, validation_ratio=0.05,
                       num_epochs_train_model=args.epochs, patience=args.epochs)))


def AgentConfig(args):
    import omegaconf
    return omegaconf.OmegaConf.create(dict(
        _target_="mbrl.planning.TrajectoryOptimizerAgent", _recursive_=False,
        planning_horizon=args.horizon, replan_freq=1, verbose=False,
        action_lb=[0.0] * 8, action_ub=[1.0] * 8,
        optimizer_cfg=dict(
            _target_="mbrl.planning.CEMOptimizer", num_iterations=5, elite_ratio=0.1,
            population_size=args.population, alpha=0.1, device="cpu",
            lower_bound="???", upper_bound="???", return_mean_elites=True,
            clipped_normal=False)))


class _Timed:
    """An mbrl-lib agent as an observation → action function, timing its calls."""

    def __init__(self, agent):
        self.agent, self.seconds = agent, 0.0

    def __call__(self, observation):
        start = time.perf_counter()
        action = self.agent.act(observation)
        self.seconds += time.perf_counter() - start
        return action


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episode-steps", type=int, default=100)
    parser.add_argument("--random-episodes", type=int, default=10)
    parser.add_argument("--iterations", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=3, help="per iteration")
    parser.add_argument("--population", type=int, default=500)
    parser.add_argument("--horizon", type=int, default=10)
    parser.add_argument("--particles", type=int, default=5)
    parser.add_argument("--epochs", type=int, default=50)
    parser.add_argument("--eval-episodes", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    sys.path.append(str(MBRL_LIB))  # last: its `tests` must not shadow the project's
    try:
        import mbrl.models
        import mbrl.planning
        import mbrl.util.common
    except ImportError as e:
        parser.error(f"needs mbrl-lib ({e}); see this file's docstring")
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)
    out = args.out or Path(tempfile.mkdtemp(prefix="pets_bench_"))
    out.mkdir(parents=True, exist_ok=True)
    print(f"mbrl-lib {mbrl.__version__} PETS on {ENV_ID}: {vars(args)}; writing to {out}")

    env = MakeEnv(ENV_ID, episode_steps=args.episode_steps)
    env.action_space.seed(args.seed)
    steps = args.episode_steps * (args.random_episodes + args.iterations * args.episodes)
    cfg = Config(args, steps)
    rng = np.random.default_rng(args.seed)
    generator = torch.Generator().manual_seed(args.seed)
    obs_shape, act_shape = env.observation_space.shape, env.action_space.shape
    model = mbrl.util.common.create_one_dim_tr_model(cfg, obs_shape, act_shape)
    buffer = mbrl.util.common.create_replay_buffer(cfg, obs_shape, act_shape, rng=rng)
    model_env = mbrl.models.ModelEnv(env, model, lambda a, o: torch.zeros(
        o.shape[0], 1, dtype=torch.bool), None, generator=generator)
    trainer = mbrl.models.ModelTrainer(model, optim_lr=1e-3, weight_decay=5e-5)
    agent = mbrl.planning.create_trajectory_optim_agent_for_model(
        model_env, AgentConfig(args), num_particles=args.particles)

    def Add(episode):
        o, a, r = episode["observations"], episode["actions"], episode["rewards"]
        for k in range(len(a)):
            buffer.add(o[k], a[k], o[k + 1], r[k], False, k == len(a) - 1)

    def Save(**more):  # after every iteration: a stopped run keeps what it did
        (out / "pets.json").write_text(json.dumps(dict(
            settings=vars(args) | dict(out=str(out)), rows=rows, **more), indent=2))

    seed = 0
    start = time.perf_counter()
    random_returns = []
    for _ in range(args.random_episodes):
        episode = RolloutEpisode(env, lambda o: env.action_space.sample(), seed)
        Add(episode)
        random_returns.append(float(episode["rewards"].sum()))
        seed += 1
    done = args.random_episodes * args.episode_steps
    rows = [dict(iteration="random", steps=done, mean=float(np.mean(random_returns)),
                 std=float(np.std(random_returns)))]
    print(f"random: {rows[0]['mean']:8.1f} ± {rows[0]['std']:6.1f} ({done} steps)")
    policy = _Timed(agent)
    for iteration in range(args.iterations):
        returns, fit_s = [], 0.0
        policy.seconds = 0.0
        for _ in range(args.episodes):
            fit_start = time.perf_counter()
            mbrl.util.common.train_model_and_save_model_and_data(
                model, trainer, cfg.overrides, buffer)
            fit_s += time.perf_counter() - fit_start
            agent.reset()
            episode = RolloutEpisode(env, policy, seed)
            Add(episode)
            returns.append(float(episode["rewards"].sum()))
            seed += 1
            done += args.episode_steps
        rows.append(dict(iteration=iteration, steps=done, mean=float(np.mean(returns)),
                         std=float(np.std(returns)), fit_s=fit_s, plan_s=policy.seconds))
        r = rows[-1]
        print(f"iteration {iteration}: {r['mean']:8.1f} ± {r['std']:6.1f} ({done} steps; "
              f"fit {fit_s:.0f} s, plan {policy.seconds:.0f} s, "
              f"{1000 * policy.seconds / (args.episodes * args.episode_steps):.0f} ms "
              "a step)")
        Save()

    seeds = range(1000, 1000 + args.eval_episodes)
    gait, mpc = [], []
    for s in seeds:
        gait.append(float(RolloutEpisode(env, GaitPolicy(), s)["rewards"].sum()))
        agent.reset()
        mpc.append(float(RolloutEpisode(env, policy, s)["rewards"].sum()))
    gait_mean = float(np.mean(gait))
    first = next((r["steps"] for r in rows[1:] if r["mean"] >= gait_mean), None)
    print(f"gait on seeds {seeds.start}–{seeds.stop - 1}: {gait_mean:.1f}; PETS's final "
          f"MPC: {np.mean(mpc):.1f} (COV {np.std(mpc) / abs(np.mean(mpc)):.2f}), "
          f"{np.mean(mpc) / gait_mean:.2f} of the gait")
    print("steps to the gait's return: " + (f"{first}" if first is not None else
                                            f"not within {done}"))
    print(f"wall time {time.perf_counter() - start:.0f} s, one thread")
    Save(gait=gait, mpc=mpc, steps_to_gait=first)


if __name__ == "__main__":
    main()
