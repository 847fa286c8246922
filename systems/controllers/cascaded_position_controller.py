"""The cascaded position → velocity P controller of a drive, with saturation."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class CascadedPositionController(LeafSystem):
    """u = clip(kv·(kp·(q_ref − q) − v), ±u_max), effort = gain·u, per joint.

    The controller of many industrial drives and of the EMPS benchmark
    (`vir = kv·(kp·(qg − q) − dq)`, force `gtau·vir`, ±10 V). Sampled every
    `period`; the output is held between samples.

    .. pydrake_system::

        name: CascadedPositionController
        input_ports:
        - position_reference
        - estimated_state
        output_ports:
        - controller_output
        - effort

    Args:
        num_joints: n; estimated_state is [q (n); v (n)].
        period: s.

    Parameters (Context): kp (n, 1/s), kv (n, u per unit/s), gain (n, effort per
    u), output_limit (n, u). Both outputs are discrete state, set at each sample
    (no Python runs at the plant's steps between them).
    """

    def __init__(self, num_joints: int, period: float):
        super().__init__()
        self._n = num_joints
        ones = np.ones(num_joints)
        self._kp = self.DeclareNumericParameter(BasicVector(ones))
        self._kv = self.DeclareNumericParameter(BasicVector(ones))
        self._gain = self.DeclareNumericParameter(BasicVector(ones))
        self._limit = self.DeclareNumericParameter(BasicVector(1e9 * ones))
        self._reference_port = self.DeclareVectorInputPort(
            "position_reference", num_joints)
        self._state_port = self.DeclareVectorInputPort(
            "estimated_state", 2 * num_joints)
        self._u = self.DeclareDiscreteState(num_joints)
        self._effort = self.DeclareDiscreteState(num_joints)  # gain·u, held with u
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("controller_output", self._u)
        self.DeclareStateOutputPort("effort", self._effort)

    def SetGains(self, context, *, position_gain, velocity_gain, effort_gain,
                 output_limit):
        for index, values in ((self._kp, position_gain), (self._kv, velocity_gain),
                              (self._gain, effort_gain), (self._limit, output_limit)):
            context.get_mutable_numeric_parameter(index).SetFromVector(values)

    def _Update(self, context, discrete_state):
        kp = context.get_numeric_parameter(self._kp).value()
        kv = context.get_numeric_parameter(self._kv).value()
        limit = context.get_numeric_parameter(self._limit).value()
        x = self._state_port.Eval(context)
        error = self._reference_port.Eval(context) - x[:self._n]
        u = np.minimum(np.maximum(kv * (kp * error - x[self._n:]), -limit), limit)
        discrete_state.get_mutable_vector(self._u).SetFromVector(u)
        gain = context.get_numeric_parameter(self._gain).value()
        discrete_state.get_mutable_vector(self._effort).SetFromVector(gain * u)
