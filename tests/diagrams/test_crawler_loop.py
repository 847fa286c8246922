"""The crawler diagram: IVK tracking on the floor, holding on to the wall, and a
tether slowing it."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.crawler_loop import CrawlerParams, MakeCrawlerLoop
from drakeloop.systems.actuators.wheel_velocity_servo import WheelVelocityServo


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


def test_wheel_servo_pi_by_hand():
    servo = WheelVelocityServo(num_wheels=1, period=0.01, kp=0.5, ki=5.0,
                               torque_limit=2.0)
    simulator = Simulator(servo)
    context = simulator.get_mutable_context()
    servo.GetInputPort("wheel_speed_command").FixValue(context, [2.0])
    servo.GetInputPort("wheel_speed").FixValue(context, [1.0])
    simulator.AdvanceTo(0.015)  # the updates at t = 0 and 0.01
    # e = 1 rad/s each time: I = 0.02, τ = 0.5 · 1 + 5 · 0.02 = 0.6 N·m
    np.testing.assert_allclose(context.get_discrete_state_vector().value(),
                               [0.02, 0.6])
    servo.GetInputPort("wheel_speed").FixValue(context, [-100.0])
    simulator.AdvanceTo(0.5)  # saturated, and the integral stops at τ_max / K_i
    np.testing.assert_allclose(context.get_discrete_state_vector().value(),
                               [0.4, 2.0])


def test_ivk_tracks_a_straight_command_on_the_floor():
    """Within 6 %: the wheels sink into the steel under 135 N of adhesion (Drake's
    compliant point contact), so they roll on a slightly smaller radius."""
    velocity, pose = _Drive(CrawlerParams(), [0.1, 0.0])
    settled = velocity[10:]
    assert np.mean(settled[:, 0]) == pytest.approx(0.1, rel=0.06)
    assert np.max(np.abs(settled[:, 1])) < 0.01
    assert abs(pose.translation()[1]) < 0.005  # straight along x


def test_ivk_turns_on_the_spot():
    velocity, _ = _Drive(CrawlerParams(), [0.0, 1.0])
    assert np.mean(velocity[10:, 1]) == pytest.approx(1.0, rel=0.1)
    assert np.max(np.abs(velocity[10:, 0])) < 0.02


def test_the_magnets_hold_it_on_the_wall_and_without_them_it_falls():
    velocity, pose = _Drive(CrawlerParams(surface="wall"), [0.1, 0.0])
    assert pose.translation()[0] == pytest.approx(0.053, abs=0.005)  # on the wall
    assert pose.translation()[2] > 1.25  # drove up from 1 m at ≈ 0.1 m/s
    _, fallen = _Drive(CrawlerParams(surface="wall", adhesion=0.0), [0.1, 0.0], 1.0)
    assert fallen.translation()[2] < 0.5  # free fall: ½ g t² ≈ 4.9 m in 1 s


def test_a_tether_pulling_down_the_wall_slows_the_climb():
    free, _ = _Drive(CrawlerParams(surface="wall"), [0.1, 0.0])
    tethered, _ = _Drive(CrawlerParams(surface="wall", tether="constant",
                                       tether_force=40.0,
                                       tether_anchor=[0.05, 0.0, -30.0]), [0.1, 0.0])
    assert np.mean(tethered[10:, 0]) < np.mean(free[10:, 0])
