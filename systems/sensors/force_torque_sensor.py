"""A six-axis force-torque sensor that reads a weld joint's reaction wrench."""

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import BasicVector, LeafSystem


class ForceTorqueSensor(LeafSystem):
    """Reports the wrench the robot's flange applies to the tool, in the sensor frame.

    .. pydrake_system::

        name: ForceTorqueSensor
        input_ports:
        - reaction_forces
        - noise (optional)
        output_ports:
        - wrench

    `reaction_forces` is the plant's reaction-forces port; the sensor reads the
    entry of the weld joint between flange and tool: the wrench on the child (the
    tool) at the joint's child frame, which is the sensor frame S. `wrench` is
    (6,) [f (N); τ (N·m)] in S, plus the bias (numeric parameter "bias") and, if
    connected, `noise` (6,) (e.g. Drake's RandomSource scaled by the noise level).
    A payload is a plant parameter (the tool body's mass), so the sensor feels it
    through the reaction wrench like a real sensor does.

    Args:
        plant: the MultibodyPlant.
        joint_name: the weld joint that carries the sensor ("ft_sensor_joint").
        bias: (6,) N, N·m, a constant offset of the reading.
    """

    def __init__(self, plant: MultibodyPlant, joint_name: str = "ft_sensor_joint",
                 bias=(0.0,) * 6):
        super().__init__()
        self._joint_index = int(plant.GetJointByName(joint_name).index())
        self._bias_index = self.DeclareNumericParameter(
            BasicVector(np.asarray(bias, dtype=float)))
        self._reaction_port = self.DeclareAbstractInputPort(
            "reaction_forces",
            plant.get_reaction_forces_output_port().Allocate())
        self._noise_port = self.DeclareVectorInputPort("noise", 6)
        self.DeclareVectorOutputPort("wrench", 6, self._CalcWrench)

    def bias_parameter_index(self):
        return self._bias_index

    def _CalcWrench(self, context, output):
        torque_force = self._reaction_port.Eval(context)[self._joint_index].get_coeffs()
        wrench = torque_force[[3, 4, 5, 0, 1, 2]]  # [f; τ]
        wrench += context.get_numeric_parameter(self._bias_index).value()
        if self._noise_port.HasValue(context):
            wrench += self._noise_port.Eval(context)
        output.SetFromVector(wrench)
