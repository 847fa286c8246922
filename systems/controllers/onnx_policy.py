"""A learned policy exported to ONNX, run inside a Drake diagram (onnxruntime)."""

from pathlib import Path
from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import LeafSystem

from drakeloop.errors import InputError


class OnnxNetwork(NamedTuple):
    """An .onnx file loaded: its onnxruntime session (one thread), the name of
    its input, and its numbers of inputs and outputs."""

    path: Path
    session: object
    input_name: str
    inputs: int
    outputs: int


def LoadOnnx(path) -> OnnxNetwork:
    """The network in the .onnx file `path`: one float32 input (batch, n_obs),
    one output (batch, n_action).

    Raises:
        FileNotFoundError: no such file.
        InputError: a last dimension that is not fixed.
    """
    import onnxruntime
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"ONNX policy '{path}' does not exist")
    options = onnxruntime.SessionOptions()
    options.intra_op_num_threads = options.inter_op_num_threads = 1
    session = onnxruntime.InferenceSession(
        str(path), options, providers=["CPUExecutionProvider"])
    (model_input,), (model_output,) = session.get_inputs(), session.get_outputs()
    n_obs, n_action = model_input.shape[-1], model_output.shape[-1]
    if not (isinstance(n_obs, int) and isinstance(n_action, int)):
        raise InputError(f"ONNX policy '{path}': its input and output need a "
                         f"fixed last dimension, not {model_input.shape} → "
                         f"{model_output.shape}")
    return OnnxNetwork(path, session, model_input.name, n_obs, n_action)


class OnnxPolicy(LeafSystem):
    """Every `period` (s): action ← clip(network(observation), low, high), held
    until the next update (a zero-order hold, as a policy acting at its control
    rate does). The network is run by onnxruntime on one thread.

    With `increment`, the policy is incremental: its output is the running sum
    r ← clip(r + increment · clip(network([observation, r]), −1, 1), lo, hi)
    (r starts at 0), which the network also sees — the residual crawler
    policy's correction (`systems.controllers.residual_step`). The observation port is then
    n_obs − n_action wide, and the input `bounds` [lo; hi] (2 n_action) gives
    the sum's bounds at each update.

    .. pydrake_system::

        name: OnnxPolicy
        input_ports:
        - observation
        - bounds (incremental policies only)
        output_ports:
        - action

    Args:
        network: the .onnx file (one float32 input (batch, n_obs), one output
            (batch, n_action)), or the `OnnxNetwork` `LoadOnnx` loaded from it.
        period: the control period, s.
        low, high: the action bounds (scalars or (n_action,)).
        increment: None, or the incremental policy's step scale (a scalar or
            (n_action,)).
    """

    def __init__(self, network, period, low=-1.0, high=1.0, increment=None):
        super().__init__()
        if not isinstance(network, OnnxNetwork):
            network = LoadOnnx(network)
        path, self._session, self._input_name, n_obs, n_action = network
        self._increment = increment
        if increment is not None:
            if n_obs <= n_action:
                raise InputError(f"ONNX policy '{path}': an incremental "
                                 f"policy's input is [observation, action], wider "
                                 f"than its {n_action} outputs; it takes {n_obs}")
            n_obs -= n_action
        self._low = np.broadcast_to(np.asarray(low, float), (n_action,))
        self._high = np.broadcast_to(np.asarray(high, float), (n_action,))
        self._observation = self.DeclareVectorInputPort("observation", n_obs)
        if increment is not None:
            self._bounds = self.DeclareVectorInputPort("bounds", 2 * n_action)
        self._action = self.DeclareDiscreteState(n_action)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("action", self._action)

    def Act(self, observation, action=None, bounds=None) -> np.ndarray:
        """The clipped action for one observation (for an incremental policy,
        the next sum from the current one, `action`, within `bounds`)."""
        if self._increment is not None:
            observation = np.append(observation, action)
        batch = np.asarray(observation, np.float32).reshape(1, -1)
        (output,) = self._session.run(None, {self._input_name: batch})
        output = output[0].astype(float)
        if self._increment is None:
            return np.clip(output, self._low, self._high)
        low, high = np.split(np.asarray(bounds, float), 2)
        return np.clip(action + self._increment * np.clip(output, -1.0, 1.0),
                       np.maximum(low, self._low), np.minimum(high, self._high))

    def _Update(self, context, discrete_state):
        action = discrete_state.get_mutable_vector(self._action)
        bounds = self._bounds.Eval(context) if self._increment is not None else None
        action.SetFromVector(self.Act(self._observation.Eval(context),
                                      action.CopyToVector(), bounds))
