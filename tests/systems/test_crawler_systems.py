"""The crawler's systems: IVK by hand, the tether's pull, the noisy velocity
sensor and the tracking reward."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex, SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drakeloop.learning.crawler.reward import GaussianMixtureReward
from drakeloop.systems.controllers.inverse_velocity_kinematics import (
    BaseVelocity,
    InverseVelocityKinematics,
    WheelSpeeds,
)
from drakeloop.systems.disturbances.tether_force import TetherForce
from drakeloop.systems.sensors.base_velocity_sensor import BaseVelocitySensor


def test_ivk_pure_translation_and_pure_rotation_by_hand():
    # 0.1 m/s straight: both wheels 0.1 / 0.025 = 4 rad/s
    np.testing.assert_allclose(WheelSpeeds(0.1, 0.0), [4.0, 4.0])
    # 1 rad/s on the spot: ∓ L ω / 2r = ∓ 0.14 / 0.05 = ∓ 2.8 rad/s
    np.testing.assert_allclose(WheelSpeeds(0.0, 1.0), [-2.8, 2.8])
    # and the forward kinematics undo it (eqs. 2.8, 2.9)
    np.testing.assert_allclose(BaseVelocity(*WheelSpeeds(0.13, -0.4)), [0.13, -0.4])


def test_ivk_system_clips_to_the_wheel_limit():
    ivk = InverseVelocityKinematics(wheel_speed_limit=5.0)
    context = ivk.CreateDefaultContext()
    ivk.GetInputPort("command").FixValue(context, [0.2, 1.0])  # 8 ∓ 2.8 rad/s
    np.testing.assert_allclose(
        ivk.GetOutputPort("wheel_speed_command").Eval(context), [5.0, 5.0])


def _Plant():
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("crawler", SpatialInertia.SolidBoxWithMass(
        7.0, 0.35, 0.35, 0.2))
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    return plant, body


def _Tether(**kwargs):
    plant, body = _Plant()
    tether = TetherForce(plant, body.index(), **kwargs)
    context = tether.CreateDefaultContext()
    poses = [RigidTransform(), RigidTransform([3.0, 0.0, 4.0])]  # body 1 at (3, 0, 4)
    tether.GetInputPort("body_poses").FixValue(context, poses)
    return tether, context


def test_tether_pulls_towards_the_anchor_with_its_magnitude():
    tether, context = _Tether(magnitude=20.0, anchor=(0.0, 0.0, 0.0))
    (force,) = tether.GetOutputPort("spatial_forces").Eval(context)
    assert int(force.body_index) == 1
    # from (3, 0, 4) towards the origin: −(3, 0, 4)/5 · 20 N
    np.testing.assert_allclose(force.F_Bq_W.translational(), [-12.0, 0.0, -16.0])
    np.testing.assert_allclose(force.F_Bq_W.rotational(), np.zeros(3))


def test_tether_impulse_every_100_control_steps():
    tether, context = _Tether(magnitude=20.0, anchor=(0.0, 0.0, 0.0), mode="impulse",
                              impulse_every=100, control_period=0.05)
    on = []
    for step in range(250):
        context.SetTime(step * 0.05 + 0.01)  # inside each control step
        on.append(tether.Magnitude(context) > 0)
    assert [i for i, x in enumerate(on) if x] == [0, 100, 200]


def test_sinusoidal_tether_never_pushes():
    tether, context = _Tether(magnitude=10.0, mode="sinusoidal", period=2.0)
    values = []
    for t in np.linspace(0, 4, 81):
        context.SetTime(t)
        values.append(tether.Magnitude(context))
    assert min(values) >= 0.0 and max(values) == pytest.approx(10.0)
    with pytest.raises(ValueError, match="tether mode 'pulse'"):
        TetherForce(_Plant()[0], BodyIndex(1), mode="pulse")


def test_a_tethered_free_body_accelerates_towards_the_anchor_at_f_over_m():
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    body = plant.AddRigidBody("crawler", SpatialInertia.SolidBoxWithMass(
        7.0, 0.35, 0.35, 0.2))
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    tether = builder.AddSystem(TetherForce(plant, body.index(), magnitude=14.0,
                                           anchor=(30.0, 0.0, 0.0)))
    builder.Connect(plant.get_body_poses_output_port(), tether.GetInputPort("body_poses"))
    builder.Connect(tether.GetOutputPort("spatial_forces"),
                    plant.get_applied_spatial_force_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.5)
    context = plant.GetMyContextFromRoot(simulator.get_context())
    p = plant.EvalBodyPoseInWorld(context, body).translation()
    # 14 N on 7 kg along +x: x = ½ · 2 m/s² · (0.5 s)² = 0.25 m
    np.testing.assert_allclose(p, [0.25, 0.0, 0.0], atol=1e-6)


def test_velocity_sensor_adds_its_bias_and_noise():
    sensor = BaseVelocitySensor(bias_amplitude=(0.01, 0.05), bias_period=8.0)
    context = sensor.CreateDefaultContext()
    sensor.GetInputPort("velocity").FixValue(context, [0.1, 0.2])
    context.SetTime(2.0)  # a quarter period: the bias at its peak
    np.testing.assert_allclose(
        sensor.GetOutputPort("measured_velocity").Eval(context), [0.11, 0.25])
    sensor.GetInputPort("noise").FixValue(context, [0.001, -0.002])
    np.testing.assert_allclose(
        sensor.GetOutputPort("measured_velocity").Eval(context), [0.111, 0.248])


def test_reward_is_one_at_zero_error_and_the_mixture_by_hand():
    assert GaussianMixtureReward(0.0, 0.0) == 1.0
    # v off by σ_v = √0.001: r_v = 0.9 e⁻¹ + 0.1 e^(−1/100); ω exact
    expected = 0.9 * np.exp(-1.0) + 0.1 * np.exp(-0.01)
    assert GaussianMixtureReward(np.sqrt(0.001), 0.0) == pytest.approx(expected)
    assert 0.0 < GaussianMixtureReward(1.0, 3.0) < 1e-3
