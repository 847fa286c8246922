"""Force regulator with braking and its contact state machine (seed eq. 2.18, fig. 2.2)."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from drakeloop.systems.controllers._impedance_math import (
    CommandedAcceleration,
    NextContactState,
)


@TemplateSystem.define("ForceRegulator_", T_list=(float, AutoDiffXd))
def ForceRegulator_(T):

    class Impl(LeafSystem_[T]):
        """ẍ_cmd = α (−B ẋ) + (1 − α) Kψ (ft_desired − ft_act).

        .. pydrake_system::

            name: ForceRegulator
            input_ports:
            - desired_wrench
            - wrench
            - velocity
            output_ports:
            - acceleration
            - brake_factor

        `wrench` is the interaction wrench ft_act (6,) N, N·m the robot applies
        to its environment; `velocity` the measured twist (6,); `acceleration`
        (6,) m/s², rad/s². The discrete state [α, in_contact] is updated every
        `period` s by the state machine of `NextContactState`; the output uses
        the state before the update, as a sampled controller does.

        Args:
            period: controller period, s (the seed's loop runs at 500 Hz).
            force_gain: (6,) Kψ, (m/s²)/N and (rad/s²)/(N·m).
            brake_gain: (6,) B, 1/s.
            release_factor: fall of α per tick once in contact, (0, 1].
            contact_on_force, contact_off_force: N, hysteresis of the contact test.
            use_braking: False gives the vanilla regulator of eq. 2.17.
        Numeric parameters: "force_gain", "brake_gain", and "switching"
        = [release_factor, contact_on_force, contact_off_force, use_braking].
        """

        def _construct(self, period=0.002, force_gain=(0.01,) * 6,
                       brake_gain=(0.0,) * 6, release_factor=0.002,
                       contact_on_force=2.0, contact_off_force=1.0,
                       use_braking=True, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (period, force_gain, brake_gain, release_factor,
                          contact_on_force, contact_off_force, use_braking)
            self._force_gain_index = self.DeclareNumericParameter(
                BasicVector_[T](np.asarray(force_gain, dtype=float)))
            self._brake_gain_index = self.DeclareNumericParameter(
                BasicVector_[T](np.asarray(brake_gain, dtype=float)))
            self._switching_index = self.DeclareNumericParameter(
                BasicVector_[T](np.array([
                    release_factor, contact_on_force, contact_off_force,
                    float(use_braking)])))
            self._desired_wrench_port = self.DeclareVectorInputPort(
                "desired_wrench", 6)
            self._wrench_port = self.DeclareVectorInputPort("wrench", 6)
            self._velocity_port = self.DeclareVectorInputPort("velocity", 6)
            self._state_index = self.DeclareDiscreteState(2)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
            self.DeclareVectorOutputPort(
                "acceleration", 6, self._CalcAcceleration)
            self.DeclareVectorOutputPort(
                "brake_factor", 1, self._CalcBrakeFactor,
                prerequisites_of_calc={
                    self.discrete_state_ticket(self._state_index)})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def force_gain_parameter_index(self):
            return self._force_gain_index

        def brake_gain_parameter_index(self):
            return self._brake_gain_index

        def switching_parameter_index(self):
            return self._switching_index

        def _Update(self, context, discrete_state):
            alpha, in_contact = context.get_discrete_state(
                self._state_index).CopyToVector()
            release, f_on, f_off, use_braking = context.get_numeric_parameter(
                self._switching_index).CopyToVector()
            discrete_state.get_mutable_vector(self._state_index).SetFromVector(
                np.array(NextContactState(
                    alpha, in_contact, self._wrench_port.Eval(context),
                    use_braking, release, f_on, f_off)))

        def _CalcAcceleration(self, context, output):
            alpha = context.get_discrete_state(self._state_index).CopyToVector()[0]
            output.SetFromVector(CommandedAcceleration(
                alpha,
                context.get_numeric_parameter(self._brake_gain_index).CopyToVector(),
                context.get_numeric_parameter(self._force_gain_index).CopyToVector(),
                self._desired_wrench_port.Eval(context),
                self._wrench_port.Eval(context),
                self._velocity_port.Eval(context)))

        def _CalcBrakeFactor(self, context, output):
            output.SetAtIndex(
                0, context.get_discrete_state(self._state_index).CopyToVector()[0])

    return Impl


ForceRegulator = ForceRegulator_[None]
