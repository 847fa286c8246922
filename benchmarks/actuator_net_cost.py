"""What the actuator net costs: to train, and to simulate with.

Prints, measured in this one run: the time to collect and to train on the
default log (the test stand with the series-elastic actuator, gait-like with
disturbances, 400 Hz for 4 minutes, the seed's network), and the cost per
simulated second of the arm6 joint diagram with its six joints driven by that
`ActuatorNet` against the same diagram with the ideal actuator (target: at most
1.2×), in interleaved rounds, the fastest and the median. `--model FOLDER`
times a model saved before (the folder a first run prints) instead of
collecting and training; `--quick` trains the same network briefly. Then where
a control period of each goes (`tick_profile.TickProfile`).

    .venv/bin/python benchmarks/actuator_net_cost.py [--model FOLDER | --quick]
"""

import argparse
import tempfile
import time

from cost_ratio import CostRatio
from tick_profile import TickProfile

from drakeloop.assets import FindAsset
from drakeloop.diagrams.actuator.actuator_stand import CollectStandLog, MakeActuator
from drakeloop.diagrams.joint.joint_loop import (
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


def _TrainedModel(duration=240.0, settings=TrainSettings()):
    start = time.perf_counter()
    table, _ = CollectStandLog(MakeActuator("sea", 0.0025), duration=duration)
    collected = time.perf_counter() - start
    series = ActuatorSeries(table["t"].to_numpy(), *(
        table[f"{JOINT}/{k}"].to_numpy()
        for k in ("position_command", "position", "velocity", "effort")), "sea")
    start = time.perf_counter()
    model = Train([series], settings)
    trained = time.perf_counter() - start
    print(f"collect {duration:g} s at 400 Hz: {collected:.1f} s; train: {trained:.1f} s "
          f"({model.epochs} epochs to the best; validation RMS "
          f"{model.validation_rms:.3g} N·m)")
    folder = model.Save(tempfile.mkdtemp(prefix="actuator_net_"))
    print(f"model saved in {folder}")
    return folder


def main(argv=None) -> list[CostRatio]:
    """Prints the measurements; returns the net / ideal ratio."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--model", help="a saved model's folder (default: train one)")
    parser.add_argument("--quick", action="store_true", help=(
        "train the seed's network for 5 epochs on 30 s: the same architecture, so "
        "the same cost to simulate, without the 4 min log and the full training"))
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds")
    args = parser.parse_args(argv)
    folder = args.model or (_TrainedModel(30.0, TrainSettings(epochs=5)) if args.quick
                            else _TrainedModel())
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
    ratio = CostRatio.FromRounds("arm6, net / ideal actuators", costs["net"],
                                 costs["ideal"], 1.2)
    print(ratio.Line())
    ticks = round(arm.duration / arm.controller_period)
    for kind, scenario in scenarios.items():
        profile = TickProfile(lambda scenario=scenario: _SecondsPerSimSecond(scenario), ticks)
        print(f"where a control period goes, {kind} actuators (one round more, "
              "under cProfile):")
        print("\n".join(profile))
        if kind == "net":
            ratio.profile = profile
    return [ratio]


if __name__ == "__main__":
    main()
