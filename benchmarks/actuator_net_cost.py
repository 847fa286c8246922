"""What the actuator net costs: to train, and to simulate with.

Prints, measured in this one run: the time to collect and to train on the
default log (the test stand with the series-elastic actuator, gait-like with
disturbances, 400 Hz for 4 minutes, the seed's network), and the cost per
simulated second of the arm6 joint diagram with its six joints driven by that
`ActuatorNet` against the same diagram with the ideal actuator (target: at most
1.2×), in interleaved rounds, the fastest and the median. `--model FOLDER`
times a model saved before (the folder a first run prints) instead of
collecting and training.

    .venv/bin/python benchmarks/actuator_net_cost.py [--model FOLDER]
"""

import argparse
import tempfile
import time

import numpy as np

from drakeloop.assets import FindAsset
from drakeloop.diagrams.actuator_stand import CollectStandLog, MakeActuator
from drakeloop.diagrams.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    MultisineReference,
    SimulateJointLoop,
)
from drakeloop.diagrams.scenario import LoadSetup, WithOverrides
from drakeloop.learning.actuator_net.data import ActuatorSeries
from drakeloop.learning.actuator_net.train import Train, TrainSettings

JOINT = "stand_joint"


def _SecondsPerSimSecond(scenario):
    loop = MakeJointLoop(scenario)
    q0 = MultisineReference(scenario, len(loop.joints)).value(0.0).ravel()
    context = CreateLoopContext(loop, initial_position=q0)
    start = time.perf_counter()
    SimulateJointLoop(loop, context, scenario.duration)
    return (time.perf_counter() - start) / scenario.duration


def _TrainedModel():
    start = time.perf_counter()
    table, _ = CollectStandLog(MakeActuator("sea", 0.0025), duration=240.0)
    collected = time.perf_counter() - start
    series = ActuatorSeries(table["t"].to_numpy(), *(
        table[f"{JOINT}/{k}"].to_numpy()
        for k in ("position_command", "position", "velocity", "effort")), "sea")
    start = time.perf_counter()
    model = Train([series], TrainSettings())
    trained = time.perf_counter() - start
    print(f"collect 4 min at 400 Hz: {collected:.1f} s; train: {trained:.1f} s "
          f"({model.epochs} epochs to the best; validation RMS "
          f"{model.validation_rms:.3g} N·m)")
    folder = model.Save(tempfile.mkdtemp(prefix="actuator_net_"))
    print(f"model saved in {folder}")
    return folder


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--model", help="a saved model's folder (default: train one)")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds")
    args = parser.parse_args()
    folder = args.model or _TrainedModel()
    arm = LoadSetup(FindAsset("scenarios/arm6_joints.yaml"), overrides=[
        "duration=5.0", "time_step=0.0005", "controller_period=0.0025"])
    scenarios = {kind: WithOverrides(arm, {
        "actuator.kind": kind, "actuator.model": str(folder),
        "actuator.parameters": dict(kp=50.0, kd=3.0) if kind == "ideal" else {}})
        for kind in ("ideal", "net")}
    costs = {kind: [] for kind in scenarios}
    for _ in range(args.rounds):
        for kind, scenario in scenarios.items():
            costs[kind].append(_SecondsPerSimSecond(scenario))
    for kind, seconds in costs.items():
        print(f"arm6, six joints, {kind:5s} actuators: {min(seconds):.3f} s per "
              "simulated second (rounds " + ", ".join(f"{s:.3f}" for s in seconds)
              + ")")
    ideal, net = np.array(costs["ideal"]), np.array(costs["net"])
    print(f"net / ideal = {net.min() / ideal.min():.2f} fastest rounds, "
          f"{np.median(net / ideal):.2f} median round (target <= 1.2)")


if __name__ == "__main__":
    main()
