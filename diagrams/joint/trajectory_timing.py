"""Time-optimal timing of a joint path with toppra, checked by sampling.

A path is a clamped cubic spline through joint waypoints (zero path velocity at
both ends) over a path parameter s ∈ [0, 1]. `TimePath` finds the fastest timing
s(t) that keeps joint velocity, acceleration and torque (through the arm's
inverse dynamics, pinocchio) within their limits, on `gridpoints` points of s.
TOPP-RA enforces the limits at the grid points only; between them a coarse grid
overshoots, so the result is sampled densely (`CheckLimits`) and refined on a
finer grid until it holds. `DrakeToppraDuration` times the same spline on the
same grid with Drake's own `pydrake.multibody.optimization.Toppra`, a cross-check.
The timed trajectory is a Drake `PiecewisePolynomial`; `TrajectorySource(
trajectory, output_derivative_order=1)` makes it a source system of [q; q̇].
"""

from typing import NamedTuple

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from drakeloop.errors import InputError
from drakeloop.systems.robot_dynamics import PinocchioRobot


class TimingError(RuntimeError):
    """toppra found no feasible timing, or the limits do not hold on any grid."""


class Limits(NamedTuple):
    velocity: np.ndarray  # (n,) rad/s
    acceleration: np.ndarray  # (n,) rad/s²
    torque: np.ndarray  # (n,) N·m


class TimedPath(NamedTuple):
    trajectory: PiecewisePolynomial  # q(t), cubic Hermite (knots every dt)
    duration: float  # s
    gridpoints: int
    worst: dict  # "velocity", "acceleration", "torque" → max |x| / limit (sampled)


def PathSpline(waypoints: np.ndarray):
    """(s_waypoints, toppra SplineInterpolator) through (m, n) waypoints, clamped."""
    import toppra as ta
    waypoints = np.asarray(waypoints, float)
    if waypoints.ndim != 2 or len(waypoints) < 2:
        raise InputError(f"waypoints must be (m >= 2, n), got {waypoints.shape}")
    ss = np.linspace(0.0, 1.0, len(waypoints))
    return ss, ta.SplineInterpolator(ss, waypoints, bc_type="clamped")


def _Solve(robot, path, limits, gridpoints):
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint
    torque = constraint.JointTorqueConstraint(
        lambda q, v, a: robot.InverseDynamics(q, v, a),
        np.column_stack([-limits.torque, limits.torque]), np.zeros(robot.n),
        discretization_scheme=constraint.DiscretizationType.Interpolation)
    constraints = [
        constraint.JointVelocityConstraint(
            np.column_stack([-limits.velocity, limits.velocity])),
        constraint.JointAccelerationConstraint(
            np.column_stack([-limits.acceleration, limits.acceleration]),
            discretization_scheme=constraint.DiscretizationType.Interpolation),
        torque]
    instance = algo.TOPPRA(constraints, path,
                           gridpoints=np.linspace(0.0, path.duration, gridpoints),
                           parametrizer="ParametrizeConstAccel")
    ta.setup_logging("WARNING")
    return instance.compute_trajectory(0.0, 0.0)


def CheckLimits(robot, trajectory: PiecewisePolynomial, limits, dt=1e-3) -> dict:
    """Max |x| / limit over the trajectory sampled every `dt` s, for velocity,
    acceleration and torque (the last from the inverse dynamics of the motion)."""
    t = np.append(np.arange(trajectory.start_time(), trajectory.end_time(), dt),
                  trajectory.end_time())
    q, v, a = (trajectory.derivative(k).vector_values(t).T for k in (0, 1, 2))
    tau = np.array([robot.InverseDynamics(*x) for x in zip(q, v, a)])
    return dict(velocity=float(np.max(np.abs(v) / limits.velocity)),
                acceleration=float(np.max(np.abs(a) / limits.acceleration)),
                torque=float(np.max(np.abs(tau) / limits.torque)))


def TimePath(robot: PinocchioRobot, waypoints, limits: Limits, *, gridpoints=100,
             tolerance=0.01, max_gridpoints=3200, dt=1e-3) -> TimedPath:
    """The fastest timing of the path through `waypoints` within `limits`.

    Starts at `gridpoints` and doubles the grid until the timed trajectory,
    sampled every `dt`, exceeds no limit by more than `tolerance` (relative).

    Raises:
        TimingError: infeasible (e.g. gravity alone exceeds a torque limit), or
            the limits still fail at `max_gridpoints`.
    """
    _, path = PathSpline(waypoints)
    while True:
        timed = _Solve(robot, path, limits, gridpoints)
        if timed is None:
            raise TimingError(f"toppra: no feasible timing on {gridpoints} grid "
                              "points (a limit cannot be met along the path)")
        # knots every dt and at the grid points' times, where toppra's piecewise
        # constant path acceleration jumps (between knots the motion is smooth)
        t = np.unique(np.round(np.concatenate([
            np.arange(0.0, timed.duration, dt), timed._ts]), 12))
        trajectory = PiecewisePolynomial.CubicHermite(
            t, np.atleast_2d(timed(t, 0)).T, np.atleast_2d(timed(t, 1)).T)
        worst = CheckLimits(robot, trajectory, limits, dt / 4)
        if max(worst.values()) <= 1.0 + tolerance:
            return TimedPath(trajectory, float(timed.duration), gridpoints, worst)
        if 2 * gridpoints > max_gridpoints:
            raise TimingError(f"limits exceeded by {max(worst.values()) - 1:.1%} on "
                              f"{gridpoints} grid points: {worst}")
        gridpoints *= 2


def DrakeToppraDuration(urdf, waypoints, limits: Limits, gridpoints: int,
                        gravity=(0.0, 0.0, -9.81)) -> float:
    """Duration (s) of Drake's Toppra on the same clamped spline and grid."""
    from pydrake.multibody.optimization import Toppra, ToppraDiscretization
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    waypoints = np.asarray(waypoints, float)
    ss = np.linspace(0.0, 1.0, len(waypoints))
    n = waypoints.shape[1]
    path = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        ss, waypoints.T, np.zeros(n), np.zeros(n))
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(urdf))
    base = plant.GetBodyByName(_RootLink(plant)).body_frame()
    plant.WeldFrames(plant.world_frame(), base)
    plant.mutable_gravity_field().set_gravity_vector(gravity)
    plant.Finalize()
    toppra = Toppra(path, plant, np.linspace(0.0, 1.0, gridpoints))
    toppra.AddJointVelocityLimit(-limits.velocity, limits.velocity)
    toppra.AddJointAccelerationLimit(-limits.acceleration, limits.acceleration,
                                     ToppraDiscretization.kInterpolation)
    toppra.AddJointTorqueLimit(-limits.torque, limits.torque,
                               ToppraDiscretization.kInterpolation)
    s = toppra.SolvePathParameterization()
    if s is None:
        raise TimingError("Drake Toppra: no feasible timing")
    return float(s.end_time())


def _RootLink(plant) -> str:
    from pydrake.multibody.tree import ModelInstanceIndex
    instance = ModelInstanceIndex(plant.num_model_instances() - 1)
    bodies = plant.GetBodyIndices(instance)
    joined = {plant.get_joint(j).child_body().index()
              for j in plant.GetJointIndices(instance)}
    (root,) = [b for b in bodies if b not in joined]
    return plant.get_body(root).name()
