"""The project's MBRL pieces on gymnasium's HalfCheetah (anchor b of the MBRL
issue): the seed tested its algorithm there with Kahn et al.'s default settings
and reports a reward of about 300 after 9 iterations, as Nagabandi et al. 2018 do.

Kahn et al.'s defaults are those of their code (CS294-112's model-based RL
assignment, which the seed's "default value" column lists): its own HalfCheetah,
which steps MuJoCo once a step (dt 0.01 s, HalfCheetah-v5's `frame_skip=1`; v5
steps 5 times, 0.05 s) over 500-step episodes, with the same reward (forward
speed less 0.1 Σu²); 10 random episodes, then per iteration 60 epochs of Adam
(batch 512, 1e-3) on all the data, the network trained on from its weights with
the random data's normalisers, and 10 episodes of random shooting (4096
sequences × 15 steps, one hidden layer of 500) on a cost that rewards forward
speed and adds 10 for each front joint (thigh ≥ 0.2 rad, shin ≥ 0, foot ≥ 0)
bent into a forward tilt.

Algorithm 2 with the project's parts: `MlpDynamics` (normalised Δo, eq. 12;
`keep_normalisers` for the warm start) and `RandomShooting` on continuous
actions (HalfCheetah's [−1, 1] actions are the planner's [0, 1] rescaled).
Episodes of an iteration run on `--workers` processes, each loading the
iteration's saved model (weights and JSON). `--frame-skip 5 --episode-steps 1000
--refit --planner-reward v5` is the setting measured before (v5's defaults, a
fresh model each iteration, the planner rewarded with v5's reward).

Prints each iteration's mean ± std return (the environment's reward summed over
the episode) and its wall time split into fitting and rollouts; writes
`--out/halfcheetah.json` after every iteration (a stopped run keeps what it did).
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


def _Env(episode_steps, frame_skip):
    import gymnasium as gym
    from gymnasium.wrappers import RescaleAction

    return RescaleAction(gym.make("HalfCheetah-v5", max_episode_steps=episode_steps,
                                  frame_skip=frame_skip), 0.0, 1.0)


def _V5Reward(o, following, a):
    """HalfCheetah-v5's reward on the model's prediction: the forward speed less
    0.1 Σ u² of the environment's action u = 2a − 1."""
    return following[..., VELOCITY] - 0.1 * ((2.0 * a - 1.0) ** 2).sum(-1)


def _KahnReward(o, following, a):
    """Kahn et al.'s planning cost, negated: the predicted forward speed less 10
    for each front joint (observations 5–7: thigh, shin, foot, rad) bent past
    its limit (0.2, 0, 0) in the current observation."""
    tilt = (o[..., 5] >= 0.2) * 10.0 + (o[..., 6] >= 0.0) * 10.0 + (o[..., 7] >= 0.0) * 10.0
    return following[..., VELOCITY] - tilt


PLANNER_REWARDS = dict(kahn=_KahnReward, v5=_V5Reward)


def _Episode(job):
    """One episode: random actions when `model` is None, else shooting over it."""
    import torch

    from drakeloop.learning.mbrl.dynamics import LoadModel
    from drakeloop.learning.mbrl.planners import RandomShooting
    from drakeloop.learning.mbrl.train import RolloutEpisode

    torch.set_num_threads(1)
    model_dir, seed, settings = job
    env = _Env(settings["episode_steps"], settings["frame_skip"])
    rng = np.random.default_rng(seed)
    if model_dir is None:
        def Act(observation):
            return rng.uniform(0.0, 1.0, 6)
    else:
        model = LoadModel(model_dir)
        planner = RandomShooting(6, settings["sequences"], settings["horizon"],
                                 binary=False, seed=seed)

        def Act(observation):
            return planner.Plan(observation, model,
                                PLANNER_REWARDS[settings["planner_reward"]])[0]
    return RolloutEpisode(env, Act, seed)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=9)
    parser.add_argument("--random-episodes", type=int, default=10)
    parser.add_argument("--episodes", type=int, default=10, help="per iteration")
    parser.add_argument("--episode-steps", type=int, default=500)
    parser.add_argument("--frame-skip", type=int, default=1,
                        help="MuJoCo steps a step: 1 is Kahn et al.'s 0.01 s, 5 v5's")
    parser.add_argument("--refit", action="store_true",
                        help="a fresh model each iteration, not trained on")
    parser.add_argument("--planner-reward", choices=sorted(PLANNER_REWARDS),
                        default="kahn")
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
    settings = dict(episode_steps=args.episode_steps, frame_skip=args.frame_skip,
                    sequences=args.sequences, horizon=args.horizon,
                    planner_reward=args.planner_reward)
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
            warm = iteration > 0 and not args.refit
            if not warm:
                model = MlpDynamics(17, 6, (args.hidden,), seed=args.seed + iteration)
            loss = model.Fit(o, a, following, epochs=args.epochs, keep_normalisers=warm)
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
