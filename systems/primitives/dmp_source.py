"""A discrete movement primitive as a Drake source of desired motion."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from drakeloop.systems.primitives.discrete_dmp import DiscreteDmp


@TemplateSystem.define("DmpSource_", T_list=(float, AutoDiffXd))
def DmpSource_(T):

    class Impl(LeafSystem_[T]):
        """Integrates a `DiscreteDmp` and outputs the motion it describes.

        .. pydrake_system::

            name: DmpSource
            input_ports:
            - goal (optional)
            - duration (optional)
            output_ports:
            - desired_position
            - desired_state
            - desired_acceleration
            - phase

        Continuous state [x; y (n); z (n)]: the phase x (1 at the start), the
        position y and the scaled velocity z = τẏ (discrete_dmp's equations).
        `desired_state` is [y; ẏ] (2n), as Drake's controllers take it;
        `desired_acceleration` is ÿ (n). The goal g (n) and the duration τ (s)
        are Context parameters (`SetGoal`, `SetDuration`, or the primitive's
        own by default); the `goal` and `duration` input ports override them
        wherever they are connected (a goal from a camera, a tempo from a
        user). Either may change during the movement: a new goal keeps
        position and velocity continuous; a new τ keeps the position and
        retimes the velocity at once (ẏ = z/τ). The start y₀ (`SetStart`; the
        default Context starts the state there, with the demonstration's start
        velocity, zero for one that started at rest) and the weights
        (`SetWeights`, so that trials of policy improvement reuse one diagram)
        are parameters too.

        Args:
            dmp: the primitive (weights, start, goal, τ, gains).
        """

        def _construct(self, dmp: DiscreteDmp, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._dmp = dmp
            n = dmp.num_dofs
            self._centers, self._widths = dmp.Basis()
            # k = 1 on flat DoFs, (g − y₀)/(g_d − y₀_d) on the others.
            self._flat_scale = dmp.flat.astype(float)
            self._inverse_amplitude = np.where(
                dmp.flat, 0.0, 1.0 / np.where(dmp.flat, 1.0, dmp.demonstrated_amplitude))
            self._goal_port = self.DeclareVectorInputPort("goal", n)
            self._duration_port = self.DeclareVectorInputPort("duration", 1)
            self._goal_index = self.DeclareNumericParameter(BasicVector_[T](dmp.goal))
            self._start_index = self.DeclareNumericParameter(BasicVector_[T](dmp.start))
            self._duration_index = self.DeclareNumericParameter(
                BasicVector_[T]([dmp.duration]))
            self._weights_index = self.DeclareNumericParameter(
                BasicVector_[T](dmp.weights.ravel()))
            self.DeclareContinuousState(BasicVector_[T](np.concatenate(
                [[1.0], dmp.start, dmp.StartScaledVelocity()])))
            self.DeclareVectorOutputPort("desired_position", n, self._CalcPosition,
                                         {self.all_state_ticket()})
            self.DeclareVectorOutputPort("desired_state", 2 * n, self._CalcState)
            self.DeclareVectorOutputPort("desired_acceleration", n,
                                         self._CalcAcceleration)
            self.DeclareVectorOutputPort("phase", 1, self._CalcPhase,
                                         {self.all_state_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._dmp, converter=converter)

        def SetGoal(self, context, goal):
            context.get_mutable_numeric_parameter(self._goal_index).SetFromVector(goal)

        def SetStart(self, context, start):
            """Sets y₀ and puts the state there at phase 1, with the primitive's
            start velocity scaled for this start and the goal in the Context
            (`DiscreteDmp.StartScaledVelocity`; zero for a demonstration that
            started at rest): set a new goal first."""
            goal = context.get_numeric_parameter(self._goal_index).CopyToVector()
            context.get_mutable_numeric_parameter(self._start_index).SetFromVector(start)
            context.SetContinuousState(np.concatenate(
                [[1.0], start, self._dmp.StartScaledVelocity(start, goal)]))

        def SetWeights(self, context, weights):
            """weights: (n, m) as the primitive's."""
            context.get_mutable_numeric_parameter(self._weights_index).SetFromVector(
                np.asarray(weights).ravel())

        def SetDuration(self, context, duration):
            context.get_mutable_numeric_parameter(self._duration_index).SetFromVector(
                [duration])

        def _Inputs(self, context):
            """(goal, start, τ) in use."""
            goal = (self._goal_port.Eval(context) if self._goal_port.HasValue(context)
                    else context.get_numeric_parameter(self._goal_index).CopyToVector())
            tau = (self._duration_port.Eval(context)[0]
                   if self._duration_port.HasValue(context)
                   else context.get_numeric_parameter(self._duration_index).CopyToVector()[0])
            start = context.get_numeric_parameter(self._start_index).CopyToVector()
            return goal, start, tau

        def _Split(self, context):
            s = context.get_continuous_state_vector().CopyToVector()
            n = self._dmp.num_dofs
            return s[0], s[1:1 + n], s[1 + n:]

        def _Acceleration(self, context):
            """(ẋ, ẏ, ż) at the context."""
            x, y, z = self._Split(context)
            goal, start, tau = self._Inputs(context)
            gains = self._dmp.gains
            basis = _Basis(x, self._centers, self._widths)
            scale = self._flat_scale + (goal - start) * self._inverse_amplitude  # k
            weights = context.get_numeric_parameter(self._weights_index).CopyToVector()
            forcing = weights.reshape(self._dmp.weights.shape) @ basis
            target = goal - (goal - start) * x + scale * forcing
            zdot = gains.alpha_z * (gains.beta_z * (target - y) - z) / tau
            return -gains.alpha_x * x / tau, z / tau, zdot

        def DoCalcTimeDerivatives(self, context, derivatives):
            xdot, ydot, zdot = self._Acceleration(context)
            derivatives.get_mutable_vector().SetFromVector(
                np.concatenate([[xdot], ydot, zdot]))

        def _CalcPosition(self, context, output):
            output.SetFromVector(self._Split(context)[1])

        def _CalcState(self, context, output):
            _, y, z = self._Split(context)
            output.SetFromVector(np.concatenate([y, z / self._Inputs(context)[2]]))

        def _CalcAcceleration(self, context, output):
            _, _, zdot = self._Acceleration(context)
            output.SetFromVector(zdot / self._Inputs(context)[2])

        def _CalcPhase(self, context, output):
            output.SetFromVector([self._Split(context)[0]])

    return Impl


def _Basis(x, centers, widths):
    """discrete_dmp.PhaseBasis at one phase x, for float (written out for one
    phase, without PhaseBasis's broadcasting) or AutoDiffXd x."""
    if isinstance(x, float):
        psi = np.exp(-widths * (x - centers) ** 2)
        return x * psi / max(psi.sum(), 1e-300)
    psi = np.array([np.exp(-h * (x - c) ** 2) for c, h in zip(centers, widths)])
    return x * psi / psi.sum()


DmpSource = DmpSource_[None]
