"""The fused impedance controller: its traced casadi tick, in casadi's virtual
machine and compiled, against the same arithmetic run on floats, through every
branch of the contact state machine; the traced kinematics and quaternion
against pinocchio's."""

import numpy as np
import pinocchio as pin
import pytest

from drakeloop.assets import FindAsset
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.compiled_function import Compiler
from drakeloop.systems.controllers._impedance_math import QuaternionFromRotation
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


def _Controller(bypass=False, compiled=False, **changed):
    kinematics = ArmKinematics(FindAsset("arm6/arm6.urdf"), "tcp")
    return CartesianImpedanceController(kinematics, bypass=bypass,
                                        compiled=compiled, **(GAINS | changed))


def _TickOutputs(dut, context_setup):
    """(next memory, next q̇_cmd, ft_act) of one tick from the inputs set by
    `context_setup(dut, context)`."""
    context = dut.CreateDefaultContext()
    context_setup(dut, context)
    update = dut.EvalUniquePeriodicDiscreteUpdate(context)
    return (update.get_vector(0).value().copy(), update.get_vector(1).value().copy(),
            dut.GetOutputPort("interaction_wrench").Eval(context))


# (initialised, α, in_contact, force along z in N): the first tick; free
# motion; contact starting (α jumps to 1); held contact releasing; contact lost.
CASES = [(0.0, 0.0, 0.0, -1.0), (1.0, 0.0, 0.0, -1.0), (1.0, 0.0, 0.0, -40.0),
         (1.0, 0.6, 1.0, -40.0), (1.0, 0.3, 1.0, -0.5)]


COMPILED = [False, pytest.param(True, marks=pytest.mark.skipif(
    Compiler() is None, reason="no C compiler to build the tick"))]


@pytest.mark.parametrize("compiled", COMPILED)
@pytest.mark.parametrize("bypass", [False, True])
@pytest.mark.parametrize("initialised, alpha, in_contact, force", CASES)
def test_traced_tick_equals_the_same_math_on_floats(
        compiled, bypass, initialised, alpha, in_contact, force):
    dut = _Controller(bypass, compiled)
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

    parameters = np.concatenate([
        context.get_numeric_parameter(i).value() for i in range(8)])
    on_floats = dut._TickMath(
        memory, np.r_[q, v], wrench, desired_pose, desired_velocity, np.ones(6),
        parameters)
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


@pytest.mark.parametrize("urdf, frame", [
    ("arm6/arm6.urdf", "tcp"), ("panda/panda.urdf", "panda_link8"),
    ("emps/emps.urdf", "cart"), ("test_stand/test_stand.urdf", "tool")])
def test_traced_kinematics_equal_pinocchios(urdf, frame):
    kinematics = ArmKinematics(FindAsset(urdf), frame)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-3.0, 3.0, kinematics.n)
        expected = kinematics.ToolPoseAndJacobian(q)
        for a, b in zip(kinematics.ToolPoseAndJacobianExpression(q), expected):
            np.testing.assert_allclose(a, np.reshape(b, np.shape(a)), atol=1e-14)


def test_quaternion_from_rotation_equals_pinocchios_on_every_branch():
    rng = np.random.default_rng(5)
    # Random rotations, and rotations by nearly π about each axis and about a
    # random axis (w ≈ 0: the square roots of x, y and z are the largest).
    axes = [*np.eye(3), *rng.standard_normal((3, 3))]
    quaternions = [*rng.standard_normal((200, 4))] + [
        np.r_[1e-4 * sign, axis] for axis in axes for sign in (-1.0, 1.0)]
    branches = set()
    for quaternion in quaternions:
        w, x, y, z = quaternion / np.linalg.norm(quaternion)
        R = pin.Quaternion(w, x, y, z).toRotationMatrix()
        expected = pin.Quaternion(R).coeffs()[[3, 0, 1, 2]]
        expected *= -1.0 if expected[0] < 0 else 1.0
        np.testing.assert_allclose(QuaternionFromRotation(R), expected, atol=1e-14)
        branches.add(int(np.argmax([np.trace(R), *np.diag(R)])))
    assert branches == {0, 1, 2, 3}



def test_the_stiffness_scale_multiplies_the_stiffness_and_keeps_the_damping_ratio():
    """A factor s on an axis' stiffness at the input port ticks as a controller
    built with stiffness K·s and damping D·√s there (ζ = D / (2√(K m)) kept)."""
    scale = np.array([2.0, 0.5, 1.5, 1.0, 1.0, 1.0])
    rng = np.random.default_rng(3)
    q, v = Q0 + 0.05 * rng.standard_normal(6), 0.2 * rng.standard_normal(6)
    memory = np.r_[np.zeros(6), np.zeros(6), 1.0, 0.0, 0.0, np.zeros(6)]

    def Inputs(dut, context):
        dut.GetInputPort("estimated_state").FixValue(context, np.r_[q, v])
        dut.GetInputPort("wrench").FixValue(context, np.zeros(6))
        dut.GetInputPort("desired_pose").FixValue(context, np.r_[
            0.5, 0.1, 0.3, 0.0, 1.0, 0.0, 0.0])
        dut.GetInputPort("desired_velocity").FixValue(context, np.zeros(6))
        if dut.HasInputPort("stiffness_scale"):
            dut.GetInputPort("stiffness_scale").FixValue(context, scale)
        context.SetDiscreteState(0, memory)

    ported = _TickOutputs(_Controller(variable_stiffness=True), Inputs)
    built = _TickOutputs(_Controller(
        stiffness=np.multiply(GAINS["stiffness"], scale),
        damping=np.multiply(GAINS["damping"], np.sqrt(scale))), Inputs)
    plain = _TickOutputs(_Controller(), Inputs)
    for a, b in zip(ported, built):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    assert not np.allclose(ported[0], plain[0])  # the scale changed the command
    assert not _Controller().HasInputPort("stiffness_scale")
