"""Peg-in-hole insertion on the impedance loop: arm6 with a peg on its flange
above a hole in a compliant fixture (`InsertionStation`).

    search ─► impedance controller ─► servo ─► plant (hydroelastic) ─► ft_sensor
      ▲                ▲                         │                        │
      └──── state ─────┴─────────────────────────┴────── wrench ◄─────────┘

`MakeInsertionLoop` builds it with the nominal insertion (`SpiralSearchInsertion`)
or a motion of the caller's; `RunInsertion` runs an episode until the peg is in
(at `success_depth` with the interaction force under `force_limit`) or the
duration ends.
"""

import collections
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd
from pydrake import symbolic
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder, EventStatus
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Demultiplexer,
    Gain,
    LogVectorOutput,
    MatrixGain,
    SymbolicVectorSystem,
)

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_experiment import DivergenceMonitor
from drakeloop.diagrams.contact.contact_station import ROBOTS
from drakeloop.diagrams.contact.impedance_loop import (
    AddArmStation,
    ApplyEffects,
    BuildImpedanceLoop,
)
from drakeloop.diagrams.insertion.gear_stage import AddGearStage
from drakeloop.diagrams.insertion.hole_fixture import AddHoleFixture, BelievedTop
from drakeloop.diagrams.insertion.insertion_station import (
    InsertionStation,
    ValidateInsertionStation,
)
from drakeloop.diagrams.meshcat_view import FramePoints
from drakeloop.effects.base import ContextSetter
from drakeloop.errors import InputError
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers.insertion_observation import (
    CONTROL_PERIOD,
    CORRECTION_INCREMENT,
    CORRECTION_LIMIT,
    STIFFNESS_INCREMENT,
    InsertionObservation,
    StiffnessScale,
)
from drakeloop.systems.controllers.onnx_policy import LoadOnnx, OnnxPolicy
from drakeloop.systems.controllers.spiral_search_insertion import (
    SpiralSearchInsertion,
)

CONTACT_MODEL = "hydroelastic_with_fallback"


def _World(scenario):
    add = AddGearStage if scenario.part == "sun_gear" else AddHoleFixture
    return lambda plant, scene_graph: add(plant, scenario)


def NominalInsertion(scenario: InsertionStation) -> SpiralSearchInsertion:
    """The search-and-insert reference of the scenario's `search` parameters,
    starting at the tool's start pose."""
    station = AddArmStation(DiagramBuilder(), scenario, torque_controlled=True,
                            world=_World(scenario), contact_model=CONTACT_MODEL)
    s = scenario.search
    return SpiralSearchInsertion(
        station.kinematics, station.geometry.X_WT0, BelievedTop(scenario),
        approach_speed=s.approach_speed, press_depth=s.press_depth,
        pitch=s.spiral_pitch, spiral_speed=s.spiral_speed,
        spiral_radius=s.spiral_radius, drop=s.drop, insert_speed=s.insert_speed,
        insert_depth=scenario.success_depth, period=s.period,
        wiggle_angle=s.wiggle_angle, wiggle_frequency=s.wiggle_frequency)


def ResidualInsertion(scenario: InsertionStation) -> Diagram:
    """The nominal insertion with a correction added to its reference position:
    input `pose_correction` (3,) m in W (a residual policy's), Drake's
    primitives (no Python per tick); outputs as the nominal's."""
    builder = DiagramBuilder()
    nominal = builder.AddNamedSystem("nominal", NominalInsertion(scenario))
    to_pose = builder.AddNamedSystem("correction_to_pose", MatrixGain(
        np.vstack([np.eye(3), np.zeros((4, 3))])))
    pose = builder.AddNamedSystem("corrected_pose", Adder(2, 7))
    builder.Connect(nominal.GetOutputPort("desired_pose"), pose.get_input_port(0))
    builder.Connect(to_pose.get_output_port(), pose.get_input_port(1))
    builder.ExportInput(nominal.GetInputPort("estimated_state"), "estimated_state")
    builder.ExportInput(to_pose.get_input_port(), "pose_correction")
    builder.ExportOutput(pose.get_output_port(), "desired_pose")
    for name in ("desired_velocity", "phase"):
        builder.ExportOutput(nominal.GetOutputPort(name), name)
    diagram = builder.Build()
    diagram.set_name("residual_insertion")
    return diagram


