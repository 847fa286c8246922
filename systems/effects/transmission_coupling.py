"""The compliant gear between a motor rotor and its link: stiffness, damping, play."""

from pydrake.systems.framework import BasicVector, LeafSystem


class TransmissionCoupling(LeafSystem):
    """Torque k·dz(q_m − q_l) + c·(v_m − v_l) on the link, its opposite on the rotor.

    dz is a dead zone of total width b (backlash): zero while |q_m − q_l| < b/2,
    else the excess. b = 0 gives a plain joint elasticity; a large k with b > 0 a
    stiff gear with play.

    .. pydrake_system::

        name: TransmissionCoupling
        input_ports:
        - state
        output_ports:
        - generalized_force

    Args:
        num_positions, num_velocities: sizes of the plant state.
        motor_index, link_index: velocity (and position) indices of the rotor's and
            the link's joints (one-DoF joints).

    Parameters (Context): [stiffness k (N·m/rad), damping c (N·m·s/rad),
    backlash b (rad)].
    """

    def __init__(self, num_positions, num_velocities, motor_index, link_index):
        super().__init__()
        self._nq = num_positions
        self._motor = motor_index
        self._link = link_index
        self.DeclareNumericParameter(BasicVector([1e4, 1.0, 0.0]))
        self._state_port = self.DeclareVectorInputPort(
            "state", num_positions + num_velocities)
        self.DeclareVectorOutputPort("generalized_force", num_velocities,
                                     self._CalcForce)

    def SetCoupling(self, context, *, stiffness, damping, backlash=0.0):
        context.get_mutable_numeric_parameter(0).SetFromVector(
            [stiffness, damping, backlash])

    def _CalcForce(self, context, output):
        # Python floats, not NumPy scalars: called at every plant step, where
        # np.clip on a scalar costs more than the rest of the call.
        k, c, b = context.get_numeric_parameter(0).value().tolist()
        x = self._state_port.Eval(context)
        twist = float(x[self._motor] - x[self._link])
        rate = float(x[self._nq + self._motor] - x[self._nq + self._link])
        half = 0.5 * b
        stretch = twist - min(max(twist, -half), half)
        torque = k * stretch + (c * rate if stretch != 0.0 or b == 0.0 else 0.0)
        output.SetZero()
        output.SetAtIndex(self._link, torque)
        output.SetAtIndex(self._motor, -torque)
