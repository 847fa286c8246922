"""Cartesian-to-joint velocity by the damped pseudo-inverse (seed eq. 2.21)."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers._impedance_math import (
    DampedPseudoInverseVelocity,
)


class CartesianToJointVelocity(LeafSystem):
    """q̇_cmd = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ_cmd, scaled to respect joint velocity limits.

    .. pydrake_system::

        name: CartesianToJointVelocity
        input_ports:
        - cartesian_velocity_command
        - estimated_state
        output_ports:
        - joint_velocity_command

    `cartesian_velocity_command` (6,) [v (m/s); ω (rad/s)] of the tool frame in W;
    `estimated_state` (2n,); `joint_velocity_command` (n,) rad/s. Stateless: the
    diagram samples it with the controller's zero-order hold.

    A damped pseudo-inverse is used rather than Drake's DifferentialInverseKinematics
    because it is what the seed's simulation and the UR's own interface do, and it
    costs one small linear solve instead of a QP per tick.

    Args:
        kinematics: the arm's `ArmKinematics` (its tool frame is the one commanded).
        damping: λ, m (numeric parameter "damping").
        velocity_limits: (n,) rad/s; defaults to the URDF's limits.
    """

    def __init__(self, kinematics: ArmKinematics, damping=0.01,
                 velocity_limits=None):
        super().__init__()
        self._kinematics = kinematics
        n = kinematics.n
        self._n = n
        self._velocity_limits = (kinematics.velocity_limit.copy()
                                 if velocity_limits is None
                                 else np.asarray(velocity_limits, dtype=float))
        self._damping_index = self.DeclareNumericParameter(
            BasicVector([damping]))
        self._twist_port = self.DeclareVectorInputPort(
            "cartesian_velocity_command", 6)
        self._state_port = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self.DeclareVectorOutputPort(
            "joint_velocity_command", n, self._CalcJointVelocity)

    def damping_parameter_index(self):
        return self._damping_index

    def _CalcJointVelocity(self, context, output):
        q = self._state_port.Eval(context)[:self._n]
        damping = context.get_numeric_parameter(self._damping_index).value()[0]
        output.SetFromVector(DampedPseudoInverseVelocity(
            self._kinematics.ToolJacobian(q), self._twist_port.Eval(context),
            damping, self._velocity_limits))