def MakeInsertionLoop(scenario: InsertionStation, *, meshcat=None,
                      motion=None, residual=False, policy=None,
                      variable_impedance=False) -> Diagram:
    """The impedance loop of `MakeImpedanceLoop` (its subsystems and exported
    outputs) in the insertion world, validated here. Its reference: `motion` (a
    system with `desired_pose` and `desired_velocity` outputs starting at the
    tool's start pose), or the nominal insertion, with the input port
    `pose_correction` (`ResidualInsertion`) if `residual`, or corrected by the
    trained policy in the folder `policy` (its `policy.onnx`; `PolicyLoop`).
    `variable_impedance`: the controller's input `stiffness_scale` (6,) is the
    loop's too (a residual policy's stiffness action)."""
    ValidateInsertionStation(scenario)
    if policy is not None:
        return PolicyLoop(scenario, policy, meshcat=meshcat)
    if motion is None:
        motion = ResidualInsertion(scenario) if residual else NominalInsertion(scenario)
    loop = BuildImpedanceLoop(scenario, meshcat=meshcat, motion=motion,
                              world=_World(scenario), contact_model=CONTACT_MODEL,
                              variable_stiffness=variable_impedance)
    loop.effect_values.append(_PegInertia(loop, scenario))
    return loop


def _PegInertia(loop: Diagram, scenario: InsertionStation):
    """The (handle, values) pair of `ApplyEffects` that gives the peg body its
    true inertia (`PegParams`) in the plant's Context; the URDF's, as the
    controller's model, stays the plant's default."""
    plant = loop.GetSubsystemByName("plant")
    robot = ROBOTS[scenario.robot]
    peg = plant.GetBodyByName(robot.tool_body)
    M_default = peg.default_spatial_inertia()
    p_BoBcm = M_default.get_com()
    I_Bcm = M_default.Shift(p_BoBcm).CalcRotationalInertia()
    p = scenario.peg
    M_true = SpatialInertia.MakeFromCentralInertia(
        p.mass_scale * M_default.get_mass(),
        p_BoBcm + [p.com_offset_x, p.com_offset_y, p.com_offset_z],
        I_Bcm * p.mass_scale)

    def Set(context, _):
        peg.SetSpatialInertiaInBodyFrame(context, M_true)
    return ContextSetter(plant, Set), {}


