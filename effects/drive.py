"""What geared drives have and hand-written URDFs leave out: a rotor's reflected
inertia, a torque constant off, a gear's load-dependent friction, and a
torque ripple periodic in the joint's angle (cogging)."""

import numpy as np

from drakeloop.effects.actuator import _CommandEffect, _OneJoint
from drakeloop.effects.base import ContextSetter, Effect, JointColumn, Parameter
from drakeloop.errors import ScenarioError
from drakeloop.systems.effects.effort_scale import EffortScale as EffortScaleBlock
from drakeloop.systems.effects.load_dependent_friction import (
    LoadDependentFriction as LoadDependentFrictionBlock,
)
from drakeloop.systems.effects.torque_ripple import HARMONICS
from drakeloop.systems.effects.torque_ripple import TorqueRipple as TorqueRippleBlock

SCALE_RANGE = (0.5, 2.0)  # a torque constant at most 2× off either way


class EffortScale(_CommandEffect):
    """The joint gets k times its commanded effort (a drive's torque constant,
    or its current sensor's gain, off by k). On several joints at once
    (target "joint1,joint2"), one k for all: drives of one type, or one
    supply voltage. Shared by every joint, no motion tells it from a scale of
    the whole mass model (`mass_scale`), with which it is reported ambiguous.

    The gap workflow tries the shared one only (where two or more joints are
    commanded): on one joint a gain is a scale of everything that joint's
    effort holds, which its motion cannot tell from its mass model and its
    friction together, and tried there it took the place of a payload and a
    friction on the test stand (round 1: 0.068 against the payload's 0.122,
    then a load-dependent friction and an inertial error to mend it). A
    per-joint scale still enters scenarios and overlays."""

    name = "effort_scale"
    target_kind = "joints"
    parameters = (Parameter("scale", "1", *SCALE_RANGE),)
    signature = "high_effort"
    exposed_by = "effort"
    indistinguishable_from = ("mass_scale",)  # k = 1 / (1 + change)

    @classmethod
    def Targets(cls, problem):
        joints = [problem.joints[j] for j in problem.commanded]
        return [",".join(joints)] if len(joints) > 1 else []

    @property
    def joints(self) -> list[str]:
        return self.target.split(",")

    def JointIndices(self, problem) -> list[int]:
        return [problem.joints.index(joint) for joint in self.joints]

    def Units(self, problem):
        return {"scale": "1"}

    def Grid(self, problem):
        return [{"scale": k} for k in np.geomspace(*SCALE_RANGE, 41)]

    def Unresolved(self, problem, values):
        if abs(values["scale"] - 1.0) < 0.002:
            return f"a scale of {values['scale']:.4g} is within 0.2 % of 1"
        return None

    def Command(self, problem, values, effort):
        out = effort.copy()
        for j in self.JointIndices(problem):
            out[:, j] = values["scale"] * effort[:, j]
        return out

    def Insert(self, parts):
        blocks = []
        for joint in self.joints:
            block = parts.builder.AddSystem(EffortScaleBlock(1))
            _OneJoint(parts, joint, block, "effort_scale")
            blocks.append(block)

        class Setter:
            def Set(self, root_context, values):
                for block in blocks:
                    block.SetScale(block.GetMyMutableContextFromRoot(root_context),
                                   values["scale"])
        return Setter()


def _Actuator(plant, joint_name):
    for index in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(index)
        if actuator.joint().name() == joint_name:
            return actuator
    raise ScenarioError(f"effects: rotor_inertia on joint '{joint_name}' needs its "
                        "actuator in the URDF (a <transmission>), whose rotor the "
                        "plant models")


class RotorInertia(Effect):
    """A rotor's inertia reflected through its gear, I_r·N², that the URDF lacks
    (or has wrong): the effort J·q̈ the drive spends on its own rotor. `inertia`
    is the change of the reflected inertia; the URDF's plus it is never below 0."""

    name = "rotor_inertia"
    stage = "load"
    parameters = (Parameter("inertia", "{e}·s²/{p}", -np.inf, np.inf, linear=True),)
    signature = "high_acceleration"
    exposed_by = "acceleration"

    def Bounds(self, problem):
        return {"inertia": (-float(problem.model.armature[self.JointIndex(problem)]),
                            np.inf)}

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        return JointColumn(problem, j, motion.a[:, j])

    def Insert(self, parts):
        actuator = _Actuator(parts.plant, self.target)
        ratio = actuator.default_gear_ratio()
        nominal = actuator.default_rotor_inertia() * ratio ** 2

        def Set(context, values):
            actuator.SetRotorInertia(context, max(nominal + values["inertia"], 0.0)
                                     / ratio ** 2)
        return ContextSetter(parts.plant, Set)


