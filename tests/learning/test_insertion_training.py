"""PPO of the residual insertion policy: the files a run writes, its resume, and
the exported ONNX actor against the policy it came from."""

import json

import numpy as np
import pandas as pd
import pytest

from drakeloop.errors import InputError
from drakeloop.learning.insertion_training import LoadPolicy, Train


def test_a_run_writes_its_policy_resumes_and_exports_the_same_actor(tmp_path):
    out = tmp_path / "run"
    Train(out, 48, randomise=True, curriculum=True, rollout_steps=48,
          checkpoint_every=48)
    first = pd.read_csv(out / "training.csv")
    assert list(first.steps) == [48]
    assert (out / "checkpoints" / "ppo_48_steps.pt").is_file()
    assert json.loads((out / "status.json").read_text())["state"] == "complete"
    # the curriculum's factor at iteration 1 of the slides' rule
    assert json.loads((out / "curriculum.json").read_text())["iteration"] == 1
    with pytest.raises(InputError, match="other settings"):
        Train(out, 96, randomise=False, rollout_steps=48)
    model = Train(out, 96, randomise=True, curriculum=True, rollout_steps=48,
                  checkpoint_every=48)
    assert model.num_timesteps == 96
    assert list(pd.read_csv(out / "training.csv").steps) == [48, 96]
    assert json.loads((out / "policy.json").read_text())["steps"] == 96
    # the ONNX actor is the loaded policy's, before its clip
    import onnxruntime
    act = LoadPolicy(out)
    session = onnxruntime.InferenceSession(str(out / "policy.onnx"),
                                           providers=["CPUExecutionProvider"])
    observations = np.random.default_rng(0).uniform(-1, 1, (20, 12)).astype(np.float32)
    for observation in observations:
        (action,) = session.run(None, {"observation": observation[None]})
        np.testing.assert_allclose(act(observation), np.clip(action[0], -1, 1),
                                   atol=1e-5)


def test_a_folder_that_is_not_a_policy_is_refused(tmp_path):
    with pytest.raises(InputError, match="not a policy trained by"):
        LoadPolicy(tmp_path)
    (tmp_path / "policy.json").write_text(json.dumps(dict(task="crawler")))
    with pytest.raises(InputError, match="not an insertion policy"):
        LoadPolicy(tmp_path)
