"""Free-space tracking: from the contact experiment's start pose the tool follows
a time-optimal path, under the seed's impedance loop or the QP baseline.

The path goes through tool poses above the surface (`OFFSETS` from the start, the
orientation kept), each solved to joint angles; toppra times the joint path
under `LIMITS` (`optimisation.trajectory_timing`), and its forward kinematics,
sampled every 10 ms, is the tool's reference. The run lasts the path and
`SETTLE` more seconds; the score is the tool's position error to the timed path.
"""

import dataclasses
from typing import NamedTuple

import numpy as np
import pandas as pd
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput
from pydrake.trajectories import PiecewisePose

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_experiment import CONTROLLERS, DivergenceMonitor
from drakeloop.diagrams.contact.contact_station import ROBOTS, ContactStation
from drakeloop.diagrams.contact.impedance_loop import MakeImpedanceLoop, StartGeometry
from drakeloop.diagrams.contact.qp_baseline import MakeQpContactLoop
from drakeloop.diagrams.joint.trajectory_timing import Limits, TimedPath, TimePath
from drakeloop.errors import InputError
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.robot_dynamics import PinocchioRobot

OFFSETS = np.array([[0.0, 0.0, 0.0], [0.10, 0.05, 0.10], [0.0, 0.15, 0.15],
                    [-0.05, 0.05, 0.05]])  # m, in W, from the start pose
SETTLE = 1.0  # s
SAMPLE = 0.01  # s


def TrackingLimits(robot: PinocchioRobot) -> Limits:
    """A third of the URDF's joint speed, 3 rad/s², 60 % of its torque."""
    return Limits(robot.velocity_limit / 3, np.full(robot.n, 3.0),
                  0.6 * robot.effort_limit)


class TrackingRun(NamedTuple):
    log: pd.DataFrame  # t, tool position and reference (m), error (m), torques
    path: TimedPath
    rmse: float  # m, tool position error over the path and the settling time
    peak_torque: np.ndarray  # (n,) N·m


def TrackingPath(scenario: ContactStation) -> tuple[TimedPath, PiecewisePose]:
    """The timed joint path and the tool reference it gives."""
    robot_spec = ROBOTS[scenario.robot]
    urdf = FindAsset(robot_spec.urdf)
    kinematics = ArmKinematics(urdf, robot_spec.tool_frame)
    start = StartGeometry(scenario)
    q = [start.q0]
    R = start.X_WT0.rotation().matrix()
    for offset in OFFSETS[1:]:
        q.append(kinematics.SolveToolPose(R, start.X_WT0.translation() + offset,
                                          q[-1]))
    timed = TimePath(kinematics, np.array(q), TrackingLimits(kinematics))
    times = np.append(np.arange(0.0, timed.duration, SAMPLE), timed.duration)
    poses = []
    for t in times:
        tool = kinematics.ToolState(timed.trajectory.value(t).ravel(),
                                    np.zeros(kinematics.n))
        poses.append(RigidTransform(RotationMatrix(tool.R_WF), tool.p_WF))
    return timed, PiecewisePose.MakeLinear(list(times), poses)


def RunTracking(scenario: ContactStation, controller: str = "impedance") -> TrackingRun:
    """Runs the tracking task; `scenario.motion_period` is set to the controller
    period (a 10 Hz reference would dominate the error)."""
    if controller not in CONTROLLERS:
        raise InputError(f"controller '{controller}': known are {CONTROLLERS}")
    timed, reference = TrackingPath(scenario)
    run = dataclasses.replace(scenario, motion_period=scenario.controller_period,
                              duration=timed.duration + SETTLE)
    make = MakeImpedanceLoop if controller == "impedance" else MakeQpContactLoop
    builder = DiagramBuilder()
    loop = builder.AddNamedSystem(f"{controller}_loop",
                                  make(run, trajectory=reference))
    period = run.controller_period
    loggers = {name: LogVectorOutput(loop.GetOutputPort(name), builder, period)
               for name in ("state", "net_actuation")}
    diagram = builder.Build()
    simulator = Simulator(diagram)
    failures = []
    monitor = DivergenceMonitor(loop, failures, period)
    simulator.set_monitor(lambda root: monitor(loop.GetMyContextFromRoot(root)))
    status = simulator.AdvanceTo(run.duration)
    if status.reason() == status.ReturnReason.kReachedTerminationCondition:
        raise failures[-1]
    context = simulator.get_context()
    state = loggers["state"].FindLog(context)
    effort = loggers["net_actuation"].FindLog(context).data()
    spec = ROBOTS[run.robot]
    kinematics = ArmKinematics(FindAsset(spec.urdf), spec.tool_frame)
    n = kinematics.n
    t = state.sample_times()
    actual = np.array([kinematics.ToolState(x[:n], x[n:]).p_WF
                       for x in state.data().T])
    desired = np.array([reference.GetPose(min(s, reference.end_time()))
                        .translation() for s in t])
    error = np.linalg.norm(actual - desired, axis=1)
    log = pd.DataFrame({"t": t, **{f"tcp_{a}": actual[:, i] for i, a in
                                   enumerate("xyz")},
                        **{f"ref_{a}": desired[:, i] for i, a in enumerate("xyz")},
                        "error": error})
    return TrackingRun(log, timed, float(np.sqrt(np.mean(error ** 2))),
                       np.max(np.abs(effort), axis=1))
