"""An actuator's effort limit, with the limit in the Context."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class EffortLimit(LeafSystem):
    """y = clip(u, −L, L), element-wise.

    pydrake 1.51 binds only the constant-limit `Saturation` (limits fixed at
    construction); identification varies L in the Context, hence this block.

    .. pydrake_system::

        name: EffortLimit
        input_ports:
        - u
        output_ports:
        - y

    Parameter (Context): limit L (size, N or N·m, > 0).
    """

    def __init__(self, size: int):
        super().__init__()
        self.DeclareNumericParameter(BasicVector(np.full(size, 1e9)))
        self._u_port = self.DeclareVectorInputPort("u", size)
        self.DeclareVectorOutputPort("y", size, self._CalcOutput)

    def SetLimit(self, context, limit):
        context.get_mutable_numeric_parameter(0).SetFromVector(
            np.broadcast_to(limit, self._u_port.size()))

    def _CalcOutput(self, context, output):
        limit = context.get_numeric_parameter(0).value()
        output.SetFromVector(np.minimum(np.maximum(self._u_port.Eval(context), -limit), limit))
