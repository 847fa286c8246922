"""A gear's dry friction that grows with the torque it transmits."""

import math

from pydrake.systems.framework import BasicVector, LeafSystem


class LoadDependentFriction(LeafSystem):
    """y = u − (Fc + μ·|y|)·tanh(v/ε) on one joint's actuator path: the gear
    passes on the drive's effort u less a friction whose level grows with what
    it passes on, y, μ = μ_d while the drive drives the load (y·v ≥ 0) and μ_b
    while the load drives it back (y·v < 0). y is solved for exactly (the map
    y ↦ y + μ·|y|·tanh(v/ε) is increasing for μ < 1, so one y answers).

    .. pydrake_system::

        name: LoadDependentFriction
        input_ports:
        - u
        - state
        output_ports:
        - y

    Args:
        num_positions, num_velocities: sizes of the plant state.
        velocity_index: the joint's index in v.

    Parameters (Context, numeric parameter 0): [Fc (N·m or N), μ_d, μ_b (1),
    ε (rad/s or m/s)].
    """

    def __init__(self, num_positions: int, num_velocities: int, velocity_index: int):
        super().__init__()
        self._v_index = num_positions + velocity_index
        self.DeclareNumericParameter(BasicVector([0.0, 0.0, 0.0, 1e-3]))
        self._u_port = self.DeclareVectorInputPort("u", 1)
        self._state_port = self.DeclareVectorInputPort(
            "state", num_positions + num_velocities)
        self.DeclareVectorOutputPort("y", 1, self._CalcOutput)

    def SetFriction(self, context, coulomb, drive, backdrive, smoothing_velocity):
        context.get_mutable_numeric_parameter(0).SetFromVector(
            [coulomb, drive, backdrive, smoothing_velocity])

    def _CalcOutput(self, context, output):
        coulomb, drive, backdrive, eps = context.get_numeric_parameter(0).value()
        u = self._u_port.Eval(context)[0]
        v = self._state_port.Eval(context)[self._v_index]
        s = math.tanh(v / eps)
        free = u - coulomb * s
        for sign in (math.copysign(1.0, free), -math.copysign(1.0, free)):
            slope = drive if sign * v >= 0 else backdrive
            y = free / (1.0 + slope * s * sign)
            if y * sign >= 0:
                break
        output.SetAtIndex(0, y)
