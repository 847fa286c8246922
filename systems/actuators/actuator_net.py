"""A learned actuator (Hwangbo et al. 2019) as a block: `ActuatorNetModel` inside."""

import casadi
import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Adder, MatrixGain

from drakeloop.errors import InputError
from drakeloop.systems.actuators._command import DeclareCommandPorts
from drakeloop.systems.actuators.actuator_net_model import (
    ActuatorNetModel,
    HistorySteps,
)
from drakeloop.systems.compiled_function import CompiledFunction, Compiler


class ActuatorNet(Diagram):
    """Joint torque from the net, for all joints at once (one batched forward pass).

    Every `period` (which must be the model's sample period) the block shifts the
    position error e = q_des − q and velocity v of each joint into its history
    (state) and evaluates the net on [e(t − d)..., v(t − d)...], clipped to the
    model's effort limit; the torque is held until the next sample, as a drive
    updates its torque once a period. (Evaluating it at every plant step instead,
    from the current e and v, cost 2.3× the ideal actuator and did not change the
    tracking measurably.) The feed-forward torque τ_ff of the command is added
    (the net was trained without one).

    .. pydrake_system::

        name: ActuatorNet
        input_ports:
        - command
        - state
        output_ports:
        - effort

    Inside: "sampler" (`ActuatorNetSampler`: the history and the held torque),
    "feedforward" (a MatrixGain taking τ_ff out of the command) and "effort"
    (an Adder), so that no Python runs at the plant's steps between samples.

    Args:
        model: a trained `ActuatorNetModel` (see `LoadModel`).
        num_joints: n, all driven by the same model.
        period: s; refused unless it is the model's sample period.
        compiled: as `ActuatorNetSampler`.
    """

    def __init__(self, model: ActuatorNetModel, num_joints: int, period: float,
                 compiled=None):
        super().__init__()
        n = num_joints
        builder = DiagramBuilder()
        sampler = builder.AddNamedSystem(
            "sampler", ActuatorNetSampler(model, n, period, compiled))
        feedforward = builder.AddNamedSystem("feedforward", MatrixGain(
            np.hstack([np.zeros((n, 2 * n)), np.eye(n)])))
        effort = builder.AddNamedSystem("effort", Adder(2, n))
        builder.ExportInput(sampler.GetInputPort("command"), "command")
        builder.ConnectInput("command", feedforward.get_input_port())
        builder.ExportInput(sampler.GetInputPort("state"), "state")
        builder.Connect(sampler.GetOutputPort("torque"), effort.get_input_port(0))
        builder.Connect(feedforward.get_output_port(), effort.get_input_port(1))
        builder.ExportOutput(effort.get_output_port(), "effort")
        builder.BuildInto(self)


class ActuatorNetSampler(LeafSystem):
    """The net's part of `ActuatorNet`: its input history and the torque it
    holds between samples, τ (n,) N·m, without the feed-forward.

    .. pydrake_system::

        name: ActuatorNetSampler
        input_ports:
        - command
        - state
        output_ports:
        - torque

    State: group 0, the history rows, newest first: [e (length × n); v
    (length × n)]; group 1, τ. The sample (the history's shift, the forward
    pass and the clip) is one casadi Function of the model's weights, run as
    compiled C where a compiler is found (`compiled_function`: 43 µs for six
    joints of the seed's net, where numpy's forward pass alone took 78 µs and
    casadi's virtual machine 180 µs) or else in the virtual machine;
    `ActuatorNetModel.Predict` is the reference it equals to round-off.

    Args:
        model, num_joints, period: as `ActuatorNet`.
        compiled: True to compile (needs a C compiler), False not to, None
            (default) where a compiler is found.
    """

    def __init__(self, model: ActuatorNetModel, num_joints: int, period: float,
                 compiled=None):
        super().__init__()
        if abs(period - model.sample_period) > 1e-6 * model.sample_period:
            raise InputError(
                f"ActuatorNet: the model was trained at a sample period of "
                f"{model.sample_period:g} s; it cannot run every {period:g} s "
                "(its history would mean other delays)")
        self._model = model
        self._n = n = num_joints
        self._steps = HistorySteps(model.history, model.sample_period)
        self._length = max(self._steps) + 1
        self._command, self._state = DeclareCommandPorts(self, num_joints)
        self._history_index = self.DeclareDiscreteState(2 * self._length * n)
        self._torque_index = self.DeclareDiscreteState(n)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("torque", self._torque_index)

        size = 2 * self._length * n
        self._inputs = np.zeros(size + 5 * n)  # [history; command; state]
        self._history, self._torque = np.zeros(size), np.zeros(n)
        function = self._SampleFunction()
        if compiled is None:
            compiled = Compiler() is not None
        if compiled:
            self._sample = CompiledFunction(function, self._inputs,
                                            [self._history, self._torque])
        else:
            def Sample():
                history, torque = function(self._inputs)
                self._history[:] = history.full().ravel()
                self._torque[:] = torque.full().ravel()
            self._sample = Sample

    def _SampleFunction(self) -> casadi.Function:
        """[history; command; state] → (next history, τ): the new e and v in
        front, the oldest dropped; per joint the features [e(t − d)...,
        v(t − d)...] over the model's delays d, and on them the standardised
        forward pass of `ActuatorNetModel.Predict`."""
        model, n, L = self._model, self._n, self._length
        inputs = casadi.MX.sym("inputs", self._inputs.size)
        # casadi reshapes column-major: column l of the (n, L) matrix is row l
        # of the (L, n) row-major history
        e_old = casadi.reshape(inputs[:L * n], n, L)
        v_old = casadi.reshape(inputs[L * n:2 * L * n], n, L)
        command, state = inputs[2 * L * n:2 * L * n + 3 * n], inputs[2 * L * n + 3 * n:]
        e = casadi.horzcat(command[:n] - state[:n], e_old[:, :L - 1])
        v = casadi.horzcat(state[n:], v_old[:, :L - 1])
        features = casadi.vertcat(e[:, self._steps].T, v[:, self._steps].T)  # (k, n)
        h = ((features - casadi.repmat(casadi.DM(model.input_mean), 1, n))
             / casadi.repmat(casadi.DM(model.input_std), 1, n))
        layers = len(model.weights) // 2
        for i in range(layers):
            W, b = model.weights[2 * i], model.weights[2 * i + 1]
            h = casadi.mtimes(casadi.DM(W), h) + casadi.repmat(casadi.DM(b), 1, n)
            if i < layers - 1:
                h = h / (1.0 + casadi.fabs(h))  # softsign
        tau = h[0, :].T * model.output_std + model.output_mean
        tau = casadi.fmin(casadi.fmax(tau, -model.effort_limit), model.effort_limit)
        return casadi.Function("actuator_net_sample", [inputs], [
            casadi.vertcat(casadi.vec(e), casadi.vec(v)), tau])

    def _Update(self, context, discrete_state):
        size = self._history.size
        self._inputs[:size] = context.get_discrete_state(self._history_index).value()
        self._inputs[size:size + 3 * self._n] = self._command.Eval(context)
        self._inputs[size + 3 * self._n:] = self._state.Eval(context)
        self._sample()
        discrete_state.get_mutable_vector(self._history_index).SetFromVector(
            self._history)
        discrete_state.get_mutable_vector(self._torque_index).SetFromVector(
            self._torque)
