"""A position-controlled actuator: a PD law with a torque limit."""

import numpy as np
from pydrake.systems.framework import BasicVector

from drakeloop.systems.actuators.ideal_actuator import IdealActuator


class PdActuator(IdealActuator):
    """τ = clip(Kp·(q_des − q) + Kd·(v_des − v) + τ_ff, ±τ_max).

    .. pydrake_system::

        name: PdActuator
        input_ports:
        - command
        - state
        output_ports:
        - effort

    Parameters (Context): kp, kd as `IdealActuator`; effort_limit τ_max (n, N·m).
    """

    def __init__(self, num_joints: int, kp=100.0, kd=1.0, effort_limit=50.0):
        super().__init__(num_joints, kp, kd)
        self._limit = self.DeclareNumericParameter(BasicVector(np.broadcast_to(
            np.asarray(effort_limit, float), num_joints).copy()))

    def SetEffortLimit(self, context, limit):
        context.get_mutable_numeric_parameter(self._limit).SetFromVector(
            np.broadcast_to(limit, self._n))

    def _CalcEffort(self, context, output):
        limit = context.get_numeric_parameter(self._limit).value()
        output.SetFromVector(np.minimum(np.maximum(self._Pd(context), -limit), limit))
