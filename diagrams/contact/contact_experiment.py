"""The 1-D contact experiment of the cobot thesis (section 3.2), run on the impedance loop.

The tool starts `start_height` above the wooden block, the reference is held
`reference_depth` inside it, and the normal force is recorded for `duration` s.
"""

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pandas as pd
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import LogVectorOutput

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_metrics import (
    ComputeContactMetrics,
    ContactCost,
    ContactMetrics,
    CostWeights,
)
from drakeloop.diagrams.contact.contact_station import ROBOTS, ContactStation
from drakeloop.diagrams.contact.impedance_loop import ApplyEffects, MakeImpedanceLoop
from drakeloop.diagrams.meshcat_view import BodyOrigins, FramePoints
from drakeloop.errors import InputError, SimulationDiverged
from drakeloop.logs import ColumnSpec
from drakeloop.systems.arm_kinematics import ArmKinematics

# Beyond these the run is declared diverged (a real robot would protective-stop).
DIVERGENCE_LIMITS = dict(
    cartesian_velocity_command=5.0,   # m/s or rad/s, any component
    wrench=5000.0,                    # N, norm of the sensor's force reading
)


class Contact1dRun(NamedTuple):
    """What one run of the experiment gives."""

    log: pd.DataFrame                 # t + named signals (see `LogColumns`)
    columns: dict                     # column → ColumnSpec, for the sidecar
    metrics: ContactMetrics
    cost: float


def DivergenceMonitor(diagram, failures: list, period: float):
    """A simulator monitor on the loop `diagram` that stops the run when a signal
    blows up, appending the `SimulationDiverged` to `failures`. The state is
    checked after every step, the twist and the wrench at the controller's ticks
    (every `period` s), where the controller has read them already: reading the
    sensor between ticks costs an extra reaction-force pass in contact."""
    twist_port = diagram.GetOutputPort("cartesian_velocity_command") \
        if diagram.HasOutputPort("cartesian_velocity_command") else None
    wrench_port = diagram.GetOutputPort("wrench")
    state_port = diagram.GetOutputPort("state")

    def Fail(time, signal, value):
        failures.append(SimulationDiverged(time, signal, value))
        return EventStatus.ReachedTermination(None, str(failures[-1]))

    def Check(context):
        state = state_port.Eval(context)
        if not np.all(np.isfinite(state)):
            return Fail(context.get_time(), "state", float("nan"))
        ticks = context.get_time() / period
        if abs(ticks - round(ticks)) > 1e-6:
            return EventStatus.Succeeded()
        if twist_port is not None:
            twist = np.max(np.abs(twist_port.Eval(context)))
            if not twist < DIVERGENCE_LIMITS["cartesian_velocity_command"]:
                return Fail(context.get_time(), "cartesian_velocity_command", twist)
        force = np.linalg.norm(wrench_port.Eval(context)[:3])
        if not force < DIVERGENCE_LIMITS["wrench"]:
            return Fail(context.get_time(), "wrench", force)
        return EventStatus.Succeeded()

    return Check


CONTROLLERS = ("impedance", "qp")
LOGGED = ("state", "wrench", "interaction_wrench", "joint_velocity_command",
          "cartesian_velocity_command", "brake_factor", "net_actuation",
          "qp_status", "solve_time")


TUNABLE = dict(
    impedance=("stiffness", "damping", "force_gain", "brake_gain",
               "brake_release_factor"),
    qp=("stiffness", "damping", "virtual_mass"))


