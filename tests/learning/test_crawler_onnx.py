"""The crawler policy exported to ONNX and run in a Drake diagram gives the torch
policy's actions, and drives the crawler as the environment does (but for one
plant step of delay)."""

import json

import numpy as np
import pytest
import torch
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.crawler.crawler_loop import StartPose
from drakeloop.diagrams.crawler.crawler_policy_loop import MakeCrawlerPolicyLoop
from drakeloop.learning.crawler.env import CrawlerEnv
from drakeloop.learning.crawler.export import ExportOnnx
from drakeloop.learning.crawler.features import ScaledObservation
from drakeloop.learning.crawler.policy import Policy
from drakeloop.learning.crawler.residual import MakeEnv
from drakeloop.systems.controllers.residual_step import (
    RESIDUAL_INCREMENT,
    Accumulate,
    CorrectionBounds,
)


def _RandomPolicy(folder, residual):
    """An untrained PPO policy whose weights are scrambled, so its actions are
    O(1) and differ between observations (fresh ones are ≈ 0)."""
    from stable_baselines3 import PPO
    model = PPO("MlpPolicy", MakeEnv("ideal", residual, episode_steps=10), seed=0,
                policy_kwargs=dict(net_arch=[16, 16], activation_fn=torch.nn.ReLU,
                                   features_extractor_class=ScaledObservation))
    generator = torch.Generator().manual_seed(1)
    with torch.no_grad():
        for parameter in model.policy.parameters():
            parameter.copy_(0.3 * torch.randn(parameter.shape, generator=generator))
    folder.mkdir()
    torch.save(model.policy.state_dict(), folder / "policy.pt")
    (folder / "policy.json").write_text(json.dumps(dict(residual=residual,
                                                        net_arch=[16, 16])))
    ExportOnnx(folder)
    return folder


@pytest.mark.parametrize("residual", [False, True])
def test_onnx_actions_equal_the_torch_policy(tmp_path, residual):
    folder = _RandomPolicy(tmp_path / "policy", residual)
    torch_policy = Policy(folder)
    loop = MakeCrawlerPolicyLoop(CrawlerEnv("ideal").params, folder)
    rng = np.random.default_rng(0)
    observations = rng.uniform([-0.3, -2.0, -0.2, -1.0], [0.3, 2.0, 0.2, 1.0], (200, 4))
    if residual:  # the network also sees the correction r; the policy sums into it
        corrections = rng.uniform(-1.0, 1.0, (200, 2))
        commands = observations[:, 2:]
        onnx_actions = np.array([
            loop.policy.Act(o, r, np.concatenate(CorrectionBounds(c)))
            for o, r, c in zip(observations, corrections, commands)])
        raw = torch_policy._model.predict(
            np.hstack([observations, corrections]).astype(np.float32),
            deterministic=True)[0]
        expected = np.array([Accumulate(r, a, c)
                             for r, a, c in zip(corrections, raw, commands)])
        # a step moves r by at most the increment (or to its bound), and here
        # does move it
        assert np.mean(np.abs(onnx_actions - corrections) <= RESIDUAL_INCREMENT + 1e-12) > 0.5
        assert np.ptp(onnx_actions - corrections) > RESIDUAL_INCREMENT
    else:
        onnx_actions = np.array([loop.policy.Act(o) for o in observations])
        expected = torch_policy._model.predict(observations.astype(np.float32),
                                               deterministic=True)[0]
        assert np.ptp(onnx_actions) > 1.0  # the actions do vary: not a trivial match
        assert np.mean(np.abs(onnx_actions) == 1.0) < 0.9  # and are not all clipped
    np.testing.assert_allclose(onnx_actions, expected, atol=1e-5)


def test_the_onnx_actor_takes_a_batch(tmp_path):
    """The file's batch dimension is free: 200 observations at once give the
    network's 200 outputs, row by row the same as one at a time."""
    import onnxruntime
    folder = _RandomPolicy(tmp_path / "policy", residual=False)
    session = onnxruntime.InferenceSession(str(folder / "policy.onnx"))
    observations = np.random.default_rng(2).uniform(-0.3, 0.3, (200, 4)).astype(np.float32)
    batch = session.run(None, {"observation": observations})[0]
    assert batch.shape == (200, 2)
    single = [session.run(None, {"observation": o[None]})[0][0] for o in observations]
    np.testing.assert_allclose(batch, single, atol=1e-6)
    with torch.no_grad():
        model = Policy(folder)._model
        mean = model.action_net(model.mlp_extractor.policy_net(
            model.features_extractor(torch.from_numpy(observations)))).numpy()
    np.testing.assert_allclose(batch, mean, atol=1e-5)


@pytest.mark.parametrize("residual", [False, True])
def test_the_onnx_diagram_drives_the_crawler_as_the_environment_does(tmp_path,
                                                                     residual):
    folder = _RandomPolicy(tmp_path / "policy", residual)
    policy, command, steps = Policy(folder), [0.1, 0.4], 30
    env = CrawlerEnv("ideal", episode_steps=steps)
    observation, start = env.reset(seed=3, options=dict(command=command))
    expected = []
    for _ in range(steps):
        observation, _, _, _, info = env.step(policy(observation))
        expected.append(info["velocity"])

    loop = MakeCrawlerPolicyLoop(env.params, folder)
    simulator = Simulator(loop.diagram)
    context = simulator.get_mutable_context()
    plant, base = loop.crawler.plant, loop.crawler.base
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetFreeBodyPose(plant_context, base, StartPose(env.params, start["heading"]))
    plant.GetJointByName("caster_swivel_joint").set_angle(plant_context,
                                                          start["caster"])
    loop.diagram.GetInputPort("command").FixValue(context, command)
    velocity = loop.diagram.GetOutputPort("velocity")
    actual = []
    for k in range(1, steps + 1):
        simulator.AdvanceTo(k * env.params.control_period)
        actual.append(velocity.Eval(context).copy())
    expected, actual = np.array(expected), np.array(actual)
    assert np.ptp(expected[:, 1]) > 0.05  # the policy does move it about
    # The diagram's servo takes each new action one plant step (5 ms) after the
    # policy computes it (all discrete updates at one instant read the state
    # before it); the environment applies it at once. So close, not equal.
    difference = np.abs(actual - expected)
    assert np.max(difference[:, 0]) < 0.005 and np.max(difference[:, 1]) < 0.06
    assert np.sqrt(np.mean(difference ** 2, axis=0)) == pytest.approx(0, abs=0.012)
