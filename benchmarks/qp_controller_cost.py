"""What the operational-space QP costs per step, and in closed loop.

Prints, measured in this one run on the QPs of a recorded contact run (every
second step of the QP-controlled arm's 1-D contact experiment): the median and
95th percentile of one controller step (`OperationalSpaceQpController.Solve`:
reading its inputs, dynamics from pinocchio, building the QP, the warm-started
proxsuite solve), compiled (the default) and through the Python bindings, and
of the bare warm-started proxsuite solve of the same QPs from Python (target:
step / bare at most 1.2×). Each runs the sequence of QPs warm-started from its
own previous solution, the three taking turns in ten blocks of a hundred, so
that a change in this shared machine's load falls on all three alike. Then the
same QPs through qpsolvers (proxqp back end, cold), and the real-time factor of
the QP-controlled arm in contact.

    .venv/bin/python benchmarks/qp_controller_cost.py
"""

import time

import numpy as np
import proxsuite
from cost_ratio import CostRatio
from tick_profile import TickProfile

from drakeloop.diagrams.contact.contact_experiment import RunContact1d
from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.contact.qp_baseline import MakeQpContactLoop
from drakeloop.optimisation.qp_crosscheck import SolveWith


def _Percentiles(seconds):
    return np.median(seconds) * 1e6, np.percentile(seconds, 95) * 1e6


def _Controller(scenario, compiled):
    """The contact loop's QP controller, and its Context."""
    diagram = MakeQpContactLoop(scenario, compiled=compiled)
    controller = diagram.GetSubsystemByName("qp_controller")
    context = controller.GetMyMutableContextFromRoot(diagram.CreateDefaultContext())
    controller.GetInputPort("desired_wrench").FixValue(context, np.zeros(6))
    return diagram, controller, context


def main() -> list[CostRatio]:
    """Prints the measurements; returns the step / bare ratio (per block of a
    hundred QPs: the block medians' ratio)."""
    scenario = ContactStation(duration=4.0)
    start = time.perf_counter()
    run = RunContact1d(scenario, controller="qp")
    wall = time.perf_counter() - start
    print(f"closed loop, 4 s of the contact experiment: {wall:.2f} s wall, real-time "
          f"factor {scenario.duration / wall:.2f}")

    n = 6
    controllers = {key: _Controller(scenario, compiled)
                   for key, compiled in (("compiled", True), ("python", False))}
    states = run.log[[c for c in run.log.columns if c.startswith(("q_", "v_"))]]
    states = states.to_numpy()[::2]
    # the desired wrench of each recorded step is not logged: drive the QPs with
    # the force the run measured along z, which keeps the force axis active
    wrenches = np.zeros((len(states), 6))
    wrenches[:, 2] = -run.log["normal_force"].to_numpy()[::2]
    _, controller, context = controllers["python"]
    problems = []
    for x, w in zip(states, wrenches):
        controller.GetInputPort("interaction_wrench").FixValue(context, w)
        problems.append(controller.Problem(context, x[:n], x[n:]))
    qp = proxsuite.proxqp.dense.QP(2 * n + 6, n + 6, 0, True)
    qp.init(**problems[0])
    qp.solve()
    qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
    times = {"compiled": [], "python": [], "bare": []}
    blocks = {"compiled": [], "bare": []}  # each block's median
    for block in np.array_split(np.arange(1, len(states)), 10):
        for key, (_, controller, context) in controllers.items():
            port = controller.GetInputPort("interaction_wrench")
            for k in block:
                port.FixValue(context, wrenches[k])
                t0 = time.perf_counter()
                controller.Solve(context, states[k, :n], states[k, n:])
                times[key].append(time.perf_counter() - t0)
        for k in block:  # H is constant: updated as the controllers do
            changed = {key: value for key, value in problems[k].items() if key != "H"}
            t0 = time.perf_counter()
            qp.update(**changed)
            qp.solve()
            times["bare"].append(time.perf_counter() - t0)
        for key in blocks:
            blocks[key].append(np.median(times[key][-len(block):]))
    via_qpsolvers = []
    for problem in problems[::10]:
        t0 = time.perf_counter()
        SolveWith(problem, "proxqp")
        via_qpsolvers.append(time.perf_counter() - t0)
    s, p, b = (_Percentiles(times[key]) for key in ("compiled", "python", "bare"))
    v = _Percentiles(via_qpsolvers)
    print(f"{len(problems)} QPs of 18 variables, 12 equalities, 18 bounds")
    print(f"controller step, compiled: median {s[0]:.0f} µs, p95 {s[1]:.0f} µs")
    print(f"controller step, Python: median {p[0]:.0f} µs, p95 {p[1]:.0f} µs")
    print(f"bare proxsuite (warm): median {b[0]:.0f} µs, p95 {b[1]:.0f} µs")
    print(f"qpsolvers (proxqp, cold): median {v[0]:.0f} µs, p95 {v[1]:.0f} µs")
    print(f"step / bare: median {s[0] / b[0]:.2f}, p95 {s[1] / b[1]:.2f}; "
          f"Python step / bare: median {p[0] / b[0]:.2f}")
    ratio = CostRatio.FromRounds("compiled QP step / bare warm-started solve, per "
                                 "block of 100", blocks["compiled"], blocks["bare"], 1.2)
    _, controller, context = controllers["compiled"]
    port = controller.GetInputPort("interaction_wrench")

    def Steps():
        for k in range(1, len(states)):
            port.FixValue(context, wrenches[k])
            controller.Solve(context, states[k, :n], states[k, n:])

    ratio.profile = TickProfile(Steps, len(states) - 1)
    print(ratio.Line())
    print("where a compiled step goes (the sequence once more, under cProfile, "
          "µs per step):")
    print("\n".join(ratio.profile))
    return [ratio]


if __name__ == "__main__":
    main()
