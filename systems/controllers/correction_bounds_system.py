"""The residual crawler policy's correction bounds as a Drake system."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drakeloop.systems.controllers.residual_step import CorrectionBounds


class CorrectionBoundsSystem(LeafSystem):
    """Command [v, ω] → [r_lo; r_hi] (4), `residual_step.CorrectionBounds`: the bounds of
    the residual policy's running sum (an `OnnxPolicy`'s `bounds` input).

    .. pydrake_system::

        name: CorrectionBoundsSystem
        input_ports:
        - command
        output_ports:
        - bounds
    """

    def __init__(self):
        super().__init__()
        self._command = self.DeclareVectorInputPort("command", 2)
        self.DeclareVectorOutputPort("bounds", 4, lambda context, output: (
            output.SetFromVector(np.concatenate(CorrectionBounds(
                self._command.Eval(context))))))
