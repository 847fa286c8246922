"""The operational-space QP: against the closed-form solution (from Drake's own
dynamics, not pinocchio's), another solver, the joint limits and its fallback."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable

from drakeloop.assets import FindAsset
from drakeloop.optimisation.qp_crosscheck import CrossCheck
from drakeloop.systems.compiled_function import Compiler
from drakeloop.systems.controllers.operational_space_qp_controller import (
    FALLBACK,
    SOLVED,
    OperationalSpaceQpController,
    QpWeights,
)
from drakeloop.systems.robot_dynamics import PinocchioRobot

URDF = FindAsset("arm6/arm6.urdf")
Q = np.array([0.3, -1.1, 1.4, -1.6, -1.5, 0.2])
V = np.array([0.2, -0.1, 0.3, 0.1, -0.2, 0.4])
DESIRED = np.array([5.0, -3.0, 8.0, 0.2, -0.1, 0.3])  # N, N·m
INTERACTION = np.array([1.0, 0.5, -2.0, 0.05, 0.0, -0.02])
MASS = np.array([2.0, 2.0, 2.0, 0.2, 0.2, 0.2])
NORMAL = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # force regulated along z


@pytest.fixture(scope="module")
def robot():
    return PinocchioRobot(URDF)


def _Controller(robot, **kwargs):
    controller = OperationalSpaceQpController(robot, "tcp", 0.002,
                                              virtual_mass=MASS,
                                              force_feedback=NORMAL, **kwargs)
    context = controller.CreateDefaultContext()
    controller.GetInputPort("estimated_state").FixValue(context, np.concatenate([Q, V]))
    controller.GetInputPort("desired_wrench").FixValue(context, DESIRED)
    controller.GetInputPort("interaction_wrench").FixValue(context, INTERACTION)
    return controller, context


def _DrakeDynamics():
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(URDF))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link"))
    plant.Finalize()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, Q)
    plant.SetVelocities(context, V)
    M = plant.CalcMassMatrix(context)
    h = plant.CalcBiasTerm(context) - plant.CalcGravityGeneralizedForces(context)
    tcp = plant.GetFrameByName("tcp")
    world = plant.world_frame()
    Jw = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, tcp,
                                           np.zeros(3), world, world)
    bias = plant.CalcBiasSpatialAcceleration(context, JacobianWrtVariable.kV, tcp,
                                             np.zeros(3), world, world)
    J = np.vstack([Jw[3:], Jw[:3]])  # [v; ω]
    drift = np.concatenate([bias.translational(), bias.rotational()])
    return M, h, J, drift


def test_unconstrained_equals_the_closed_form_operational_space_solution(robot):
    controller, context = _Controller(robot, weights=QpWeights(1.0, 0.0, 0.0),
                                      effort_limit=1e6)
    tau, status, _ = controller.Solve(context, Q, V)
    assert status == SOLVED
    M, h, J, drift = _DrakeDynamics()
    xdd = (DESIRED - NORMAL * INTERACTION) / MASS
    # square, full-rank J: the task is met exactly; τ from the dynamics with the
    # measured external wrench (−interaction) along the force axis z
    qdd = np.linalg.solve(J, xdd - drift)
    expected = M @ qdd + h + J.T @ (NORMAL * INTERACTION)
    np.testing.assert_allclose(tau, expected, rtol=1e-4, atol=1e-4)


def test_active_torque_limit_holds_and_another_solver_agrees(robot):
    tau_max = np.array([150.0, 20.0, 150.0, 28.0, 28.0, 28.0])  # lift: gravity > 20
    controller, context = _Controller(robot, effort_limit=tau_max)
    tau, status, _ = controller.Solve(context, Q, V)
    assert status == SOLVED
    assert abs(tau[1]) == pytest.approx(20.0, abs=1e-6)  # active, and held
    assert np.all(np.abs(tau) <= tau_max + 1e-6)
    # the same QP through qpsolvers: proxqp, clarabel (interior point), osqp (ADMM)
    solutions = CrossCheck(controller.Problem(context, Q, V))
    for name, z in solutions.items():
        np.testing.assert_allclose(z[6:12], tau, atol=1e-3, err_msg=name)
        assert abs(z[7]) <= 20.0 + 1e-4, name


def test_a_motion_towards_a_joint_limit_stops_at_it(robot):
    """Joint 2 (elbow, limit ±π) driven hard towards its upper limit by the
    posture law: integrated over time, it stops at the limit, never past it."""
    posture = Q.copy()
    posture[2] = 6.0  # beyond the limit
    controller, context = _Controller(robot, posture=posture,
                                      posture_gains=(400.0, 5.0),
                                      weights=QpWeights(0.0, 1.0, 0.0))
    q, v = Q.copy(), np.zeros(6)
    controller.GetInputPort("desired_wrench").FixValue(context, np.zeros(6))
    controller.GetInputPort("interaction_wrench").FixValue(context, np.zeros(6))
    h = 0.002
    upper = robot.upper[2]
    highest = -np.inf
    for _ in range(1500):
        tau, status, _ = controller.Solve(context, q, v)
        assert status == SOLVED
        a = np.linalg.solve(robot.MassMatrix(q), tau - robot.Bias(q, v))
        v = v + h * a
        q = q + h * v
        highest = max(highest, q[2])
    assert highest <= upper + 1e-6
    assert q[2] == pytest.approx(upper, abs=0.02)
    assert abs(v[2]) < 0.05


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=pytest.mark.skipif(
    Compiler() is None, reason="no C++ compiler to build the step"))])
def test_infeasible_request_gives_the_safe_command_and_a_flag(robot, compiled):
    controller, context = _Controller(robot, effort_limit=1.0,
                                      acceleration_limit=1e-3, compiled=compiled)
    tau, status, _ = controller.Solve(context, Q, V)
    assert status == FALLBACK
    assert np.all(np.isfinite(tau))
    assert np.all(np.abs(tau) <= 1.0 + 1e-12)


def _TurnedAxes(folder):
    """arm6 with its joints about x, y and a skew axis as well as z: every joint
    type the compiled step builds."""
    text = URDF.read_text()
    for joint, axis in (("shoulder_pan_joint", "0 1 0"), ("wrist_1_joint", "0 0.6 0.8"),
                        ("wrist_2_joint", "1 0 0")):
        head, tail = text.split(f'<joint name="{joint}" type="revolute">', 1)
        tail = tail.replace('<axis xyz="0 0 1"/>', f'<axis xyz="{axis}"/>', 1)
        text = f'{head}<joint name="{joint}" type="revolute">{tail}'
    path = folder / "arm6_turned.urdf"
    path.write_text(text)
    robot = PinocchioRobot(path)
    assert {j.shortname() for j in robot.model.joints[1:]} == {
        "JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
    return robot


@pytest.mark.skipif(Compiler() is None, reason="no C++ compiler to build the step")
@pytest.mark.parametrize("axes", ["arm6", "turned"])
def test_the_compiled_step_is_the_python_one(robot, axes, tmp_path):
    """The compiled step (pinocchio, the generated assembly, proxsuite in C++)
    against the Python one over a sequence of states, each warm-started from
    its own previous solution: the same commands, status and accelerations,
    the torque limit active in some steps."""
    if axes == "turned":
        robot = _TurnedAxes(tmp_path)
    compiled, compiled_context = _Controller(robot, effort_limit=40.0, compiled=True)
    python, python_context = _Controller(robot, effort_limit=40.0, compiled=False)
    rng = np.random.default_rng(2)
    limited = 0
    for _ in range(60):
        q, v = Q + rng.uniform(-0.3, 0.3, 6), rng.uniform(-1.0, 1.0, 6)
        wrench = rng.uniform(-30.0, 30.0, 6)
        results = []
        for controller, context in ((compiled, compiled_context),
                                    (python, python_context)):
            controller.GetInputPort("interaction_wrench").FixValue(context, wrench)
            tau, status, _ = controller.Solve(context, q, v)
            results.append((tau, status, controller.acceleration,
                            controller.task_acceleration))
        (tau_c, status_c, a_c, x_c), (tau_p, status_p, a_p, x_p) = results
        assert status_c == status_p == SOLVED
        np.testing.assert_allclose(tau_c, tau_p, atol=1e-8)
        np.testing.assert_allclose(a_c, a_p, atol=1e-8)
        np.testing.assert_allclose(x_c, x_p, atol=1e-8)
        limited += np.any(np.abs(tau_c) >= 40.0 - 1e-9)
    assert limited >= 5  # the torque limit was active in some


def test_the_compiled_step_refuses_a_joint_it_does_not_build(tmp_path):
    """A prismatic joint is named, and the Python step offered instead."""
    text = URDF.read_text().replace('<joint name="elbow_joint" type="revolute">',
                                    '<joint name="elbow_joint" type="prismatic">')
    (tmp_path / "arm6_prismatic.urdf").write_text(text)
    robot = PinocchioRobot(tmp_path / "arm6_prismatic.urdf")
    with pytest.raises(ValueError, match="'elbow_joint'.*JointModelPZ.*compiled=False"):
        _Controller(robot, compiled=True)
