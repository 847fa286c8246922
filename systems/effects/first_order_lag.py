"""A first-order lag of an actuator command, with its time constant in the Context."""

import math

from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.errors import InputError


class FirstOrderLag(LeafSystem):
    """y_k = y_{k−1} + α·(u_k − y_{k−1}), α = 1 − exp(−h/T), every `period` h.

    The exact discretisation of T·ẏ + y = u for a held input. Drake's
    `FirstOrderLowPassFilter` fixes T at construction; identification varies it in
    the Context, hence this block.

    .. pydrake_system::

        name: FirstOrderLag
        input_ports:
        - u
        output_ports:
        - y

    Args:
        size: command size.
        period: s, update period h.

    Parameter (Context): time constant T (s, > 0).
    """

    def __init__(self, size: int, period: float):
        super().__init__()
        self._period = period
        self.DeclareNumericParameter(BasicVector([1e-3]))
        self._u_port = self.DeclareVectorInputPort("u", size)
        self._y = self.DeclareDiscreteState(size)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareVectorOutputPort("y", size, self._CalcOutput)

    def SetTimeConstant(self, context, time_constant: float):
        if not time_constant > 0:
            raise InputError(f"time constant must be > 0, got {time_constant}")
        context.get_mutable_numeric_parameter(0).SetAtIndex(0, time_constant)

    def _Next(self, context):
        T = context.get_numeric_parameter(0).GetAtIndex(0)
        alpha = 1.0 - math.exp(-self._period / T)
        y = context.get_discrete_state(self._y).value()
        return y + alpha * (self._u_port.Eval(context) - y)

    def _Update(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._y).SetFromVector(self._Next(context))

    def _CalcOutput(self, context, output):
        output.SetFromVector(self._Next(context))
