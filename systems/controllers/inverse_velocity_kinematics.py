"""Inverse velocity kinematics (IVK) of a differential drive (crawler seed, eqs.
2.6–2.9): the baseline velocity controller the crawler uses today."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

WHEEL_RADIUS = 0.025  # m, the crawler's driven wheels (seed section 4.2)
TRACK = 0.14  # m, between the wheels (7 cm either side of the centre)


def WheelSpeeds(v, omega, radius=WHEEL_RADIUS, track=TRACK) -> np.ndarray:
    """[φ̇_left, φ̇_right] (rad/s) for base speed v (m/s) and yaw rate ω (rad/s):
    φ̇_l = v/r − Lω/(2r), φ̇_r = v/r + Lω/(2r) (eqs. 2.6, 2.7)."""
    return np.array([v / radius - track * omega / (2 * radius),
                     v / radius + track * omega / (2 * radius)])


def BaseVelocity(left, right, radius=WHEEL_RADIUS, track=TRACK) -> np.ndarray:
    """[v, ω] from the wheel speeds: v = r(φ̇_r + φ̇_l)/2, ω = r(φ̇_r − φ̇_l)/L
    (eqs. 2.8, 2.9)."""
    return np.array([radius * (right + left) / 2, radius * (right - left) / track])


class InverseVelocityKinematics(LeafSystem):
    """Commanded [v, ω] → wheel speed commands [φ̇_left, φ̇_right], each clipped
    to ±`wheel_speed_limit`.

    .. pydrake_system::

        name: InverseVelocityKinematics
        input_ports:
        - command
        output_ports:
        - wheel_speed_command

    Parameters (Context): [wheel radius (m), track (m), wheel speed limit
    (rad/s)] — the top speed 0.2 m/s of the seed is 8 rad/s at r = 2.5 cm.
    """

    def __init__(self, radius=WHEEL_RADIUS, track=TRACK, wheel_speed_limit=8.0):
        super().__init__()
        self.DeclareNumericParameter(BasicVector([radius, track, wheel_speed_limit]))
        self._command = self.DeclareVectorInputPort("command", 2)
        self.DeclareVectorOutputPort("wheel_speed_command", 2, self._Calc)

    def _Calc(self, context, output):
        radius, track, limit = context.get_numeric_parameter(0).value()
        v, omega = self._command.Eval(context)
        output.SetFromVector(np.clip(WheelSpeeds(v, omega, radius, track),
                                     -limit, limit))
