"""A noisy, biased measurement of a mobile base's forward speed and yaw rate
(crawler seed, section 4.3)."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class BaseVelocitySensor(LeafSystem):
    """[v̂, ω̂] = [v, ω] + b(t) + n, with b(t) = A · sin(2π t / T + φ) a slowly
    drifting bias and n the `noise` input (e.g. Drake's RandomSource scaled by
    the standard deviations: randomness then lives in the Context and a seed
    reproduces a run).

    .. pydrake_system::

        name: BaseVelocitySensor
        input_ports:
        - velocity
        - noise (optional)
        output_ports:
        - measured_velocity

    `velocity` (2,) [v (m/s), ω (rad/s)] true, in the base frame. Parameters
    (Context): bias amplitude A (2,), bias period T (s), bias phase φ (rad).
    """

    def __init__(self, bias_amplitude=(0.0, 0.0), bias_period=10.0, bias_phase=0.0):
        super().__init__()
        self.DeclareNumericParameter(BasicVector(
            [*bias_amplitude, bias_period, bias_phase]))
        self._velocity = self.DeclareVectorInputPort("velocity", 2)
        self._noise = self.DeclareVectorInputPort("noise", 2)
        self.DeclareVectorOutputPort("measured_velocity", 2, self._Calc)

    def Bias(self, context) -> np.ndarray:
        a_v, a_w, period, phase = context.get_numeric_parameter(0).value()
        return np.array([a_v, a_w]) * np.sin(
            2 * np.pi * context.get_time() / period + phase)

    def _Calc(self, context, output):
        measured = self._velocity.Eval(context) + self.Bias(context)
        if self._noise.HasValue(context):
            measured = measured + self._noise.Eval(context)
        output.SetFromVector(measured)
