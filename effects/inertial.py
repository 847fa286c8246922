"""A payload nobody entered: a point mass on a body."""

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.tree import SpatialInertia, UnitInertia

from drakeloop.effects.base import ContextSetter, Effect, Parameter


class PayloadMass(Effect):
    """A point mass at the origin of a body's frame (a tool, a load on a cart)."""

    name = "payload_mass"
    stage = "load"
    target_kind = "body"
    parameters = (Parameter("mass", "kg", 0.0, np.inf, linear=True),)
    signature = "high_acceleration"
    exposed_by = "acceleration"

    @classmethod
    def Targets(cls, problem):
        return list(problem.payload_bodies)

    def Columns(self, problem, values, motion):
        return problem.model.PointMassEffort(self.target, motion)[:, :, None]

    def Units(self, problem):
        return {"mass": "kg"}

    def ModifyPlant(self, parts):
        plant = parts.plant
        body = plant.AddRigidBody(
            f"payload_{self.target}", parts.model_instance,
            SpatialInertia(1e-9, np.zeros(3), UnitInertia(1e-6, 1e-6, 1e-6)))
        plant.WeldFrames(plant.GetBodyByName(self.target).body_frame(),
                         body.body_frame(), RigidTransform())
        self._body_name = body.name()

    def Insert(self, parts):
        body = parts.plant.GetBodyByName(self._body_name)
        return ContextSetter(parts.plant, lambda context, values: body.SetMass(
            context, max(values["mass"], 1e-9)))
