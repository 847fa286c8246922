"""A learned actuator (Hwangbo et al. 2019) as a block: `ActuatorNetModel` inside."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drakeloop.errors import InputError
from drakeloop.systems.actuators._command import DeclareCommandPorts, SplitCommand
from drakeloop.systems.actuators.actuator_net_model import (
    ActuatorNetModel,
    HistorySteps,
)


class ActuatorNet(LeafSystem):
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

    Args:
        model: a trained `ActuatorNetModel` (see `LoadModel`).
        num_joints: n, all driven by the same model.
        period: s; refused unless it is the model's sample period.
    """

    def __init__(self, model: ActuatorNetModel, num_joints: int, period: float):
        super().__init__()
        if abs(period - model.sample_period) > 1e-6 * model.sample_period:
            raise InputError(
                f"ActuatorNet: the model was trained at a sample period of "
                f"{model.sample_period:g} s; it cannot run every {period:g} s "
                "(its history would mean other delays)")
        self._model = model
        self._n = num_joints
        self._steps = HistorySteps(model.history, model.sample_period)
        self._length = max(self._steps) + 1
        self._command, self._state = DeclareCommandPorts(self, num_joints)
        # History rows, newest first: [e (length × n); v (length × n)]; then τ.
        self._x = self.DeclareDiscreteState(2 * self._length * num_joints
                                            + num_joints)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareVectorOutputPort("effort", num_joints, self._CalcEffort,
                                     {self.xd_ticket(),
                                      self._command.ticket()})

    def Features(self, e_history, v_history) -> np.ndarray:
        """(n, 2·len(history)) features from histories (length × n), newest first."""
        return np.concatenate([e_history[self._steps].T, v_history[self._steps].T],
                              axis=1)

    def _Update(self, context, discrete_state):
        n, L = self._n, self._length
        x = context.get_discrete_state(self._x).value()
        q_des, _, _ = SplitCommand(self._command.Eval(context), n)
        state = self._state.Eval(context)
        e = np.vstack([q_des - state[:n], x[:L * n].reshape(L, n)[:-1]])
        v = np.vstack([state[n:], x[L * n:2 * L * n].reshape(L, n)[:-1]])
        tau = self._model.Predict(self.Features(e, v))
        discrete_state.get_mutable_vector(self._x).SetFromVector(
            np.concatenate([e.ravel(), v.ravel(), tau]))

    def _CalcEffort(self, context, output):
        tau = context.get_discrete_state(self._x).value()[-self._n:]
        output.SetFromVector(tau + SplitCommand(self._command.Eval(context),
                                                self._n)[2])
