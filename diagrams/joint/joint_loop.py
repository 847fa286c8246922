"""A robot from a URDF under a joint-level controller, with effects, as a Diagram.

The joint-space counterpart of `impedance_loop`: what the gap workflow replays
logs on and what hidden-effect tests and the demo generate logs from.

    reference ─► CascadedPositionController ─► effort ─► [actuator effects] ─► B ─┐
                        ▲                                                         ▼
           measured_state ◄─ S ◄─ [+ sensor offsets] ◄─ plant ◄─ Σ generalized forces
                                                          ▲          (friction, offsets,
                                                          └───────── transmissions)

Efforts enter through the plant's `applied_generalized_force` port, so the URDF
needs no transmissions; rotors added by transmission effects are measured and
driven instead of their links, as a drive with a motor encoder is.
"""

from typing import NamedTuple

import numpy as np
import pandas as pd
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import (
    Adder,
    Demultiplexer,
    LogVectorOutput,
    MatrixGain,
    Multiplexer,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from drakeloop.descriptions import PopulatePackages, UnknownPackageHint
from drakeloop.diagrams.effect_parts import EffectParts
from drakeloop.diagrams.joint.joint_station import (
    CheckEffectTarget,
    CheckJointCounts,
    JointStation,
    RobotFile,
    RobotUrdf,
)
from drakeloop.effects import MakeEffect
from drakeloop.errors import ScenarioError, SimulationDiverged
from drakeloop.logs import ColumnSpec
from drakeloop.systems.controllers.cascaded_position_controller import (
    CascadedPositionController,
)
from drakeloop.urdf import WORLD, RootLink, UnitsOf, UrdfJoints

DIVERGENCE_POSITION = 1e3  # m or rad: beyond it a run is declared diverged
# s between divergence checks: reading the state after every plant step cost a
# third of a test stand's simulation at four plant steps a millisecond
DIVERGENCE_CHECK_PERIOD = 0.005


class JointLoop(NamedTuple):
    diagram: object
    plant: MultibodyPlant
    joints: list  # names of the actuated one-DoF joints, in order
    joint_types: list  # "revolute" | "prismatic"
    effects: list  # Effect objects, in scenario order
    handles: dict  # effect key → handle with Set(root_context, values)
    controller: CascadedPositionController | None
    sinks: dict  # "state", "effort", "controller_output", "reference" → VectorLogSink
    scenario: JointStation


def _Selection(plant, joints, rotors) -> np.ndarray:
    """S: plant state → measured [q; v] of the joints (rotor side where present)."""
    n = len(joints)
    nq = plant.num_positions()
    S = np.zeros((2 * n, nq + plant.num_velocities()))
    for i, name in enumerate(joints):
        joint = plant.GetJointByName(rotors[name][1] if name in rotors else name)
        S[i, joint.position_start()] = 1.0
        S[n + i, nq + joint.velocity_start()] = 1.0
    return S


def MakeJointLoop(scenario: JointStation, *, reference=None, effort=None,
                  log_period=None) -> JointLoop:
    """Builds the loop of `scenario` with its effects.

    Args:
        reference: PiecewisePolynomial (n,) of position references, or a
            System with a `desired_position` (n,) output (a `DmpSource` or
            `RhythmicDmpSource`, closed loop only); default the scenario's
            multisine. Ignored when `effort` is given.
        effort: PiecewisePolynomial (n,) of commanded efforts (open loop: no
            controller).
        log_period: s, sample period of the sinks (default: the time step).
    """
    urdf = RobotUrdf(scenario)
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(scenario.time_step))
    plant.set_name("plant")
    parser = Parser(plant)
    PopulatePackages(parser.package_map(), RobotFile(scenario), scenario.robot_packages)
    try:
        (instance,) = parser.AddModels(str(urdf))
    except RuntimeError as e:  # Drake's parser: the user's file, not our bug
        raise ScenarioError(f"robot: Drake cannot load {scenario.robot}: "
                            f"{UnknownPackageHint(str(e))}") from None
    root = RootLink(urdf)
    if root != WORLD:  # else the URDF welds itself to the world
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(root))
    plant.mutable_gravity_field().set_gravity_vector(scenario.gravity)
    joints = [name for name, _ in UrdfJoints(urdf)]
    types = [t for _, t in UrdfJoints(urdf)]
    n = len(joints)
    CheckJointCounts(scenario, joints)  # before the lists are indexed by joint
    parts = EffectParts(builder, plant, instance, scenario.controller_period)
    effects = [MakeEffect(e.name, e.target) for e in scenario.effects]
    for i, effect in enumerate(effects):
        CheckEffectTarget(i, effect, joints, plant.HasBodyNamed, urdf)
    for effect in effects:
        effect.ModifyPlant(parts)
    plant.Finalize()
    handles = {}
    for effect in effects:
        handles[effect.key] = effect.Insert(parts)

    actuator = None
    if effort is not None:
        controller = None
        command = builder.AddSystem(TrajectorySource(effort)).get_output_port()
    elif scenario.actuator.kind != "controller":
        controller = None
        if hasattr(reference, "GetOutputPort"):
            raise ScenarioError(f"actuator.kind {scenario.actuator.kind}: a reference "
                                "system drives the controller only (actuator.kind: "
                                "controller)")
        if reference is None:
            reference = MultisineReference(scenario, n)
        source = builder.AddSystem(TrajectorySource(
            _WithRates(reference, n)))
        source.set_name("reference")
        actuator = builder.AddSystem(_MakeActuator(scenario, n))
        actuator.set_name("actuator")
        builder.Connect(source.get_output_port(), actuator.GetInputPort("command"))
        command = actuator.GetOutputPort("effort")
    else:
        c = scenario.controller
        if not c.position_gain:
            raise ScenarioError("controller: a closed-loop run needs "
                                "controller.position_gain")
        controller = builder.AddSystem(
            CascadedPositionController(n, scenario.controller_period))
        controller.set_name("controller")
        if reference is None:
            reference = MultisineReference(scenario, n)
        if hasattr(reference, "GetOutputPort"):  # a System, e.g. a movement primitive
            source = builder.AddSystem(reference)
            reference_port = source.GetOutputPort("desired_position")
        else:
            source = builder.AddSystem(TrajectorySource(reference))
            reference_port = source.get_output_port()
        source.set_name("reference")
        builder.Connect(reference_port, controller.GetInputPort("position_reference"))
        command = controller.GetOutputPort("effort")

    # Effort path: per-joint actuator stages, then into generalized forces.
    B = _Selection(plant, joints, parts.rotors)[n:, plant.num_positions():].T
    applied = _ActuatorPath(builder, command, joints, parts.stages)
    to_forces = builder.AddSystem(MatrixGain(B))
    builder.Connect(applied, to_forces.get_input_port())
    forces = [to_forces.get_output_port(), *parts.forces]
    total = builder.AddSystem(Adder(len(forces), plant.num_velocities()))
    for i, port in enumerate(forces):
        builder.Connect(port, total.get_input_port(i))
    builder.Connect(total.get_output_port(),
                    plant.get_applied_generalized_force_input_port())

    # Measurement path.
    state = plant.get_state_output_port()
    if parts.offsets:
        offset = builder.AddSystem(Adder(1 + len(parts.offsets), state.size()))
        builder.Connect(state, offset.get_input_port(0))
        for i, port in enumerate(parts.offsets):
            builder.Connect(port, offset.get_input_port(i + 1))
        state = offset.get_output_port()
    select = builder.AddSystem(MatrixGain(_Selection(plant, joints, parts.rotors)))
    select.set_name("measured_state")
    builder.Connect(state, select.get_input_port())
    if controller is not None:
        builder.Connect(select.get_output_port(),
                        controller.GetInputPort("estimated_state"))
    if actuator is not None:
        builder.Connect(select.get_output_port(), actuator.GetInputPort("state"))

    period = log_period or scenario.time_step
    sinks = dict(state=LogVectorOutput(select.get_output_port(), builder, period),
                 effort=LogVectorOutput(command, builder, period))
    if controller is not None:
        sinks["controller_output"] = LogVectorOutput(
            controller.GetOutputPort("controller_output"), builder, period)
    if effort is None:
        sinks["reference"] = LogVectorOutput(
            reference_port if controller is not None else source.get_output_port(),
            builder, period)
    builder.ExportOutput(select.get_output_port(), "measured_state")
    diagram = builder.Build()
    diagram.set_name("joint_loop")
    return JointLoop(diagram, plant, joints, types, effects, handles, controller,
                     sinks, scenario)


