"""Velocity-level inverse kinematics for a velocity-controlled cobot, three ways,
on the same motion: the seed's damped pseudo-inverse (scaled down as a whole
when a joint would exceed its limit), the velocity QP (`VelocityQpController`)
and Drake's own `DoDifferentialInverseKinematics` (same limits, same period).

The motion: from the contact experiment's start pose the tool is commanded a
constant twist, a straight line at `speed`, for `duration` s; the joints follow
the commanded velocities exactly (q ← q + h q̇, the ideal velocity servo), so
only the IK differs. Scored by how far the tool got along the line, how far it
strayed from it, the twist error and the joint speeds against their limits.
"""

import time
from typing import NamedTuple

import numpy as np
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsParameters,
    DifferentialInverseKinematicsStatus,
    DoDifferentialInverseKinematics,
)

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_station import ROBOTS, ContactStation
from drakeloop.diagrams.contact.impedance_loop import StartGeometry
from drakeloop.errors import InputError
from drakeloop.systems.controllers._impedance_math import DampedPseudoInverseVelocity
from drakeloop.systems.controllers.velocity_qp_controller import VelocityQpController
from drakeloop.systems.robot_dynamics import PinocchioRobot

METHODS = ("pseudo_inverse", "qp", "drake_diff_ik")


class IkRun(NamedTuple):
    t: np.ndarray
    p: np.ndarray  # (N, 3) tool positions, m
    qdot: np.ndarray  # (N, n) commanded joint velocities, rad/s
    progress: float  # m along the line at the end
    deviation: float  # m, the largest distance from the line
    twist_error: float  # RMS ‖J q̇ − ẋ_cmd‖ (m/s, rad/s together)
    speed_ratio: float  # max |q̇| / limit
    step_time: float  # s, median per step


class DrakeDiffIk:
    """`DoDifferentialInverseKinematics` with a robot's limits at period h."""

    def __init__(self, robot: PinocchioRobot, period: float, velocity_limit):
        self._parameters = DifferentialInverseKinematicsParameters(robot.n, robot.n)
        self._parameters.set_time_step(period)
        self._parameters.set_joint_position_limits((robot.lower, robot.upper))
        self._parameters.set_joint_velocity_limits((-velocity_limit, velocity_limit))

    def Solve(self, q, J, twist) -> np.ndarray:
        """q̇ for the twist [v; ω] with J's rows [v; ω] (Drake orders [ω; v])."""
        result = DoDifferentialInverseKinematics(
            q, np.zeros_like(q), np.concatenate([twist[3:], twist[:3]]),
            np.vstack([J[3:], J[:3]]), self._parameters)
        if result.status != DifferentialInverseKinematicsStatus.kSolutionFound:
            return np.zeros_like(q)
        return result.joint_velocities


def RunVelocityIk(method: str, scenario: ContactStation, *, direction=(0.0, 1.0, 0.0),
                  speed=0.5, duration=0.6, velocity_limit=1.0, damping=0.01
                  ) -> IkRun:
    """Integrates the commanded line with one IK method.

    Args:
        direction: of the line in W; speed: m/s; velocity_limit: rad/s, every
            joint (a cautious cobot setting, so that the limits bind).
    """
    if method not in METHODS:
        raise InputError(f"method '{method}': known are {METHODS}")
    spec = ROBOTS[scenario.robot]
    robot = PinocchioRobot(FindAsset(spec.urdf))
    frame = robot.FrameId(spec.tool_frame)
    start = StartGeometry(scenario)
    h = scenario.controller_period
    limit = np.full(robot.n, velocity_limit)
    line = np.asarray(direction, float) / np.linalg.norm(direction)
    twist = np.concatenate([speed * line, np.zeros(3)])
    qp = VelocityQpController(robot, spec.tool_frame, h, damping, limit)
    drake = DrakeDiffIk(robot, h, limit)
    q = start.q0.copy()
    steps = int(round(duration / h))
    p, qdots, errors, seconds = [], [], [], []
    for _ in range(steps):
        X, J, _ = robot.FrameKinematics(frame, q, np.zeros(robot.n))
        p.append(X.translation.copy())
        t0 = time.perf_counter()
        if method == "pseudo_inverse":
            qdot = DampedPseudoInverseVelocity(J, twist, damping, limit)
        elif method == "qp":
            qdot = qp.Solve(q, twist, damping)
        else:
            qdot = drake.Solve(q, J, twist)
        seconds.append(time.perf_counter() - t0)
        qdots.append(qdot)
        errors.append(np.linalg.norm(J @ qdot - twist))
        q = q + h * qdot
    p = np.array(p)
    offset = p - p[0]
    along = offset @ line
    across = np.linalg.norm(offset - np.outer(along, line), axis=1)
    qdots = np.array(qdots)
    return IkRun(np.arange(steps) * h, p, qdots, float(along[-1]),
                 float(across.max()), float(np.sqrt(np.mean(np.square(errors)))),
                 float(np.max(np.abs(qdots)) / velocity_limit),
                 float(np.median(seconds)))


def CompareVelocityIk(scenario: ContactStation, **kwargs) -> dict[str, IkRun]:
    return {method: RunVelocityIk(method, scenario, **kwargs) for method in METHODS}
