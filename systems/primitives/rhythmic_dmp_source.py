"""A rhythmic movement primitive as a Drake source of desired motion."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from drakeloop.systems.primitives.rhythmic_dmp import RhythmicDmp


@TemplateSystem.define("RhythmicDmpSource_", T_list=(float, AutoDiffXd))
def RhythmicDmpSource_(T):

    class Impl(LeafSystem_[T]):
        """Integrates a `RhythmicDmp` whose frequency and amplitude may change
        while it runs.

        .. pydrake_system::

            name: RhythmicDmpSource
            input_ports:
            - frequency (optional)
            - amplitude (optional)
            output_ports:
            - desired_position
            - desired_state
            - desired_acceleration
            - phase

        Continuous state [φ; y (n); z (n); f; r]: the phase (rad), the position,
        the velocity in phase units z = dy/dφ, and the frequency f (Hz) and
        amplitude r (1 = demonstrated) in use, which follow their commands
        with the time constant `smoothing`. All DoFs share the phase:

            φ̇ = 2πf,  ẏ = 2πf z,  ż = 2πf α_z (β_z (g + r f(φ) − y) − z)

        In phase the limit cycle does not depend on f, so a new frequency
        changes the tempo and not the path, and a new amplitude scales the
        path about the anchor g; neither makes position or velocity jump.
        The commands are the `frequency` and `amplitude` input ports where
        connected, else the Context parameters (`SetFrequency`,
        `SetAmplitude`; by default the demonstration's 1/period and 1).
        The default state is on the limit cycle at φ = 0.
        `desired_state` is [y; ẏ] (2n), `desired_acceleration` ÿ (n),
        `phase` φ mod 2π.

        Args:
            dmp: the primitive.
            smoothing: s, time constant of the frequency and amplitude.
        """

        def _construct(self, dmp: RhythmicDmp, smoothing: float = 0.2, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not smoothing > 0:
                raise ValueError(f"smoothing must be > 0 s, got {smoothing}")
            self._dmp, self._smoothing = dmp, smoothing
            n = dmp.num_dofs
            self._centers, self._concentration = dmp.Basis()
            self._frequency_port = self.DeclareVectorInputPort("frequency", 1)
            self._amplitude_port = self.DeclareVectorInputPort("amplitude", 1)
            self._frequency_index = self.DeclareNumericParameter(
                BasicVector_[T]([1.0 / dmp.period]))
            self._amplitude_index = self.DeclareNumericParameter(BasicVector_[T]([1.0]))
            cycle = dmp.LimitCycle()
            self.DeclareContinuousState(BasicVector_[T](np.concatenate(
                [[0.0], cycle[0], cycle[1], [1.0 / dmp.period, 1.0]])))
            state = {self.all_state_ticket()}
            self.DeclareVectorOutputPort("desired_position", n, self._CalcPosition, state)
            self.DeclareVectorOutputPort("desired_state", 2 * n, self._CalcState, state)
            self.DeclareVectorOutputPort("desired_acceleration", n,
                                         self._CalcAcceleration)
            self.DeclareVectorOutputPort("phase", 1, self._CalcPhase, state)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._dmp, other._smoothing, converter=converter)

        def SetFrequency(self, context, frequency):
            context.get_mutable_numeric_parameter(self._frequency_index).SetFromVector(
                [frequency])

        def SetAmplitude(self, context, amplitude):
            context.get_mutable_numeric_parameter(self._amplitude_index).SetFromVector(
                [amplitude])

        def _Commands(self, context):
            frequency = (self._frequency_port.Eval(context)[0]
                         if self._frequency_port.HasValue(context) else
                         context.get_numeric_parameter(self._frequency_index)
                         .CopyToVector()[0])
            amplitude = (self._amplitude_port.Eval(context)[0]
                         if self._amplitude_port.HasValue(context) else
                         context.get_numeric_parameter(self._amplitude_index)
                         .CopyToVector()[0])
            return frequency, amplitude

        def _Split(self, context):
            s = context.get_continuous_state_vector().CopyToVector()
            n = self._dmp.num_dofs
            return s[0], s[1:1 + n], s[1 + n:1 + 2 * n], s[1 + 2 * n], s[2 + 2 * n]

        def _Derivatives(self, context):
            phi, y, z, f, r = self._Split(context)
            frequency, amplitude = self._Commands(context)
            g = self._dmp.gains
            psi = _VonMises(phi, self._centers, self._concentration)
            target = self._dmp.anchor + r * (self._dmp.weights @ psi) / psi.sum()
            rate = 2 * np.pi * f
            return (rate, rate * z, rate * g.alpha_z * (g.beta_z * (target - y) - z),
                    (frequency - f) / self._smoothing, (amplitude - r) / self._smoothing)

        def DoCalcTimeDerivatives(self, context, derivatives):
            dphi, dy, dz, df, dr = self._Derivatives(context)
            derivatives.get_mutable_vector().SetFromVector(
                np.concatenate([[dphi], dy, dz, [df, dr]]))

        def _CalcPosition(self, context, output):
            output.SetFromVector(self._Split(context)[1])

        def _CalcState(self, context, output):
            _, y, z, f, _ = self._Split(context)
            output.SetFromVector(np.concatenate([y, 2 * np.pi * f * z]))

        def _CalcAcceleration(self, context, output):
            _, _, z, f, _ = self._Split(context)
            _, _, dz, df, _ = self._Derivatives(context)
            output.SetFromVector(2 * np.pi * (df * z + f * dz))

        def _CalcPhase(self, context, output):
            output.SetFromVector([np.fmod(self._Split(context)[0], 2 * np.pi)])

    return Impl


def _VonMises(phi, centers, h):
    """ψᵢ(φ) (m,), for float or AutoDiffXd φ."""
    if isinstance(phi, float):
        return np.exp(h * (np.cos(phi - centers) - 1.0))
    return np.array([np.exp(h * (np.cos(phi - c) - 1.0)) for c in centers])


RhythmicDmpSource = RhythmicDmpSource_[None]