def _WithRates(reference, n):
    """[q_ref; q̇_ref; 0] (3n) from a position reference: an actuator's command."""
    breaks = reference.get_segment_times()
    q = np.hstack([reference.value(t) for t in breaks])
    v = np.hstack([reference.EvalDerivative(t, 1) for t in breaks])
    return PiecewisePolynomial.FirstOrderHold(
        breaks, np.vstack([q, v, np.zeros((n, len(breaks)))]))


def _MakeActuator(scenario, n):
    from drakeloop.systems.actuators.actuator_net import ActuatorNet
    from drakeloop.systems.actuators.actuator_net_model import LoadModel
    from drakeloop.systems.actuators.dc_motor import DcMotor
    from drakeloop.systems.actuators.ideal_actuator import IdealActuator
    from drakeloop.systems.actuators.pd_actuator import PdActuator
    from drakeloop.systems.actuators.series_elastic_actuator import (
        SeriesElasticActuator,
    )
    a = scenario.actuator
    if a.kind == "net":
        model = LoadModel(a.model)
        return ActuatorNet(model, n, model.sample_period)
    if a.kind == "sea":
        return SeriesElasticActuator(n, scenario.controller_period, **a.parameters)
    classes = dict(ideal=IdealActuator, pd=PdActuator, dc_motor=DcMotor)
    return classes[a.kind](n, **a.parameters)


