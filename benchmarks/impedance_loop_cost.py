"""Cost of the impedance loop in steady contact, against the plant and servo alone.

Runs the contact experiment's scenario until the contact has settled (3 s), then
times (a) the loop with the fused controller, (b) the loop with the wired-up
blocks, (c) the plant and servo alone, started in the same settled state and
holding it (zero velocity command), (d) the same with the force sensor's wrench
read every 2 ms tick (the plant's reaction forces, which (c) never computes), in
5 interleaved rounds of 1 simulated s each. Prints the real-time factors and the ratios of wall time per simulated
second from the fastest round of each (this machine is shared: a round's time
varies by up to 2× with its neighbours' load; the fastest is the least
disturbed), and the median round's ratio beside it; then where a tick of each
goes (`tick_profile.TickProfile`: self time per function, µs per 2 ms tick).

    .venv/bin/python benchmarks/impedance_loop_cost.py
"""

import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput
from tick_profile import TickProfile

from drakeloop.diagrams.contact_station import ContactStation
from drakeloop.diagrams.impedance_loop import AddArmStation, MakeImpedanceLoop

SETTLE, ROUND, ROUNDS = 3.0, 1.0, 5


def _Timed(simulator, duration):
    t0 = simulator.get_context().get_time()
    start = time.perf_counter()
    simulator.AdvanceTo(t0 + duration)
    return (time.perf_counter() - start) / duration  # wall s per simulated s


def _SettledLoop(fused):
    diagram = MakeImpedanceLoop(ContactStation(fused_controller=fused))
    simulator = Simulator(diagram)
    simulator.AdvanceTo(SETTLE)
    return diagram, simulator


def _PlantAndServo(settled_diagram, settled_context, read_sensor=False):
    builder = DiagramBuilder()
    scenario = ContactStation()
    station = AddArmStation(builder, scenario)
    hold = builder.AddSystem(ConstantVectorSource(np.zeros(6)))
    builder.Connect(hold.get_output_port(),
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


def main():
    fused_diagram, fused = _SettledLoop(True)
    _, wired = _SettledLoop(False)
    base_diagram, base = _PlantAndServo(fused_diagram, fused.get_context())
    _, read = _PlantAndServo(fused_diagram, fused.get_context(), read_sensor=True)
    simulators = dict(fused=fused, wired=wired, plant_and_servo=base,
                      with_sensor_read=read)
    rounds = {name: [] for name in simulators}
    for _ in range(ROUNDS):
        for name, simulator in simulators.items():
            rounds[name].append(_Timed(simulator, ROUND))
    force = -fused_diagram.GetOutputPort("interaction_wrench").Eval(
        fused.get_context())[2]
    wrench = base_diagram.GetSubsystemByName("ft_sensor").GetOutputPort(
        "wrench").Eval(base_diagram.GetSubsystemByName("ft_sensor")
                       .GetMyContextFromRoot(base.get_context()))
    print(f"steady contact: normal force {force:.1f} N (loop), "
          f"{abs(wrench[2]):.1f} N sensor z (plant and servo alone)")
    for name, costs in rounds.items():
        print(f"{name:>16}: real-time factor {1 / min(costs):6.2f}  "
              f"({1e3 * min(costs):6.1f} ms per simulated s; rounds "
              + ", ".join(f"{1e3 * c:.0f}" for c in costs) + ")")
    for base, base_label in (("plant_and_servo", "plant and servo alone"),
                             ("with_sensor_read", "plant, servo, sensor read")):
        base_costs = np.array(rounds[base])
        for name, label in (("fused", "fused controller"), ("wired", "wired-up blocks ")):
            costs = np.array(rounds[name])
            print(f"{label} / {base_label}: {costs.min() / base_costs.min():.2f}x "
                  f"fastest rounds, {np.median(costs / base_costs):.2f}x median round"
                  + (" (target <= 1.2x)" if (name, base) == ("fused", "plant_and_servo")
                     else ""))
    ticks = round(ROUND / ContactStation().controller_period)
    for name, simulator in simulators.items():
        print(f"where a tick goes, {name} (one round more, under cProfile):")
        print("\n".join(TickProfile(lambda: _Timed(simulator, ROUND), ticks)))


if __name__ == "__main__":
    main()
