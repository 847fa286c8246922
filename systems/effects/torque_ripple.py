"""A torque periodic in one joint's angle (cogging, a gear's mesh)."""

import math

from pydrake.systems.framework import BasicVector, LeafSystem

HARMONICS = 2


class TorqueRipple(LeafSystem):
    """Generalized force −Σₖ (aₖ·cos(2πk·q/P) + bₖ·sin(2πk·q/P)), k = 1..2, on
    one joint: the ripple the drive must supply on top of the dynamics.

    .. pydrake_system::

        name: TorqueRipple
        input_ports:
        - state
        output_ports:
        - generalized_force

    Args:
        num_positions, num_velocities: sizes of the plant state.
        position_index, velocity_index: the joint's indices in q and v.

    Parameters (Context, numeric parameter 0): [period P (rad or m), a₁, b₁,
    a₂, b₂ (N·m or N)].
    """

    def __init__(self, num_positions: int, num_velocities: int, position_index: int,
                 velocity_index: int):
        super().__init__()
        self._q_index, self._v_index = position_index, velocity_index
        self.DeclareNumericParameter(BasicVector([1.0] + [0.0] * 2 * HARMONICS))
        self._state_port = self.DeclareVectorInputPort(
            "state", num_positions + num_velocities)
        self.DeclareVectorOutputPort("generalized_force", num_velocities,
                                     self._CalcForce)

    def SetRipple(self, context, period, amplitudes):
        context.get_mutable_numeric_parameter(0).SetFromVector([period, *amplitudes])

    def _CalcForce(self, context, output):
        period, *amplitudes = context.get_numeric_parameter(0).value()
        q = self._state_port.Eval(context)[self._q_index]
        ripple = sum(amplitudes[2 * k] * math.cos(2 * math.pi * (k + 1) * q / period)
                     + amplitudes[2 * k + 1] * math.sin(2 * math.pi * (k + 1) * q / period)
                     for k in range(HARMONICS))
        output.SetZero()
        output.SetAtIndex(self._v_index, -ripple)