def _ActuatorPath(builder, command, joints, stages):
    if not stages:
        return command
    n = len(joints)
    split = builder.AddSystem(Demultiplexer(n, 1))
    join = builder.AddSystem(Multiplexer(n))
    builder.Connect(command, split.get_input_port())
    for i, joint in enumerate(joints):
        port = split.get_output_port(i)
        for input_port, output_port in stages.get(joint, []):
            builder.Connect(port, input_port)
            port = output_port
        builder.Connect(port, join.get_input_port(i))
    return join.get_output_port()


def MultisineReference(scenario: JointStation, n: int) -> PiecewisePolynomial:
    """The scenario's multisine, phases from its seed, sampled at the time step."""
    r = scenario.reference
    if not r.amplitude:
        raise ScenarioError("reference: a generated run needs reference.amplitude")
    rng = np.random.default_rng(scenario.seed)
    t = np.arange(0.0, scenario.duration + 2 * scenario.time_step,
                  scenario.time_step)
    phases = rng.uniform(0, 2 * np.pi, (n, len(r.frequencies)))
    q = np.zeros((n, len(t)))
    for i in range(n):
        for f, phase in zip(r.frequencies, phases[i]):
            q[i] += r.amplitude[i] / len(r.frequencies) * (
                np.sin(2 * np.pi * f * t + phase) - np.sin(phase))
        q[i] += r.offset[i]
    return PiecewisePolynomial.FirstOrderHold(t, q)


def SetEffectValues(loop: JointLoop, root_context, values: dict[str, dict]):
    """Sets effect parameters in `root_context`: effect key → {param: value}."""
    for key, params in values.items():
        loop.handles[key].Set(root_context, params)


def ScenarioEffectValues(loop: JointLoop) -> dict[str, dict]:
    return {effect.key: dict(config.parameters)
            for effect, config in zip(loop.effects, loop.scenario.effects)}


