"""Removes the tool's own gravity and inertial wrench from the sensor reading (eq. 2.14–2.16)."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.systems.controllers._impedance_math import InteractionWrench
from drakeloop.systems.sensors.tool_state_sensor import RotationFromPose


class PayloadCompensator(LeafSystem):
    """ft_act = ft_filtered − ft_inertial, shifted to the tool centre point, in W.

    .. pydrake_system::

        name: PayloadCompensator
        input_ports:
        - wrench
        - pose
        - velocity
        - acceleration (optional)
        output_ports:
        - interaction_wrench

    `wrench` (6,) is the (filtered) sensor reading in the sensor frame S; `pose`
    and `velocity` are the tool centre point T's (7,) pose and (6,) twist in W,
    with S rigidly offset from T; `acceleration` (6,) [a; ω̇] of S in W, taken as
    zero when not connected (the seed's eq. 2.15 uses pose and velocity only).
    `interaction_wrench` (6,) N, N·m is what the robot applies to the environment,
    at T, in W.

    Args:
        p_TS_T: (3,) m, the sensor origin in the tool frame.
        mass: kg, everything mounted after the sensor (tool and payload).
        p_SC_S: (3,) m, its centre of mass in S.
        inertia_C_S: (3,) kg·m², its principal moments about C along S's axes.
        gravity: (3,) m/s², gravity in W.
    Numeric parameter "payload" = [mass, p_SC_S (3), inertia_C_S (3)].
    """

    def __init__(self, p_TS_T, mass=0.0, p_SC_S=(0.0, 0.0, 0.0),
                 inertia_C_S=(0.0, 0.0, 0.0), gravity=(0.0, 0.0, -9.81)):
        super().__init__()
        self._p_TS_T = np.asarray(p_TS_T, dtype=float)
        self._gravity = np.asarray(gravity, dtype=float)
        self._payload_index = self.DeclareNumericParameter(BasicVector(
            np.concatenate([[mass], p_SC_S, inertia_C_S])))
        self._wrench_port = self.DeclareVectorInputPort("wrench", 6)
        self._pose_port = self.DeclareVectorInputPort("pose", 7)
        self._velocity_port = self.DeclareVectorInputPort("velocity", 6)
        self._acceleration_port = self.DeclareVectorInputPort("acceleration", 6)
        self.DeclareVectorOutputPort(
            "interaction_wrench", 6, self._CalcInteractionWrench)

    def payload_parameter_index(self):
        return self._payload_index

    def _CalcInteractionWrench(self, context, output):
        pose = self._pose_port.Eval(context)
        A_WS = (self._acceleration_port.Eval(context)
                if self._acceleration_port.HasValue(context) else np.zeros(6))
        output.SetFromVector(InteractionWrench(
            self._wrench_port.Eval(context), RotationFromPose(pose), pose[:3],
            self._velocity_port.Eval(context), A_WS, self._p_TS_T,
            context.get_numeric_parameter(self._payload_index).value(),
            self._gravity))
