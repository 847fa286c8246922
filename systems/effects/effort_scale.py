"""A drive's torque constant off: the joint gets k times its command."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class EffortScale(LeafSystem):
    """y = k·u, element-wise.

    Drake's `Gain` fixes k at construction; identification varies k in the
    Context, hence this block.

    .. pydrake_system::

        name: EffortScale
        input_ports:
        - u
        output_ports:
        - y

    Parameter (Context): scale k (size, 1).
    """

    def __init__(self, size: int):
        super().__init__()
        self.DeclareNumericParameter(BasicVector(np.ones(size)))
        self._u_port = self.DeclareVectorInputPort("u", size)
        self.DeclareVectorOutputPort("y", size, self._CalcOutput)

    def SetScale(self, context, scale):
        context.get_mutable_numeric_parameter(0).SetFromVector(
            np.broadcast_to(scale, self._u_port.size()))

    def _CalcOutput(self, context, output):
        output.SetFromVector(context.get_numeric_parameter(0).value()
                             * self._u_port.Eval(context))
