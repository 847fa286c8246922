"""Magnetic adhesion: each wheel pulled towards the steel surface it drives on."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import BasicVector, LeafSystem


class MagneticAdhesion(LeafSystem):
    """A constant force F along −n (n the surface's outward normal, in W) at the
    centre of each of `bodies` (the seed: 135 N per wheel, section 4.2).

    .. pydrake_system::

        name: MagneticAdhesion
        output_ports:
        - spatial_forces

    Parameters (Context): [F (N), n (3)].
    """

    def __init__(self, body_indices, force=135.0, normal=(0.0, 0.0, 1.0)):
        super().__init__()
        self._bodies = list(body_indices)
        normal = np.asarray(normal, float)
        self.DeclareNumericParameter(BasicVector(
            [force, *(normal / np.linalg.norm(normal))]))
        self.DeclareAbstractOutputPort(
            "spatial_forces",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]), self._Calc,
            {self.all_parameters_ticket()})  # computed once, not every step

    def _Calc(self, context, output):
        force, *normal = context.get_numeric_parameter(0).value()
        forces = []
        for body in self._bodies:
            f = ExternallyAppliedSpatialForce()
            f.body_index = body
            f.p_BoBq_B = np.zeros(3)
            f.F_Bq_W = SpatialForce(np.zeros(3), -force * np.asarray(normal))
            forces.append(f)
        output.set_value(forces)
