"""Pneumatic chambers behind on/off valves: each chamber's gauge pressure fills
towards the supply while its valve is open and vents towards 0 while it is shut,
each a first-order lag, updated at a fixed period.

Ours because Drake's `FirstOrderLowPassFilter` is continuous-time (it would make
the discrete plant's diagram a hybrid one, integrated with error control through
every valve edge) and has one time constant, where a chamber fills and vents at
different rates.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem


class PneumaticChambers(LeafSystem):
    """`valve` (n, in [0, 1]) is each valve's duty cycle: open while
    (t mod pwm_period) < duty · pwm_period, so 1 is open and 0 shut throughout
    (the binary valves of the seed), and 0.5 open for the first half of each
    PWM period. `pressure` (n, kPa gauge) is the chambers' state.

    Args:
        size: the number of chambers.
        supply: the supply's gauge pressure (kPa).
        fill_time_constant, vent_time_constant: the lags (s).
        pwm_period: the valves' switching period for duty cycles (s).
        period: the update period (s).

    .. pydrake_system::

        name: PneumaticChambers
        input_ports:
        - valve
        output_ports:
        - pressure
    """

    def __init__(self, size: int, supply: float, fill_time_constant: float,
                 vent_time_constant: float, pwm_period: float, period: float):
        super().__init__()
        self._supply, self._pwm, self._period = supply, pwm_period, period
        self._fill = 1.0 - np.exp(-period / fill_time_constant)
        self._vent = 1.0 - np.exp(-period / vent_time_constant)
        self._valve = self.DeclareVectorInputPort("valve", size)
        state = self.DeclareDiscreteState(size)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("pressure", state)

    def _Update(self, context, discrete_state):
        p = context.get_discrete_state_vector().value()
        duty = np.minimum(np.maximum(self._valve.Eval(context), 0.0), 1.0)
        phase = np.fmod(context.get_time() + 1e-9, self._pwm) / self._pwm
        open_ = phase < duty
        target = np.where(open_, self._supply, 0.0)
        rate = np.where(open_, self._fill, self._vent)
        discrete_state.get_mutable_vector().SetFromVector(p + rate * (target - p))
