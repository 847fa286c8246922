"""The effect blocks and the cascaded controller against values worked out by hand."""

import math

import pytest

from drakeloop.systems.controllers.cascaded_position_controller import (
    CascadedPositionController,
)
from drakeloop.systems.effects.actuator_delay import ActuatorDelay
from drakeloop.systems.effects.effort_limit import EffortLimit
from drakeloop.systems.effects.first_order_lag import FirstOrderLag
from drakeloop.systems.effects.joint_friction import JointFriction
from drakeloop.systems.effects.transmission_coupling import TransmissionCoupling


def _Tick(system, context):
    update = system.EvalUniquePeriodicDiscreteUpdate(context)
    for group in range(update.num_groups()):
        context.SetDiscreteState(group, update.get_vector(group).CopyToVector())


def test_joint_friction_is_stribeck_and_opposes_motion():
    dut = JointFriction(2, 2, velocity_index=1)
    assert dut.GetInputPort("state").size() == 4
    assert dut.GetOutputPort("generalized_force").size() == 2
    context = dut.CreateDefaultContext()
    dut.SetFriction(context, coulomb=2.0, static=5.0, stribeck_velocity=0.1,
                    smoothing_velocity=1e-4)
    port = dut.GetInputPort("state")
    for v, expected in [(0.1, -(2.0 + 3.0 * math.exp(-1.0))), (-1.0, 2.0),
                        (0.0, 0.0)]:
        port.FixValue(context, [0.0, 0.0, 0.0, v])
        force = dut.GetOutputPort("generalized_force").Eval(context)
        assert force[0] == 0.0
        assert force[1] == pytest.approx(expected, rel=1e-6)


def test_actuator_delay_interpolates_between_samples():
    dut = ActuatorDelay(1, period=0.01, max_delay=0.05)
    context = dut.CreateDefaultContext()
    dut.SetDelay(context, 0.025)  # two and a half samples
    u = dut.GetInputPort("u")
    outputs = []
    for k in range(6):
        u.FixValue(context, [float(k)])
        outputs.append(dut.GetOutputPort("y").Eval(context)[0])
        _Tick(dut, context)
    # y_k = u_{k-2.5} = k - 2.5 once the buffer holds the past (zeros before).
    assert outputs[3:] == pytest.approx([0.5, 1.5, 2.5])
    with pytest.raises(ValueError, match="delay must be in"):
        dut.SetDelay(context, 1.0)


def test_first_order_lag_step_response():
    h, T = 0.01, 0.05
    dut = FirstOrderLag(1, h)
    context = dut.CreateDefaultContext()
    dut.SetTimeConstant(context, T)
    dut.GetInputPort("u").FixValue(context, [1.0])
    for _ in range(10):
        _Tick(dut, context)
    # After 10 held steps: 1 − exp(−10h/T).
    assert context.get_discrete_state_vector().GetAtIndex(0) == pytest.approx(
        1 - math.exp(-10 * h / T))
    # Over the next period it puts out the continuous response's mean over it:
    # (1/h)∫ from 10h to 11h of (1 − exp(−t/T)) dt.
    mean = 1 - T / h * (math.exp(-10 * h / T) - math.exp(-11 * h / T))
    assert dut.GetOutputPort("y").Eval(context)[0] == pytest.approx(mean, rel=1e-12)


def test_effort_limit_clips_symmetrically():
    dut = EffortLimit(2)
    context = dut.CreateDefaultContext()
    dut.SetLimit(context, [1.0, 3.0])
    dut.GetInputPort("u").FixValue(context, [-2.0, 2.0])
    assert list(dut.GetOutputPort("y").Eval(context)) == [-1.0, 2.0]


def test_transmission_coupling_dead_zone_and_reaction():
    dut = TransmissionCoupling(2, 2, motor_index=1, link_index=0)
    context = dut.CreateDefaultContext()
    dut.SetCoupling(context, stiffness=100.0, damping=2.0, backlash=0.02)
    port = dut.GetInputPort("state")
    # Twist 0.005 inside the half gap 0.01: no torque at all.
    port.FixValue(context, [0.0, 0.005, 0.0, 1.0])
    assert list(dut.GetOutputPort("generalized_force").Eval(context)) == [0.0, 0.0]
    # Twist 0.03: 0.02 beyond the gap, relative speed 1 rad/s.
    port.FixValue(context, [0.0, 0.03, 0.0, 1.0])
    link, motor = dut.GetOutputPort("generalized_force").Eval(context)
    assert link == pytest.approx(100.0 * 0.02 + 2.0 * 1.0)
    assert motor == pytest.approx(-link)


def test_cascaded_controller_law_and_saturation():
    dut = CascadedPositionController(1, 0.001)
    assert dut.GetInputPort("estimated_state").size() == 2
    context = dut.CreateDefaultContext()
    dut.SetGains(context, position_gain=[10.0], velocity_gain=[2.0],
                 effort_gain=[3.0], output_limit=[5.0])
    dut.GetInputPort("position_reference").FixValue(context, [0.1])
    dut.GetInputPort("estimated_state").FixValue(context, [0.0, 0.2])
    _Tick(dut, context)
    u = 2.0 * (10.0 * 0.1 - 0.2)  # 1.6, inside the limit
    assert dut.GetOutputPort("controller_output").Eval(context)[0] == pytest.approx(u)
    assert dut.GetOutputPort("effort").Eval(context)[0] == pytest.approx(3.0 * u)
    dut.GetInputPort("position_reference").FixValue(context, [1.0])
    _Tick(dut, context)
    assert dut.GetOutputPort("controller_output").Eval(context)[0] == 5.0
