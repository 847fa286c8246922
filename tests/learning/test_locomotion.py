"""ANYmal C's locomotion environment, its training and evaluation, and the
trained policy as a Drake diagram."""

import dataclasses
import json

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.quadruped.locomotion_policy_loop import MakeLocomotionPolicyLoop
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.learning.locomotion.env import AnymalLocomotionEnv

DT = 0.005


@pytest.fixture(scope="module")
def env():
    return AnymalLocomotionEnv()


def test_gymnasium_s_and_sb3_s_checkers_pass_and_seeded_resets_repeat(env):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as check_sb3
    check_env(env, skip_render_check=True)
    check_sb3(env, warn=False)
    runs = []
    for _ in range(2):
        observation, info = env.reset(seed=11)
        steps = [env.step(np.full(12, 0.3))[:2] for _ in range(20)]
        runs.append((observation, info["machine"], steps))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1]
    for (a, ra), (b, rb) in zip(runs[0][2], runs[1][2]):
        np.testing.assert_array_equal(a, b)
        assert ra == rb
    other, _ = env.reset(seed=12)
    assert not np.array_equal(other, runs[0][0])


def test_the_environment_is_registered_under_its_id():
    import gymnasium as gym
    made = gym.make("drakeloop.learning.environments:drakeloop/AnymalLocomotion-v0")
    # The slides' 108 numbers and the trot's phase (sin, cos).
    assert made.observation_space.shape == (110,) and made.action_space.shape == (12,)
    made.close()


@pytest.mark.parametrize("command, tracking", [
    ([0.0, 0.0, 0.0], 1.0 + 0.5),
    ([1.0, 0.0, 0.0], np.exp(-1.0 / 0.25) + 0.5),  # standing: |v_cmd − v|² = 1
])
def test_standing_still_earns_the_tracking_reward_of_its_command(command, tracking):
    """Without the costs (k_c = 0), a robot standing still earns
    T·(exp(−|v_cmd|²/0.25) + 0.5·exp(−ω_cmd²/0.25)) a step (no gait: the
    trot would step in place)."""
    still = dataclasses.replace(LoadScenario("anymal").setup, gait="none")
    env = AnymalLocomotionEnv(still, randomise=False)
    env.reset(seed=0, options={"command": command, "curriculum": 0.0})
    for _ in range(800):  # 4 s: the stance's sway settles
        _, reward, terminated, _, _ = env.step(np.zeros(12))
        assert not terminated
    assert reward == pytest.approx(DT * tracking, rel=1e-3)


def test_a_robot_whose_drives_give_way_falls_and_the_episode_ends():
    weak = dataclasses.replace(LoadScenario("anymal").setup, position_gain=1.0,
                               velocity_gain=0.1)
    env = AnymalLocomotionEnv(weak)
    env.reset(seed=0)
    fell_at = None
    for step in range(400):
        _, _, terminated, truncated, info = env.step(np.zeros(12))
        if terminated:
            fell_at = (step + 1) * DT
            break
    assert fell_at is not None and fell_at < 2.0
    assert info["fallen"] and not truncated


def test_the_onnx_policy_in_a_diagram_walks_as_the_environment_does(env, tmp_path):
    """The same (untrained) actor, run by the environment step by step and by
    `OnnxPolicy` inside one diagram: the same motion to round-off."""
    from stable_baselines3 import PPO

    from drakeloop.learning.crawler.export import ExportOnnx
    from drakeloop.learning.locomotion.policy import PolicyKwargs
    from drakeloop.systems.controllers.onnx_policy import OnnxPolicy
    model = PPO("MlpPolicy", env, seed=3, policy_kwargs=PolicyKwargs(), device="cpu")
    with __import__("torch").no_grad():  # an actor that moves the legs visibly
        for p in model.policy.action_net.parameters():
            p.mul_(30.0)
    ExportOnnx(model, tmp_path / "policy.onnx")
    actor = OnnxPolicy(tmp_path / "policy.onnx", DT)
    command = [0.5, 0.0, 0.2]
    env_no_draws = AnymalLocomotionEnv(randomise=False)
    observation, _ = env_no_draws.reset(seed=5, options={"command": command})
    plant = env_no_draws.loop.plant
    start = plant.GetPositionsAndVelocities(
        plant.GetMyContextFromRoot(env_no_draws._simulator.get_context()))
    moved = 0.0
    for _ in range(100):
        action = actor.Act(observation)
        moved = max(moved, np.max(np.abs(action)))
        observation, *_ = env_no_draws.step(action)
    by_env = plant.GetPositionsAndVelocities(
        plant.GetMyContextFromRoot(env_no_draws._simulator.get_context()))

    loop = MakeLocomotionPolicyLoop(LoadScenario("anymal").setup, tmp_path, command)
    context = loop.diagram.CreateDefaultContext()
    station_plant = loop.station.plant
    station_plant.SetPositionsAndVelocities(
        station_plant.GetMyMutableContextFromRoot(context), start)
    Simulator(loop.diagram, context).AdvanceTo(100 * DT)
    by_diagram = station_plant.GetPositionsAndVelocities(
        station_plant.GetMyContextFromRoot(context))
    assert moved > 0.1  # the actions are not all near zero
    assert np.linalg.norm(by_env - start) > 0.1  # it moved
    np.testing.assert_allclose(by_diagram, by_env, rtol=0, atol=1e-9)


