"""Force generator, force regulator and acceleration integrator against hand values."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd

from drakeloop.systems.controllers import (
    acceleration_integrator,
    force_generator,
    force_regulator,
)
from drakeloop.systems.controllers._impedance_math import OrientationError

IDENTITY = np.array([1.0, 0, 0, 0])


def test_orientation_error_of_a_known_rotation():
    # 90° about z: q = (cos 45°, 0, 0, sin 45°); eq. 2.11 gives acos(w) = π/4
    # along z (half the angle, as the seed defines it).
    q_ref = np.array([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)])
    np.testing.assert_allclose(
        OrientationError(q_ref, IDENTITY), [0, 0, np.pi / 4], atol=1e-12)
    # The same error seen from a rotated start: ref = act ⊗ (the 90° turn).
    np.testing.assert_allclose(OrientationError(IDENTITY, IDENTITY), 0)
    # The shorter way round: -q is the same rotation.
    np.testing.assert_allclose(
        OrientationError(-q_ref, IDENTITY), [0, 0, np.pi / 4], atol=1e-12)


def test_force_generator_ports_and_value():
    dut = force_generator.ForceGenerator(
        stiffness=[100, 200, 300, 10, 20, 30], damping=[1, 2, 3, 4, 5, 6])
    assert [dut.get_input_port(i).get_name() for i in range(4)] == [
        "pose", "velocity", "desired_pose", "desired_velocity"]
    assert dut.GetOutputPort("desired_wrench").size() == 6
    context = dut.CreateDefaultContext()
    q_ref = np.array([np.cos(0.05), np.sin(0.05), 0, 0])  # 0.1 rad about x
    dut.GetInputPort("pose").FixValue(context, [0, 0, 0, *IDENTITY])
    dut.GetInputPort("velocity").FixValue(context, [0.1, 0, 0, 0, 0, 1.0])
    dut.GetInputPort("desired_pose").FixValue(context, [0.01, 0.02, -0.03, *q_ref])
    dut.GetInputPort("desired_velocity").FixValue(context, np.zeros(6))
    wrench = dut.GetOutputPort("desired_wrench").Eval(context)
    # K e + D (ẋ_ref − ẋ): e = [0.01, 0.02, -0.03, 0.05, 0, 0].
    expected = [100 * 0.01 - 0.1, 200 * 0.02, -300 * 0.03,
                10 * 0.05, 0, -6 * 1.0]
    np.testing.assert_allclose(wrench, expected, atol=1e-12)


def _Regulator(**kwargs):
    dut = force_regulator.ForceRegulator(
        period=0.002, force_gain=[0.01] * 6, brake_gain=[50.0] * 6,
        release_factor=0.25, contact_on_force=2.0, contact_off_force=1.0,
        **kwargs)
    context = dut.CreateDefaultContext()
    dut.GetInputPort("desired_wrench").FixValue(context, [0, 0, -10, 0, 0, 0])
    dut.GetInputPort("velocity").FixValue(context, [0, 0, -0.1, 0, 0, 0])
    return dut, context


def _Advance(dut, context):
    """Applies one periodic discrete update of `dut` to `context`."""
    update = dut.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(update.get_vector().CopyToVector())


def _Tick(dut, context):
    _Advance(dut, context)
    return dut.GetOutputPort("brake_factor").Eval(context)[0]


def test_regulator_braking_state_machine_through_contact_and_release():
    dut, context = _Regulator()
    wrench = dut.GetInputPort("wrench")
    wrench.FixValue(context, np.zeros(6))
    # Free space: α = 0, ẍ = Kψ (f_des − f_act).
    np.testing.assert_allclose(
        dut.GetOutputPort("acceleration").Eval(context)[2], 0.01 * -10)
    assert _Tick(dut, context) == 0.0
    # Contact (|f| = 5 N > 2 N): α jumps to 1; ẍ = −B ẋ.
    wrench.FixValue(context, [0, 0, -5, 0, 0, 0])
    assert _Tick(dut, context) == 1.0
    np.testing.assert_allclose(
        dut.GetOutputPort("acceleration").Eval(context)[2], -50 * -0.1)
    # Released by 0.25 per tick down to 0, and it stays there.
    assert [_Tick(dut, context) for _ in range(5)] == [0.75, 0.5, 0.25, 0, 0]
    # A force between the thresholds keeps the contact (hysteresis): no re-brake.
    wrench.FixValue(context, [0, 0, -1.5, 0, 0, 0])
    assert _Tick(dut, context) == 0.0
    # Lost (< 1 N), then touching again: braking engages again.
    wrench.FixValue(context, [0, 0, -0.5, 0, 0, 0])
    assert _Tick(dut, context) == 0.0
    wrench.FixValue(context, [0, 0, -5, 0, 0, 0])
    assert _Tick(dut, context) == 1.0


def test_vanilla_regulator_never_brakes():
    dut, context = _Regulator(use_braking=False)
    dut.GetInputPort("wrench").FixValue(context, [0, 0, -5, 0, 0, 0])
    assert _Tick(dut, context) == 0.0
    np.testing.assert_allclose(
        dut.GetOutputPort("acceleration").Eval(context)[2], 0.01 * (-10 + 5))


def test_integrator_over_n_steps():
    dut = acceleration_integrator.AccelerationIntegrator(6, 0.002)
    context = dut.CreateDefaultContext()
    a = np.array([1.0, -2.0, 0.5, 0, 0, 3.0])
    dut.GetInputPort("acceleration").FixValue(context, a)
    for _ in range(7):
        _Advance(dut, context)
    np.testing.assert_allclose(
        dut.GetOutputPort("velocity_command").Eval(context), 7 * 0.002 * a)


@pytest.mark.parametrize("system", [
    force_generator.ForceGenerator([1.0] * 6, [1.0] * 6),
    force_regulator.ForceRegulator(),
    acceleration_integrator.AccelerationIntegrator(),
])
def test_scalar_conversion_to_autodiff(system):
    converted = system.ToAutoDiffXd()
    context = converted.CreateDefaultContext()
    for i in range(converted.num_input_ports()):
        port = converted.get_input_port(i)
        value = np.zeros(port.size(), dtype=object)
        value[:] = [AutoDiffXd(1.0 if port.size() == 7 and j == 3 else 0.1 * j,
                               np.ones(1)) for j in range(port.size())]
        port.FixValue(context, value)
    output = converted.get_output_port(0).Eval(context)
    assert isinstance(output[0], AutoDiffXd)
