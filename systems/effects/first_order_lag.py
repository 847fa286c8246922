"""A first-order lag of an actuator command, with its time constant in the Context."""

import math

from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.errors import InputError


class FirstOrderLag(LeafSystem):
    """T·ẏ + y = u for a command held over each period h, exactly: the state is
    the lag's output at the stamps, y[k+1] = φ·y[k] + (1 − φ)·u[k], φ =
    exp(−h/T), and the output over [t[k], t[k+1]) is the mean of the continuous
    response over it, u[k] + β·(y[k] − u[k]), β = (T/h)(1 − φ): the plant gets
    the impulse a continuous lag would give it in every period. Drake's
    `FirstOrderLowPassFilter` fixes T at construction; identification varies it
    in the Context, hence this block.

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

    def _Phi(self, context):
        T = context.get_numeric_parameter(0).GetAtIndex(0)
        phi = math.exp(-self._period / T)
        return phi, T / self._period * (1.0 - phi)

    def _Update(self, context, discrete_state):
        phi, _ = self._Phi(context)
        y = context.get_discrete_state(self._y).value()
        discrete_state.get_mutable_vector(self._y).SetFromVector(
            phi * y + (1.0 - phi) * self._u_port.Eval(context))

    def _CalcOutput(self, context, output):
        _, beta = self._Phi(context)
        u = self._u_port.Eval(context)
        output.SetFromVector(u + beta * (context.get_discrete_state(self._y).value() - u))