def PolicyLoop(scenario: InsertionStation, policy, *, meshcat=None) -> Diagram:
    """The residual loop with its `pose_correction` from a trained policy
    (`drakeloop insertion train`'s `policy.onnx` in the folder `policy`) run
    by onnxruntime every `CONTROL_PERIOD`, as `learning.insertion.env` runs it
    step by step: `InsertionObservation` → `OnnxPolicy` (its state r, the
    running sum of the actions within ±1) → the correction ×`CORRECTION_LIMIT`
    → `pose_correction`. A variable-impedance policy (6 outputs) also moves the
    stiffness: r's last three are the exponent e → `StiffnessScale` (a
    `SymbolicVectorSystem`) → `stiffness_scale`. The loop's outputs, and
    `pose_correction` (m) (and `stiffness_scale`). One difference: the
    controller takes each new correction one controller period after the
    policy computes it (Drake's discrete updates at one instant all read the
    state before it), where the environment applies it at once.

    Raises:
        FileNotFoundError: the folder has no `policy.onnx`.
        InputError: the network has neither 3 nor 6 outputs.
    """
    builder = DiagramBuilder()
    robot = ROBOTS[scenario.robot]
    loaded = LoadOnnx(Path(policy) / "policy.onnx")
    n_action = loaded.outputs
    if n_action not in (3, 6):
        raise InputError(f"{loaded.path}: an insertion policy has 3 outputs (the "
                         f"correction) or 6 (and the stiffness), not {n_action}")
    variable = n_action == 6
    network = OnnxPolicy(loaded, CONTROL_PERIOD, increment=np.repeat(
        [CORRECTION_INCREMENT, STIFFNESS_INCREMENT], 3)[:n_action])
    loop = builder.AddNamedSystem("loop", MakeInsertionLoop(
        scenario, meshcat=meshcat, residual=True, variable_impedance=variable))
    observation = builder.AddNamedSystem("observation", InsertionObservation(
        ArmKinematics(FindAsset(robot.urdf), robot.tool_frame), BelievedTop(scenario)))
    for name in ("state", "interaction_wrench", "desired_pose"):
        builder.Connect(loop.GetOutputPort(name), observation.GetInputPort(name))
    builder.AddNamedSystem("policy", network)
    bounds = builder.AddNamedSystem("action_bounds", ConstantVectorSource(
        np.repeat([-1.0, 1.0], n_action)))
    builder.Connect(observation.get_output_port(), network.GetInputPort("observation"))
    builder.Connect(bounds.get_output_port(), network.GetInputPort("bounds"))
    split = builder.AddNamedSystem("action_split", Demultiplexer([3, n_action - 3])
                                   if variable else Demultiplexer([3]))
    builder.Connect(network.GetOutputPort("action"), split.get_input_port())
    correction = builder.AddNamedSystem("correction", Gain(CORRECTION_LIMIT, 3))
    builder.Connect(split.get_output_port(0), correction.get_input_port())
    builder.Connect(correction.get_output_port(), loop.GetInputPort("pose_correction"))
    for i in range(loop.num_output_ports()):
        port = loop.get_output_port(i)
        builder.ExportOutput(port, port.get_name())
    builder.ExportOutput(correction.get_output_port(), "pose_correction")
    if variable:
        exponent = symbolic.MakeVectorVariable(3, "e")
        stiffness = builder.AddNamedSystem("stiffness_scale", SymbolicVectorSystem(
            input=exponent, output=StiffnessScale(exponent, exp=symbolic.exp)))
        builder.Connect(split.get_output_port(1), stiffness.get_input_port())
        builder.Connect(stiffness.get_output_port(), loop.GetInputPort("stiffness_scale"))
        builder.ExportOutput(stiffness.get_output_port(), "stiffness_scale")
    diagram = builder.Build()
    diagram.set_name("insertion_policy_loop")
    diagram.effect_values = loop.effect_values
    return diagram


def FrameHole(meshcat, scenario: InsertionStation) -> None:
    """Meshcat's camera on a close view of the peg above the hole."""
    hole = BelievedTop(scenario)
    FramePoints(meshcat, [hole - [0.03, 0.03, 0.03], hole + [0.03, 0.03, 0.05]],
                min_radius=0.08)


def Inserted(scenario: InsertionStation, top: float, tip, force: float) -> bool:
    """The task's success: the peg's tip (m, world) `success_depth` below the
    fixture's top `top` (m) with the interaction force's norm `force` (N) at
    most `force_limit`."""
    return top - tip[2] >= scenario.success_depth and force <= scenario.force_limit


class PeakForce:
    """The episode's peak interaction force, fed the force's norm `Add(time,
    force)` at every plant step: `peak` (N), the largest mean over the last
    `force_window` s (a force sensor's band), and `step_peak` (N), the largest at
    one step. Counted from the controller's first tick, before which the
    interaction wrench is the sensor's raw reading (the peg's weight).

    The window, because a stiff first touch lasts about one plant step and its
    value there grows as the step shrinks: on the nominal insertion (hole 1.5 mm
    off) 108, 175, 267 and 369 N at 1, 0.5, 0.25 and 0.125 ms, while the largest
    10 ms mean stays at 41–43 N (the press during the search)."""

    def __init__(self, scenario: InsertionStation):
        self._window, self._start = scenario.force_window, scenario.controller_period
        self._samples = collections.deque()  # (time, force) within the window
        self._sum = 0.0
        self.peak = self.step_peak = 0.0

    def Add(self, time: float, force: float) -> None:
        if time < self._start:
            return
        if self._samples and time <= self._samples[-1][0]:  # the same step again
            self._sum -= self._samples.pop()[1]
        self._samples.append((time, force))
        self._sum += force
        while self._samples[0][0] <= time - self._window * (1 - 1e-9):
            self._sum -= self._samples.popleft()[1]
        self.peak = max(self.peak, self._sum / len(self._samples))
        self.step_peak = max(self.step_peak, force)


