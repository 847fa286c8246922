"""A pure transport delay of an actuator command, with the delay in the Context."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.errors import InputError


class ActuatorDelay(LeafSystem):
    """y(t) = u(t − d), sampled every `period`, d interpolated linearly.

    Drake's `DiscreteTimeDelay` fixes a whole number of steps at construction;
    identification needs d as a continuous Context parameter, hence this block.

    .. pydrake_system::

        name: ActuatorDelay
        input_ports:
        - u
        output_ports:
        - y

    Args:
        size: command size.
        period: s, sample period of the buffer.
        max_delay: s, the longest delay the buffer holds.

    Parameter (Context): delay d (s), 0 ≤ d ≤ max_delay.
    """

    def __init__(self, size: int, period: float, max_delay: float):
        super().__init__()
        self._size = size
        self._period = period
        self._length = int(np.ceil(max_delay / period)) + 2
        self.DeclareNumericParameter(BasicVector([0.0]))
        self._u_port = self.DeclareVectorInputPort("u", size)
        self._buffer = self.DeclareDiscreteState(size * self._length)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Shift)
        self.DeclareVectorOutputPort("y", size, self._CalcOutput)

    def SetDelay(self, context, delay: float):
        limit = (self._length - 2) * self._period
        if not 0 <= delay <= limit:
            raise InputError(f"delay must be in [0, {limit:g}] s, got {delay}")
        context.get_mutable_numeric_parameter(0).SetAtIndex(0, delay)

    def _History(self, context):
        """Rows: newest (the current input) first."""
        past = context.get_discrete_state(self._buffer).value().reshape(
            self._length, self._size)
        return np.vstack([self._u_port.Eval(context), past[:-1]])

    def _Shift(self, context, discrete_state):
        history = self._History(context)
        discrete_state.get_mutable_vector(self._buffer).SetFromVector(
            history.ravel())

    def _CalcOutput(self, context, output):
        steps = context.get_numeric_parameter(0).GetAtIndex(0) / self._period
        k = int(steps)
        w = steps - k
        history = self._History(context)
        output.SetFromVector((1 - w) * history[k] + w * history[k + 1])
