"""The crawler diagram: IVK tracking on the floor, holding on to the wall, and a
tether slowing it."""

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain

from drakeloop.diagrams.crawler.crawler_loop import CrawlerStation, MakeCrawlerLoop
from drakeloop.systems.actuators.wheel_velocity_servo import (
    SetServoGains,
    WheelVelocityServo,
)


def _Drive(params, command, duration=3.0):
    loop = MakeCrawlerLoop(params)
    simulator = Simulator(loop.diagram)
    context = simulator.get_mutable_context()
    loop.diagram.GetInputPort("command").FixValue(context, command)
    samples = []
    for t in np.arange(0.1, duration + 1e-9, 0.1):
        simulator.AdvanceTo(t)
        samples.append(loop.diagram.GetOutputPort("velocity").Eval(context))
    plant_context = loop.plant.GetMyContextFromRoot(context)
    pose = loop.plant.EvalBodyPoseInWorld(plant_context, loop.base)
    return np.array(samples), pose


def test_wheel_servo_reference_ramps_and_stops_at_the_windup_band():
    servo = WheelVelocityServo(num_wheels=1, period=0.01, ki=5.0, torque_limit=2.0)
    simulator = Simulator(servo)
    context = simulator.get_mutable_context()
    servo.GetInputPort("wheel_speed_command").FixValue(context, [2.0])
    servo.GetInputPort("wheel_position").FixValue(context, [0.0])
    simulator.AdvanceTo(0.015)  # the updates at t = 0 and 0.01: φ_ref = 2 · 2 h
    np.testing.assert_allclose(context.get_discrete_state_vector().value(), [0.04])
    np.testing.assert_allclose(servo.GetOutputPort("desired_state").Eval(context),
                               [0.04, 2.0])
    simulator.AdvanceTo(0.5)  # the wheel stuck at 0: φ_ref stops at τ_max / K_i
    np.testing.assert_allclose(context.get_discrete_state_vector().value(), [0.4])


def _ServoedWheel(load):
    """One wheel (J = 1e-4 kg·m²) under the servo at 5 ms, a load torque `load`."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=0.005, discrete_contact_approximation="sap"), builder)
    wheel = plant.AddRigidBody("wheel", SpatialInertia(
        1.0, np.zeros(3), UnitInertia(1e-4, 1e-4, 1e-4)))
    joint = plant.AddJoint(RevoluteJoint("spin", plant.world_frame(),
                                         wheel.body_frame(), [0.0, 0.0, 1.0]))
    actuator = plant.AddJointActuator("motor", joint, effort_limit=2.0)
    SetServoGains([actuator], kp=0.5, ki=5.0)
    plant.Finalize()
    servo = builder.AddSystem(WheelVelocityServo(num_wheels=1, period=0.005))
    angle = builder.AddSystem(MatrixGain(np.array([[1.0, 0.0]])))
    builder.Connect(plant.get_state_output_port(), angle.get_input_port())
    builder.Connect(angle.get_output_port(), servo.GetInputPort("wheel_position"))
    builder.Connect(servo.GetOutputPort("desired_state"),
                    plant.get_desired_state_input_port(plant.GetModelInstanceByName(
                        "DefaultModelInstance")))
    builder.ExportInput(servo.GetInputPort("wheel_speed_command"), "command")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.GetInputPort("command").FixValue(context, [4.0])
    plant.get_applied_generalized_force_input_port().FixValue(
        plant.GetMyContextFromRoot(context), [-load])
    simulator.AdvanceTo(3.0)
    q, v = plant.GetMyContextFromRoot(context).get_discrete_state_vector().value()
    reference = servo.GetMyContextFromRoot(context).get_discrete_state_vector()
    return v, reference.value()[0] - q


def test_wheel_servo_integral_holds_the_speed_under_load():
    speed, lag = _ServoedWheel(load=0.5)
    assert speed == pytest.approx(4.0, abs=1e-3)  # PI: no steady-state error
    # K_i (φ_ref − φ) = load, on the φ_ref the plant's last step used: one
    # update (h φ̇_cmd = 0.005 · 4 rad) behind the servo's state
    assert lag - 0.005 * 4.0 == pytest.approx(0.5 / 5.0, rel=0.02)


def test_wheel_servo_torque_limit_lets_an_overload_win():
    speed, lag = _ServoedWheel(load=3.0)  # more than τ_max = 2 N·m
    assert speed < 0.0  # the load turns the wheel backwards
    assert lag == pytest.approx(2.0 / 5.0, abs=0.01)  # at the anti-windup band


def test_ivk_tracks_a_straight_command_on_the_floor():
    """Within 2 % (0.8 % measured): the wheels sink into the steel under 135 N of
    adhesion (Drake's compliant point contact), so they roll on a slightly
    smaller radius."""
    velocity, pose = _Drive(CrawlerStation(), [0.1, 0.0])
    settled = velocity[10:]
    assert np.mean(settled[:, 0]) == pytest.approx(0.1, rel=0.02)
    assert np.max(np.abs(settled[:, 1])) < 0.01
    assert abs(pose.translation()[1]) < 0.005  # straight along x


def test_ivk_turns_on_the_spot():
    velocity, _ = _Drive(CrawlerStation(), [0.0, 1.0])
    assert np.mean(velocity[10:, 1]) == pytest.approx(1.0, rel=0.03)
    assert np.max(np.abs(velocity[10:, 0])) < 0.02


def test_the_magnets_hold_it_on_the_wall_and_without_them_it_falls():
    velocity, pose = _Drive(CrawlerStation(surface="wall",
                                          servo_integral_limit=np.inf), [0.1, 0.0])
    assert pose.translation()[0] == pytest.approx(0.053, abs=0.005)  # on the wall
    assert pose.translation()[2] > 1.25  # drove up from 1 m at ≈ 0.1 m/s
    _, fallen = _Drive(CrawlerStation(surface="wall", adhesion=0.0), [0.1, 0.0], 1.0)
    assert fallen.translation()[2] < 0.5  # free fall: ½ g t² ≈ 4.9 m in 1 s


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_the_servo_integral_limit_lets_gravity_slow_the_climb(direction):
    """Above its integral limit τ_I the P term carries the rest of the load: each
    wheel carries L = m g r / 2 (7 kg) up the wall, so the crawler falls short by
    r (L − τ_I) / K_p, climbing or descending. The band is held one step behind
    the wheel, which moves the integral by K_i h v / r: solved for v,
    v = (v_cmd − r (L − τ_I) / K_p) / (1 + K_i h / K_p)."""
    velocity, _ = _Drive(CrawlerStation(surface="wall", servo_integral_limit=0.3),
                         [0.1 * direction, 0.0])
    r, kp, ki, h = 0.025, 0.5, 5.0, 0.005
    load = 7.0 * 9.81 * r / 2
    expected = (0.1 * direction - r * (load - 0.3) / kp) / (1 + ki * h / kp)
    assert np.mean(velocity[10:, 0]) == pytest.approx(expected, rel=0.02)


def test_a_tether_pulling_down_the_wall_slows_the_climb():
    free, _ = _Drive(CrawlerStation(surface="wall"), [0.1, 0.0])
    tethered, _ = _Drive(CrawlerStation(surface="wall", tether="constant",
                                       tether_force=40.0,
                                       tether_anchor=[0.05, 0.0, -30.0]), [0.1, 0.0])
    assert np.mean(tethered[10:, 0]) < np.mean(free[10:, 0])