class ContactExperiment:
    """The experiment's diagram, built once; each `Run` only changes its Context
    (DESIGN.md rule 2): gains (`TUNABLE[controller]`) and the noise seed.

    Args:
        scenario: the run (validated by the loop's maker; not modified).
        controller: "impedance" (the seed's loop on the velocity-controlled arm)
            or "qp" (the operational-space QP on the torque-controlled arm).
        meshcat: drawn and recorded there if given (the caller publishes).
    """

    def __init__(self, scenario: ContactStation, controller: str = "impedance", *,
                 meshcat=None):
        if controller not in CONTROLLERS:
            raise InputError(f"controller '{controller}': known are {CONTROLLERS}")
        from drakeloop.diagrams.contact.qp_baseline import MakeQpContactLoop
        make = MakeImpedanceLoop if controller == "impedance" else MakeQpContactLoop
        self.scenario, self.controller, self._meshcat = scenario, controller, meshcat
        builder = DiagramBuilder()
        self._loop = builder.AddNamedSystem(f"{controller}_loop",
                                            make(scenario, meshcat=meshcat))
        period = scenario.controller_period
        self._loggers = {
            name: LogVectorOutput(self._loop.GetOutputPort(name), builder, period)
            for name in LOGGED if self._loop.HasOutputPort(name)}
        self._diagram = builder.Build()
        self._simulator = Simulator(self._diagram)
        self._failures = []
        monitor = DivergenceMonitor(
            self._loop, self._failures, scenario.controller_period)
        self._simulator.set_monitor(
            lambda root: monitor(self._loop.GetMyContextFromRoot(root)))
        self._initial = self._diagram.CreateDefaultContext()
        if meshcat is not None:
            plant = self._loop.GetSubsystemByName("plant")
            FramePoints(meshcat, BodyOrigins(plant, plant.GetMyContextFromRoot(
                self._initial)))

    def SetGains(self, context, gains: dict):
        """Puts `gains` (name → value, names from `TUNABLE`) in the loop's part
        of `context`."""
        unknown = set(gains) - set(TUNABLE[self.controller])
        if unknown:
            raise InputError(f"not tunable for '{self.controller}': {sorted(unknown)}; "
                             f"tunable: {TUNABLE[self.controller]}")
        if self.controller == "impedance":
            if not self._loop.HasSubsystemNamed("controller"):
                raise InputError("gains are set on the fused impedance controller: "
                                 "the scenario needs fused_controller: true")
            controller = self._loop.GetSubsystemByName("controller")
            controller.SetGains(controller.GetMyMutableContextFromRoot(context), **gains)
            return
        generator = self._loop.GetSubsystemByName("force_generator")
        sub = generator.GetMyMutableContextFromRoot(context)
        for name, index in (("stiffness", generator.stiffness_parameter_index()),
                            ("damping", generator.damping_parameter_index())):
            if name in gains:
                sub.get_mutable_numeric_parameter(index).SetFromVector(gains[name])
        if "virtual_mass" in gains:
            qp = self._loop.GetSubsystemByName("qp_controller")
            qp.SetParameter(qp.GetMyMutableContextFromRoot(context), "virtual_mass",
                            gains["virtual_mass"])

    def Run(self, gains: dict | None = None, *, seed: int | None = None,
            weights: CostWeights = CostWeights(),
            progress: Callable[[float], None] | None = None) -> Contact1dRun:
        """One run from the start pose with `gains`; `seed` draws the sensor
        noise (the scenario's seed when None).

        Raises:
            SimulationDiverged: with the time and the signal that blew up.
        """
        from pydrake.common import RandomGenerator
        context = self._initial.Clone()
        # first: it also resets every parameter without randomness to its default
        self._diagram.SetRandomContext(context, RandomGenerator(
            self.scenario.seed if seed is None else seed))
        ApplyEffects(self._loop, context)
        self.SetGains(context, gains or {})
        self._simulator.reset_context(context)
        self._failures.clear()
        duration = self.scenario.duration
        meshcat = self._meshcat
        if meshcat is not None:
            meshcat.StartRecording(set_visualizations_while_recording=False)
        self._simulator.Initialize()
        t = 0.0
        while t < duration - 1e-12:
            t = min(t + 0.25, duration)
            status = self._simulator.AdvanceTo(t)
            if status.reason() == status.ReturnReason.kReachedTerminationCondition:
                raise self._failures[-1]
            if progress is not None:
                progress(t)
        if meshcat is not None:
            meshcat.StopRecording()
            meshcat.PublishRecording()
        context = self._simulator.get_context()
        logs = {name: logger.FindLog(context) for name, logger in self._loggers.items()}
        log, columns = _LogTable(self.scenario, logs)
        metrics = ComputeContactMetrics(log["t"], log["normal_force"])
        return Contact1dRun(log, columns, metrics, ContactCost(metrics, weights))


