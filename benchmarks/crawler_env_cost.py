"""What the crawler environment costs.

Prints, measured in this one run: environment steps per second with 1 and 2
subprocess workers (Stable-Baselines3's SubprocVecEnv, random actions), and the
ratio of one wrapped `step` to the bare `Simulator.AdvanceTo` of 50 ms it
contains (target: wrapper overhead at most 20 %).

    .venv/bin/python benchmarks/crawler_env_cost.py
"""

import time

import numpy as np

from drakeloop.learning.crawler.env import CrawlerEnv

STEPS = 400


def _StepsPerSecond(workers):
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv
    vec = make_vec_env(CrawlerEnv, n_envs=workers, seed=0,
                       env_kwargs=dict(variant="tether-constant"),
                       vec_env_cls=SubprocVecEnv if workers > 1 else DummyVecEnv)
    vec.reset()
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for _ in range(STEPS // workers):
        vec.step(rng.uniform(-1, 1, (workers, 2)))
    rate = (STEPS // workers) * workers / (time.perf_counter() - start)
    vec.close()
    return rate


def main():
    for workers in (1, 2):
        print(f"{workers} worker(s): {_StepsPerSecond(workers):.0f} env steps/s")
    env = CrawlerEnv("tether-constant")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for _ in range(STEPS):
        env.step(rng.uniform(-1, 1, 2))
    wrapped = (time.perf_counter() - start) / STEPS
    simulator = env._simulator  # the same simulator, advanced bare
    context = simulator.get_mutable_context()
    start = time.perf_counter()
    for _ in range(STEPS):
        simulator.AdvanceTo(context.get_time() + env.params.control_period)
    bare = (time.perf_counter() - start) / STEPS
    print(f"one step {1e3 * wrapped:.2f} ms, its bare AdvanceTo {1e3 * bare:.2f} ms: "
          f"wrapper overhead {100 * (wrapped / bare - 1):.1f} % (target <= 20 %)")


if __name__ == "__main__":
    main()
