"""Dry friction on one joint: Coulomb with an optional Stribeck peak."""

import math

from pydrake.systems.framework import BasicVector, LeafSystem


class JointFriction(LeafSystem):
    """Generalized force −(Fc + (Fs − Fc)·exp(−(v/vs)²))·tanh(v/ε) on one joint.

    Drake ignores URDF joint `friction`, so dry friction is this block, fed to the
    plant's `applied_generalized_force` input (through an adder). Viscous friction
    is the plant's own joint damping, not this block.

    .. pydrake_system::

        name: JointFriction
        input_ports:
        - state
        output_ports:
        - generalized_force

    Args:
        num_positions, num_velocities: sizes of the plant state.
        velocity_index: the joint's index in the velocity vector.

    Parameters (Context, numeric parameter 0): [coulomb Fc (N or N·m), static Fs
    (N or N·m; set Fs = Fc for pure Coulomb), stribeck_velocity vs (m/s or rad/s),
    smoothing_velocity ε (m/s or rad/s)].
    """

    def __init__(self, num_positions: int, num_velocities: int, velocity_index: int):
        super().__init__()
        self._nq = num_positions
        self._index = velocity_index
        self.DeclareNumericParameter(BasicVector([0.0, 0.0, 0.1, 1e-3]))
        self._state_port = self.DeclareVectorInputPort(
            "state", num_positions + num_velocities)
        self.DeclareVectorOutputPort("generalized_force", num_velocities,
                                     self._CalcForce)

    def SetFriction(self, context, *, coulomb, static=None, stribeck_velocity=0.1,
                    smoothing_velocity=1e-3):
        values = [coulomb, coulomb if static is None else static,
                  stribeck_velocity, smoothing_velocity]
        context.get_mutable_numeric_parameter(0).SetFromVector(values)

    def _CalcForce(self, context, output):
        fc, fs, vs, eps = context.get_numeric_parameter(0).value()
        v = self._state_port.Eval(context)[self._nq + self._index]
        magnitude = fc + (fs - fc) * math.exp(-(v / vs) ** 2)
        output.SetZero()
        output.SetAtIndex(self._index, -magnitude * math.tanh(v / eps))