def test_training_writes_weights_resumes_and_the_folder_evaluates(tmp_path):
    from drakeloop.cli import main
    from drakeloop.learning.locomotion.policy import Policy
    from drakeloop.learning.locomotion.train import Train
    out = tmp_path / "run"
    Train("ideal", out, 512, envs=2, checkpoint_every=512)  # one rollout: 2 × 256
    assert (out / "checkpoints" / "ppo_512_steps.pt").is_file()
    model = Train("ideal", out, 1024, envs=2, checkpoint_every=512)  # resumed
    assert model.num_timesteps == 1024
    rows = (out / "training.csv").read_text().splitlines()
    assert [r.split(",")[0] for r in rows[1:]] == ["512", "1024"]
    curriculum = json.loads((out / "curriculum.json").read_text())
    assert curriculum["iteration"] == 2
    assert curriculum["factor"] == pytest.approx(0.3 ** (0.997 ** 2))
    observation = np.linspace(-1, 1, 110).astype(np.float32)
    np.testing.assert_allclose(Policy(out)(observation),
                               model.predict(observation, deterministic=True)[0])
    with pytest.raises(Exception, match="resuming a run of other settings"):
        Train("ideal", out, 3000, envs=2, algorithm="trpo")
    with pytest.raises(Exception, match="--workers 3: give 1"):
        Train("ideal", tmp_path / "other", 3000, envs=2, workers=3)

    evaluation = tmp_path / "eval"
    assert main(["locomotion", "eval", "--policy", str(out), "--episodes", "2",
                 "--duration", "2.5", "--out", str(evaluation)]) == 0
    summary = json.loads((evaluation / "summary.json").read_text())
    assert summary["all"]["episodes"] == 2
    for name in ("episodes.csv", "tracking.png", "best.html", "worst.html"):
        assert (evaluation / name).stat().st_size > 0
    assert main(["locomotion", "eval", "--policy", str(out), "--out",
                 str(evaluation)]) == 2  # not empty, no --force


def test_the_verbs_refuse_bad_input_in_one_line(tmp_path, capsys):
    from drakeloop.cli import main
    assert main(["locomotion", "train", "--actuator", "net", "--steps", "10",
                 "--out", str(tmp_path / "a")]) == 2
    assert "--actuator net needs --actuator-model" in capsys.readouterr().err
    assert main(["locomotion", "eval", "--policy", str(tmp_path), "--out",
                 str(tmp_path / "b")]) == 2
    assert "policy.json does not exist" in capsys.readouterr().err
    assert main(["locomotion", "eval", "--policy", str(tmp_path), "--machine",
                 "test_stand", "--out", str(tmp_path / "b")]) == 2
    assert "this verb takes QuadrupedStation" in capsys.readouterr().err
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


def test_a_sensing_delay_shows_the_state_one_control_period_late():
    """With the state sensed 5 ms late (one control period), under the same
    open-loop actions the delayed observation of the base and joints at step k
    is the prompt one at step k − 1; at reset the buffer holds the start, not
    zeros (a base quaternion of zero)."""
    setup = LoadScenario("anymal").setup
    prompt = AnymalLocomotionEnv(setup, randomise=False)
    late = AnymalLocomotionEnv(dataclasses.replace(setup, sensing_delay=0.005),
                               randomise=False)
    actions = np.random.default_rng(2).uniform(-0.5, 0.5, (20, 12))
    seen = []
    for env in (prompt, late):
        observation, _ = env.reset(seed=4, options={"command": [0.5, 0.0, 0.0]})
        rows = [observation]
        for action in actions:
            rows.append(env.step(action)[0])
        seen.append(np.array(rows))
    state = slice(0, 33)  # gravity, base velocities, joint positions and velocities
    np.testing.assert_array_equal(seen[1][0, state], seen[0][0, state])
    np.testing.assert_allclose(seen[1][1:, state], seen[0][:-1, state], atol=1e-6)
    assert np.abs(seen[1][5:, state] - seen[0][5:, state]).max() > 1e-3  # it moved


def test_the_reward_is_clipped_at_zero_when_the_costs_outweigh_the_tracking():
    """k_c = 10⁶: every cost outweighs the tracking; the reward is 0, never
    negative, so that falling never pays."""
    env = AnymalLocomotionEnv(randomise=False)
    env.reset(seed=0, options={"command": [1.0, 0.0, 0.0], "curriculum": 1e6})
    rewards = [env.step(np.full(12, 0.5 * (-1) ** k))[1] for k in range(20)]
    assert rewards == [0.0] * 20
