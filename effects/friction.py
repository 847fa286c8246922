"""Joint friction: Coulomb, viscous and Stribeck."""

import numpy as np

from drakeloop.effects.base import (
    ContextSetter,
    Effect,
    JointColumn,
    Parameter,
)
from drakeloop.systems.effects.joint_friction import JointFriction

SMOOTHING_VELOCITY = 1e-3  # m/s or rad/s: Coulomb friction's ε where a config omits it
SMOOTHING_RATIO = 0.01  # Stribeck friction's ε / vs where a config omits it
MIN_PEAK = 0.02  # of the Coulomb level: a smaller static excess is no Stribeck peak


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
        context, **parameters(values)))


class CoulombFriction(Effect):
    """Dry friction of constant size opposing the joint's motion,
    Fc·tanh(v/ε): below the smoothing velocity ε (the "stiction tolerance" of
    Drake's regularised friction) the joint creeps, its friction proportional
    to v. ε is fitted: how a joint creeps while it nearly sticks sets its
    friction at every slow reversal."""

    name = "coulomb_friction"
    filtered_columns = True
    stage = "load"
    parameters = (Parameter("force", "{e}", 0.0, np.inf, linear=True),
                  Parameter("smoothing_velocity", "{p}/s", 0.0, 1.0, log_scale=True,
                            default=SMOOTHING_VELOCITY))
    signature = "near_velocity_reversal"
    exposed_by = "velocity"

    def Bounds(self, problem):
        speed = problem.SpeedScale(self.JointIndex(problem))
        return super().Bounds(problem) | {"smoothing_velocity": (1e-4 * speed,
                                                                 0.25 * speed)}

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        return JointColumn(problem, j,
                           np.tanh(motion.v[:, j] / values["smoothing_velocity"]))

    def Insert(self, parts):
        return _AddFriction(parts, self.target, lambda values: dict(
            coulomb=values["force"],
            smoothing_velocity=values.get("smoothing_velocity", SMOOTHING_VELOCITY)))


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
    (Fc + ΔFs·exp(−(v/vs)²))·tanh(v/(r·vs)), static friction Fc + ΔFs ≥ Fc.

    r·vs is the velocity below which the friction is proportional to v (the
    "stiction tolerance" of Drake's regularised friction). Its ratio r to vs is
    fitted, as Coulomb friction's smoothing velocity is: the peak lives at low
    speed, where how the joint creeps sets the friction as much as vs does.
    r ≤ 0.5 keeps a peak that the smoothing does not flatten."""

    name = "stribeck_friction"
    filtered_columns = True
    stage = "load"
    parameters = (Parameter("coulomb", "{e}", 0.0, np.inf, linear=True),
                  Parameter("static_excess", "{e}", 0.0, np.inf, linear=True),
                  Parameter("stribeck_velocity", "{p}/s", 0.0, 1.0, log_scale=True),
                  Parameter("smoothing_ratio", "1", 0.01, 0.5, log_scale=True,
                            default=SMOOTHING_RATIO, grid=4))
    signature = "near_velocity_reversal"
    exposed_by = "velocity"

    def Bounds(self, problem):
        speed = problem.SpeedScale(self.JointIndex(problem))
        return super().Bounds(problem) | {"stribeck_velocity": (0.01 * speed,
                                                                0.5 * speed)}

    def Unresolved(self, problem, values):
        if values["static_excess"] < MIN_PEAK * values["coulomb"]:
            return (f"a static excess of {values['static_excess']:.3g} is under "
                    f"{MIN_PEAK:.0%} of the Coulomb level ({values['coulomb']:.3g}): "
                    "no peak, Coulomb friction")
        return None

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        v = motion.v[:, j]
        sign = np.tanh(v / (values["smoothing_ratio"] * values["stribeck_velocity"]))
        peak = np.exp(-(v / values["stribeck_velocity"]) ** 2)
        return np.concatenate([JointColumn(problem, j, sign),
                               JointColumn(problem, j, sign * peak)], axis=2)

    def Insert(self, parts):
        return _AddFriction(parts, self.target, lambda values: dict(
            coulomb=values["coulomb"],
            static=values["coulomb"] + values["static_excess"],
            stribeck_velocity=values["stribeck_velocity"],
            smoothing_velocity=values.get("smoothing_ratio", SMOOTHING_RATIO)
            * values["stribeck_velocity"]))
