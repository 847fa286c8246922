"""A learned policy exported to ONNX, run inside a Drake diagram (onnxruntime)."""

from pathlib import Path

import numpy as np
from pydrake.systems.framework import LeafSystem


class OnnxPolicy(LeafSystem):
    """Every `period` (s): action ← clip(network(observation), low, high), held
    until the next update (a zero-order hold, as a policy acting at its control
    rate does). The network is run by onnxruntime on one thread.

    .. pydrake_system::

        name: OnnxPolicy
        input_ports:
        - observation
        output_ports:
        - action

    Args:
        path: the .onnx file: one float32 input (batch, n_obs), one output
            (batch, n_action).
        period: the control period, s.
        low, high: the action bounds (scalars or (n_action,)).
    """

    def __init__(self, path, period, low=-1.0, high=1.0):
        super().__init__()
        import onnxruntime
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"ONNX policy '{path}' does not exist")
        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = 1
        self._session = onnxruntime.InferenceSession(
            str(path), options, providers=["CPUExecutionProvider"])
        (model_input,), (model_output,) = (self._session.get_inputs(),
                                           self._session.get_outputs())
        self._input_name = model_input.name
        n_obs, n_action = model_input.shape[-1], model_output.shape[-1]
        if not (isinstance(n_obs, int) and isinstance(n_action, int)):
            raise ValueError(f"ONNX policy '{path}': its input and output need a "
                             f"fixed last dimension, not {model_input.shape} → "
                             f"{model_output.shape}")
        self._low = np.broadcast_to(np.asarray(low, float), (n_action,))
        self._high = np.broadcast_to(np.asarray(high, float), (n_action,))
        self._observation = self.DeclareVectorInputPort("observation", n_obs)
        self._action = self.DeclareDiscreteState(n_action)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self.DeclareStateOutputPort("action", self._action)

    def Act(self, observation) -> np.ndarray:
        """The clipped action for one observation."""
        batch = np.asarray(observation, np.float32).reshape(1, -1)
        (action,) = self._session.run(None, {self._input_name: batch})
        return np.clip(action[0].astype(float), self._low, self._high)

    def _Update(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._action).SetFromVector(
            self.Act(self._observation.Eval(context)))
