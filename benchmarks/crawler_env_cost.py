"""What the crawler environment costs.

Prints, measured in this one run: environment steps per second with 1 and 2
subprocess workers (Stable-Baselines3's SubprocVecEnv, random actions), and the
ratio of one wrapped `step` to the `Simulator.AdvanceTo` of 50 ms inside it,
timed in the same steps (target: wrapper overhead at most 20 %).

    .venv/bin/python benchmarks/crawler_env_cost.py
"""

import time

import numpy as np

from drakeloop.learning.crawler.env import CrawlerEnv

STEPS = 1000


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


class TimedSimulator:
    """The environment's Simulator, adding up the time its AdvanceTo takes."""

    def __init__(self, simulator):
        self._simulator, self.seconds = simulator, 0.0

    def AdvanceTo(self, t):
        start = time.perf_counter()
        self._simulator.AdvanceTo(t)
        self.seconds += time.perf_counter() - start

    def __getattr__(self, name):
        return getattr(self._simulator, name)


def main():
    for workers in (1, 2):
        print(f"{workers} worker(s): {_StepsPerSecond(workers):.0f} env steps/s")
    env = CrawlerEnv("tether-constant")
    env.reset(seed=0)
    env._simulator = TimedSimulator(env._simulator)  # the same simulator, timed
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for _ in range(STEPS):
        env.step(rng.uniform(-1, 1, 2))
    wrapped = (time.perf_counter() - start) / STEPS
    bare = env._simulator.seconds / STEPS
    print(f"one step {1e3 * wrapped:.2f} ms, the AdvanceTo of 50 ms inside it "
          f"{1e3 * bare:.2f} ms: wrapper overhead {100 * (wrapped / bare - 1):.1f} % "
          f"(target <= 20 %)")

if __name__ == "__main__":
    main()
