"""The One Euro filter: a low-pass filter with an adaptive cut-off (seed, "Force filter")."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from drakeloop.systems.controllers._impedance_math import OneEuroStep


@TemplateSystem.define("OneEuroFilter_", T_list=(float, AutoDiffXd))
def OneEuroFilter_(T):

    class Impl(LeafSystem_[T]):
        """Casiez et al.'s One Euro filter, sampled every `period` s, with bypass.

        .. pydrake_system::

            name: OneEuroFilter
            input_ports:
            - u
            output_ports:
            - y

        The first sample initialises the estimate; afterwards each tick applies
        `OneEuroStep`. The output is the estimate held in the state, or, with
        bypass on, the input itself (as the seed does for clean simulated signals).

        Args:
            size: signal length.
            period: sampling period, s.
            min_cutoff: Hz, the cut-off of a still signal.
            beta: s, growth of the cut-off with the signal's speed (Hz per unit/s).
            derivative_cutoff: Hz, cut-off of the speed estimate.
            bypass: pass the input through unfiltered.
        Numeric parameter "filter" = [min_cutoff, beta, derivative_cutoff, bypass].
        """

        def _construct(self, size=6, period=0.002, min_cutoff=5.0, beta=0.05,
                       derivative_cutoff=10.0, bypass=False, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (size, period, min_cutoff, beta, derivative_cutoff,
                          bypass)
            self._size = size
            self._period = period
            self._parameter_index = self.DeclareNumericParameter(
                BasicVector_[T](np.array([
                    min_cutoff, beta, derivative_cutoff, float(bypass)])))
            self._input_port = self.DeclareVectorInputPort("u", size)
            # State: [x̂ (size), ẋ̂ (size), initialised (1)].
            self._state_index = self.DeclareDiscreteState(2 * size + 1)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
            self.DeclareVectorOutputPort("y", size, self._CalcOutput)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def parameter_index(self):
            return self._parameter_index

        def _Update(self, context, discrete_state):
            n = self._size
            s = context.get_discrete_state(self._state_index).CopyToVector()
            u = self._input_port.Eval(context)
            min_cutoff, beta, d_cutoff, _ = context.get_numeric_parameter(
                self._parameter_index).CopyToVector()
            if s[2 * n] < 0.5:
                x_hat, dx_hat = u, u * 0.0
            else:
                x_hat, dx_hat = OneEuroStep(
                    u, s[:n], s[n:2 * n], self._period, min_cutoff, beta,
                    d_cutoff)
            discrete_state.get_mutable_vector(self._state_index).SetFromVector(
                np.concatenate([x_hat, dx_hat, [s[2 * n] * 0.0 + 1.0]]))

        def _CalcOutput(self, context, output):
            bypass = context.get_numeric_parameter(
                self._parameter_index).CopyToVector()[3]
            if bypass > 0.5:
                output.SetFromVector(self._input_port.Eval(context))
            else:
                output.SetFromVector(context.get_discrete_state(
                    self._state_index).CopyToVector()[:self._size])

    return Impl


OneEuroFilter = OneEuroFilter_[None]
