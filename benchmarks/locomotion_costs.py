"""What ANYmal's locomotion environment and its policy cost.

Prints, measured in this one run, for the ideal actuator and the actuator net:
plant steps per second of the bare station (the diagram advanced with a held
action), environment steps per second, and the ratio of one wrapped `step` to
the diagram's advance of one control period timed inside it (target ≤ 1.2);
then the policy's evaluation per call: onnxruntime on the exported actor, and
the same actor in torch (target ≤ 25 µs a call).

    .venv/bin/python benchmarks/locomotion_costs.py [--actuator-model out/anymal-net]
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.quadruped.quadruped_station import MakeQuadrupedLoop
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.learning.locomotion.env import AnymalLocomotionEnv

sys.path.insert(0, str(Path(__file__).resolve().parent))
from crawler_env_cost import TimedSimulator  # noqa: E402

STEPS = 2000  # 10 s at 200 Hz


def _BareStation(setup):
    loop = MakeQuadrupedLoop(setup)
    context = loop.diagram.CreateDefaultContext()
    loop.diagram.GetInputPort("action").FixValue(context, np.zeros(12))
    loop.diagram.GetInputPort("command").FixValue(context, np.zeros(3))
    simulator = Simulator(loop.diagram, context)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(STEPS * setup.control_period)
    return STEPS * setup.control_period / setup.time_step / (time.perf_counter() - start)


def _Environment(setup):
    env = AnymalLocomotionEnv(setup, episode_steps=10 ** 9)
    env.reset(seed=0)
    env._simulator = TimedSimulator(env._simulator)  # the same simulator, timed
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for _ in range(STEPS):
        _, _, terminated, _, _ = env.step(0.1 * rng.standard_normal(12))
        if terminated:
            env.reset()
    wall = time.perf_counter() - start
    return STEPS / wall, wall / env._simulator.seconds


def _PolicyCost():
    from stable_baselines3 import PPO

    from drakeloop.learning.crawler.export import ExportOnnx
    from drakeloop.learning.locomotion.policy import PolicyKwargs
    from drakeloop.systems.controllers.onnx_policy import LoadOnnx
    env = AnymalLocomotionEnv()
    model = PPO("MlpPolicy", env, policy_kwargs=PolicyKwargs(), device="cpu")
    with tempfile.TemporaryDirectory() as folder:
        network = LoadOnnx(ExportOnnx(model, Path(folder) / "policy.onnx"))
        size = env.observation_space.shape[0]  # 108, and the gait's phase
        observation = np.zeros((1, size), np.float32)
        calls = 20000
        for _ in range(100):
            network.session.run(None, {network.input_name: observation})
        start = time.perf_counter()
        for _ in range(calls):
            network.session.run(None, {network.input_name: observation})
        onnx = (time.perf_counter() - start) / calls
    import torch
    torch.set_num_threads(1)
    with torch.no_grad():
        x = torch.zeros((1, size))
        start = time.perf_counter()
        for _ in range(calls // 10):
            model.policy.action_net(model.policy.mlp_extractor.forward_actor(x))
        eager = (time.perf_counter() - start) / (calls // 10)
    return onnx, eager, size


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--actuator-model", type=Path, default=Path("out/anymal-net"))
    args = parser.parse_args()
    ideal = LoadScenario("anymal").setup
    machines = [("ideal", ideal)]
    if (args.actuator_model / "metadata.json").is_file():
        machines.append(("actuator net", LoadScenario("anymal", overrides=[
            "actuator=actuator_net", f"actuator_model={args.actuator_model}"]).setup))
    else:
        print(f"(no net at {args.actuator_model}: the ideal actuator only)")
    for name, setup in machines:
        plant_rate = _BareStation(setup)
        rate, ratio = _Environment(setup)
        print(f"{name}: bare station {plant_rate:.0f} plant steps/s; environment "
              f"{rate:.0f} steps/s ({rate * setup.control_period:.2f}× real time); "
              f"step / diagram advance {ratio:.2f} (target ≤ 1.2)")
    onnx, eager, size = _PolicyCost()
    print(f"policy ({size} → 256 → 128 → 12, tanh): onnxruntime {onnx * 1e6:.1f} µs a call, "
          f"torch {eager * 1e6:.1f} µs (target ≤ 25 µs)")


if __name__ == "__main__":
    main()
