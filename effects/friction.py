"""Joint friction: Coulomb, viscous and Stribeck."""

import numpy as np

from drakeloop.effects.base import (
    ContextSetter,
    Effect,
    JointColumn,
    Parameter,
)
from drakeloop.systems.effects.joint_friction import JointFriction


def _AddFriction(parts, joint, parameters):
    """A `JointFriction` block on `joint`; `parameters(values)` maps the effect's
    values to `SetFriction`'s keywords."""
    plant = parts.plant
    block = parts.builder.AddSystem(JointFriction(
        plant.num_positions(), plant.num_velocities(),
        plant.GetJointByName(joint).velocity_start()))
    block.set_name(f"friction_{joint}")
    parts.builder.Connect(plant.get_state_output_port(),
                          block.get_input_port())
    parts.AddGeneralizedForce(block.get_output_port())
    return ContextSetter(block, lambda context, values: block.SetFriction(
        context, smoothing_velocity=parts.smoothing_velocity,
        **parameters(values)))


class CoulombFriction(Effect):
    """Dry friction of constant size opposing the joint's motion."""

    name = "coulomb_friction"
    filtered_columns = True
    stage = "load"
    parameters = (Parameter("force", "{e}", 0.0, np.inf, linear=True),)
    signature = "near_velocity_reversal"
    exposed_by = "velocity"

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        return JointColumn(problem, j, problem.Sign(motion.v[:, j], j))

    def Insert(self, parts):
        return _AddFriction(parts, self.target,
                            lambda values: dict(coulomb=values["force"]))


class ViscousFriction(Effect):
    """Friction proportional to the joint's velocity (the plant's joint damping)."""

    name = "viscous_friction"
    filtered_columns = True
    stage = "load"
    parameters = (Parameter("coefficient", "{e}·s/{p}", 0.0, np.inf, linear=True),)
    signature = "high_speed"
    exposed_by = "velocity"

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        return JointColumn(problem, j, motion.v[:, j])

    def Insert(self, parts):
        joint = parts.plant.GetJointByName(self.target)
        return ContextSetter(parts.plant, lambda context, values: joint.SetDamping(
            context, values["coefficient"]))


class StribeckFriction(Effect):
    """Dry friction with a static peak:
    (Fc + ΔFs·exp(−(v/vs)²))·sign(v), static friction Fc + ΔFs ≥ Fc."""

    name = "stribeck_friction"
    filtered_columns = True
    stage = "load"
    parameters = (Parameter("coulomb", "{e}", 0.0, np.inf, linear=True),
                  Parameter("static_excess", "{e}", 0.0, np.inf, linear=True),
                  Parameter("stribeck_velocity", "{p}/s", 0.0, 1.0, log_scale=True))
    signature = "near_velocity_reversal"
    exposed_by = "velocity"

    def Bounds(self, problem):
        speed = problem.SpeedScale(self.JointIndex(problem))
        return super().Bounds(problem) | {"stribeck_velocity": (0.01 * speed,
                                                                0.5 * speed)}

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        v = motion.v[:, j]
        sign = problem.Sign(v, j)
        peak = np.exp(-(v / values["stribeck_velocity"]) ** 2)
        return np.concatenate([JointColumn(problem, j, sign),
                               JointColumn(problem, j, sign * peak)], axis=2)

    def Insert(self, parts):
        return _AddFriction(parts, self.target, lambda values: dict(
            coulomb=values["coulomb"],
            static=values["coulomb"] + values["static_excess"],
            stribeck_velocity=values["stribeck_velocity"]))
