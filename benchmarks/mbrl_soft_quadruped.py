"""MBRL on the soft quadruped, side by side in one run: random shooting and CEM
(Algorithm 2 with data aggregation) against the open-loop benchmark gait and
against SB3 PPO's learning curve over as many environment steps and more; the
planner's speed against the seed's 3 Hz budget; where training's
time goes.

Prints, measured in this run:
1. planner speed, one thread: random shooting of 15,000 sequences × 25 steps
   through a 1 × 300 network (the seed's largest setting) and of the run's own
   setting, as a ratio to the 333 ms budget; CEM at equal model evaluations;
   each with the compiled step and with the torch step it replaces;
2. per variant (`--variants`: shooting and CEM on the MLP; `pets`, CEM on a
   probabilistic ensemble with trajectory sampling; `continuous`, CEM on duty
   cycles), per iteration: mean ± std of the episodes' returns (Σ forward mm/s
   per step), and the seconds spent fitting, simulating and planning;
3. the final models' MPC over `--eval-episodes` fresh episodes (mean, COV) as a
   fraction of the benchmark gait's on the same seeds;
4. PPO (SB3 defaults, n_steps = one episode) to `--ppo-factor` times an MBRL
   run's steps, once per seed of `--ppo-seeds`, its deterministic policy's mean
   return on the same seeds every `--ppo-every` steps;
5. the environment steps each method needed to reach the gait's mean return
   (MBRL: an iteration's episodes; PPO: its evaluations, the median over its
   seeds) and their ratio.

The defaults fit about half an hour on two cores: 100-step episodes (35 s),
10 random episodes, 5 iterations of 3, 2000 sequences × 10 steps (the seed: 300
steps, 5 iterations of 5, 5000 × 25 on a laptop over about 3 hours).

    .venv/bin/python benchmarks/mbrl_soft_quadruped.py [--workers 2] [--out DIR]
"""

import argparse
import json
import math
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from drakeloop.learning.crawler.weights import WithoutTempLogs
from drakeloop.learning.mbrl.dynamics import TORCH_STEP_ROWS, MlpDynamics
from drakeloop.learning.mbrl.env import SoftQuadrupedEnv
from drakeloop.learning.mbrl.evaluation import Evaluate, LatestModel
from drakeloop.learning.mbrl.mpc import MpcPolicy
from drakeloop.learning.mbrl.planners import Cem, RandomShooting
from drakeloop.learning.mbrl.train import MbrlSettings, RolloutEpisode, TrainMbrl

BUDGET_S = 1 / 3  # the seed's 3 Hz
# name → (planner, model, environment, particles per sequence)
VARIANTS = {
    "shooting": ("shooting", "mlp", "drakeloop/SoftQuadruped-v0", 1),
    "cem": ("cem", "mlp", "drakeloop/SoftQuadruped-v0", 1),
    "pets": ("cem", "ensemble", "drakeloop/SoftQuadruped-v0", 5),
    "continuous": ("cem", "mlp", "drakeloop/SoftQuadrupedContinuous-v0", 1),
}


class _TorchStep:
    """The model's torch step alone (what runs without a C++ compiler)."""

    step_rows = TORCH_STEP_ROWS

    def __init__(self, model):
        self.Step = lambda o, a, generator=None: model.TorchStep(o, a)


