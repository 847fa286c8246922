"""The Cartesian primitive: quaternion algebra by hand, a demonstrated pose path
reproduced, any goal orientation reached on the unit sphere."""

import numpy as np

from drakeloop.systems.primitives import cartesian_dmp as dut

T = np.arange(0.0, 1.0005, 0.001)
S = 10 * T ** 3 - 15 * T ** 4 + 6 * T ** 5


def _Demonstration():
    axis = np.stack([np.ones_like(T), np.sin(np.pi * S), 0.5 * np.ones_like(T)], 1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    orientation = dut.FromRotationVector(axis * (1.5 * S)[:, None])
    position = np.stack([S, 0.2 * S, np.sin(np.pi * S) ** 2], 1)
    return position, orientation


def _Angle(p, q):
    return np.linalg.norm(dut.RotationVector(dut.Multiply(p, dut.Conjugate(q))), axis=-1)


def test_quaternion_helpers_by_hand():
    quarter_turn_z = np.array([np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)])
    np.testing.assert_allclose(dut.RotationVector(quarter_turn_z), [0, 0, np.pi / 2])
    np.testing.assert_allclose(dut.RotationVector(-quarter_turn_z), [0, 0, np.pi / 2])
    np.testing.assert_allclose(dut.Multiply(quarter_turn_z, quarter_turn_z), [0, 0, 0, 1],
                               atol=1e-15)
    r = np.array([0.3, -1.1, 0.4])
    np.testing.assert_allclose(dut.RotationVector(dut.FromRotationVector(r)), r)


def test_a_pose_path_is_reproduced_and_stays_on_the_unit_sphere():
    position, orientation = _Demonstration()
    dmp = dut.ImitatePose(T, position, orientation, 30)
    pose = dmp.Rollout(T)
    assert np.abs(pose.position - position).max() < 1e-3
    assert _Angle(pose.orientation, orientation).max() < 3e-3  # rad
    np.testing.assert_allclose(np.linalg.norm(pose.orientation, axis=1), 1.0, atol=1e-12)


def test_a_new_goal_orientation_is_reached_and_held():
    position, orientation = _Demonstration()
    dmp = dut.ImitatePose(T, position, orientation, 30)
    goal = dut.FromRotationVector(np.array([0.0, -0.5, 2.5]))
    pose = dmp.Rollout(np.arange(0.0, 4.0, 0.001), goal_orientation=goal,
                       goal_position=[0.5, 0.5, 0.0])
    assert _Angle(pose.orientation[-1], goal) < 1e-6
    np.testing.assert_allclose(pose.angular_velocity[-1], 0.0, atol=1e-5)
    np.testing.assert_allclose(pose.position[-1], [0.5, 0.5, 0.0], atol=1e-6)


def _Source(dmp, period, duration, goal=None):
    """The CartesianDmpSource's pose and velocity held over each step to
    `duration` (read halfway through it)."""
    from pydrake.systems.analysis import Simulator

    from drakeloop.systems.primitives.cartesian_dmp_source import CartesianDmpSource
    source = CartesianDmpSource(dmp, period)
    simulator = Simulator(source)
    context = simulator.get_mutable_context()
    if goal is not None:
        source.SetGoal(context, *goal)
    poses, velocities = [], []
    for k in range(round(duration / period) + 1):
        simulator.AdvanceTo((k + 0.5) * period)
        poses.append(source.GetOutputPort("desired_pose").Eval(context))
        velocities.append(source.GetOutputPort("desired_velocity").Eval(context))
    return np.array(poses), np.array(velocities)


def test_the_source_steps_as_the_rollout_integrates():
    position, orientation = _Demonstration()
    dmp = dut.ImitatePose(T, position, orientation, 40)
    poses, velocities = _Source(dmp, 0.002, 1.5)
    times = np.arange(len(poses)) * 0.002
    rollout = dmp.Rollout(times)
    np.testing.assert_allclose(poses[:, :3], rollout.position, atol=1e-9)
    # the same quaternion up to sign (the source reports w ≥ 0)
    assert _Angle(poses[:, 3:], rollout.orientation).max() < 1e-9
    np.testing.assert_allclose(velocities[:, 3:], rollout.angular_velocity, atol=1e-9)
    # and the demonstration's end is reached, at rest
    np.testing.assert_allclose(poses[-1, :3], position[-1], atol=2e-3)
    assert _Angle(poses[-1, 3:], orientation[-1]) < 2e-3
    assert np.abs(velocities[-1]).max() < 0.05


def test_the_source_reaches_a_goal_set_in_its_context():
    position, orientation = _Demonstration()
    dmp = dut.ImitatePose(T, position, orientation, 40)
    goal_orientation = dut.FromRotationVector(np.array([0.0, 0.0, -2.0]))
    poses, _ = _Source(dmp, 0.002, 3.0, goal=([0.3, -0.4, 0.2], goal_orientation))
    np.testing.assert_allclose(poses[-1, :3], [0.3, -0.4, 0.2], atol=1e-4)
    assert _Angle(poses[-1, 3:], goal_orientation) < 1e-4
    np.testing.assert_allclose(np.linalg.norm(poses[:, 3:], axis=1), 1.0, atol=1e-12)
