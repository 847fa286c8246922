"""The project's MBRL pieces on gymnasium's HalfCheetah (anchor b of the MBRL
issue): the seed tested its algorithm there with Kahn et al.'s default settings
and reports a reward of about 300 after 9 iterations, as Nagabandi et al. 2018 do.

Algorithm 2 with the project's parts: `R` random episodes, then per iteration an
`MlpDynamics` fitted afresh on all the data so far (normalised Δo, eq. 12) and
`K` episodes of random shooting over it (`RandomShooting`, continuous actions;
HalfCheetah's [−1, 1] actions are the planner's [0, 1] rescaled). The planner's
reward is the environment's on the model's prediction: the predicted next
observation's forward speed (observation 8, the root's x speed) less 0.1 Σu².
Episodes of an iteration run on `--workers` processes, each loading the
iteration's saved model (weights and JSON).

Prints each iteration's mean ± std return (the environment's reward summed over
the episode) and its wall time split into fitting and rollouts; writes
`--out/halfcheetah.json` after every iteration (a stopped run keeps what it did).
Kahn et al.'s defaults (the seed's "default value" column): S = 4096 sequences,
horizon 15, one hidden layer of 500, 10 random episodes, 10 episodes per
iteration, 1000-step episodes; `--episodes` and `--epochs` can cut the cost.
Needs the `mujoco` package (the benchmarks extra).

    .venv/bin/python benchmarks/mbrl_halfcheetah.py --workers 2 --out out/cheetah
"""

import argparse
import json
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

VELOCITY = 8  # the root's x speed in HalfCheetah-v5's observation


def _Env(episode_steps):
    import gymnasium as gym
    from gymnasium.wrappers import RescaleAction

    return RescaleAction(gym.make("HalfCheetah-v5", max_episode_steps=episode_steps),
                         0.0, 1.0)


def _Reward(o, following, a):
    """HalfCheetah-v5's reward on the model's prediction: the forward speed less
    0.1 Σ u² of the environment's action u = 2a − 1."""
    return following[..., VELOCITY] - 0.1 * ((2.0 * a - 1.0) ** 2).sum(-1)


def _Episode(job):
    """One episode: random actions when `model` is None, else shooting over it."""
    import torch

    from drakeloop.learning.mbrl.dynamics import LoadModel
    from drakeloop.learning.mbrl.planners import RandomShooting
    from drakeloop.learning.mbrl.train import RolloutEpisode

    torch.set_num_threads(1)
    model_dir, seed, settings = job
    env = _Env(settings["episode_steps"])
    rng = np.random.default_rng(seed)
    if model_dir is None:
        def Act(observation):
            return rng.uniform(0.0, 1.0, 6)
    else:
        model = LoadModel(model_dir)
        planner = RandomShooting(6, settings["sequences"], settings["horizon"],
                                 binary=False, seed=seed)

        def Act(observation):
            return planner.Plan(observation, model, _Reward)[0]
    return RolloutEpisode(env, Act, seed)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=9)
    parser.add_argument("--random-episodes", type=int, default=10)
    parser.add_argument("--episodes", type=int, default=10, help="per iteration")
    parser.add_argument("--episode-steps", type=int, default=1000)
    parser.add_argument("--sequences", type=int, default=4096)
    parser.add_argument("--horizon", type=int, default=15)
    parser.add_argument("--hidden", type=int, default=500)
    parser.add_argument("--epochs", type=int, default=60)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    import torch

    from drakeloop.learning.mbrl.dynamics import MlpDynamics

    torch.set_num_threads(1)
    out = args.out or Path(tempfile.mkdtemp(prefix="cheetah_"))
    out.mkdir(parents=True, exist_ok=True)
    settings = dict(episode_steps=args.episode_steps, sequences=args.sequences,
                    horizon=args.horizon)
    record = dict(settings=vars(args) | dict(out=str(out)), iterations=[])
    print(f"HalfCheetah-v5, MBRL with aggregation: {vars(args)}; writing to {out}")
    started = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        jobs = [(None, args.seed * 100_000 + i, settings)
                for i in range(args.random_episodes)]
        data = list(pool.map(_Episode, jobs))
        returns = [float(e["rewards"].sum()) for e in data]
        record["iterations"].append(dict(iteration=-1, returns=returns))
        print(f"random: {np.mean(returns):8.1f} ± {np.std(returns):6.1f} "
              f"({time.perf_counter() - started:.0f} s)")
        for iteration in range(args.iterations):
            t0 = time.perf_counter()
            o = np.concatenate([e["observations"][:-1] for e in data])
            a = np.concatenate([e["actions"] for e in data])
            following = np.concatenate([e["observations"][1:] for e in data])
            model = MlpDynamics(17, 6, (args.hidden,), seed=args.seed + iteration)
            loss = model.Fit(o, a, following, epochs=args.epochs)
            model_dir = out / f"model_{iteration:02d}"
            model.Save(model_dir)
            t1 = time.perf_counter()
            jobs = [(str(model_dir), args.seed * 100_000 + 1000 * (iteration + 1) + i,
                     settings) for i in range(args.episodes)]
            episodes = list(pool.map(_Episode, jobs))
            t2 = time.perf_counter()
            data += episodes
            returns = [float(e["rewards"].sum()) for e in episodes]
            record["iterations"].append(dict(
                iteration=iteration, returns=returns, samples=len(o),
                final_loss=float(loss[-1]), fit_s=t1 - t0, rollout_s=t2 - t1,
                plan_s=float(np.mean([e["plan_s"] for e in episodes])),
                simulate_s=float(np.mean([e["simulate_s"] for e in episodes]))))
            (out / "halfcheetah.json").write_text(json.dumps(record, indent=1))
            print(f"iteration {iteration}: {np.mean(returns):8.1f} ± {np.std(returns):6.1f}"
                  f"  (fit {t1 - t0:.0f} s on {len(o)} samples, rollouts {t2 - t1:.0f} s;"
                  f" planning {np.mean([e['plan_s'] for e in episodes]):.0f} s an episode)",
                  flush=True)
    print(f"wall time {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
