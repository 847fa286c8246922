"""The impedance model: the wrench the robot should exert (seed eq. 2.10–2.11)."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from drakeloop.systems.controllers._impedance_math import DesiredWrench


@TemplateSystem.define("ForceGenerator_", T_list=(float, AutoDiffXd))
def ForceGenerator_(T):

    class Impl(LeafSystem_[T]):
        """ft_desired = K (x_ref − x) + D (ẋ_ref − ẋ), orientation error by eq. 2.11.

        .. pydrake_system::

            name: ForceGenerator
            input_ports:
            - pose
            - velocity
            - desired_pose
            - desired_velocity
            output_ports:
            - desired_wrench

        Poses are (7,) [p (m); q_wxyz], velocities (6,) [v (m/s); ω (rad/s)], the
        wrench (6,) [f (N); τ (N·m)], all in the world frame.

        Args:
            stiffness: (6,) K, N/m for x, y, z and N·m/rad for the rotations.
            damping: (6,) D, N·s/m and N·m·s/rad.
        Both are numeric parameters of the Context ("stiffness", "damping").
        """

        def _construct(self, stiffness=(1.0,) * 6, damping=(0.0,) * 6,
                       converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._stiffness = np.asarray(stiffness, dtype=float)
            self._damping = np.asarray(damping, dtype=float)
            self._stiffness_index = self.DeclareNumericParameter(
                BasicVector_[T](self._stiffness))
            self._damping_index = self.DeclareNumericParameter(
                BasicVector_[T](self._damping))
            self._pose_port = self.DeclareVectorInputPort("pose", 7)
            self._velocity_port = self.DeclareVectorInputPort("velocity", 6)
            self._desired_pose_port = self.DeclareVectorInputPort(
                "desired_pose", 7)
            self._desired_velocity_port = self.DeclareVectorInputPort(
                "desired_velocity", 6)
            self.DeclareVectorOutputPort("desired_wrench", 6, self._CalcWrench)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._stiffness, other._damping,
                            converter=converter)

        def stiffness_parameter_index(self):
            return self._stiffness_index

        def damping_parameter_index(self):
            return self._damping_index

        def _CalcWrench(self, context, output):
            output.SetFromVector(DesiredWrench(
                self._pose_port.Eval(context),
                self._velocity_port.Eval(context),
                self._desired_pose_port.Eval(context),
                self._desired_velocity_port.Eval(context),
                context.get_numeric_parameter(self._stiffness_index).CopyToVector(),
                context.get_numeric_parameter(self._damping_index).CopyToVector()))

    return Impl


ForceGenerator = ForceGenerator_[None]
