"""A geared DC motor behind a PD position loop: the torque–speed line limits it."""

import numpy as np
from pydrake.systems.framework import BasicVector

from drakeloop.systems.actuators.ideal_actuator import IdealActuator


class DcMotor(IdealActuator):
    """The PD law's torque, limited by the motor's torque–speed line at the joint:

        τ_max(v) = τ_stall · (1 − |v| / v_no_load)   (≥ 0) in the direction of
        motion, τ_stall against it (regenerative braking is not limited here)

    .. pydrake_system::

        name: DcMotor
        input_ports:
        - command
        - state
        output_ports:
        - effort

    Parameters (Context): kp, kd as `IdealActuator`; stall_torque (n, N·m at the
    joint), no_load_speed (n, rad/s at the joint).
    """

    def __init__(self, num_joints: int, kp=100.0, kd=1.0, stall_torque=50.0,
                 no_load_speed=10.0):
        super().__init__(num_joints, kp, kd)
        ones = np.ones(num_joints)
        self._stall = self.DeclareNumericParameter(BasicVector(stall_torque * ones))
        self._speed = self.DeclareNumericParameter(BasicVector(no_load_speed * ones))

    def SetMotor(self, context, stall_torque, no_load_speed):
        n = self._n
        context.get_mutable_numeric_parameter(self._stall).SetFromVector(
            np.broadcast_to(stall_torque, n))
        context.get_mutable_numeric_parameter(self._speed).SetFromVector(
            np.broadcast_to(no_load_speed, n))

    def _CalcEffort(self, context, output):
        tau = self._Pd(context)
        v = self._state.Eval(context)[self._n:]
        stall = context.get_numeric_parameter(self._stall).value()
        speed = context.get_numeric_parameter(self._speed).value()
        along = np.maximum(stall * (1.0 - np.abs(v) / speed), 0.0)
        # Pushing with the motion: the line; against it: the stall torque.
        upper = np.where(v >= 0, along, stall)
        lower = -np.where(v <= 0, along, stall)
        output.SetFromVector(np.minimum(np.maximum(tau, lower), upper))