def RunContact1d(scenario: ContactStation, *, meshcat=None,
                 weights: CostWeights = CostWeights(),
                 progress: Callable[[float], None] | None = None,
                 controller: str = "impedance") -> Contact1dRun:
    """Builds the loop, runs the experiment once with the scenario's gains and
    computes its metrics and cost (see `ContactExperiment`)."""
    return ContactExperiment(scenario, controller, meshcat=meshcat).Run(
        weights=weights, progress=progress)


def _LogTable(scenario, logs):
    """The run as one table in the drakeloop log format."""
    robot = ROBOTS[scenario.robot]
    kinematics = ArmKinematics(FindAsset(robot.urdf), robot.tool_frame)
    names = [kinematics.model.names[i] for i in range(1, kinematics.model.njoints)]
    n = len(names)
    state = logs["state"].data()
    t = logs["state"].sample_times()
    columns, data = {}, {"t": t}

    def Add(name, values, signal, unit, role):
        data[name] = values
        columns[name] = ColumnSpec(signal, unit, role)

    for i, joint in enumerate(names):
        Add(f"q_{joint}", state[i], f"{joint}/position", "rad", "measurement")
        Add(f"v_{joint}", state[n + i], f"{joint}/velocity", "rad/s",
            "measurement")
        if "joint_velocity_command" in logs:
            Add(f"vcmd_{joint}", logs["joint_velocity_command"].data()[i],
                f"{joint}/velocity_command", "rad/s", "input")
        Add(f"tau_{joint}", logs["net_actuation"].data()[i], f"{joint}/effort",
            "N·m", "input")
    p_WT = np.array([kinematics.ToolState(state[:n, k], state[n:, k]).p_WF
                     for k in range(len(t))]).T
    for i, axis in enumerate("xyz"):
        Add(f"tcp_{axis}", p_WT[i], f"tcp/position_{axis}", "m", "measurement")
    labels = ("fx", "fy", "fz", "tx", "ty", "tz")
    units = ("N",) * 3 + ("N·m",) * 3
    for i, (label, unit) in enumerate(zip(labels, units)):
        Add(f"ft_{label}", logs["wrench"].data()[i], f"ft_sensor/{label}", unit,
            "measurement")
        Add(f"interaction_{label}", logs["interaction_wrench"].data()[i],
            f"controller/interaction_wrench_{label}", unit, "internal")
    twist_labels = ("vx", "vy", "vz", "wx", "wy", "wz")
    for i, label in enumerate(twist_labels if "cartesian_velocity_command" in logs
                              else ()):
        Add(f"xdot_cmd_{label}", logs["cartesian_velocity_command"].data()[i],
            f"controller/cartesian_velocity_command_{label}",
            "m/s" if i < 3 else "rad/s", "internal")
    if "brake_factor" in logs:
        Add("brake_factor", logs["brake_factor"].data()[0],
            "controller/brake_factor", "1", "internal")
    if "qp_status" in logs:
        Add("qp_status", logs["qp_status"].data()[0], "controller/qp_status", "1",
            "internal")
        Add("qp_solve_time", logs["solve_time"].data()[0],
            "controller/qp_solve_time", "s", "internal")
    Add("normal_force", -logs["interaction_wrench"].data()[2],
        "controller/normal_force", "N", "internal")
    # A discrete plant's sampled outputs (the reaction forces the sensor reads)
    # hold no value before its first step: the log starts after it.
    table = pd.DataFrame(data)
    table = table[table["t"] >= scenario.time_step].reset_index(drop=True)
    return table, columns
