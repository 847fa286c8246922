"""An open-loop, timing-based valve sequence: a table of valve patterns, each
held for one period, repeated."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class ValveSequence(LeafSystem):
    """`valve` = patterns[⌊t / period⌋ mod len(patterns)].

    Args:
        patterns: (k × n) the valve commands (0/1, or duty cycles in [0, 1]).
        period: how long each pattern is held (s).

    .. pydrake_system::

        name: ValveSequence
        output_ports:
        - valve
    """

    def __init__(self, patterns, period: float):
        super().__init__()
        self._patterns = np.asarray(patterns, float)
        self._period = period
        self.DeclareVectorOutputPort("valve", self._patterns.shape[1], self._Calc)

    def _Calc(self, context, output):
        k = int(np.floor(context.get_time() / self._period + 1e-9))
        output.SetFromVector(self._patterns[k % len(self._patterns)])
