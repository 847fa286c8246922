"""What the insertion environment's step costs against the bare diagram advance.

Times, in interleaved rounds, the first 4 s of a nominal episode (the approach,
the peg onto the fixture and in: 40 steps of 0.1 s) two ways: `InsertionEnv.step`
with a zero action (setting the correction, advancing, measuring the tip and
the force, the reward), and a Simulator on the same diagram
(`MakeInsertionLoop(..., residual=True)`) advanced by the same 0.1 s steps with
nothing else (target: env / bare at most 1.2×). Prints the ratios of the fastest
rounds and the median round, and where an env step goes (cProfile). With
`--variable-impedance`, both with the stiffness input (the environment's
stiffness actions at zero, the bare diagram's factor fixed at 1).

    .venv/bin/python benchmarks/insertion_env_cost.py [--rounds 5] [--variable-impedance]
"""

import argparse
import time

import numpy as np
from cost_ratio import CostRatio
from pydrake.systems.analysis import Simulator
from tick_profile import TickProfile

from drakeloop.diagrams.insertion.insertion_loop import MakeInsertionLoop
from drakeloop.learning.insertion.env import InsertionEnv
from drakeloop.systems.controllers.insertion_observation import CONTROL_PERIOD

STEPS = 40


def _Env(env):
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, np.float32)
    start = time.perf_counter()
    for _ in range(STEPS):
        env.step(action)
    return time.perf_counter() - start


def _Bare(diagram):
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("pose_correction").FixValue(context, np.zeros(3))
    if diagram.HasInputPort("stiffness_scale"):
        diagram.GetInputPort("stiffness_scale").FixValue(context, np.ones(6))
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    start = time.perf_counter()
    for k in range(1, STEPS + 1):
        simulator.AdvanceTo(k * CONTROL_PERIOD)
    return time.perf_counter() - start


def main(argv=None) -> list[CostRatio]:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds")
    parser.add_argument("--variable-impedance", action="store_true",
                        help="with the stiffness actions (and input)")
    args = parser.parse_args(argv)
    env = InsertionEnv(randomise={}, variable_impedance=args.variable_impedance)
    diagram = MakeInsertionLoop(env.setup, residual=True,
                                variable_impedance=args.variable_impedance)
    costs = {"env": [], "bare": []}
    for _ in range(args.rounds):
        costs["env"].append(_Env(env))
        costs["bare"].append(_Bare(diagram))
    for name, seconds in costs.items():
        print(f"{name}: {STEPS} steps of {CONTROL_PERIOD} s in {min(seconds):.2f} s "
              "(rounds " + ", ".join(f"{s:.2f}" for s in seconds) + ")")
    ratio = CostRatio.FromRounds("insertion env step / bare diagram advance",
                                 costs["env"], costs["bare"], 1.2)
    ratio.profile = TickProfile(lambda: _Env(env), STEPS)
    print(ratio.Line())
    print("where an env step goes (one round more, under cProfile, per step):")
    print("\n".join(ratio.profile))
    return [ratio]


if __name__ == "__main__":
    main()
