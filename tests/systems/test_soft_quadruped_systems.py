"""The soft quadruped's own blocks, each against values worked out by hand."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, VectorLogSink

from drakeloop.systems.actuators.pneumatic_chambers import PneumaticChambers
from drakeloop.systems.controllers.valve_sequence import ValveSequence
from drakeloop.systems.effects.play_hysteresis import PlayHysteresis
from drakeloop.systems.sensors.torso_tracker import TorsoTracker


def _Run(system, value, end, period):
    builder = DiagramBuilder()
    block = builder.AddSystem(system)
    source = builder.AddSystem(ConstantVectorSource(np.asarray(value, float)))
    builder.Connect(source.get_output_port(), block.get_input_port())
    sink = builder.AddSystem(VectorLogSink(block.get_output_port().size(), period))
    builder.Connect(block.get_output_port(), sink.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(end)
    log = sink.FindLog(simulator.get_context())
    return log.sample_times(), log.data()


def test_chambers_fill_and_vent_as_first_order_lags_of_their_own_time_constants():
    period, supply = 0.001, 40.0
    chambers = PneumaticChambers(2, supply, fill_time_constant=0.08,
                                 vent_time_constant=0.12, pwm_period=1 / 15,
                                 period=period)
    t, p = _Run(chambers, [1.0, 0.0], 0.3, period)
    # open from t = 0: n updates by 1 − e^(−T/τ) each → 40 (1 − e^(−nT/τ)) at t = nT
    k = np.searchsorted(t, 0.2 - 1e-9)
    assert p[0, k] == pytest.approx(supply * (1 - np.exp(-t[k] / 0.08)), rel=1e-9)
    assert np.all(p[1] == 0.0)  # shut from full vacuum: stays at 0 gauge


def test_a_duty_cycle_opens_the_valve_for_its_fraction_of_each_pwm_period():
    period, pwm = 0.001, 0.1
    chambers = PneumaticChambers(1, 40.0, 1e-6, 1e-6, pwm, period)  # instantaneous
    t, p = _Run(chambers, [0.3], 0.5, period)
    # an update at t sees the valve at t and sets p for (t, t + T]: open at
    # phases [0, 0.3) → p = 40 for samples whose previous update's phase < 0.3
    shown = p[0, 1:]
    phase = np.fmod(t[:-1] + 1e-9, pwm) / pwm
    np.testing.assert_allclose(shown, np.where(phase < 0.3, 40.0, 0.0), atol=1e-6)
    assert np.mean(shown) == pytest.approx(0.3 * 40.0, rel=0.02)


def test_play_hysteresis_follows_only_beyond_half_its_width():
    play = PlayHysteresis(1, width=4.0, period=0.1)
    context = play.CreateDefaultContext()
    outputs = []
    for u in (1.0, 3.0, 5.0, 4.0, 2.0, 0.0):  # up, then back down
        play.get_input_port().FixValue(context, [u])
        context.SetDiscreteState(play.EvalUniquePeriodicDiscreteUpdate(context).value())
        outputs.append(play.get_output_port().Eval(context)[0])
    # y = clip(y, u − 2, u + 2): 0 → 0 (|1| < 2), 1, 3, 3 (within 2 of 4), 3, 2
    np.testing.assert_allclose(outputs, [0.0, 1.0, 3.0, 3.0, 3.0, 2.0])


def test_valve_sequence_holds_each_pattern_for_one_period_and_repeats():
    sequence = ValveSequence([[1, 0], [0, 1], [1, 1]], period=0.35)
    context = sequence.CreateDefaultContext()
    for t, expected in ((0.0, [1, 0]), (0.349, [1, 0]), (0.35, [0, 1]), (0.7, [1, 1]),
                        (1.05, [1, 0]), (3 * 1.05 + 0.4, [0, 1])):
        context.SetTime(t)
        np.testing.assert_array_equal(sequence.get_output_port().Eval(context), expected)


def test_torso_tracker_reads_the_quaternion_and_planar_motion_of_its_body():
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("torso", SpatialInertia.SolidCubeWithDensity(1000.0, 0.1))
    plant.Finalize()
    tracker = TorsoTracker(plant, body.index())
    context = tracker.CreateDefaultContext()
    poses = [RigidTransform()] * plant.num_bodies()
    velocities = [SpatialVelocity.Zero()] * plant.num_bodies()
    yaw = 0.7
    poses[body.index()] = RigidTransform(RollPitchYaw(0.0, 0.0, yaw), [0.3, -0.2, 0.05])
    velocities[body.index()] = SpatialVelocity(w=[0, 0, 1.0], v=[0.01, 0.02, 0.03])
    tracker.GetInputPort("body_poses").FixValue(context, poses)
    tracker.GetInputPort("body_spatial_velocities").FixValue(context, velocities)
    np.testing.assert_allclose(tracker.GetOutputPort("orientation").Eval(context),
                               [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)], atol=1e-12)
    np.testing.assert_allclose(tracker.GetOutputPort("planar").Eval(context),
                               [0.3, -0.2, 0.01, 0.02], atol=1e-12)
