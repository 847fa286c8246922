"""The nominal peg insertion: move down, press, spiral-search, push in (and, for a
gear, wiggle about the tool's axis)."""

import math

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.systems.framework import LeafSystem

from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.sensors.tool_state_sensor import PoseVector

APPROACH, SEARCH, INSERT = 0, 1, 2  # phases


class SpiralSearchInsertion(LeafSystem):
    """A reactive reference for the impedance loop, every `period` s.

    .. pydrake_system::

        name: SpiralSearchInsertion
        input_ports:
        - estimated_state
        output_ports:
        - desired_pose
        - desired_velocity
        - phase

    Approach: the reference moves straight down from the start pose at
    `approach_speed` to `press_depth` below the believed hole's top, so that
    the impedance presses the peg on the fixture. Search: an Archimedean spiral
    about the believed centre, `pitch` of radius per turn at `spiral_speed`
    along the path, out to `spiral_radius` and round that circle after
    (`spiral_speed` 0: no search, hold). Insert, as soon as the measured tool
    tip is `drop` below the top (the peg has found the hole, in any phase):
    the reference's (x, y) is set to the tip's and it moves down at
    `insert_speed` to `insert_depth` + `press_depth` below the top. The
    orientation is the start's, turned about the vertical through the tip by
    `wiggle_angle`·sin(2π·`wiggle_frequency`·τ), τ the time since the search
    began (0 rad: none): a gear's teeth that land on its mate's are walked
    into the gaps, and a mate that turns freely is turned into mesh.

    `desired_pose` (7,) [p (m); q_wxyz] and `desired_velocity` (6,) [v; ω] in W
    (the reference's change over the last period), as `MotionGenerator`'s;
    `phase` (1,) 0 approach, 1 search, 2 insert. All are state output ports.

    Args:
        kinematics: the arm's, its tool frame the peg's tip.
        X_WT0: the tool's start pose (RigidTransform), above the believed hole.
        top: (3,) m, the believed hole centre on the fixture's top face.
        speeds and lengths: m/s and m, as above; period: s.
    """

    def __init__(self, kinematics: ArmKinematics, X_WT0, top, *, approach_speed,
                 press_depth, pitch, spiral_speed, spiral_radius, drop,
                 insert_speed, insert_depth, period, wiggle_angle=0.0,
                 wiggle_frequency=1.0):
        super().__init__()
        self._kinematics = kinematics
        self._R = X_WT0.rotation().matrix()
        self._top = np.asarray(top, float)
        self._approach_step = approach_speed * period
        self._insert_step = insert_speed * period
        self._press_z = self._top[2] - press_depth
        self._insert_z = self._top[2] - insert_depth - press_depth
        self._spiral = (pitch / (2 * math.pi), spiral_speed * period, spiral_radius)
        self._drop_z = self._top[2] - drop
        self._period = period
        self._wiggle = (wiggle_angle, 2 * math.pi * wiggle_frequency)
        p0 = X_WT0.translation()
        # [phase, θ (rad), reference x, y, z (m), τ (s)]
        self._machine = self.DeclareDiscreteState([APPROACH, 0.0, *p0, 0.0])
        self._pose = self.DeclareDiscreteState(PoseVector(self._R, p0))
        self._velocity = self.DeclareDiscreteState(6)
        self._phase = self.DeclareDiscreteState(1)
        self._state_port = self.DeclareVectorInputPort(
            "estimated_state", 2 * kinematics.n)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("desired_pose", self._pose)
        self.DeclareStateOutputPort("desired_velocity", self._velocity)
        self.DeclareStateOutputPort("phase", self._phase)

    def _Update(self, context, discrete_state):
        phase, theta, *p, tau = context.get_discrete_state(self._machine).value()
        p = np.array(p)
        before = p.copy()
        n = self._kinematics.n
        x = self._state_port.Eval(context)
        tip = self._kinematics.ToolState(x[:n], x[n:]).p_WF
        if phase != INSERT and tip[2] < self._drop_z:
            phase, p[:2] = INSERT, tip[:2]
        if phase == APPROACH:
            p[2] = max(p[2] - self._approach_step, self._press_z)
            if p[2] == self._press_z and self._spiral[1] > 0:
                phase = SEARCH
        elif phase == SEARCH:
            b, step, largest = self._spiral
            radius = min(b * theta, largest)
            theta += step / max(radius, step)  # an arc of `step` per period
            radius = min(b * theta, largest)
            p[:2] = self._top[:2] + radius * np.array([math.cos(theta),
                                                       math.sin(theta)])
        else:  # INSERT
            p[2] = max(p[2] - self._insert_step, self._insert_z)
        angle_before = self._WiggleAngle(tau)
        if phase != APPROACH:
            tau += self._period
        angle = self._WiggleAngle(tau)
        R = RotationMatrix.MakeZRotation(angle).matrix() @ self._R
        discrete_state.get_mutable_vector(self._machine).SetFromVector(
            [phase, theta, *p, tau])
        discrete_state.get_mutable_vector(self._pose).SetFromVector(PoseVector(R, p))
        discrete_state.get_mutable_vector(self._velocity).SetFromVector(
            [*(p - before) / self._period, 0.0, 0.0,
             (angle - angle_before) / self._period])
        discrete_state.get_mutable_vector(self._phase).SetFromVector([phase])

    def _WiggleAngle(self, tau):
        amplitude, omega = self._wiggle
        return amplitude * math.sin(omega * tau)