def CreateLoopContext(loop: JointLoop, *, initial_position=None, values=None):
    """A fresh Context with the scenario's controller gains and effect values."""
    context = loop.diagram.CreateDefaultContext()
    c = loop.scenario.controller
    if loop.controller is not None:
        loop.controller.SetGains(
            loop.controller.GetMyMutableContextFromRoot(context),
            position_gain=c.position_gain, velocity_gain=c.velocity_gain,
            effort_gain=c.effort_gain, output_limit=c.output_limit)
    SetEffectValues(loop, context, ScenarioEffectValues(loop) | (values or {}))
    if initial_position is not None:
        plant = loop.plant
        plant_context = plant.GetMyMutableContextFromRoot(context)
        for name, q0 in zip(loop.joints, initial_position):
            _SetJointPosition(plant, plant_context, name, q0)
        for name, q0 in zip(loop.joints, initial_position):
            rotor = f"rotor_joint_{name}"  # a transmission effect's rotor
            if plant.HasJointNamed(rotor):
                _SetJointPosition(plant, plant_context, rotor, q0)
    return context


def _SetJointPosition(plant, plant_context, name, value):
    joint = plant.GetJointByName(name)
    positions = plant.GetPositions(plant_context)
    positions[joint.position_start()] = value
    plant.SetPositions(plant_context, positions)


def SimulateJointLoop(loop: JointLoop, context,
                      duration: float) -> tuple[pd.DataFrame, dict]:
    """Runs the loop from `context` for `duration` s; returns its log table and
    column specs (`LoopTable`).

    Raises:
        SimulationDiverged: a position beyond `DIVERGENCE_POSITION` or not finite
            (checked every `DIVERGENCE_CHECK_PERIOD` s, and when the simulator
            fails).
    """
    for sink in loop.sinks.values():
        sink.FindMutableLog(context).Clear()
    simulator = Simulator(loop.diagram, context)
    state_port = loop.diagram.GetOutputPort("measured_state")
    failures, next_check = [], [context.get_time()]
    succeeded = EventStatus.Succeeded()

    def Check(root_context):
        if root_context.get_time() < next_check[0]:
            return succeeded
        next_check[0] = root_context.get_time() + DIVERGENCE_CHECK_PERIOD
        x = state_port.Eval(root_context)
        worst = float(np.abs(x[:len(loop.joints)]).max())  # NaN if any is
        if not worst < DIVERGENCE_POSITION:
            failures.append(SimulationDiverged(root_context.get_time(),
                                               "measured_state", worst))
            return EventStatus.ReachedTermination(None, str(failures[-1]))
        return succeeded

    simulator.set_monitor(Check)
    try:
        simulator.AdvanceTo(duration)
    except RuntimeError as e:
        if failures:
            raise failures[0] from None
        raise SimulationDiverged(context.get_time(), f"simulator ({e})",
                                 float("nan")) from e
    if failures:
        raise failures[0]
    return LoopTable(loop, context)


def LoopTable(loop: JointLoop, context) -> tuple[pd.DataFrame, dict]:
    """The sinks of `loop` as a log table (t + signals) and its column specs."""
    n = len(loop.joints)
    state = loop.sinks["state"].FindLog(context)
    t = state.sample_times()
    table = {"t": t}
    columns = {}
    c = loop.scenario.controller
    for i, (joint, kind) in enumerate(zip(loop.joints, loop.joint_types)):
        p, e = UnitsOf(kind)
        signals = [("position", state.data()[i], p, "measurement"),
                   ("velocity", state.data()[n + i], f"{p}/s", "measurement"),
                   ("effort", loop.sinks["effort"].FindLog(context).data()[i], e,
                    "input" if "reference" not in loop.sinks else "measurement")]
        if "controller_output" in loop.sinks:
            signals.append(
                ("controller_output",
                 loop.sinks["controller_output"].FindLog(context).data()[i],
                 c.output_unit, "internal"))
        if "reference" in loop.sinks:
            signals.append(
                ("position_reference",
                 loop.sinks["reference"].FindLog(context).data()[i], p, "input"))
        for kind_name, values, unit, role in signals:
            name = f"{joint}/{kind_name}"
            table[name] = values
            columns[name] = ColumnSpec(name, unit, role)
    return pd.DataFrame(table), columns