class LoadDependentFriction(Effect):
    """A gear's dry friction that grows with the torque it transmits:
    (Fc + μ·|τ|)·sign(v), τ the effort it passes on (what the nominal model
    needs for the motion), μ = μ_d while the drive drives the load (τ·v ≥ 0) and
    μ_b while the load drives it back. A gear of efficiency η driving loses
    (1 − η)/η of what it passes on: μ_d = (1 − η)/η."""

    name = "load_dependent_friction"
    filtered_columns = True
    stage = "load"
    parameters = (Parameter("coulomb", "{e}", 0.0, np.inf, linear=True),
                  Parameter("drive", "1", 0.0, 1.0, linear=True),
                  Parameter("backdrive", "1", 0.0, 1.0, linear=True))
    signature = "high_effort"
    exposed_by = "effort"

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        tau = (problem.BaseEffort(np.arange(len(problem.t))) if motion is problem.motion
               else problem.model.Effort(motion))[:, j]
        v = motion.v[:, j]
        sign = problem.Sign(v, j)
        driving = tau * v >= 0
        return np.concatenate([JointColumn(problem, j, sign),
                               JointColumn(problem, j, np.abs(tau) * sign * driving),
                               JointColumn(problem, j, np.abs(tau) * sign * ~driving)],
                              axis=2)

    def Insert(self, parts):
        plant = parts.plant
        block = parts.builder.AddSystem(LoadDependentFrictionBlock(
            plant.num_positions(), plant.num_velocities(),
            plant.GetJointByName(self.target).velocity_start()))
        block.set_name(f"load_dependent_friction_{self.target}")
        parts.builder.Connect(plant.get_state_output_port(), block.GetInputPort("state"))
        parts.AddActuatorStage(self.target, block.GetInputPort("u"), block.GetOutputPort("y"))
        return ContextSetter(block, lambda context, values: block.SetFriction(
            context, values["coulomb"], values["drive"], values["backdrive"],
            values.get("smoothing_velocity", 1e-3)))


def _RippleNames():
    return [f"{part}{k + 1}" for k in range(HARMONICS) for part in ("cos", "sin")]


class TorqueRipple(Effect):
    """A torque periodic in the joint's angle, Σₖ aₖ·cos(2πk·q/P) + bₖ·sin(2πk·q/P)
    for k = 1, 2 (cogging, a gear's mesh), that the drive must supply. The period
    P is found (a fine grid over where the ripple shows below the comparison's
    band) unless the effect is given with one."""

    name = "torque_ripple"
    filtered_columns = True
    stage = "load"
    parameters = (Parameter("period", "{p}", 0.0, np.inf, log_scale=True),
                  *(Parameter(name, "{e}", -np.inf, np.inf, linear=True)
                    for name in _RippleNames()))
    signature = "everywhere"
    exposed_by = "position"

    def Bounds(self, problem):
        j = self.JointIndex(problem)
        travel = float(np.ptp(problem.motion.q[problem.rows, j]))
        # A ripple of period P passes at |v|/P Hz: under the band's cutoff at the
        # joint's typical speed, and at least two periods over the travel.
        speed = float(np.median(np.abs(problem.motion.v[problem.rows, j])))
        lower = max(speed / problem.cutoff, 1e-6)
        return super().Bounds(problem) | {"period": (lower, max(0.5 * travel, 2 * lower))}

    def Grid(self, problem):
        lo, hi = self.Bounds(problem)["period"]
        # The fit's error is many-valleyed in P: the grid steps by 2 % so that a
        # local search starts in the right valley.
        return [{"period": P} for P in np.geomspace(lo, hi, max(
            2, int(np.ceil(np.log(hi / lo) / np.log(1.02))) + 1))]

    def Columns(self, problem, values, motion):
        j = self.JointIndex(problem)
        phase = 2 * np.pi * motion.q[:, j] / values["period"]
        return np.concatenate([JointColumn(problem, j, f((k + 1) * phase))
                               for k in range(HARMONICS) for f in (np.cos, np.sin)],
                              axis=2)

    def Insert(self, parts):
        plant = parts.plant
        joint = plant.GetJointByName(self.target)
        block = parts.builder.AddSystem(TorqueRippleBlock(
            plant.num_positions(), plant.num_velocities(), joint.position_start(),
            joint.velocity_start()))
        block.set_name(f"torque_ripple_{self.target}")
        parts.builder.Connect(plant.get_state_output_port(), block.get_input_port())
        parts.AddGeneralizedForce(block.get_output_port())
        return ContextSetter(block, lambda context, values: block.SetRipple(
            context, values["period"], [values[n] for n in _RippleNames()]))
