"""The actuator models against responses worked out by hand."""

import pytest

from drakeloop.systems.actuators.dc_motor import DcMotor
from drakeloop.systems.actuators.ideal_actuator import IdealActuator
from drakeloop.systems.actuators.pd_actuator import PdActuator
from drakeloop.systems.actuators.series_elastic_actuator import SeriesElasticActuator


def _Effort(system, command, state):
    context = system.CreateDefaultContext()
    system.GetInputPort("command").FixValue(context, command)
    system.GetInputPort("state").FixValue(context, state)
    return context, system.GetOutputPort("effort").Eval(context)


def test_all_models_share_the_command_interface():
    for system in (IdealActuator(2), PdActuator(2), DcMotor(2),
                   SeriesElasticActuator(2, 0.0025)):
        assert system.GetInputPort("command").size() == 6
        assert system.GetInputPort("state").size() == 4
        assert system.GetOutputPort("effort").size() == 2


def test_ideal_and_pd_step():
    # A 0.1 rad step with the joint at rest: Kp·0.1 + τ_ff.
    _, tau = _Effort(IdealActuator(1, kp=80.0, kd=2.0), [0.1, 0.0, 0.5], [0.0, 0.0])
    assert tau[0] == pytest.approx(80.0 * 0.1 + 0.5)
    # Moving at 1 rad/s towards it: the damping subtracts Kd·1.
    _, tau = _Effort(IdealActuator(1, kp=80.0, kd=2.0), [0.1, 0.0, 0.0], [0.0, 1.0])
    assert tau[0] == pytest.approx(8.0 - 2.0)
    # The PD actuator clips the same step at its limit.
    _, tau = _Effort(PdActuator(1, kp=800.0, kd=2.0, effort_limit=30.0),
                     [0.1, 0.0, 0.0], [0.0, 0.0])
    assert tau[0] == 30.0


def test_dc_motor_torque_speed_limit():
    motor = DcMotor(1, kp=1000.0, kd=0.0, stall_torque=20.0, no_load_speed=10.0)
    # At half the no-load speed, pushing along the motion: half the stall torque.
    _, tau = _Effort(motor, [1.0, 0.0, 0.0], [0.0, 5.0])
    assert tau[0] == pytest.approx(10.0)
    # Braking against the motion is limited by the stall torque only.
    _, tau = _Effort(motor, [-1.0, 0.0, 0.0], [0.0, 5.0])
    assert tau[0] == pytest.approx(-20.0)
    # Beyond the no-load speed it cannot push at all.
    _, tau = _Effort(motor, [1.0, 0.0, 0.0], [0.0, 12.0])
    assert tau[0] == 0.0


def test_series_elastic_spring_torque_and_dynamics():
    sea = SeriesElasticActuator(1, 0.001, spring_stiffness=300.0, delay=0.0,
                                friction=0.0, current_bandwidth=1e6)
    context = sea.CreateDefaultContext()
    sea.SetMotorPosition(context, [0.02])
    sea.GetInputPort("command").FixValue(context, [0.02, 0.0, 0.0])
    sea.GetInputPort("state").FixValue(context, [0.0, 0.0])
    # Spring deflection 0.02 rad: 6 N·m on the joint.
    assert sea.GetOutputPort("effort").Eval(context)[0] == pytest.approx(6.0)
    # One step: the motor's PD holds θ = q_des (no torque), the spring pulls it
    # back: θ̈ = −k·0.02 / J_m, integrated semi-implicitly over h.
    update = sea.EvalUniquePeriodicDiscreteUpdate(context).get_vector().value()
    J = 0.05
    dtheta = -0.001 * 6.0 / J
    assert update[1] == pytest.approx(dtheta, rel=1e-3)
    assert update[0] == pytest.approx(0.02 + 0.001 * dtheta, rel=1e-6)
    with pytest.raises(ValueError, match="unknown parameter"):
        sea.SetParameters(context, stiffness=1.0)
