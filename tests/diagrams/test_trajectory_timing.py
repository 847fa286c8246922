"""Time-optimal timing of an arm6 joint path: limits hold when sampled densely,
and the duration agrees with Drake's own Toppra on the same path and grid."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource

from drakeloop.assets import FindAsset
from drakeloop.diagrams.joint.trajectory_timing import (
    CheckLimits,
    DrakeToppraDuration,
    Limits,
    TimePath,
    TimingError,
)
from drakeloop.systems.robot_dynamics import PinocchioRobot

URDF = FindAsset("arm6/arm6.urdf")
WAYPOINTS = np.array([[0.0, -1.2, 1.5, -1.5, -1.57, 0.0],
                      [0.8, -1.6, 1.2, -1.2, -1.2, 0.5],
                      [1.5, -1.0, 0.8, -1.8, -1.57, 1.0]])
EFFORT = np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])


@pytest.fixture(scope="module")
def robot():
    return PinocchioRobot(URDF)


@pytest.mark.parametrize("name, limits", [
    ("acceleration-bound", Limits(np.full(6, np.pi), np.full(6, 8.0), EFFORT)),
    ("torque-bound", Limits(np.full(6, 3 * np.pi), np.full(6, 60.0), 0.6 * EFFORT)),
])
def test_limits_hold_when_sampled_and_drake_agrees(robot, name, limits):
    timed = TimePath(robot, WAYPOINTS, limits, gridpoints=25)
    worst = CheckLimits(robot, timed.trajectory, limits, dt=2e-4)
    assert max(worst.values()) <= 1.01, worst
    binding = "acceleration" if name == "acceleration-bound" else "torque"
    assert worst[binding] > 0.98  # time-optimal: the binding limit is reached
    drake = DrakeToppraDuration(URDF, WAYPOINTS, limits, timed.gridpoints)
    assert timed.duration == pytest.approx(drake, rel=0.02)
    q = timed.trajectory
    np.testing.assert_allclose(q.value(0.0).ravel(), WAYPOINTS[0], atol=1e-9)
    np.testing.assert_allclose(q.value(timed.duration).ravel(), WAYPOINTS[-1],
                               atol=1e-6)


def test_a_coarse_grid_overshoots_and_is_refined(robot):
    limits = Limits(np.full(6, 3 * np.pi), np.full(6, 60.0), 0.6 * EFFORT)
    timed = TimePath(robot, WAYPOINTS, limits, gridpoints=25)
    assert timed.gridpoints > 25  # 25 and 50 points overshoot the torque limit


def test_infeasible_path_says_so(robot):
    weak = Limits(np.full(6, np.pi), np.full(6, 8.0), np.full(6, 1.0))  # < gravity
    with pytest.raises(TimingError, match="no feasible timing"):
        TimePath(robot, WAYPOINTS, weak)


def test_timed_path_as_a_source_system(robot):
    timed = TimePath(robot, WAYPOINTS,
                     Limits(np.full(6, np.pi), np.full(6, 8.0), EFFORT))
    builder = DiagramBuilder()
    source = builder.AddSystem(TrajectorySource(timed.trajectory,
                                                output_derivative_order=1))
    log = LogVectorOutput(source.get_output_port(), builder, 0.01)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(timed.duration)
    data = log.FindLog(simulator.get_context()).data()
    assert data.shape[0] == 12
    assert np.max(np.abs(data[6:])) <= np.pi * 1.01
