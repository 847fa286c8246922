"""PPO's environments in Ray actors give the rollouts of SB3's own
vectorised environments, seed for seed."""

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

ray = pytest.importorskip("ray")


@pytest.fixture(scope="module")
def local_ray():
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False,
             configure_logging=False)
    yield
    ray.shutdown()


def _CartPole():
    return gym.make("CartPole-v1")


def test_steps_resets_and_attributes_are_those_of_sb3s_own(local_ray):
    from drakeloop.learning.common.ray_vec_env import RayVecEnv
    ours, theirs = RayVecEnv([_CartPole] * 2), DummyVecEnv([_CartPole] * 2)
    for vec in (ours, theirs):
        vec.seed(7)
    np.testing.assert_array_equal(ours.reset(), theirs.reset())
    actions = np.random.default_rng(0).integers(0, 2, (120, 2))
    ended = 0
    for action in actions:  # random actions end CartPole's episodes in ~20 steps
        a, b = ours.step(action), theirs.step(action)
        for x, y in zip(a[:3], b[:3]):
            np.testing.assert_array_equal(x, y)
        for info_a, info_b in zip(a[3], b[3]):
            assert info_a.keys() == info_b.keys()
            if "terminal_observation" in info_b:
                ended += 1
                np.testing.assert_array_equal(info_a["terminal_observation"],
                                              info_b["terminal_observation"])
    assert ended >= 4  # the auto-reset was exercised
    assert ours.get_attr("spec")[0].id == "CartPole-v1"
    ours.set_attr("marker", 3, indices=[1])
    assert ours.env_method("get_wrapper_attr", "marker", indices=[1]) == [3]
    assert ours.has_attr("marker") is False  # only one of the two has it
    ours.close()
    theirs.close()


def test_an_insertion_run_on_ray_trains_the_policy_of_a_local_run(local_ray, tmp_path):
    import torch

    from drakeloop.learning.crawler.weights import ReadWeights
    from drakeloop.learning.insertion.train import Train
    for backend in ("local", "ray"):
        Train(tmp_path / backend, 24, randomise=True, rollout_steps=24,
              backend=backend)
    a, b = (ReadWeights(tmp_path / backend / "policy.pt") for backend in ("local", "ray"))
    assert a.keys() == b.keys()
    for name in a:
        torch.testing.assert_close(a[name], b[name], rtol=0, atol=0)
    # and the update moved them (the exploration's log std starts at −2): the
    # comparison is not of two initial networks
    assert torch.all(a["log_std"] != -2.0)
