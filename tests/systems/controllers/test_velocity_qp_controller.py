"""The velocity QP against the damped pseudo-inverse and Drake's differential IK."""

import numpy as np
import pytest

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.contact.velocity_ik_comparison import CompareVelocityIk, DrakeDiffIk
from drakeloop.systems.controllers.velocity_qp_controller import VelocityQpController
from drakeloop.systems.robot_dynamics import PinocchioRobot

Q = np.array([0.3, -1.1, 1.4, -1.6, -1.5, 0.2])
H = 0.002


@pytest.fixture(scope="module")
def robot():
    return PinocchioRobot(FindAsset("arm6/arm6.urdf"))


def _Jacobian(robot, q):
    return robot.FrameKinematics(robot.FrameId("tcp"), q, np.zeros(6))[1]


def test_without_active_limits_it_is_the_damped_pseudo_inverse(robot):
    qp = VelocityQpController(robot, "tcp", H, damping=0.01)
    twist = np.array([0.05, -0.02, 0.03, 0.1, 0.0, -0.1])
    J = _Jacobian(robot, Q)
    expected = J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(6), twist)
    np.testing.assert_allclose(qp.Solve(Q, twist, 0.01), expected, atol=1e-6)


def test_with_a_binding_limit_it_is_the_best_twist_the_limits_allow(robot):
    """Optimality: no other velocity within the same bounds (Drake's, which keeps
    the twist's direction) has a smaller twist error."""
    limit = np.full(6, 0.5)
    qp = VelocityQpController(robot, "tcp", H, damping=0.0, velocity_limit=limit)
    twist = np.array([0.0, 0.8, 0.0, 0.0, 0.0, 0.0])  # 0.8 m/s: beyond the limits
    J = _Jacobian(robot, Q)
    ours = qp.Solve(Q, twist, 0.0)
    drake = DrakeDiffIk(robot, H, limit).Solve(Q, J, twist)
    for qdot in (ours, drake):
        assert np.all(np.abs(qdot) <= limit + 1e-6)
    assert np.max(np.abs(ours)) == pytest.approx(0.5, abs=1e-5)  # binding (solver tol.)
    assert np.linalg.norm(J @ ours - twist) < np.linalg.norm(J @ drake - twist)
    achieved = J @ drake  # Drake scales the twist, keeping its direction
    assert achieved @ twist / (np.linalg.norm(achieved) * np.linalg.norm(twist)) \
        == pytest.approx(1.0, abs=1e-6)


def test_a_position_limit_holds_over_the_step(robot):
    qp = VelocityQpController(robot, "tcp", H)
    q = Q.copy()
    q[2] = robot.upper[2] - 1e-3  # elbow 1 mrad from its limit
    J = _Jacobian(robot, q)
    qdot_free = np.linalg.lstsq(J, np.array([0, 0, 0.3, 0, 0, 0]), rcond=None)[0]
    twist = J @ (np.sign(qdot_free[2]) * qdot_free)  # pushes the elbow up
    qdot = qp.Solve(q, twist, 0.01)
    assert q[2] + H * qdot[2] <= robot.upper[2] + 1e-9


def test_on_the_same_line_the_qp_goes_further_and_the_others_keep_the_line():
    runs = CompareVelocityIk(ContactStation(), speed=1.0, duration=0.4)
    for run in runs.values():
        assert run.speed_ratio <= 1.0 + 1e-6
    assert runs["qp"].progress > runs["drake_diff_ik"].progress
    assert runs["qp"].twist_error < runs["drake_diff_ik"].twist_error
    for name in ("drake_diff_ik", "pseudo_inverse"):
        assert runs[name].deviation < 1e-3  # m from the line
    # the scaled pseudo-inverse and Drake's IK solve the same problem here
    assert runs["pseudo_inverse"].progress == pytest.approx(
        runs["drake_diff_ik"].progress, rel=1e-3)
