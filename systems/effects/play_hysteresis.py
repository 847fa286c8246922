"""A play (backlash) operator on a signal: the output follows the input only once
the input has moved more than half the play's width away from it, so that the
output against the input traces a loop of that width, independent of rate.

Ours: Drake has no hysteresis primitive (its `Saturation` and `DeadZone`-like
blocks are memoryless). It stands for the elastomer's hysteresis between a
chamber's pressure and its leg's bend (MBRL walking seed, section 2.3).
"""

import numpy as np
from pydrake.systems.framework import LeafSystem


class PlayHysteresis(LeafSystem):
    """y ← clip(y, u − width/2, u + width/2) every `period` (s), element-wise;
    y starts at 0 (the default Context).

    .. pydrake_system::

        name: PlayHysteresis
        input_ports:
        - u
        output_ports:
        - y
    """

    def __init__(self, size: int, width: float, period: float):
        super().__init__()
        self._half = 0.5 * width
        self._u = self.DeclareVectorInputPort("u", size)
        state = self.DeclareDiscreteState(size)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("y", state)

    def _Update(self, context, discrete_state):
        y = context.get_discrete_state_vector().value()
        u = self._u.Eval(context)
        discrete_state.get_mutable_vector().SetFromVector(
            np.minimum(np.maximum(y, u - self._half), u + self._half))
