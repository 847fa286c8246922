"""The whole impedance controller of seed section 2.3 in one callback, for speed."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drakeloop.errors import InputError
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.compiled_function import CompiledFunction, Compiler
from drakeloop.systems.controllers._impedance_math import (
    CommandedAcceleration,
    DampedPseudoInverseVelocity,
    DesiredWrench,
    InteractionWrench,
    NextContactState,
    OneEuroStep,
    QuaternionFromRotation,
)
from drakeloop.systems.controllers._traced import (
    DeclareParameterVector,
    Select,
    TracedFunction,
)


class CartesianImpedanceController(LeafSystem):
    """Force filter, payload compensator, force generator, force regulator with
    braking, acceleration integrator and damped pseudo-inverse, fused.

    .. pydrake_system::

        name: CartesianImpedanceController
        input_ports:
        - estimated_state
        - wrench
        - desired_pose
        - desired_velocity
        - stiffness_scale (with variable_stiffness only)
        output_ports:
        - joint_velocity_command
        - cartesian_velocity_command
        - interaction_wrench
        - brake_factor

    The same arithmetic (`_impedance_math`) and the same sampling as the wired-up
    blocks (OneEuroFilter → PayloadCompensator → ForceGenerator → ForceRegulator →
    AccelerationIntegrator → CartesianToJointVelocity → ZeroOrderHold, see
    `diagrams.contact.impedance_loop`), so both give the same trajectory to round-off; it
    computes the tool kinematics once per tick instead of once per block, and
    runs the kinematics and the arithmetic as one casadi Function traced from
    `ArmKinematics.ToolPoseAndJacobianExpression` and `_impedance_math` at
    construction (`_traced.TracedFunction`), compiled to C where a compiler is
    found (`compiled_function.CompiledFunction`). Every `period`
    s it updates, from the values before the tick: the filter, the contact state
    [α, in_contact], ẋ_cmd, and the held joint command q̇_cmd = IK(ẋ_cmd, q) (a
    one-tick computational delay, as on the robot).

    Ports: `estimated_state` (2n,) [q; v]; `wrench` (6,) the raw sensor reading in
    the sensor frame; `desired_pose` (7,), `desired_velocity` (6,) in W;
    `stiffness_scale` (6,) the factor on each axis' stiffness, its damping
    scaled by the factor's square root (the damping ratio kept: variable
    impedance, a policy's action; declared with `variable_stiffness` only);
    `joint_velocity_command` (n,) rad/s; `cartesian_velocity_command` (6,) ẋ_cmd;
    `interaction_wrench` (6,) ft_act at the tool centre point in W; `brake_factor`
    (1,) α.

    The other keyword arguments are those of the blocks of the same names (units
    there).

    Args:
        kinematics: `ArmKinematics` of the arm, tool frame = tool centre point;
            revolute and prismatic joints.
        p_TS_T: (3,) m, sensor origin in the tool frame.
        compiled: run the tick as compiled C (built on first use, about a
            second; needs a C++ compiler) rather than in casadi's virtual
            machine; None (default): compiled where a compiler is found.
        variable_stiffness: declare the input `stiffness_scale`.

    Numeric parameters: "stiffness", "damping", "force_gain", "brake_gain",
    "switching" [release_factor, contact_on_force, contact_off_force,
    use_braking], "filter" [min_cutoff, beta, derivative_cutoff, bypass],
    "payload" [mass, p_SC_S, inertia_C_S], "ik_damping".
    """

    def __init__(self, kinematics: ArmKinematics, *, period, stiffness, damping,
                 force_gain, brake_gain, release_factor, contact_on_force,
                 contact_off_force, use_braking, min_cutoff, beta,
                 derivative_cutoff, bypass, p_TS_T, payload_mass=0.0,
                 p_SC_S=(0.0, 0.0, 0.0), inertia_C_S=(0.0, 0.0, 0.0),
                 ik_damping=0.01, velocity_limits=None,
                 gravity=(0.0, 0.0, -9.81), compiled=None,
                 variable_stiffness=False):
        super().__init__()
        self._kinematics = kinematics
        n = kinematics.n
        self._n = n
        self._period = period
        self._p_TS_T = np.asarray(p_TS_T, dtype=float)
        self._gravity = np.asarray(gravity, dtype=float)
        self._velocity_limits = (kinematics.velocity_limit.copy()
                                 if velocity_limits is None
                                 else np.asarray(velocity_limits, dtype=float))

        ((self._stiffness_index, self._damping_index, self._force_gain_index,
          self._brake_gain_index, self._switching_index, self._filter_index,
          self._payload_index, self._ik_damping_index),
         self._parameters, self._parameter_sizes) = DeclareParameterVector(self, [
             stiffness, damping, force_gain, brake_gain,
             [release_factor, contact_on_force, contact_off_force,
              float(use_braking)],
             [min_cutoff, beta, derivative_cutoff, float(bypass)],
             np.concatenate([[payload_mass], p_SC_S, inertia_C_S]),
             [ik_damping]])

        self._state_port = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._wrench_port = self.DeclareVectorInputPort("wrench", 6)
        self._desired_pose_port = self.DeclareVectorInputPort("desired_pose", 7)
        self._desired_velocity_port = self.DeclareVectorInputPort(
            "desired_velocity", 6)
        self._stiffness_scale_port = (self.DeclareVectorInputPort(
            "stiffness_scale", 6) if variable_stiffness else None)
        # State: the memory x̂ (6), ẋ̂ (6), initialised (1), α (1), in_contact
        # (1), ẋ_cmd (6); and the held command q̇_cmd (n) in a group of its own,
        # so that its output port needs no Python callback.
        self._slices = dict(
            x_hat=slice(0, 6), dx_hat=slice(6, 12), initialised=12, alpha=13,
            in_contact=14, twist=slice(15, 21))
        self._state_index = self.DeclareDiscreteState(21)
        self._command_index = self.DeclareDiscreteState(n)
        # The same arithmetic on numpy arrays took ~110 µs a tick (most of the
        # loop's cost at 500 Hz); traced, 13 µs beside 10 µs of pinocchio and
        # quaternion calls; with the kinematics traced in, 17 µs in casadi's
        # VM and 4 µs compiled (benchmarks/impedance_loop_cost.py).
        self._tick = TracedFunction("impedance_tick", self._TickMath, dict(
            state=(21,), x=(2 * n,), wrench=(6,), desired_pose=(7,),
            desired_velocity=(6,), stiffness_scale=(6,),
            parameters=(sum(self._parameter_sizes),)))
        self._tick.arguments["stiffness_scale"][:] = 1.0
        if compiled is None:
            compiled = Compiler() is not None
        self._run_tick = self._tick
        if compiled:
            self._run_tick = CompiledFunction(
                self._tick.function, self._tick.inputs, self._tick.results)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        state_ticket = {self.discrete_state_ticket(self._state_index)}
        self.DeclareStateOutputPort("joint_velocity_command", self._command_index)
        self.DeclareVectorOutputPort(
            "cartesian_velocity_command", 6,
            lambda c, o: o.SetFromVector(self._State(c)[self._slices["twist"]]),
            prerequisites_of_calc=state_ticket)
        self.DeclareVectorOutputPort(
            "interaction_wrench", 6, self._CalcInteractionWrench)
        self.DeclareVectorOutputPort(
            "brake_factor", 1,
            lambda c, o: o.SetAtIndex(0, self._State(c)[self._slices["alpha"]]),
            prerequisites_of_calc=state_ticket)

    def SetGains(self, context, **gains):
        """Sets any of stiffness, damping, force_gain, brake_gain (6 each) and
        brake_release_factor in this controller's `context`."""
        vectors = dict(stiffness=self._stiffness_index, damping=self._damping_index,
                       force_gain=self._force_gain_index,
                       brake_gain=self._brake_gain_index)
        unknown = set(gains) - set(vectors) - {"brake_release_factor"}
        if unknown:
            raise InputError(f"unknown gain(s) {sorted(unknown)}")
        for name, index in vectors.items():
            if name in gains:
                context.get_mutable_numeric_parameter(index).SetFromVector(gains[name])
        if "brake_release_factor" in gains:
            context.get_mutable_numeric_parameter(self._switching_index).SetAtIndex(
                0, float(gains["brake_release_factor"]))

    def _State(self, context):
        return context.get_discrete_state(self._state_index).value()

    def _Tick(self, context):
        """Runs the traced tick on this context's inputs: the next state, the
        next command and ft_act land in `self._tick.results`."""
        a = self._tick.arguments
        a["state"][:] = self._State(context)
        a["x"][:] = self._state_port.Eval(context)
        a["wrench"][:] = self._wrench_port.Eval(context)
        a["desired_pose"][:] = self._desired_pose_port.Eval(context)
        a["desired_velocity"][:] = self._desired_velocity_port.Eval(context)
        if self._stiffness_scale_port is not None:
            a["stiffness_scale"][:] = self._stiffness_scale_port.Eval(context)
        a["parameters"][:] = self._parameters.Eval(context)
        self._run_tick()

    def _Update(self, context, discrete_state):
        self._Tick(context)
        next_state, next_command, _ = self._tick.results
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(
            next_state)
        discrete_state.get_mutable_vector(self._command_index).SetFromVector(
            next_command)

    def _CalcInteractionWrench(self, context, output):
        self._Tick(context)
        output.SetFromVector(self._tick.results[2])

    def _TickMath(self, state, x, wrench, desired_pose, desired_velocity,
                  stiffness_scale, parameters):
        """One tick from the values before it: (next memory, next q̇_cmd,
        ft_act)."""
        s = self._slices
        R_WF, p_WF, J = self._kinematics.ToolPoseAndJacobianExpression(x[:self._n])
        V_WF = J @ x[self._n:]
        pose = np.concatenate([p_WF, QuaternionFromRotation(R_WF)])
        (stiffness, damping, force_gain, brake_gain, switching, filter_,
         payload, ik_damping) = np.split(
            parameters, np.cumsum(self._parameter_sizes)[:-1])
        release, f_on, f_off, use_braking = switching
        min_cutoff, beta, d_cutoff, bypass = filter_

        filtered = Select(bypass > 0.5, wrench, state[s["x_hat"]])
        wrench_actual = InteractionWrench(
            filtered, R_WF, p_WF, V_WF, np.zeros(6), self._p_TS_T, payload,
            self._gravity)
        wrench_desired = DesiredWrench(
            pose, V_WF, desired_pose, desired_velocity, stiffness * stiffness_scale,
            damping * np.sqrt(stiffness_scale))
        alpha = state[s["alpha"]]
        acceleration = CommandedAcceleration(
            alpha, brake_gain, force_gain, wrench_desired, wrench_actual, V_WF)
        alpha_next, contact_next = NextContactState(
            alpha, state[s["in_contact"]], wrench_actual, use_braking, release,
            f_on, f_off)
        x_hat, dx_hat = OneEuroStep(
            wrench, state[s["x_hat"]], state[s["dx_hat"]], self._period,
            min_cutoff, beta, d_cutoff)
        first = state[s["initialised"]] < 0.5
        twist = state[s["twist"]]
        qdot = DampedPseudoInverseVelocity(
            J, twist, ik_damping[0], self._velocity_limits)

        next_state = np.empty_like(state)
        next_state[s["x_hat"]] = Select(first, wrench, x_hat)
        next_state[s["dx_hat"]] = Select(first, wrench * 0.0, dx_hat)
        next_state[s["initialised"]] = 1.0
        next_state[s["alpha"]] = alpha_next
        next_state[s["in_contact"]] = contact_next
        next_state[s["twist"]] = twist + acceleration * self._period
        return next_state, qdot, wrench_actual
