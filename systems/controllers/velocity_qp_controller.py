"""Cartesian-to-joint velocity as a QP, for velocity-controlled cobots."""

import numpy as np
import proxsuite
from pydrake.systems.framework import BasicVector, LeafSystem

from drakeloop.systems.controllers._warm_qp import WarmStartedQp
from drakeloop.systems.robot_dynamics import PinocchioRobot


class VelocityQpController(LeafSystem):
    """The task of `CartesianToJointVelocity` with the joint limits as constraints:

        min  ‖J q̇ − ẋ_cmd‖² + λ² ‖q̇‖²
        s.t. max(−q̇_max, (q_min − q)/h) ≤ q̇ ≤ min(q̇_max, (q_max − q)/h)

    J the task frame's Jacobian ([v; ω] in W, pinocchio), h the period over which
    a position limit must hold (one control step, as Drake's
    `DoDifferentialInverseKinematics` takes it). Where no limit binds it is the
    damped pseudo-inverse; where one does, the least-squares best twist the limits
    allow (Drake's differential IK instead keeps the twist's direction and scales
    its size, `alpha`). proxsuite's dense solver, warm-started.

    .. pydrake_system::

        name: VelocityQpController
        input_ports:
        - cartesian_velocity_command
        - estimated_state
        output_ports:
        - joint_velocity_command

    Stateless like `CartesianToJointVelocity` (the diagram samples it), so the two
    swap in a diagram.

    Args:
        robot: the arm (its URDF's limits unless `velocity_limit` is given).
        frame: the task frame.
        period: h, s.
        damping: λ, m (numeric parameter 0).
        velocity_limit: (n,) rad/s.
    """

    def __init__(self, robot: PinocchioRobot, frame: str, period: float,
                 damping=0.01, velocity_limit=None):
        super().__init__()
        self._robot = robot
        self._frame = robot.FrameId(frame)
        self._n = robot.n
        self._h = period
        self._velocity_limit = (robot.velocity_limit.copy() if velocity_limit is None
                                else np.broadcast_to(velocity_limit, robot.n).copy())
        self.DeclareNumericParameter(BasicVector([damping]))
        self._twist = self.DeclareVectorInputPort("cartesian_velocity_command", 6)
        self._state = self.DeclareVectorInputPort("estimated_state", 2 * robot.n)
        self.DeclareVectorOutputPort("joint_velocity_command", robot.n,
                                     self._CalcJointVelocity)
        self._solver = WarmStartedQp(robot.n, 0)

    def Bounds(self, q) -> tuple[np.ndarray, np.ndarray]:
        r = self._robot
        return (np.maximum(-self._velocity_limit, (r.lower - q) / self._h),
                np.minimum(self._velocity_limit, (r.upper - q) / self._h))

    def Problem(self, q, twist, damping) -> dict:
        """H, g, l_box, u_box of the step's QP over q̇."""
        _, J, _ = self._robot.FrameKinematics(self._frame, q, np.zeros(self._n))
        lower, upper = self.Bounds(q)
        return dict(H=2 * (J.T @ J + damping ** 2 * np.eye(self._n)),
                    g=-2 * J.T @ twist, l_box=lower, u_box=upper)

    def Solve(self, q, twist, damping) -> np.ndarray:
        problem = self.Problem(q, twist, damping)
        results = self._solver.Solve(problem)
        if results.info.status != proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED:
            return np.zeros(self._n)  # stop: always within the limits
        return np.clip(results.x, problem["l_box"], problem["u_box"])

    def _CalcJointVelocity(self, context, output):
        q = self._state.Eval(context)[:self._n]
        damping = context.get_numeric_parameter(0).GetAtIndex(0)
        output.SetFromVector(self.Solve(q, self._twist.Eval(context), damping))
