"""The acceleration integrator: ẋ_cmd[k+1] = ẋ_cmd[k] + ẍ_cmd[k] T (seed eq. 2.19)."""

from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem


@TemplateSystem.define("AccelerationIntegrator_", T_list=(float, AutoDiffXd))
def AccelerationIntegrator_(T):

    class Impl(LeafSystem_[T]):
        """Integrates the commanded acceleration into a velocity command.

        .. pydrake_system::

            name: AccelerationIntegrator
            input_ports:
            - acceleration
            output_ports:
            - velocity_command

        The output is the discrete state ẋ_cmd[k] (before the tick's update).

        Args:
            size: length of the signal, 6 for a twist.
            period: T, s.
        """

        def _construct(self, size=6, period=0.002, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._size = size
            self._period = period
            self._acceleration_port = self.DeclareVectorInputPort(
                "acceleration", size)
            self._state_index = self.DeclareDiscreteState(size)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
            self.DeclareStateOutputPort("velocity_command", self._state_index)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._size, other._period,
                            converter=converter)

        def _Update(self, context, discrete_state):
            x = context.get_discrete_state(self._state_index).CopyToVector()
            discrete_state.get_mutable_vector(self._state_index).SetFromVector(
                x + self._acceleration_port.Eval(context) * self._period)

    return Impl


AccelerationIntegrator = AccelerationIntegrator_[None]
