"""The fused impedance controller: its traced casadi tick against the same
arithmetic run on floats, through every branch of the contact state machine."""

import numpy as np
import pinocchio as pin
import pytest

from drakeloop.assets import FindAsset
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers.cartesian_impedance_controller import (
    CartesianImpedanceController,
)

Q0 = np.array([3.13, -1.49, 2.13, -2.2, -1.57, -1.58])
GAINS = dict(
    period=0.002, stiffness=[5000.0] * 3 + [300.0] * 3,
    damping=[400.0] * 3 + [20.0] * 3, force_gain=[0.008] * 6,
    brake_gain=[30.0] * 6, release_factor=0.01, contact_on_force=5.0,
    contact_off_force=2.0, use_braking=True, min_cutoff=5.0, beta=0.01,
    derivative_cutoff=1.0, p_TS_T=[0.0, 0.0, -0.1], payload_mass=0.4,
    p_SC_S=[0.0, 0.0, 0.03], inertia_C_S=[1e-3, 1e-3, 2e-3])


def _Controller(bypass=False):
    kinematics = ArmKinematics(FindAsset("arm6/arm6.urdf"), "tcp")
    return CartesianImpedanceController(kinematics, bypass=bypass, **GAINS)


# (initialised, α, in_contact, force along z in N): the first tick; free
# motion; contact starting (α jumps to 1); held contact releasing; contact lost.
CASES = [(0.0, 0.0, 0.0, -1.0), (1.0, 0.0, 0.0, -1.0), (1.0, 0.0, 0.0, -40.0),
         (1.0, 0.6, 1.0, -40.0), (1.0, 0.3, 1.0, -0.5)]


@pytest.mark.parametrize("bypass", [False, True])
@pytest.mark.parametrize("initialised, alpha, in_contact, force", CASES)
def test_traced_tick_equals_the_same_math_on_floats(
        bypass, initialised, alpha, in_contact, force):
    dut = _Controller(bypass)
    context = dut.CreateDefaultContext()
    rng = np.random.default_rng(7)
    q, v = Q0 + 0.05 * rng.standard_normal(6), 0.2 * rng.standard_normal(6)
    wrench = np.r_[rng.standard_normal(2), force, 0.3 * rng.standard_normal(3)]
    desired_pose = np.r_[0.5, 0.1, 0.3, pin.Quaternion(
        pin.rpy.rpyToMatrix(np.pi - 0.1, 0.05, 0.2)).coeffs()[[3, 0, 1, 2]]]
    desired_velocity = 0.1 * rng.standard_normal(6)
    dut.GetInputPort("estimated_state").FixValue(context, np.r_[q, v])
    dut.GetInputPort("wrench").FixValue(context, wrench)
    dut.GetInputPort("desired_pose").FixValue(context, desired_pose)
    dut.GetInputPort("desired_velocity").FixValue(context, desired_velocity)
    x_hat = wrench + 0.1 * rng.standard_normal(6)  # the filter near the reading
    memory = np.r_[x_hat, rng.standard_normal(6), initialised,
                   alpha, in_contact, 0.01 * rng.standard_normal(6)]
    context.SetDiscreteState(0, memory)

    update = dut.EvalUniquePeriodicDiscreteUpdate(context)
    traced = [update.get_vector(0).value(), update.get_vector(1).value(),
              dut.GetOutputPort("interaction_wrench").Eval(context)]

    R, p, J = dut._kinematics.ToolPoseAndJacobian(q)
    parameters = np.concatenate([
        context.get_numeric_parameter(i).value() for i in range(8)])
    on_floats = dut._TickMath(
        memory, v, R.copy(), p.copy(), pin.Quaternion(R).coeffs(), J.copy(),
        wrench, desired_pose, desired_velocity, parameters)
    for a, b in zip(traced, on_floats):
        np.testing.assert_allclose(a, np.asarray(b, dtype=float),
                                   rtol=1e-12, atol=1e-12)
    if initialised > 0.5 and force < -5.0 and in_contact < 0.5:
        assert traced[0][13] == 1.0   # braking switched on at contact


def test_joint_velocity_command_is_the_held_state():
    dut = _Controller()
    context = dut.CreateDefaultContext()
    context.SetDiscreteState(1, np.arange(6.0))
    np.testing.assert_array_equal(
        dut.GetOutputPort("joint_velocity_command").Eval(context), np.arange(6.0))
