"""The joint velocity servo from Drake's primitives against its Python reference,
on a state and a command that wind it up into its anti-windup band and out."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from drakeloop.assets import FindAsset
from drakeloop.systems.actuators.joint_velocity_servo import JointVelocityServo
from drakeloop.systems.actuators.joint_velocity_servo_diagram import (
    JointVelocityServoDiagram,
)
from drakeloop.systems.arm_kinematics import ArmKinematics

URDF = FindAsset("arm6/arm6.urdf")
PERIOD = 0.001
Q0 = np.array([3.13, -1.49, 2.13, -2.2, -1.57, -1.58])
LIMIT = np.full(6, 0.02)  # rad


def _Run(servo, gravity_feedforward):
    """desired_state and actuation, sampled every period for 0.4 s, with the
    joints swinging ±0.1 rad and a command of 2 rad/s, then −2 rad/s."""
    builder = DiagramBuilder()
    builder.AddSystem(servo)
    t = np.linspace(0.0, 0.4, 81)
    phase = np.arange(6)[:, None]
    q = Q0[:, None] + 0.1 * np.sin(8.0 * t + phase)
    v = 0.8 * np.cos(8.0 * t + phase)
    state = builder.AddSystem(TrajectorySource(
        PiecewisePolynomial.FirstOrderHold(t, np.vstack([q, v]))))
    command = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
        [0.0, 0.2, 0.5], np.c_[np.full(6, 2.0), np.full(6, -2.0), np.full(6, -2.0)])))
    builder.Connect(state.get_output_port(), servo.GetInputPort("estimated_state"))
    builder.Connect(command.get_output_port(), servo.GetInputPort("velocity_command"))
    logs = [LogVectorOutput(servo.GetOutputPort(name), builder, PERIOD)
            for name in ("desired_state", "actuation")]
    probe = LogVectorOutput(state.get_output_port(), builder, PERIOD)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.4)
    context = simulator.get_context()
    return [log.FindLog(context).data() for log in [*logs, probe]]


@pytest.mark.parametrize("gravity_feedforward", [True, False])
def test_primitives_equal_the_python_servo(gravity_feedforward):
    reference = JointVelocityServo(ArmKinematics(URDF, "tcp"), PERIOD, LIMIT, Q0,
                                   gravity_feedforward)
    fast = JointVelocityServoDiagram(URDF, "base_link", PERIOD, LIMIT, Q0,
                                     gravity_feedforward)
    (desired, actuation, state), (desired_fast, actuation_fast, _) = (
        _Run(reference, gravity_feedforward), _Run(fast, gravity_feedforward))
    np.testing.assert_allclose(desired_fast, desired, rtol=0, atol=1e-12)
    np.testing.assert_allclose(actuation_fast, actuation, rtol=0, atol=1e-9)
    if gravity_feedforward:  # the shoulder and elbow hold the arm up
        assert np.abs(actuation[1:3]).min() > 1.0
    else:
        assert not actuation.any()
    # The command winds q_ref into the anti-windup band, and it stays there. (A
    # log at t_k holds the values before the update at t_k: q_ref of t_(k-1),
    # clipped about q(t_(k-1)).)
    offset = desired[:6, 1:] - state[:6, :-1]
    assert np.abs(offset).max() <= LIMIT[0] + 1e-12
    assert np.isclose(offset.max(), LIMIT[0]) and np.isclose(offset.min(), -LIMIT[0])
