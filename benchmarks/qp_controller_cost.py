"""What the operational-space QP costs per step, and in closed loop.

Prints, measured in this one run on the QPs of a recorded contact run (every
second step of the QP-controlled arm's 1-D contact experiment): the median and
95th percentile of one controller step (`OperationalSpaceQpController.Solve`:
reading its inputs, dynamics from pinocchio, building the QP, the warm-started
proxsuite solve), compiled (the default) and through the Python bindings, of
the bare warm-started proxsuite solve of the same QPs from Python (target:
step / bare at most 1.5×), and of the same QPs through qpsolvers (proxqp back
end, cold); then the real-time factor of the QP-controlled arm in contact.

    .venv/bin/python benchmarks/qp_controller_cost.py
"""

import time

import numpy as np
import proxsuite

from drakeloop.diagrams.contact_experiment import RunContact1d
from drakeloop.diagrams.scenario import Scenario
from drakeloop.optimisation.qp_crosscheck import SolveWith


def _Percentiles(seconds):
    return np.median(seconds) * 1e6, np.percentile(seconds, 95) * 1e6


def main():
    scenario = Scenario(duration=4.0)
    start = time.perf_counter()
    run = RunContact1d(scenario, controller="qp")
    wall = time.perf_counter() - start
    print(f"closed loop, 4 s of the contact experiment: {wall:.2f} s wall, real-time "
          f"factor {scenario.duration / wall:.2f}")

    step, problems = _Steps(scenario, run, compiled=True)
    python_step, _ = _Steps(scenario, run, compiled=False)
    n = 6
    qp = proxsuite.proxqp.dense.QP(2 * n + 6, n + 6, 0, True)
    qp.init(**problems[0])
    qp.solve()
    qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
    bare, via_qpsolvers = [], []
    for problem in problems:  # H is constant: updated as the controller does
        changed = {key: value for key, value in problem.items() if key != "H"}
        t0 = time.perf_counter()
        qp.update(**changed)
        qp.solve()
        bare.append(time.perf_counter() - t0)
    for problem in problems[::10]:
        t0 = time.perf_counter()
        SolveWith(problem, "proxqp")
        via_qpsolvers.append(time.perf_counter() - t0)
    s, b, v = _Percentiles(step), _Percentiles(bare), _Percentiles(via_qpsolvers)
    p = _Percentiles(python_step)
    print(f"{len(problems)} QPs of 18 variables, 12 equalities, 18 bounds")
    print(f"controller step, compiled: median {s[0]:.0f} µs, p95 {s[1]:.0f} µs")
    print(f"controller step, Python: median {p[0]:.0f} µs, p95 {p[1]:.0f} µs")
    print(f"bare proxsuite (warm): median {b[0]:.0f} µs, p95 {b[1]:.0f} µs")
    print(f"qpsolvers (proxqp, cold): median {v[0]:.0f} µs, p95 {v[1]:.0f} µs")
    print(f"step / bare: median {s[0] / b[0]:.2f}, p95 {s[1] / b[1]:.2f} (target <= 1.5); "
          f"Python step / bare: median {p[0] / b[0]:.2f}")


def _Steps(scenario, run, compiled):
    """The controller's step times on the run's states, and their QPs."""
    from drakeloop.diagrams.qp_baseline import MakeQpContactLoop
    diagram = MakeQpContactLoop(scenario, compiled=compiled)
    controller = diagram.GetSubsystemByName("qp_controller")
    context = diagram.CreateDefaultContext()
    sub = controller.GetMyMutableContextFromRoot(context)
    n = 6
    states = run.log[[c for c in run.log.columns if c.startswith(("q_", "v_"))]]
    controller.GetInputPort("desired_wrench").FixValue(sub, np.zeros(6))
    # the desired wrench of each recorded step is not logged: drive the QPs with
    # the force the run measured along z, which keeps the force axis active
    force = -run.log["normal_force"].to_numpy()
    problems, step = [], []
    for k, x in enumerate(states.to_numpy()[::2]):
        q, v = x[:n], x[n:]
        w = np.zeros(6)
        w[2] = force[2 * k]
        controller.GetInputPort("interaction_wrench").FixValue(sub, w)
        t0 = time.perf_counter()
        controller.Solve(sub, q, v)
        step.append(time.perf_counter() - t0)
        problems.append(controller.Problem(sub, q, v))
    return step, problems


if __name__ == "__main__":
    main()