class InsertionRun(NamedTuple):
    """One episode: `success` the peg reached `success_depth` below the
    fixture's top with the interaction force under `force_limit`, at `time` s
    (None if not); `peak_force` N, the largest mean of the interaction force's
    norm over `force_window`, and `step_peak_force` N, its largest at one plant
    step (`PeakForce`);
    `depth` m, the tip's deepest below the top; `log` the tip position (m)
    and the interaction force's norm (N) every `log_period` s (and a
    policy's correction of the reference, m, and with variable impedance the
    factor on the x, y, z stiffness)."""

    success: bool
    time: float | None
    peak_force: float
    step_peak_force: float
    depth: float
    log: pd.DataFrame


def RunInsertion(scenario: InsertionStation, *, meshcat=None, motion=None,
                 policy=None, log_period=0.01) -> InsertionRun:
    """Runs one episode of `MakeInsertionLoop` (stopping at success), of the
    nominal insertion, a `motion` or a trained `policy` (its folder); with
    `meshcat`, drawn and recorded there (the caller saves `StaticHtml()`).

    Raises:
        SimulationDiverged: a signal blew up (the time and the signal named).
    """
    builder = DiagramBuilder()
    loop = builder.AddNamedSystem("loop", MakeInsertionLoop(
        scenario, meshcat=meshcat, motion=motion, policy=policy))
    logged = [name for name in ("state", "interaction_wrench", "pose_correction",
                                "stiffness_scale") if loop.HasOutputPort(name)]
    sinks = {name: LogVectorOutput(loop.GetOutputPort(name), builder, log_period)
             for name in logged}
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    ApplyEffects(loop, context)
    robot = ROBOTS[scenario.robot]
    kinematics = ArmKinematics(FindAsset(robot.urdf), robot.tool_frame)
    n = kinematics.n
    top = BelievedTop(scenario)[2]
    state_port = loop.GetOutputPort("state")
    force_port = loop.GetOutputPort("interaction_wrench")
    failures, success, peak = [], [], PeakForce(scenario)
    diverged = DivergenceMonitor(loop, failures, scenario.controller_period)

    def Monitor(root_context):
        loop_context = loop.GetMyContextFromRoot(root_context)
        status = diverged(loop_context)
        if failures:
            return status
        force = float(np.linalg.norm(force_port.Eval(loop_context)[:3]))
        peak.Add(root_context.get_time(), force)
        x = state_port.Eval(loop_context)
        tip = kinematics.ToolState(x[:n], x[n:]).p_WF
        if Inserted(scenario, top, tip, force):
            success.append((root_context.get_time(), top - tip[2]))
            return EventStatus.ReachedTermination(None, "the peg is in")
        return EventStatus.Succeeded()

    simulator.set_monitor(Monitor)
    if meshcat is not None:
        FrameHole(meshcat, scenario)
        meshcat.StartRecording(set_visualizations_while_recording=False)
    simulator.AdvanceTo(scenario.duration)
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
    if failures:
        raise failures[0]
    state = sinks["state"].FindLog(context)
    wrench = sinks["interaction_wrench"].FindLog(context)
    x = state.data()
    tips = np.array([kinematics.ToolState(x[:n, k], x[n:, k]).p_WF
                     for k in range(x.shape[1])])
    forces = np.linalg.norm(wrench.data()[:3], axis=0)
    t = state.sample_times()
    log = pd.DataFrame(dict(t=t, tip_x=tips[:, 0], tip_y=tips[:, 1],
                            tip_z=tips[:, 2], force=forces))
    for name, column in (("pose_correction", "correction"),
                         ("stiffness_scale", "stiffness_scale")):
        if name in sinks:
            for axis, row in zip("xyz", sinks[name].FindLog(context).data()):
                log[f"{column}_{axis}"] = row
    depth = float(top - tips[:, 2].min())
    if success:
        (time, depth_at_success), = success
        return InsertionRun(True, time, peak.peak, peak.step_peak,
                            max(depth, depth_at_success), log)
    return InsertionRun(False, None, peak.peak, peak.step_peak, depth, log)
