"""Cost of the impedance loop in steady contact, against the plant and servo alone.

Runs the contact experiment's scenario until the contact has settled (3 s), then
times, from that state, in 9 interleaved rounds of 1 simulated s each:
  - the loop with the fused controller, its tick compiled to C and, beside it,
    run in casadi's virtual machine; the loop with the wired-up blocks;
  - the plant and servo alone, fed the very velocity commands the fused loop
    sent (recorded in a run of its own, replayed by a TrajectorySource): the
    same contact physics, step for step (the replay's final state is checked
    against the loop's); with and without the force sensor's wrench read every
    2 ms tick (the plant's reaction forces, which the plant alone never
    computes);
  - the plant and servo holding the settled state (zero velocity command),
    the baseline of earlier measurements: static contact is cheaper physics
    than the regulated contact the loop keeps.
Prints the real-time factors and the ratios of wall time per simulated second
from the fastest round of each (this machine is shared: a round's time varies
by up to 2× with its neighbours' load; the fastest is the least disturbed),
and the median round's ratio beside it; then where a tick of each goes
(`tick_profile.TickProfile`: self time per function, µs per 2 ms tick).

    .venv/bin/python benchmarks/impedance_loop_cost.py
"""

import time

import numpy as np
from cost_ratio import CostRatio
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    LogVectorOutput,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial
from tick_profile import TickProfile

from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.contact.impedance_loop import AddArmStation, MakeImpedanceLoop
from drakeloop.systems.controllers.cartesian_impedance_controller import (
    CartesianImpedanceController,
)

SETTLE, ROUND, ROUNDS = 3.0, 1.0, 9


def _Timed(simulator, duration):
    t0 = simulator.get_context().get_time()
    start = time.perf_counter()
    simulator.AdvanceTo(t0 + duration)
    return (time.perf_counter() - start) / duration  # wall s per simulated s


def _Fused(compiled):
    """The fused controller's CartesianImpedanceController, compiled or not."""
    original = CartesianImpedanceController.__init__

    def Init(self, *args, **kwargs):
        original(self, *args, **kwargs, compiled=compiled)

    CartesianImpedanceController.__init__ = Init
    try:
        return MakeImpedanceLoop(ContactStation(fused_controller=True))
    finally:
        CartesianImpedanceController.__init__ = original


def _Settled(diagram):
    simulator = Simulator(diagram)
    simulator.AdvanceTo(SETTLE)
    return simulator


def _RecordedCommands(end):
    """The fused loop's joint velocity commands up to `end` s, as the
    zero-order hold the servo saw: a command computed at the tick t_k is read
    by the servo at t_k + 1 ms and t_k + 2 ms (the log at t_k holds the one
    before it)."""
    builder = DiagramBuilder()
    loop = builder.AddSystem(_Fused(True))
    log = LogVectorOutput(loop.GetOutputPort("joint_velocity_command"), builder,
                          ContactStation().controller_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(end)
    samples = log.FindLog(simulator.get_context())
    t, commands = samples.sample_times(), samples.data()
    return PiecewisePolynomial.ZeroOrderHold(
        np.r_[t - 0.75 * ContactStation().controller_period, end + 1.0],
        np.c_[commands, commands[:, -1:]])


def _PlantAndServo(settled_diagram, settled_context, commands=None,
                   read_sensor=False):
    builder = DiagramBuilder()
    scenario = ContactStation()
    station = AddArmStation(builder, scenario)
    source = builder.AddSystem(ConstantVectorSource(np.zeros(6)) if commands is None
                               else TrajectorySource(commands))
    builder.Connect(source.get_output_port(),
                    station.servo.GetInputPort("velocity_command"))
    if read_sensor:
        LogVectorOutput(station.sensor.GetOutputPort("wrench"), builder,
                        scenario.controller_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    for name in ("plant", "servo"):
        source = settled_diagram.GetSubsystemByName(name)
        target = diagram.GetSubsystemByName(name)
        target.GetMyMutableContextFromRoot(context).SetStateAndParametersFrom(
            source.GetMyContextFromRoot(settled_context))
    context.SetTime(settled_context.get_time())
    simulator.Initialize()
    return diagram, simulator


def _PlantState(diagram, simulator):
    plant = diagram.GetSubsystemByName("plant")
    return plant.GetPositionsAndVelocities(
        plant.GetMyContextFromRoot(simulator.get_context()))


def main() -> list[CostRatio]:
    """Prints the measurements; returns the ratio the issue's target is on."""
    commands = _RecordedCommands(SETTLE + (ROUNDS + 1) * ROUND)
    fused_diagram = _Fused(True)
    fused = _Settled(fused_diagram)
    settled = (fused_diagram, fused.get_context())
    replay_diagram, replay = _PlantAndServo(*settled, commands)
    simulators = dict(
        fused=fused, fused_vm=_Settled(_Fused(False)),
        wired=_Settled(MakeImpedanceLoop(ContactStation(fused_controller=False))),
        replay=replay, replay_sensor=_PlantAndServo(*settled, commands, True)[1],
        held=_PlantAndServo(*settled)[1])
    labels = dict(
        fused="fused, compiled", fused_vm="fused, casadi VM", wired="wired-up blocks",
        replay="plant and servo, the loop's commands",
        replay_sensor="the same, sensor read", held="plant and servo holding still")
    rounds = {name: [] for name in simulators}
    for _ in range(ROUNDS):
        for name, simulator in simulators.items():
            rounds[name].append(_Timed(simulator, ROUND))
    difference = np.abs(_PlantState(fused_diagram, fused)
                        - _PlantState(replay_diagram, replay)).max()
    force = -fused_diagram.GetOutputPort("interaction_wrench").Eval(
        fused.get_context())[2]
    print(f"steady contact: normal force {force:.1f} N; the replay's plant state "
          f"differs from the loop's by {difference:.1e} at the end "
          f"({'the same physics' if difference < 1e-9 else 'NOT the same physics'})")
    for name, costs in rounds.items():
        print(f"{labels[name]:>37}: real-time factor {1 / min(costs):5.2f} "
              f"({1e3 * min(costs):6.1f} ms per simulated s; rounds "
              + ", ".join(f"{1e3 * c:.0f}" for c in costs) + ")")
    for base in ("replay", "replay_sensor", "held"):
        for name in ("fused", "fused_vm", "wired"):
            target = 1.2 if (name, base) == ("fused", "replay") else None
            print(CostRatio.FromRounds(f"{labels[name]} / {labels[base]}",
                                       rounds[name], rounds[base], target).Line())
    ticks = round(ROUND / ContactStation().controller_period)
    profiles = {}
    for name, simulator in simulators.items():
        profiles[name] = TickProfile(lambda simulator=simulator: _Timed(simulator, ROUND), ticks)
        print(f"where a tick goes, {labels[name]} (one round more, under cProfile):")
        print("\n".join(profiles[name]))
    return [CostRatio.FromRounds(
        "fused impedance loop / plant and servo, steady contact", rounds["fused"],
        rounds["replay"], 1.2, profile=profiles["fused"])]


if __name__ == "__main__":
    main()
