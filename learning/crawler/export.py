"""A trained policy's actor as ONNX, for `diagrams.crawler.crawler_policy_loop` and
`diagrams.insertion.insertion_loop`.

Written with onnx's own graph helpers, not `torch.onnx.export`: the actor is a
plain MLP, and torch's exporter traces it with torch.export, 1.7 s a policy
(5 s the first in a process) where writing its few nodes takes milliseconds,
and it fixed the batch dimension at 1."""

from pathlib import Path

import numpy as np

from drakeloop.learning.crawler.weights import POLICY_WEIGHTS, LoadPolicy

OPSET = 17


def ExportOnnx(source, path=None) -> Path:
    """Writes the deterministic actor of a trained policy folder (read from its
    weights, `weights.LoadPolicy`) or of a PPO model as ONNX: observation
    (batch, n_obs; the crawler's 4, a residual's 6, with r) float32 → the
    action mean (batch, n_action), before the clip to [−1, 1] and, for a
    residual policy, before it is summed into r and IVK is added (all done by
    `diagrams.crawler.crawler_policy_loop`, as `Policy` does them). Default path:
    `policy.onnx` in the folder."""
    import onnx
    if hasattr(source, "policy"):
        policy = source.policy
    else:
        policy, _ = LoadPolicy(Path(source), Path(source) / POLICY_WEIGHTS)
    if path is None:
        path = Path(source) / "policy.onnx"
    graph = _Graph()
    x = graph.Layers("observation", [policy.features_extractor,
                                     policy.mlp_extractor.policy_net, policy.action_net])
    graph.nodes[-1].output[0] = x = "action"  # the last node is action_net's Gemm
    n_obs, n_action = policy.observation_space.shape[0], policy.action_net.out_features
    model = onnx.helper.make_model(onnx.helper.make_graph(
        graph.nodes, "actor",
        [onnx.helper.make_tensor_value_info("observation", onnx.TensorProto.FLOAT,
                                            ["batch", n_obs])],
        [onnx.helper.make_tensor_value_info(x, onnx.TensorProto.FLOAT,
                                            ["batch", n_action])],
        graph.initializers), opset_imports=[onnx.helper.make_opsetid("", OPSET)],
        producer_name="drakeloop")
    onnx.checker.check_model(model, full_check=True)
    onnx.save(model, str(path))
    return Path(path)


class _Graph:
    """The nodes and weights of a chain of torch modules: Linear (Gemm), ReLU,
    Tanh, Sequential, SB3's FlattenExtractor (on a flat observation, nothing)
    and `features.ScaledObservation` (Mul)."""

    def __init__(self):
        self.nodes, self.initializers = [], []

    def Layers(self, x: str, modules) -> str:
        import torch
        from stable_baselines3.common.torch_layers import FlattenExtractor

        from drakeloop.learning.crawler.features import ScaledObservation
        for module in modules:
            if isinstance(module, torch.nn.Sequential):
                x = self.Layers(x, list(module))
            elif isinstance(module, torch.nn.Linear):
                x = self._Node("Gemm", [x, self._Weight(module.weight),
                                        self._Weight(module.bias)], transB=1)
            elif isinstance(module, torch.nn.ReLU):
                x = self._Node("Relu", [x])
            elif isinstance(module, torch.nn.Tanh):
                x = self._Node("Tanh", [x])
            elif isinstance(module, ScaledObservation):
                x = self._Node("Mul", [x, self._Weight(module.scale)])
            elif not isinstance(module, (FlattenExtractor, torch.nn.Identity)):
                raise TypeError(f"ExportOnnx writes Linear, ReLU, Tanh and the "
                                f"observation's scaling, not {type(module).__name__}")
        return x

    def _Weight(self, tensor) -> str:
        import onnx
        name = f"w{len(self.initializers)}"
        self.initializers.append(onnx.numpy_helper.from_array(
            tensor.detach().cpu().numpy().astype(np.float32), name))
        return name

    def _Node(self, op: str, inputs: list[str], **attributes) -> str:
        import onnx
        output = f"{op.lower()}{len(self.nodes)}"
        self.nodes.append(onnx.helper.make_node(op, inputs, [output], **attributes))
        return output
