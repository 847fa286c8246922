"""A single-joint actuator test stand: an actuator model driving the test-stand
joint (`assets/test_stand`: a 2 kg arm with its load inertia, with or without
gravity), excited by a programme, with optional external torque pulses, logged
in the one log format."""

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    LogVectorOutput,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from drakeloop.assets import FindAsset
from drakeloop.diagrams.actuator.excitation import DisturbancePulses, Programme
from drakeloop.errors import InputError
from drakeloop.logs import ColumnSpec
from drakeloop.systems.actuators.dc_motor import DcMotor
from drakeloop.systems.actuators.ideal_actuator import IdealActuator
from drakeloop.systems.actuators.pd_actuator import PdActuator
from drakeloop.systems.actuators.series_elastic_actuator import SeriesElasticActuator

JOINT = "stand_joint"
ACTUATORS = ("ideal", "pd", "dc_motor", "sea")


def MakeActuator(kind: str, period: float, **parameters):
    """One-joint actuator model by name; `parameters` go to its constructor."""
    if kind == "ideal":
        return IdealActuator(1, **parameters)
    if kind == "pd":
        return PdActuator(1, **parameters)
    if kind == "dc_motor":
        return DcMotor(1, **parameters)
    if kind == "sea":
        return SeriesElasticActuator(1, period, **parameters)
    raise InputError(f"unknown actuator '{kind}'; known: {ACTUATORS}")


def CollectStandLog(actuator, *, programme="gait", duration=240.0, rate=400.0,
                    seed=0, gravity=True, disturbance=5.0, time_step=5e-4,
                    offset=0.3):
    """Runs the stand and returns (table, columns) sampled at `rate`.

    Args:
        actuator: an actuator system with `command`, `state`, `effort` (one joint).
        programme: see `excitation.PROGRAMMES`.
        disturbance: N·m, magnitude of the external torque pulses (0: none).
    """
    rng = np.random.default_rng(seed)
    t, q_des = Programme(programme, duration, rate, rng, offset=offset)
    v_des = np.gradient(q_des, t)
    pulses = DisturbancePulses(t, rng, magnitude=disturbance) if disturbance else \
        np.zeros_like(t)
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(time_step))
    Parser(plant).AddModels(str(FindAsset("test_stand/test_stand.urdf")))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("stand"))
    if not gravity:
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    builder.AddSystem(actuator)
    command = builder.AddSystem(TrajectorySource(
        PiecewisePolynomial.FirstOrderHold(t, np.vstack([q_des, v_des,
                                                         np.zeros_like(t)]))))
    external = builder.AddSystem(TrajectorySource(
        PiecewisePolynomial.ZeroOrderHold(t, pulses[None, :])))
    builder.Connect(command.get_output_port(), actuator.GetInputPort("command"))
    builder.Connect(plant.get_state_output_port(), actuator.GetInputPort("state"))
    total = builder.AddSystem(Adder(2, 1))
    builder.Connect(actuator.GetOutputPort("effort"), total.get_input_port(0))
    builder.Connect(external.get_output_port(), total.get_input_port(1))
    builder.Connect(total.get_output_port(),
                    plant.get_applied_generalized_force_input_port())
    period = 1.0 / rate
    sinks = dict(state=LogVectorOutput(plant.get_state_output_port(), builder, period),
                 effort=LogVectorOutput(actuator.GetOutputPort("effort"), builder,
                                        period),
                 command=LogVectorOutput(command.get_output_port(), builder, period))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), [q_des[0]])
    if hasattr(actuator, "SetMotorPosition"):
        actuator.SetMotorPosition(actuator.GetMyMutableContextFromRoot(context),
                                  [q_des[0]])
    simulator.AdvanceTo(t[-1])
    log = {k: s.FindLog(context) for k, s in sinks.items()}
    n = min(len(l.sample_times()) for l in log.values())
    table = {"t": log["state"].sample_times()[:n],
             f"{JOINT}/position_command": log["command"].data()[0, :n],
             f"{JOINT}/velocity_command": log["command"].data()[1, :n],
             f"{JOINT}/position": log["state"].data()[0, :n],
             f"{JOINT}/velocity": log["state"].data()[1, :n],
             f"{JOINT}/effort": log["effort"].data()[0, :n]}
    import pandas as pd
    columns = {
        f"{JOINT}/position_command": ColumnSpec(f"{JOINT}/position_command", "rad",
                                                "input"),
        f"{JOINT}/velocity_command": ColumnSpec(f"{JOINT}/velocity_command", "rad/s",
                                                "input"),
        f"{JOINT}/position": ColumnSpec(f"{JOINT}/position", "rad", "measurement"),
        f"{JOINT}/velocity": ColumnSpec(f"{JOINT}/velocity", "rad/s", "measurement"),
        f"{JOINT}/effort": ColumnSpec(f"{JOINT}/effort", "N·m", "measurement")}
    return pd.DataFrame(table), columns
