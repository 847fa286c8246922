"""Speed and accuracy of a discrete DMP, side by side with movement_primitives and
pydmps (issue 21), and the DmpSource's cost in a diagram next to the plant.

1. Integration: a 1 s demonstration at 1 kHz in 50 DoF (each a minimum-jerk
   move plus a hump, from rest to rest, different amplitudes), imitated with 60
   weights per DoF by each library, then integrated over the same 1 s at 1 kHz:
   drakeloop's `DiscreteDmp.Rollout` (first-order-hold filters), movement_
   primitives' `DMP.open_loop` (its Cython RK4, the default) and pydmps'
   `DMPs_discrete.rollout` (Euler in Python). Prints the fastest of 7 calls of
   each and the largest reproduction error of each.
2. In a diagram: arm6 (discrete plant at 1 ms) under the cascaded position
   controller, 2 simulated s, referenced by a TrajectorySource or by a
   DmpSource (6 DoF, 8 weights), and the plant alone; fastest of 3 rounds each.

    .venv/bin/pip install -e '.[benchmarks]'
    .venv/bin/python benchmarks/dmp_speed.py
"""

import time

import numpy as np

from drakeloop.systems.primitives.discrete_dmp import Imitate

DOF, WEIGHTS, PERIOD = 50, 60, 0.001


def Demonstration():
    t = np.arange(0.0, 1.0 + PERIOD / 2, PERIOD)
    jerk = 10 * t ** 3 - 15 * t ** 4 + 6 * t ** 5
    rng = np.random.default_rng(0)
    amplitude, hump = rng.uniform(-1, 1, DOF), rng.uniform(-0.5, 0.5, DOF)
    return t, np.outer(jerk, amplitude) + np.outer(np.sin(np.pi * t) ** 4, hump)


def Fastest(fn, repeats=7):
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


def Ours(t, Y):
    dmp = Imitate(t, Y, WEIGHTS)
    seconds, rollout = Fastest(lambda: dmp.Rollout(t))
    return seconds, np.abs(rollout.position - Y).max()


def MovementPrimitives(t, Y):
    from movement_primitives.dmp import DMP
    dmp = DMP(n_dims=DOF, execution_time=1.0, dt=PERIOD, n_weights_per_dim=WEIGHTS,
              int_dt=PERIOD)
    dmp.imitate(t, Y)
    dmp.configure(start_y=Y[0], goal_y=Y[-1])
    seconds, (_, Y_mp) = Fastest(dmp.open_loop)
    n = min(len(Y_mp), len(Y))
    return seconds, np.abs(Y_mp[:n] - Y[:n]).max()


def Pydmps(t, Y):
    from pydmps.dmp_discrete import DMPs_discrete
    dmp = DMPs_discrete(n_dmps=DOF, n_bfs=WEIGHTS, dt=PERIOD)
    dmp.imitate_path(y_des=Y.T)

    def Run():
        dmp.reset_state()
        return dmp.rollout(timesteps=len(t))[0]
    seconds, Y_pd = Fastest(Run, repeats=3)
    return seconds, np.abs(Y_pd - Y).max()


def _Arm6Loop(reference):
    """arm6 under the cascaded controller, referenced by `reference`
    ("trajectory", "dmp") or, for None, the plant alone with no actuation."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    from drakeloop.assets import FindAsset
    from drakeloop.systems.controllers.cascaded_position_controller import (
        CascadedPositionController,
    )
    from drakeloop.systems.primitives.dmp_source import DmpSource
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(PERIOD))
    Parser(plant).AddModels(FindAsset("arm6/arm6.urdf"))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link"))
    plant.Finalize()
    start = np.array([-0.7, -1.2, 1.5, -1.9, -1.57, 0.0])
    if reference is None:
        zero = builder.AddSystem(ConstantVectorSource(np.zeros(6)))
        builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
        return builder.Build(), None
    t = np.arange(0.0, 2.0 + PERIOD / 2, PERIOD)
    s = np.minimum(t / 1.5, 1.0)
    q = start + np.outer(10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5, np.full(6, 0.5))
    if reference == "dmp":
        source = builder.AddSystem(DmpSource(Imitate(t, q, 8)))
        port = source.GetOutputPort("desired_position")
    else:
        source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.CubicShapePreserving(
            t, q.T, zero_end_point_derivatives=True)))
        port = source.get_output_port()
    controller = builder.AddSystem(CascadedPositionController(6, PERIOD))
    builder.Connect(port, controller.GetInputPort("position_reference"))
    builder.Connect(plant.get_state_output_port(), controller.GetInputPort("estimated_state"))
    builder.Connect(controller.GetOutputPort("effort"), plant.get_actuation_input_port())
    return builder.Build(), controller


def DiagramSeconds(reference, rounds=3, duration=2.0):
    from pydrake.systems.analysis import Simulator

    from drakeloop.diagrams.strike.strike_station import ARM6_GAINS
    diagram, controller = _Arm6Loop(reference)
    best = np.inf
    for _ in range(rounds):
        context = diagram.CreateDefaultContext()
        if controller is not None:
            controller.SetGains(controller.GetMyMutableContextFromRoot(context),
                                position_gain=ARM6_GAINS.position_gain,
                                velocity_gain=ARM6_GAINS.velocity_gain,
                                effort_gain=ARM6_GAINS.effort_gain,
                                output_limit=ARM6_GAINS.output_limit)
        simulator = Simulator(diagram, context)
        start = time.perf_counter()
        simulator.AdvanceTo(duration)
        best = min(best, time.perf_counter() - start)
    return best / duration


def main():
    t, Y = Demonstration()
    rows = [("drakeloop Rollout", *Ours(t, Y))]
    for name, fn in (("movement_primitives open_loop (rk4-cython)", MovementPrimitives),
                     ("pydmps rollout", Pydmps)):
        try:
            rows.append((name, *fn(t, Y)))
        except ImportError as e:
            print(f"{name}: not installed ({e.name}); pip install '.[benchmarks]'")
    print(f"1 s at 1 kHz, {DOF} DoF, {WEIGHTS} weights each (fastest of 7; pydmps of 3)")
    print(f"{'':45s} {'seconds':>9s} {'max error':>10s} {'time / ours':>12s}")
    for name, seconds, error in rows:
        print(f"{name:45s} {seconds:9.4f} {error:10.2e} {seconds / rows[0][1]:12.1f}")
    plant = DiagramSeconds(None)
    trajectory = DiagramSeconds("trajectory")
    dmp = DiagramSeconds("dmp")
    print("\narm6 at 1 ms, wall s per simulated s (fastest of 3 rounds of 2 s):")
    print(f"  plant alone {plant:.3f}; controller + TrajectorySource {trajectory:.3f} "
          f"({trajectory / plant:.2f}× the plant); controller + DmpSource {dmp:.3f} "
          f"({dmp / plant:.2f}× the plant, {dmp / trajectory:.2f}× the trajectory)")


if __name__ == "__main__":
    main()
