"""A trained crawler policy's actor as ONNX, for `diagrams.crawler_policy_loop`."""

from pathlib import Path

from drakeloop.learning.crawler.weights import POLICY_WEIGHTS, LoadPolicy


def ExportOnnx(source, path=None) -> Path:
    """Writes the deterministic actor of a trained policy folder (read from its
    weights, `weights.LoadPolicy`) or of a PPO model as ONNX: observation
    (batch, 4; a residual's 6, with r) float32 → the action mean (batch, 2),
    before the clip to [−1, 1] and, for a residual policy, before it is summed
    into r and IVK is added (all done by `diagrams.crawler_policy_loop`, as
    `Policy` does them). Default path: `policy.onnx` in the folder."""
    import torch
    if hasattr(source, "policy"):
        policy = source.policy
    else:
        policy, _ = LoadPolicy(Path(source), Path(source) / POLICY_WEIGHTS)
    if path is None:
        path = Path(source) / "policy.onnx"
    actor = torch.nn.Sequential(policy.features_extractor, policy.mlp_extractor.policy_net,
                                policy.action_net).eval()
    example = torch.zeros(1, policy.observation_space.shape[0])
    torch.onnx.export(actor, (example,), str(path), input_names=["observation"],
                      output_names=["action"], dynamo=True, external_data=False,
                      verbose=False)
    return Path(path)
