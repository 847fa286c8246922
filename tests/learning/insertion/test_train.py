"""PPO of the residual insertion policy: the files a run writes, its resume, the
exported ONNX actor against the policy it came from, and that actor run inside
the insertion diagram against the environment run with the policy."""

import json

import numpy as np
import pandas as pd
import pytest

from drakeloop.diagrams.insertion.hole_fixture import BelievedTop
from drakeloop.diagrams.insertion.insertion_loop import MakeInsertionLoop, RunInsertion
from drakeloop.errors import InputError
from drakeloop.learning.crawler.weights import ReadWeights
from drakeloop.learning.insertion import train as insertion_training
from drakeloop.learning.insertion.env import InsertionEnv
from drakeloop.learning.insertion.train import LoadPolicy, Train
from drakeloop.systems.controllers.insertion_observation import (
    CONTROL_PERIOD,
    CORRECTION_LIMIT,
)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A run of 48 steps with the curriculum at rate 0.5 (the hole's y exempt
    from it), what it wrote, and its resume to 96 (refused first with other
    settings, another scenario among them) that keeps the rate and the exemption;
    its run.json is made one
    from before the penalties' choice, which resumes with them fixed; and what
    each environment was built with (`scale_penalties`), in both runs."""
    out = tmp_path_factory.mktemp("insertion") / "run"
    built = []  # each environment's keyword arguments, as training made it
    make_env = insertion_training._MakeEnv

    def MakeEnv(*args, **kwargs):
        built.append(kwargs)
        return make_env(*args, **kwargs)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(insertion_training, "_MakeEnv", MakeEnv)
        Train(out, 48, randomise=True, curriculum=True, curriculum_rate=0.5,
              curriculum_exempt=["hole.offset_y"], rollout_steps=48,
              checkpoint_every=48)
        first = dict(
            steps=list(pd.read_csv(out / "training.csv").steps),
            checkpoint=(out / "checkpoints" / "ppo_48_steps.pt").is_file(),
            status=json.loads((out / "status.json").read_text())["state"],
            curriculum=json.loads((out / "curriculum.json").read_text())["iteration"],
            policy=json.loads((out / "policy.json").read_text()),
            scale_penalties=[kwargs["scale_penalties"] for kwargs in built])
        settings = json.loads((out / "run.json").read_text())
        for key in ("curriculum_penalties", "force_penalty", "peak_force_penalty"):
            del settings[key]
        (out / "run.json").write_text(json.dumps(settings))
        with pytest.raises(InputError, match="other settings"):
            Train(out, 96, randomise=False, rollout_steps=48)
        with pytest.raises(InputError, match="other settings.*'scenario'"):
            Train(out, 96, randomise=True, curriculum=True, rollout_steps=48,
                  scenario="insertion_gear")
        del built[:]
        model = Train(out, 96, randomise=True, curriculum=True, rollout_steps=48,
                      checkpoint_every=48)
        first["resumed_scale_penalties"] = [kwargs["scale_penalties"] for kwargs in built]
    return out, first, model


def test_a_run_writes_its_policy_resumes_and_exports_the_same_actor(run):
    out, first, model = run
    policy = first["policy"]
    assert {k: first[k] for k in ("steps", "checkpoint", "status", "curriculum")} == dict(
        steps=[48], checkpoint=True, status="complete", curriculum=1)
    # the environments trained with the penalties the run recorded
    assert (first["scale_penalties"], first["resumed_scale_penalties"]) == ([True], [False])
    penalties = ("curriculum_penalties", "force_penalty", "peak_force_penalty")
    assert [policy[k] for k in penalties] == ["scaled", 1.0, 0.0]
    resumed = json.loads((out / "policy.json").read_text())
    assert [resumed[k] for k in penalties] == ["fixed", 1.0, 0.0]
    stage = json.loads((out / "curriculum.json").read_text())
    # k = 0.3^(0.5^i) at i = 2 after the resume: 0.3^0.25
    assert (stage["iteration"], stage["rate"]) == (2, 0.5)
    assert stage["factor"] == pytest.approx(0.3 ** 0.25, rel=1e-12)
    assert model.num_timesteps == 96
    assert list(pd.read_csv(out / "training.csv").steps) == [48, 96]
    assert json.loads((out / "policy.json").read_text())["steps"] == 96
    assert json.loads((out / "policy.json").read_text())["curriculum_exempt"] == [
        "hole.offset_y"]
    # the ONNX actor is the loaded policy's, before its clip
    import onnxruntime
    act, _ = LoadPolicy(out)
    session = onnxruntime.InferenceSession(str(out / "policy.onnx"),
                                           providers=["CPUExecutionProvider"])
    observations = np.random.default_rng(0).uniform(-1, 1, (20, 12)).astype(np.float32)
    for observation in observations:
        (action,) = session.run(None, {"observation": observation[None]})
        np.testing.assert_allclose(act(observation), np.clip(action[0], -1, 1),
                                   atol=1e-5)


def test_the_success_ratio_sets_the_learning_rate_and_survives_a_resume(tmp_path):
    out = tmp_path / "run"
    Train(out, 96, randomise=False, rollout_steps=48, checkpoint_every=48,
          learning_rate="success")  # an episode ends, at about 75 steps
    model = Train(out, 144, randomise=False, rollout_steps=48, checkpoint_every=48,
                  learning_rate="constant")  # resumed: keeps its own schedule
    table = pd.read_csv(out / "training.csv")
    assert list(table.steps) == [48, 96, 144] and list(table.episodes[:2]) == [0, 1]
    # the thesis' schedule from the successes logged: R = successes / 100 (the
    # window is not full), lr = 3e-4 · (0.05 + 0.95 · (1 − R)) for the next update;
    # the row at 144 holds only if the resume restored the outcomes
    ratio = table.successes.cumsum() / 100
    np.testing.assert_allclose(table.learning_rate, 3e-4 * (0.05 + 0.95 * (1 - ratio)),
                               rtol=1e-3)
    assert table.learning_rate.iloc[-1] < 3e-4
    assert model.policy.optimizer.param_groups[0]["lr"] == pytest.approx(
        table.learning_rate.iloc[-1], rel=1e-3)  # the last update used it
    schedule = ReadWeights(out / "checkpoints" / "ppo_144_steps.pt")[
        "learning_rate_schedule"]
    assert len(schedule["outcomes"]) == table.episodes.sum()
    assert json.loads((out / "policy.json").read_text())["learning_rate"] == "success"


def test_the_policy_system_steps_the_correction_as_the_trained_policy(run):
    out = run[0]
    act, _ = LoadPolicy(out)
    loop = MakeInsertionLoop(_Setup(), policy=out)
    network = loop.GetSubsystemByName("policy")
    rng = np.random.default_rng(1)
    for _ in range(20):
        observation = rng.uniform(-1, 1, 12).astype(np.float32)
        correction = observation[9:].astype(float)  # r, in units of the limit
        # the environment's step: the correction moves by the action's
        # 0.5 mm per unit, within ±5 mm
        expected = np.clip(correction * CORRECTION_LIMIT + act(observation) * 5e-4,
                           -CORRECTION_LIMIT, CORRECTION_LIMIT)
        r = network.Act(observation[:9], correction, np.repeat([-1.0, 1.0], 3))
        np.testing.assert_allclose(r * CORRECTION_LIMIT, expected, atol=1e-9)


def _Setup():
    from drakeloop.diagrams.scenario import LoadScenario
    return LoadScenario("insertion").setup


@pytest.fixture(scope="module")
def variable_run(tmp_path_factory):
    """A run of 48 steps whose policy sets the stiffness too; its resume
    without variable impedance is refused."""
    out = tmp_path_factory.mktemp("insertion") / "variable"
    Train(out, 48, randomise=False, variable_impedance=True, rollout_steps=48,
          checkpoint_every=48)
    with pytest.raises(InputError, match="variable_impedance"):
        Train(out, 96, randomise=False, rollout_steps=48)
    return out


def test_a_variable_impedance_policy_exports_six_actions(variable_run):
    import onnxruntime
    act, meta = LoadPolicy(variable_run)
    assert meta["variable_impedance"] is True
    assert json.loads((variable_run / "policy.json").read_text())[
        "variable_impedance"] is True
    session = onnxruntime.InferenceSession(str(variable_run / "policy.onnx"),
                                           providers=["CPUExecutionProvider"])
    observations = np.random.default_rng(2).uniform(-1, 1, (10, 15)).astype(np.float32)
    for observation in observations:
        (action,) = session.run(None, {"observation": observation[None]})
        assert action.shape == (1, 6)
        np.testing.assert_allclose(act(observation), np.clip(action[0], -1, 1),
                                   atol=1e-5)


@pytest.mark.parametrize("which", ["run", "variable_run"])
def test_the_policy_in_the_diagram_inserts_as_in_the_environment(which, request):
    out = request.getfixturevalue(which)
    out = out[0] if which == "run" else out
    act, meta = LoadPolicy(out)
    variable = meta["variable_impedance"]
    setup = _Setup()
    env = InsertionEnv(randomise={}, variable_impedance=variable)
    observation, _ = env.reset(seed=0)
    corrections, stiffness, tips, done = [], [], [], False
    while not done:
        observation, _, terminated, truncated, info = env.step(act(observation))
        corrections.append(env._correction.copy())
        stiffness.append(info.get("stiffness_scale", np.ones(3)))
        tips.append(info["tip"])
        done = terminated or truncated
    episode = RunInsertion(setup, policy=out)
    assert episode.success == info["success"]
    log = episode.log
    ends = CONTROL_PERIOD * np.arange(1, len(tips) + 1)  # of the environment's steps
    ends = ends[ends <= log.t.iloc[-1] + 1e-9]
    rows = log.iloc[np.searchsorted(log.t, ends - 1e-9)]
    # the correction the diagram's policy held over each control period, and the
    # tip at its end, as the environment's (the diagram's controller takes a
    # correction one controller period, 2 ms, later)
    np.testing.assert_allclose(rows[[f"correction_{a}" for a in "xyz"]].to_numpy(),
                               np.array(corrections)[:len(ends)], atol=2e-5)
    np.testing.assert_allclose(rows[[f"tip_{a}" for a in "xyz"]].to_numpy(),
                               np.array(tips)[:len(ends)], atol=5e-5)
    assert len(ends) >= len(tips) - 1
    assert np.ptp(np.array(corrections)) > 1e-4  # the policy moved the reference
    assert BelievedTop(setup)[2] - np.array(tips)[:, 2].min() > setup.success_depth / 2
    if variable:  # and the stiffness, as the environment's
        factors = rows[[f"stiffness_scale_{a}" for a in "xyz"]].to_numpy()
        np.testing.assert_allclose(factors, np.array(stiffness)[:len(ends)], rtol=1e-3)
        assert np.ptp(factors) > 1e-3
    else:
        assert "stiffness_scale_x" not in log


def test_a_folder_that_is_not_a_policy_is_refused(tmp_path):
    with pytest.raises(InputError, match="not a policy trained by"):
        LoadPolicy(tmp_path)
    (tmp_path / "policy.json").write_text(json.dumps(dict(task="crawler")))
    with pytest.raises(InputError, match="not an insertion policy"):
        LoadPolicy(tmp_path)


def test_a_run_trains_on_the_scenario_it_names(tmp_path):
    """The gear stage's environments, 48 steps, its name in run.json and
    policy.json; a scenario of another kind is refused before anything is
    written."""
    built = []
    make_env = insertion_training._MakeEnv

    def MakeEnv(*args, **kwargs):
        env = make_env(*args, **kwargs)
        built.append(env.setup.part)
        return env
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(insertion_training, "_MakeEnv", MakeEnv)
        Train(tmp_path / "gear", 48, randomise=False, rollout_steps=48,
              scenario="insertion_gear")
    assert built == ["sun_gear"]
    for name in ("run.json", "policy.json"):
        assert json.loads((tmp_path / "gear" / name).read_text())["scenario"] == (
            "insertion_gear")
    with pytest.raises(InputError, match="--scenario 'contact_1d': a scenario of kind"):
        Train(tmp_path / "other", 48, scenario="contact_1d")
    assert not (tmp_path / "other").exists()


@pytest.mark.parametrize("weights, option", [
    (dict(force_penalty=-1.0), "--force-penalty"),
    (dict(peak_force_penalty=float("inf")), "--peak-force-penalty")])
def test_a_bad_penalty_weight_is_refused_before_anything_is_written(tmp_path, weights,
                                                                    option):
    with pytest.raises(InputError, match=f"^{option} must be a finite number >= 0"):
        Train(tmp_path / "run", 48, **weights)
    assert not (tmp_path / "run").exists()
