"""Actuator logs from a whole robot: every joint of a joint scenario, driven by
the scenario's actuator, follows its own excitation programme about the
scenario's working pose, as the actuator-net seed collected ANYmal's logs on the
robot itself. Gravity and the coupling between joints load each actuator
differently, which a single-joint stand does not."""

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from drakeloop.diagrams.actuator.excitation import Programme
from drakeloop.diagrams.joint.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    SimulateJointLoop,
)
from drakeloop.diagrams.joint.joint_station import JointStation, RobotUrdf
from drakeloop.errors import ScenarioError
from drakeloop.logs import ColumnSpec
from drakeloop.urdf import UrdfJoints


def ExcitationReference(scenario: JointStation, n: int, *, programme="mixed",
                        duration=120.0, rate=400.0, seed=0,
                        amplitude=0.5) -> PiecewisePolynomial:
    """Per joint, `programme` about `reference.offset` with `amplitude` ×
    `reference.amplitude` (rad), sampled at `rate` (Hz); each joint draws its
    own random stream."""
    r = scenario.reference
    if len(r.offset) != n or len(r.amplitude) != n:
        raise ScenarioError(f"reference: offset and amplitude need {n} values each")
    rows = []
    for i in range(n):
        rng = np.random.default_rng([seed, i])
        t, q = Programme(programme, duration, rate, rng, offset=r.offset[i],
                         amplitude=amplitude * r.amplitude[i])
        rows.append(q)
    return PiecewisePolynomial.FirstOrderHold(t, np.vstack(rows))


def SetInitialActuatorState(loop, context, q0):
    """Starts an actuator with internal state (the SEA's motor) at rest at q0."""
    actuator = loop.diagram.GetSubsystemByName("actuator") \
        if loop.diagram.HasSubsystemNamed("actuator") else None
    if actuator is not None and hasattr(actuator, "SetMotorPosition"):
        actuator.SetMotorPosition(actuator.GetMyMutableContextFromRoot(context), q0)


def ExciteJoints(scenario: JointStation, *, programme="mixed", duration=120.0,
                 rate=400.0, seed=0, amplitude=0.5):
    """Runs the excitation and returns (table, columns) sampled at `rate`, with
    `<joint>/position_command`, `position`, `velocity` and `effort` per joint.

    Raises:
        ScenarioError: the scenario has no actuator (`actuator.kind: controller`).
    """
    if scenario.actuator.kind == "controller":
        raise ScenarioError("actuator.kind: actuator logs need an actuator "
                            "(ideal, pd, dc_motor, sea or net), not 'controller'")
    n = len(UrdfJoints(RobotUrdf(scenario)))
    reference = ExcitationReference(scenario, n, programme=programme,
                                    duration=duration, rate=rate, seed=seed,
                                    amplitude=amplitude)
    loop = MakeJointLoop(scenario, reference=reference, log_period=1.0 / rate)
    q0 = reference.value(0.0).ravel()
    context = CreateLoopContext(loop, initial_position=q0)
    SetInitialActuatorState(loop, context, q0)
    table, columns = SimulateJointLoop(loop, context, reference.end_time())
    renamed = {}
    for joint in loop.joints:
        old, new = f"{joint}/position_reference", f"{joint}/position_command"
        renamed[old] = new
        columns[new] = ColumnSpec(new, columns.pop(old).unit, "input")
    return table.rename(columns=renamed), columns
