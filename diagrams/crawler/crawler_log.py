"""A crawler drive, logged in the drakeloop log format: what a real crawler's
recorder would hold, for the gap workflow's diff-drive mode
(`assets/scenarios/crawler_wall.yaml`).

The crawler follows a programme of commands under IVK (a new random [v, ω] every
`hold` seconds); every control period the log takes the wheel speeds and torques
(encoders, motor currents), the velocity sensor's [v̂, ω̂] and the pose in the
surface plane (`diagrams.mobile.diff_drive_base`: on the wall e1 up, e2 = −y).
"""

from pathlib import Path

import numpy as np
import pandas as pd
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.crawler.crawler_loop import WHEELS, CrawlerStation, MakeCrawlerLoop
from drakeloop.errors import InputError
from drakeloop.logs import ColumnSpec, WriteLog

COLUMNS = {
    "left_speed": ColumnSpec("left_wheel/velocity", "rad/s", "measurement"),
    "right_speed": ColumnSpec("right_wheel/velocity", "rad/s", "measurement"),
    "left_torque": ColumnSpec("left_wheel/effort", "N·m", "measurement"),
    "right_torque": ColumnSpec("right_wheel/effort", "N·m", "measurement"),
    "v": ColumnSpec("base/linear_velocity", "m/s", "measurement"),
    "w": ColumnSpec("base/angular_velocity", "rad/s", "measurement"),
    "x": ColumnSpec("base/x", "m", "measurement"),
    "y": ColumnSpec("base/y", "m", "measurement"),
    "yaw": ColumnSpec("base/yaw", "rad", "measurement"),
}


def PlaneAxes(surface: str) -> np.ndarray:
    """(2, 3): the surface plane's axes e1, e2 in the world."""
    if surface == "floor":
        return np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    return np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])


def DriveCrawler(params: CrawlerStation, path, *, duration=120.0, hold=3.0,
                 max_speed=0.15, max_turn=0.6, seed=0) -> Path:
    """Simulates `duration` s of random commands and writes the log to `path`
    (.csv or .parquet, with its sidecar); returns the path."""
    if duration < 2 * hold:
        raise InputError(f"duration {duration} s: at least two commands of {hold} s")
    loop = MakeCrawlerLoop(params)
    diagram, plant = loop.diagram, loop.plant
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.SetRandomContext(context, RandomGenerator(seed))
    rng = np.random.default_rng(seed)
    command_port = diagram.GetInputPort("command")
    measured = diagram.GetOutputPort("measured_velocity")
    plant_context = plant.GetMyContextFromRoot(context)
    wheels = [plant.GetJointByName(f"{w}_joint") for w in WHEELS[:2]]
    axes = PlaneAxes(params.surface)
    rows = []
    h = params.control_period
    for k in range(int(round(duration / h)) + 1):
        if k % int(round(hold / h)) == 0:
            command = [rng.uniform(-max_speed, max_speed), rng.uniform(-max_turn, max_turn)]
            command_port.FixValue(context, command)
        simulator.AdvanceTo(k * h)
        pose = plant.EvalBodyPoseInWorld(plant_context, loop.base)
        heading = axes @ pose.rotation().matrix()[:, 0]
        torque = plant.get_net_actuation_output_port().Eval(plant_context)
        rows.append([k * h, *[j.get_angular_rate(plant_context) for j in wheels],
                     *torque, *measured.Eval(context), *(axes @ pose.translation()),
                     np.arctan2(heading[1], heading[0])])
    table = pd.DataFrame(rows, columns=["t", *COLUMNS])
    table["yaw"] = np.unwrap(table["yaw"].to_numpy())
    return WriteLog(table, path, COLUMNS)
