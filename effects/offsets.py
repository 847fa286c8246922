"""Constant offsets: in the effort a joint needs, and in a position sensor."""

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource

from drakeloop.effects.base import (
    ContextSetter,
    Effect,
    JointColumn,
    Parameter,
)
from drakeloop.urdf import UnitsOf


def _OneEntry(source, index, size, name, sign):
    """Sets entry `index` of a constant source of `size` to sign·values[name]."""
    def Set(context, values):
        value = np.zeros(size)
        value[index] = sign * values[name]
        source.get_mutable_source_value(context).SetFromVector(value)
    return ContextSetter(source, Set)


class EffortOffset(Effect):
    """A constant effort the actuator must supply on top of the dynamics (a
    constant load, a cable, a current-sensor offset), signed like the effort."""

    name = "effort_offset"
    stage = "load"
    parameters = (Parameter("offset", "{e}", -np.inf, np.inf, linear=True),)
    signature = "everywhere"
    exposed_by = "time"

    def Columns(self, problem, values, motion):
        return JointColumn(problem, self.JointIndex(problem), np.ones(len(motion.q)))

    def Insert(self, parts):
        plant = parts.plant
        n = plant.num_velocities()
        source = parts.builder.AddSystem(ConstantVectorSource(np.zeros(n)))
        source.set_name(f"effort_offset_{self.target}")
        parts.AddGeneralizedForce(source.get_output_port())
        index = plant.GetJointByName(self.target).velocity_start()
        return _OneEntry(source, index, n, "offset", -1.0)


class SensorBias(Effect):
    """A constant bias of a position sensor: measured = true + bias."""

    name = "sensor_bias"
    stage = "motion"
    target_kind = "position"
    parameters = (Parameter("bias", "{p}", -0.2, 0.2),)
    signature = "position_range"
    exposed_by = "position"

    @classmethod
    def Targets(cls, problem):
        return [f"{problem.joints[j]}/position" for j in problem.compared]

    @property
    def joint(self) -> str:
        return self.target.split("/")[0]

    def JointIndex(self, problem):
        return problem.joints.index(self.joint)

    def Units(self, problem):
        return {"bias": UnitsOf(problem.JointType(self.joint)).position}

    def Unresolved(self, problem, values):
        """A bias at the end of its range (an encoder 0.2 rad off would be seen
        at once): the log wants more than a bias can be, so it is another effect
        (a gravity-model error on the Panda's joint 7)."""
        limit = self.parameters[0].upper
        if abs(values["bias"]) >= 0.99 * limit:
            return (f"its bias ends at the edge of its range (±{limit:g}): the log "
                    "wants more than an encoder's bias can be")
        return None

    def Motion(self, problem, values, motion):
        q = motion.q.copy()
        q[:, self.JointIndex(problem)] -= values["bias"]
        return motion._replace(q=q)

    def Insert(self, parts):
        plant = parts.plant
        size = plant.num_positions() + plant.num_velocities()
        source = parts.builder.AddSystem(ConstantVectorSource(np.zeros(size)))
        source.set_name(f"sensor_bias_{self.joint}")
        parts.AddMeasurementOffset(source.get_output_port())
        index = plant.GetJointByName(self.joint).position_start()
        return _OneEntry(source, index, size, "bias", 1.0)