def PlannerSpeed(sequences, horizon):
    """[(planner, step, seconds a plan)] for the compiled and the torch step."""
    torch.set_num_threads(1)
    model = MlpDynamics(16, 8, (300,))
    observation = np.zeros(16, np.float32)
    rows = []
    for step, stepper in (("compiled", model), ("torch", _TorchStep(model))):
        for name, planner in (
                ("shooting", RandomShooting(8, sequences, horizon)),
                ("cem", Cem(8, sequences // 5, sequences // 50, 5, horizon))):
            policy = MpcPolicy(stepper, planner, 0.35)
            policy(observation)
            start = time.perf_counter()
            for _ in range(3):
                policy(observation)
            rows.append((name, step, (time.perf_counter() - start) / 3))
    return rows


def PpoCurve(total, every, episode_steps, seeds, seed=0):
    """SB3 PPO trained in chunks of `every` steps up to `total`, its deterministic
    policy's mean return on `seeds` after each: [(steps, mean, std, wall s)]."""
    from stable_baselines3 import PPO
    torch.set_num_threads(1)
    env = SoftQuadrupedEnv(episode_steps=episode_steps)
    judge = SoftQuadrupedEnv(episode_steps=episode_steps)  # PPO's own stays mid-rollout
    model = WithoutTempLogs(PPO("MlpPolicy", env, n_steps=episode_steps,
                                batch_size=episode_steps // 2, seed=seed, verbose=0))
    curve, wall = [], 0.0
    while model.num_timesteps < total:
        start = time.perf_counter()
        model.learn(every, reset_num_timesteps=False)
        wall += time.perf_counter() - start
        returns = [float(RolloutEpisode(
            judge, lambda o: model.predict(o, deterministic=True)[0], s)["rewards"].sum())
            for s in seeds]
        curve.append((model.num_timesteps, float(np.mean(returns)),
                      float(np.std(returns)), wall))
    return curve


def FirstAt(pairs, threshold):
    """The first steps whose return reaches `threshold`, or None."""
    return next((steps for steps, value in pairs if value >= threshold), None)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--episode-steps", type=int, default=100)
    parser.add_argument("--random-episodes", type=int, default=10)
    parser.add_argument("--iterations", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--sequences", type=int, default=2000)
    parser.add_argument("--horizon", type=int, default=10)
    parser.add_argument("--eval-episodes", type=int, default=5)
    parser.add_argument("--ppo-factor", type=int, default=5,
                        help="PPO's steps as a multiple of an MBRL run's; 0: no PPO")
    parser.add_argument("--ppo-every", type=int, default=1250)
    parser.add_argument("--ppo-seeds", default="0",
                        help="PPO's seeds (comma list); its steps to the gait are "
                             "their median")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--variants", default="shooting,cem",
                        help=f"comma-separated, of {sorted(VARIANTS)}")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    try:
        ppo_seeds = [int(x) for x in args.ppo_seeds.split(",")] if args.ppo_factor else []
    except ValueError:
        parser.error(f"--ppo-seeds: a comma list of integers, got '{args.ppo_seeds}'")
    out = args.out or Path(tempfile.mkdtemp(prefix="mbrl_bench_"))
    print(f"runs in {out}")

    print("1. planner speed (one thread, untrained 1 × 300 network)")
    for sequences, horizon in ((15000, 25), (args.sequences, args.horizon)):
        for name, step, seconds in PlannerSpeed(sequences, horizon):
            print(f"   {name:8s} {step:8s} step {sequences:5d} × {horizon:2d}: "
                  f"{1000 * seconds:6.0f} ms, {seconds / BUDGET_S:.2f} × the 333 ms budget")

    variants = args.variants.split(",")
    unknown = set(variants) - set(VARIANTS)
    if unknown:
        parser.error(f"--variants: unknown {sorted(unknown)}; known {sorted(VARIANTS)}")
    results, mbrl_rows = {}, {}
    steps = None
    for variant in variants:
        planner, model, env, particles = VARIANTS[variant]
        settings = MbrlSettings(
            env=env, iterations=args.iterations, random_episodes=args.random_episodes,
            episodes_per_iteration=args.episodes, episode_steps=args.episode_steps,
            planner=planner, model=model, particles=particles,
            sequences=args.sequences, horizon=args.horizon, workers=args.workers)
        start = time.perf_counter()
        summary = TrainMbrl(out / variant, settings)
        wall = time.perf_counter() - start
        rows = summary["iterations"]
        steps = sum(r["steps"] for r in rows)
        mbrl_rows[variant] = (list(zip(np.cumsum([r["steps"] for r in rows]).tolist(),
                                       [r["mean"] for r in rows])), steps)
        print(f"2. {variant}: {steps} environment steps, {wall:.0f} s on "
              f"{args.workers} workers")
        for r in rows:
            print(f"   iteration {r['iteration']:2d}: return {r['mean']:7.1f} ± "
                  f"{r['std']:5.1f}   fit {r['fit_s']:5.1f} s, simulate "
                  f"{r['simulate_s']:6.1f} s, plan {r['plan_s']:6.1f} s")
        seeds = 1000
        evaluation = Evaluate(LatestModel(out / variant), settings.env,
                              episodes=args.eval_episodes,
                              episode_steps=args.episode_steps, planner=planner,
                              sequences=args.sequences, horizon=args.horizon,
                              particles=particles, seed=seeds)
        results[variant] = evaluation
        m, g = evaluation["mpc"], evaluation["gait"]
        print(f"3. {variant} MPC over {args.eval_episodes} fresh episodes: "
              f"{m['mean']:.1f} (COV {m['cov']:.2f}); gait {g['mean']:.1f} (COV "
              f"{g['cov']:.2f}); MPC / gait {evaluation['mpc_over_gait']:.2f}")
    gait = results[variants[0]]["gait"]["mean"]
    seeds = range(1000, 1000 + args.eval_episodes)
    total = args.ppo_factor * steps
    ppo_firsts = []  # per PPO seed: the steps to the gait's return, inf if never
    for ppo_seed in ppo_seeds:
        curve = PpoCurve(total, args.ppo_every, args.episode_steps, seeds, ppo_seed)
        print(f"4. PPO (seed {ppo_seed}), its deterministic policy on the same "
              f"{args.eval_episodes} seeds:")
        for done, mean, std, wall in curve:
            print(f"   after {done:6d} steps ({wall:4.0f} s of training): return "
                  f"{mean:7.1f} ± {std:5.1f}, {mean / gait:.2f} of the gait")
        first = FirstAt([(done, mean) for done, mean, _, _ in curve], gait)
        ppo_firsts.append(math.inf if first is None else first)
    ppo_first = float(np.median(ppo_firsts)) if ppo_firsts else None
    if ppo_firsts:
        print(f"   PPO first reached the gait's return after {ppo_firsts} steps "
              f"(inf: not within {total}); median {ppo_first:g}")
    for variant, (rows, _) in mbrl_rows.items():
        first = FirstAt(rows, gait)
        if first is None:
            print(f"5. {variant}: never reached the gait's mean return in training")
        elif ppo_first is None:
            print(f"5. {variant} reached the gait's return after {first} steps")
        elif math.isinf(ppo_first):
            print(f"5. {variant} reached the gait's return after {first} steps; PPO's "
                  f"median not within {total}: ratio > {total / first:.1f}")
        else:
            print(f"5. {variant} reached the gait's return after {first} steps, PPO's "
                  f"median after {ppo_first:g}: PPO needed {ppo_first / first:.1f}× the "
                  f"steps (to the resolution of {args.ppo_every} steps)")
    (out / "benchmark.json").write_text(json.dumps(
        {k: {n: v for n, v in r.items() if not n.endswith("_valves")}
         for k, r in results.items()}, indent=1))


if __name__ == "__main__":
    main()
