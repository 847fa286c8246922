"""The ideal actuator: the effort is exactly the PD law of the command."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.systems.actuators._command import DeclareCommandPorts, SplitCommand


class IdealActuator(LeafSystem):
    """τ = Kp·(q_des − q) + Kd·(v_des − v) + τ_ff: no delay, no dynamics, no limit,
    what simulators assume and hardware never delivers.

    .. pydrake_system::

        name: IdealActuator
        input_ports:
        - command
        - state
        output_ports:
        - effort

    Args:
        num_joints: n.

    Parameters (Context): kp (n, N·m/rad), kd (n, N·m·s/rad).
    """

    def __init__(self, num_joints: int, kp=100.0, kd=1.0):
        super().__init__()
        self._n = num_joints
        self._kp = self.DeclareNumericParameter(BasicVector(np.broadcast_to(
            np.asarray(kp, float), num_joints).copy()))
        self._kd = self.DeclareNumericParameter(BasicVector(np.broadcast_to(
            np.asarray(kd, float), num_joints).copy()))
        self._command, self._state = DeclareCommandPorts(self, num_joints)
        self.DeclareVectorOutputPort("effort", num_joints, self._CalcEffort)

    def SetGains(self, context, kp, kd):
        n = self._n
        context.get_mutable_numeric_parameter(self._kp).SetFromVector(
            np.broadcast_to(kp, n))
        context.get_mutable_numeric_parameter(self._kd).SetFromVector(
            np.broadcast_to(kd, n))

    def _Pd(self, context):
        q_des, v_des, tau_ff = SplitCommand(self._command.Eval(context), self._n)
        x = self._state.Eval(context)
        kp = context.get_numeric_parameter(self._kp).value()
        kd = context.get_numeric_parameter(self._kd).value()
        return kp * (q_des - x[:self._n]) + kd * (v_des - x[self._n:]) + tau_ff

    def _CalcEffort(self, context, output):
        output.SetFromVector(self._Pd(context))
