"""Operational-space control of a torque-controlled arm as one QP per step."""

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin
import proxsuite
from pydrake.systems.framework import LeafSystem

from drakeloop.systems.compiled_function import Compiler
from drakeloop.systems.controllers._compiled_qp_step import CompiledQpStep
from drakeloop.systems.controllers._traced import (
    DeclareParameterVector,
    Maximum,
    Minimum,
    Select,
    TracedFunction,
)
from drakeloop.systems.controllers._warm_qp import WarmStartedQp
from drakeloop.systems.robot_dynamics import PinocchioRobot

SOLVED, FALLBACK = 0.0, 1.0
_SOLVED = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
_WORLD_ALIGNED = pin.LOCAL_WORLD_ALIGNED  # J and J̇q̇ as [v; ω] in W
FREE = 1e9  # bound on the task slack (free)


class QpWeights(NamedTuple):
    task: float = 1.0  # on ‖s‖², s the task-acceleration error (m/s², rad/s²)
    posture: float = 1e-3  # on ‖q̈ − q̈_posture‖²
    effort: float = 1e-6  # on ‖τ‖²


class OperationalSpaceQpController(LeafSystem):
    """Task-space impedance for a torque-controlled arm, one QP every `period`.

    Decision variables z = [q̈ (n); τ (n); s (6)]; with the task frame T's
    Jacobian J ([v; ω] in W) and drift J̇q̇ (pinocchio), mass matrix M and bias
    h = C q̇ + g (pinocchio, rotor inertia added), at every step it solves

        min  w_t ‖s‖² + w_p ‖q̈ − q̈_p‖² + w_τ ‖τ‖²
        s.t. M q̈ − τ = −h − Jᵀ (c ⊙ w_int)     (rigid-body dynamics)
             J q̈ − s = ẍ_des − J̇q̇             (the task, s its slack)
             −τ_max ≤ τ ≤ τ_max,  a_lo ≤ q̈ ≤ a_hi

    with the impedance law ẍ_des = Λ_d⁻¹ (w_des − c ⊙ w_int): Λ_d the virtual
    mass and inertia, w_des = K e + D ė the desired wrench of `ForceGenerator`,
    w_int the measured interaction wrench the tool applies on its surroundings,
    c the per-axis force-feedback selection (1 where the force is regulated, as
    along a surface normal; 0 where motion is: hybrid force/motion control).
    Along the force axes the dynamics carry the measured wrench (the torque
    cancels it and adds Λ ẍ_des, so the contact force settles at w_des; feeding
    w_des forward instead passes its damping D·ẋ straight to the torque, a
    velocity gain the 2 ms step cannot hold, and the torque chatters); along
    the motion axes they do not (fed back there, the delayed measurement of a
    sticking tangential contact drove a stick-slip instability within a
    second of contact). q̈_p = K_n (q_n − q) − D_n q̇ is a posture law; the
    acceleration bounds come from the joint velocity and position limits
    (`AccelerationBounds`). proxsuite's dense solver, warm-started from the
    previous step (the fast path, DESIGN.md); the warm start lives in this
    object, not the Context: it changes iterations, not results beyond the
    solver tolerance.

    A solve that fails or reaches its iteration limit gives the safe command
    "hold with damping", τ = clip(g(q) − M D_n q̇), and `status` = 1 (0: solved).

    .. pydrake_system::

        name: OperationalSpaceQpController
        input_ports:
        - estimated_state
        - desired_wrench
        - interaction_wrench
        output_ports:
        - actuation
        - status
        - solve_time
        - frame_acceleration

    `actuation` (n) N·m, held between steps; `solve_time` (1) s, proxsuite's;
    `frame_acceleration` (6) [a; ω̇] in W of `acceleration_frame` as the step's
    solution q̈ moves it (what a payload compensator needs to remove the tool's
    inertial wrench from a force reading).

    Args:
        robot: the arm's dynamics (its URDF's limits are the defaults).
        frame: the task frame (e.g. the tool centre point).
        period: s.
        virtual_mass: (6,) kg, kg·m² of Λ_d.
        force_feedback: (6,) or scalar, 1 to feed the measured wrench back on
            that axis ([f; τ] in W), 0 not to.
        posture: (n,) rad, q_n.
        posture_gains: (K_n 1/s², D_n 1/s).
        effort_limit, acceleration_limit: (n,) N·m, rad/s².
        lookahead: s, horizon of the position-limit bound.
        max_iterations: of proxsuite.
        acceleration_frame: the frame of `frame_acceleration` (default `frame`).
        compiled: run the step as one compiled call (`_compiled_qp_step`: the
            same QP, built on first use; needs a C++ compiler) rather than
            through pinocchio's and proxsuite's Python bindings; None (default):
            compiled where a compiler is found.

    Parameters (Context): virtual_mass, force_feedback, posture, posture_gains,
    effort_limit (numeric parameters in that order).
    """

    def __init__(self, robot: PinocchioRobot, frame: str, period: float, *,
                 virtual_mass=(2.0,) * 3 + (0.2,) * 3, force_feedback=1.0,
                 posture=None, posture_gains=(25.0, 10.0), effort_limit=None,
                 acceleration_limit=None, lookahead=0.05, weights=QpWeights(),
                 max_iterations=100, acceleration_frame=None, compiled=None):
        super().__init__()
        self._robot = robot
        self._frame = robot.FrameId(frame)
        self._acceleration_frame = robot.FrameId(acceleration_frame or frame)
        n = self._n = robot.n
        self._period = period
        self._lookahead = lookahead
        self._weights = weights
        self._acceleration_limit = np.broadcast_to(
            np.inf if acceleration_limit is None else acceleration_limit, n).copy()
        # all of them also in one vector, read once per change of the parameters
        indices, self._parameters, self._parameter_sizes = DeclareParameterVector(
            self, [virtual_mass,
                   np.broadcast_to(np.asarray(force_feedback, float), 6),
                   np.zeros(n) if posture is None else posture, posture_gains,
                   robot.effort_limit if effort_limit is None else
                   np.broadcast_to(effort_limit, n)])
        self._p = dict(zip(("virtual_mass", "force_feedback", "posture",
                            "posture_gains", "effort_limit"), indices))
        self._state = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._desired = self.DeclareVectorInputPort("desired_wrench", 6)
        self._interaction = self.DeclareVectorInputPort("interaction_wrench", 6)
        self._x = self.DeclareDiscreteState(n + 8)  # τ, status, solve time, [a; ω̇]
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareVectorOutputPort(
            "actuation", n, lambda c, o: o.SetFromVector(self._Held(c)[:n]),
            {self.xd_ticket()})
        self.DeclareVectorOutputPort(
            "status", 1, lambda c, o: o.SetFromVector(self._Held(c)[n:n + 1]),
            {self.xd_ticket()})
        self.DeclareVectorOutputPort(
            "solve_time", 1, lambda c, o: o.SetFromVector(self._Held(c)[n + 1:n + 2]),
            {self.xd_ticket()})
        self.DeclareVectorOutputPort(
            "frame_acceleration", 6,
            lambda c, o: o.SetFromVector(self._Held(c)[n + 2:]), {self.xd_ticket()})
        nz = 2 * n + 6
        self._H = np.zeros((nz, nz))
        w = weights
        self._H[np.arange(n), np.arange(n)] = 2 * w.posture
        self._H[np.arange(n, 2 * n), np.arange(n, 2 * n)] = 2 * w.effort
        self._H[np.arange(2 * n, nz), np.arange(2 * n, nz)] = 2 * w.task
        # the rest of the QP, built from pinocchio's terms by one traced
        # function into the arrays proxsuite reads (a step took 79-81 µs with
        # the same arithmetic in numpy, 52-54 µs so; qp_controller_cost.py)
        self._g, self._b = np.zeros(nz), np.zeros(n + 6)
        self._A = np.zeros((n + 6, nz))
        self._l_box, self._u_box = np.zeros(nz), np.zeros(nz)
        self._assemble = TracedFunction(
            "operational_space_qp", self._AssembleMath, dict(
                crba=(n, n), h=(n,), J=(6, n), drift=(6,), q=(n,), v=(n,),
                interaction=(6,), desired=(6,),
                parameters=(sum(self._parameter_sizes),)),
            results=[self._g, self._A, self._b, self._l_box, self._u_box])
        self._changed = dict(g=self._g, A=self._A, b=self._b, l_box=self._l_box,
                             u_box=self._u_box)  # H is constant
        self._problem = dict(H=self._H, **self._changed)
        self._zero = np.zeros(n)
        if compiled is None:
            compiled = Compiler() is not None
        self._compiled = self._solver = None
        if compiled:  # the effort limit, τ's bound, is the inputs' last n
            self._compiled = CompiledQpStep(robot.model, self._frame, self._H,
                                            max_iterations, self._assemble,
                                            self._assemble.inputs.size - n)
        else:
            self._solver = WarmStartedQp(nz, n + 6, max_iterations=max_iterations,
                                         timings=True)

    def _Held(self, context):
        return context.get_discrete_state(self._x).value()

    def Parameter(self, context, name) -> np.ndarray:
        return context.get_numeric_parameter(self._p[name]).value()

    def SetParameter(self, context, name, value):
        context.get_mutable_numeric_parameter(self._p[name]).SetFromVector(
            np.broadcast_to(value, len(self.Parameter(context, name))))

    def AccelerationBounds(self, q, v) -> tuple[np.ndarray, np.ndarray]:
        """(a_lo, a_hi) rad/s²: the velocity limits over one period, and the
        position limits as a critically damped approach of time constant T (the
        lookahead): a ≤ 2(q_max − q)/T² − 2√2·v/T, so that a joint driven into
        its limit settles on it instead of overshooting (a plain constant-
        acceleration lookahead, q + vT + aT²/2 ≤ q_max, overshoots by ~4 %).
        The position bound wins a conflict. (Floats or `_traced.Symbol`s.)"""
        r, h, T = self._robot, self._period, self._lookahead
        damping = (2 * np.sqrt(2) / T) * v
        position_hi = (2 / T ** 2) * (r.upper - q) - damping
        position_lo = (2 / T ** 2) * (r.lower - q) - damping
        velocity_hi = (r.velocity_limit - v) / h
        lo = Maximum(Maximum(-self._acceleration_limit,
                             velocity_hi - 2 * r.velocity_limit / h), position_lo)
        hi = Minimum(Minimum(self._acceleration_limit, velocity_hi), position_hi)
        lo = np.array([Select(p_hi < a, b, a)
                       for p_hi, a, b in zip(position_hi, lo, hi)])
        hi = np.array([Select(p_lo > b, a, b)
                       for p_lo, a, b in zip(position_lo, lo, hi)])
        return lo, hi

    def Problem(self, context, q, v) -> dict:
        """The step's QP in proxsuite's dense form: H, g, A, b, l_box, u_box over
        z = [q̈; τ; s] (`qp_crosscheck` hands the same to other solvers)."""
        return {key: value.copy() for key, value in self._Fill(context, q, v).items()}

    def _Fill(self, context, q, v) -> dict:
        """`Problem` in preallocated arrays (valid until the next call). Calls
        pinocchio directly, not `PinocchioRobot`'s wrappers (their copies and
        the mass matrix's symmetrisation cost 5 µs a step; the traced function
        completes crba's upper triangle)."""
        r, a = self._robot, self._assemble.arguments
        model, data = r.model, r.data
        pin.forwardKinematics(model, data, q, v, self._zero)
        pin.updateFramePlacements(model, data)
        a["J"][:] = pin.computeFrameJacobian(model, data, q, self._frame, _WORLD_ALIGNED)
        a["drift"][:] = pin.getFrameClassicalAcceleration(model, data, self._frame,
                                                          _WORLD_ALIGNED).vector
        a["crba"][:] = pin.crba(model, data, q)
        a["h"][:] = pin.nonLinearEffects(model, data, q, v)
        self._WriteInputs(context, q, v)
        self._assemble()
        return self._problem

    def _WriteInputs(self, context, q, v):
        """The assembly's arguments that pinocchio's terms are not."""
        a = self._assemble.arguments
        a["q"][:] = q
        a["v"][:] = v
        a["interaction"][:] = self._interaction.Eval(context)
        a["desired"][:] = self._desired.Eval(context)
        a["parameters"][:] = self._parameters.Eval(context)

    def _AssembleMath(self, crba, h, J, drift, q, v, interaction, desired,
                      parameters):
        """g, A, b, l_box, u_box of the step's QP (see the class); `crba`:
        pinocchio's M without rotor inertia, its upper triangle filled."""
        n = self._n
        virtual_mass, feedback, posture, (k_n, d_n), tau_max = np.split(
            parameters, np.cumsum(self._parameter_sizes)[:-1])
        M = np.array([[crba[min(i, j), max(i, j)] for j in range(n)]
                      for i in range(n)]) + np.diag(self._robot.armature)
        xdd = (desired - feedback * interaction) / virtual_mass
        qdd_posture = k_n * (posture - q) - d_n * v
        g = np.zeros(2 * n + 6, dtype=object)
        g[:n] = -2 * self._weights.posture * qdd_posture
        A = np.zeros((n + 6, 2 * n + 6), dtype=object)
        A[:n, :n] = M
        A[:n, n:2 * n] = -np.eye(n)
        A[n:, :n] = J
        A[n:, 2 * n:] = -np.eye(6)
        b = np.concatenate([-h - J.T @ (feedback * interaction), xdd - drift])
        a_lo, a_hi = self.AccelerationBounds(q, v)
        l_box = np.concatenate([a_lo, -tau_max, np.full(6, -FREE)])
        u_box = np.concatenate([a_hi, tau_max, np.full(6, FREE)])
        return g, A, b, l_box, u_box

    def Solve(self, context, q, v) -> tuple[np.ndarray, float, float]:
        """(τ, status, solve time s) for the inputs in `context` at state (q, v);
        the solution's q̈ is kept in `self.acceleration`, the task frame's
        acceleration J q̈ + J̇q̇ in `self.task_acceleration`."""
        n = self._n
        if self._compiled is not None:
            self._WriteInputs(context, q, v)
            step = self._compiled
            solved = step.Run()
            seconds = step.solve_time * 1e-6
            if solved:
                self.acceleration = step.x[:n].copy()
                self.task_acceleration = step.task_acceleration.copy()
                return step.torque.copy(), SOLVED, seconds
        else:
            results = self._solver.Solve(self._Fill(context, q, v), self._changed)
            info, x = results.info, results.x  # x: a view of the solver's memory
            seconds = info.solve_time * 1e-6
            tau = x[n:2 * n]
            # (a NaN or inf anywhere makes the sum so; ufuncs, not np.clip and
            # np.all, whose wrappers cost 5-8 µs here)
            if info.status == _SOLVED and math.isfinite(x.sum()):
                # the solver meets the bounds to its tolerance (~1e-5); the
                # limit is a hard one, so the command is projected onto it
                tau_max = self._u_box[n:2 * n]
                self.acceleration = x[:n].copy()
                a = self._assemble.arguments
                self.task_acceleration = a["J"] @ self.acceleration + a["drift"]
                return np.minimum(np.maximum(tau, -tau_max), tau_max), SOLVED, seconds
        self.acceleration = np.zeros(n)
        self.task_acceleration = self._assemble.arguments["drift"].copy()
        return self.SafeCommand(context, q, v), FALLBACK, seconds

    def SafeCommand(self, context, q, v) -> np.ndarray:
        """Hold with damping: τ = clip(g(q) − M·D_n·q̇), N·m."""
        r = self._robot
        d_n = self.Parameter(context, "posture_gains")[1]
        tau_max = self.Parameter(context, "effort_limit")
        return np.clip(r.Bias(q, np.zeros(self._n)) - r.MassMatrix(q) @ (d_n * v),
                       -tau_max, tau_max)

    def _Update(self, context, discrete_state):
        x = self._state.Eval(context)
        q, v = x[:self._n], x[self._n:]
        tau, status, seconds = self.Solve(context, q, v)
        if self._acceleration_frame == self._frame:
            acceleration = self.task_acceleration
        else:
            _, J, drift = self._robot.FrameKinematics(self._acceleration_frame, q, v)
            acceleration = J @ self.acceleration + drift
        discrete_state.get_mutable_vector(self._x).SetFromVector(
            np.concatenate([tau, [status, seconds], acceleration]))

