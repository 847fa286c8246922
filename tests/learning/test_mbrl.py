"""Model-based RL: the models and planners against known systems and optima,
eq. 14 by hand, the MPC as a Drake system against the same policy in the
environment, and a short run of Algorithm 2 (that it learns, and that a kill
loses nothing)."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import torch
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drakeloop.diagrams.quadruped.soft_quadruped_loop import MakeSoftQuadrupedLoop
from drakeloop.learning.mbrl.dynamics import (
    EnsembleDynamics,
    LoadModel,
    MlpDynamics,
    Normaliser,
)
from drakeloop.learning.mbrl.env import SoftQuadrupedEnv
from drakeloop.learning.mbrl.evaluation import PredictionError
from drakeloop.learning.mbrl.mpc import MpcPolicy
from drakeloop.learning.mbrl.planners import Cem, RandomShooting
from drakeloop.learning.mbrl.train import MbrlSettings, RolloutEpisode, TrainMbrl
from drakeloop.systems.controllers.model_predictive_controller import (
    ModelPredictiveController,
)


def test_the_normalisation_round_trips_and_makes_zero_mean_unit_spread():
    data = np.random.default_rng(0).normal([3.0, -1.0, 5.0], [2.0, 0.1, 0.0], (500, 3))
    n = Normaliser.Of(data)
    z = n.Apply(data)
    np.testing.assert_allclose(z[:, :2].mean(0), 0.0, atol=1e-5)
    np.testing.assert_allclose(z[:, :2].std(0), 1.0, atol=1e-5)
    np.testing.assert_allclose(z[:, 2], 0.0, atol=1e-5)  # constant: only shifted
    np.testing.assert_allclose(n.Invert(z), data, atol=1e-5)
    t = torch.from_numpy(data.astype(np.float32))
    np.testing.assert_allclose(n.Invert(n.Apply(t)).numpy(), data, atol=1e-4)


def _LinearData(rows, seed):
    rng = np.random.default_rng(seed)
    A = np.array([[0.0, 0.1, 0.0], [-0.1, 0.0, 0.05], [0.0, 0.0, -0.2]])
    B = np.array([[0.2, 0.0], [0.0, 0.3], [0.1, -0.1]])
    o = rng.normal(0.0, 1.0, (rows, 3)).astype(np.float32)
    a = rng.uniform(0.0, 1.0, (rows, 2)).astype(np.float32)
    return o, a, (o + o @ A.T + a @ B.T).astype(np.float32)


def test_the_mlp_learns_a_known_linear_system_to_five_percent():
    """One-step error over the spread of Δo on fresh data (measured: 2.2–2.5 %)."""
    model = MlpDynamics(3, 2, hidden=(64,), seed=0)
    model.Fit(*_LinearData(4000, 0), epochs=60, batch_size=128)
    o, a, following = _LinearData(1000, 1)  # fresh data
    predicted = model.Step(torch.from_numpy(o), torch.from_numpy(a)).numpy()
    error = np.sqrt(np.mean((predicted - following) ** 2, axis=0))
    spread = np.std(following - o, axis=0)
    assert np.all(error < 0.05 * spread), error / spread


def test_a_warm_started_fit_keeps_its_normalisers_and_trains_on_from_its_weights():
    """Data aggregation as Kahn et al.'s code does it: the second fit starts where
    the first ended (its first epoch's loss below a fresh model's first epoch on
    more data of the same system) with the statistics of the first data."""
    model = MlpDynamics(3, 2, hidden=(32,), seed=0)
    model.Fit(*_LinearData(2000, 0), epochs=20)
    mean, std = model.inputs.mean.copy(), model.inputs.std.copy()
    more = _LinearData(2000, 1)
    warm = model.Fit(*more, epochs=1, keep_normalisers=True)
    np.testing.assert_array_equal(model.inputs.mean, mean)
    np.testing.assert_array_equal(model.inputs.std, std)
    fresh = MlpDynamics(3, 2, hidden=(32,), seed=0)
    cold = fresh.Fit(*more, epochs=1)
    assert not np.array_equal(fresh.inputs.mean, mean)  # this data's own statistics
    assert warm[0] < 0.5 * cold[0], (warm, cold)


def test_the_folded_step_is_the_normalised_network_to_round_off():
    model = MlpDynamics(3, 2, hidden=(16, 8), seed=1)
    model.Fit(*_LinearData(500, 0), epochs=3)
    o, a, _ = (torch.from_numpy(x) for x in _LinearData(50, 3))
    with torch.no_grad():  # eqs. 10–11 written out
        x = (torch.cat([o, a], 1) - torch.from_numpy(model.inputs.mean)) / torch.from_numpy(
            model.inputs.std)
        reference = o + model.nets[0](x) * torch.from_numpy(model.targets.std) \
            + torch.from_numpy(model.targets.mean)
    torch.testing.assert_close(model.Step(o, a), reference, rtol=1e-5, atol=1e-6)


def test_a_saved_model_loads_back_to_the_same_predictions(tmp_path):
    model = EnsembleDynamics(3, 2, hidden=(16,), seed=4, members=3)
    model.Fit(*_LinearData(300, 0), epochs=2)
    model.Save(tmp_path / "m")
    loaded = LoadModel(tmp_path / "m")
    o, a, _ = (torch.from_numpy(x) for x in _LinearData(7, 2))
    torch.testing.assert_close(loaded.MemberMeans(o, a), model.MemberMeans(o, a))


def test_the_ensembles_spread_grows_away_from_its_data():
    rng = np.random.default_rng(0)
    o = rng.uniform(-1.0, 1.0, (2000, 1)).astype(np.float32)
    a = np.zeros((2000, 1), np.float32)
    model = EnsembleDynamics(1, 1, hidden=(32, 32), seed=0, members=5)
    model.Fit(o, a, o + np.sin(3 * o), epochs=40)
    def Spread(x):
        means = model.MemberMeans(torch.tensor([[x]]), torch.zeros(1, 1))
        return float(means.std(dim=0))
    inside, outside = Spread(0.0), Spread(6.0)
    assert outside > 5 * inside, (inside, outside)


class _Integrator:
    """A known model: the next observation is the observation plus the action."""

    def Step(self, o, a, generator=None):
        return o + a


def _Toward(target):
    return lambda o, following, a: -((following - torch.as_tensor(target)) ** 2).sum(-1)


@pytest.mark.parametrize("planner, tolerance", [
    (RandomShooting(2, sequences=5000, horizon=1, binary=False, seed=0), 0.05),
    (Cem(2, population=500, elites=50, iterations=6, horizon=1, binary=False,
         seed=0), 0.01)])
def test_planners_find_the_optimum_of_a_quadratic_reward(planner, tolerance):
    start = np.array([0.1, 0.2], np.float32)
    target = np.array([0.4, 0.9], np.float32)  # optimum a* = target − start
    action, _ = planner.Plan(start, _Integrator(), _Toward(target))
    np.testing.assert_allclose(action, [0.3, 0.7], atol=tolerance)


@pytest.mark.parametrize("planner", [
    # 3000 draws of the 256 two-step sequences miss the best with p ≈ 1e-5
    RandomShooting(4, sequences=3000, horizon=2, seed=0),
    Cem(4, population=100, elites=10, iterations=4, horizon=3, seed=0)])
def test_planners_find_the_best_binary_valves(planner):
    w = torch.tensor([1.0, -1.0, 2.0, -0.5])
    action, predicted = planner.Plan(np.zeros(4, np.float32), _Integrator(),
                                     lambda o, following, a: ((following - o) * w).sum(-1))
    np.testing.assert_array_equal(action, [1, 0, 1, 0])
    assert predicted == pytest.approx(3.0 * planner.horizon)  # the best: 3 per step


class _Biased:
    def __init__(self, bias):
        self.bias = torch.as_tensor(bias)

    def Step(self, o, a, generator=None):
        return o + self.bias


def test_prediction_error_is_eq_14_against_the_steps_predicted():
    observations = np.zeros((2, 11, 16), np.float32)  # a system at rest
    actions = np.zeros((2, 10, 8), np.float32)
    bias = np.zeros(16, np.float32)
    bias[12], bias[0] = 0.001, 2.0  # per step: 1 mm forward, 2 kPa
    error = PredictionError(_Biased(bias), observations, actions, horizon=4)
    h = np.arange(1, 5)
    np.testing.assert_allclose(error["eq14"], 0.5 * (h ** 2) * (0.001 ** 2 + 4.0),
                               rtol=1e-5)
    np.testing.assert_allclose(error["forward_rms_m"], 0.001 * h, rtol=1e-5)


class _Recording:
    """A policy that remembers what it was asked and answered."""

    def __init__(self, policy):
        self.policy, self.asked, self.answered = policy, [], []

    def reset(self):
        self.policy.reset()

    def __call__(self, observation):
        self.asked.append(np.array(observation))
        self.answered.append(np.array(self.policy(observation)))
        return self.answered[-1]


def _Mpc(seed):
    model = MlpDynamics(16, 8, hidden=(32,), seed=seed)  # untrained: any map will do
    return MpcPolicy(model, RandomShooting(8, sequences=64, horizon=4, seed=seed), 0.35)


def test_the_mpc_system_in_a_diagram_acts_as_the_policy_in_the_environment():
    steps = 6
    env = SoftQuadrupedEnv(episode_steps=steps, heading_spread=0.0)
    in_env = _Recording(_Mpc(2))
    in_env.reset()
    RolloutEpisode(env, in_env, seed=0)

    builder = DiagramBuilder()
    loop = MakeSoftQuadrupedLoop(env.params)
    builder.AddSystem(loop.diagram)
    in_diagram = _Recording(_Mpc(2))
    controller = builder.AddSystem(ModelPredictiveController(
        in_diagram, 16, 8, period=0.35, lead=0.5 * env.params.time_step))
    builder.Connect(loop.diagram.GetOutputPort("observation"),
                    controller.get_input_port())
    builder.Connect(controller.get_output_port(), loop.diagram.GetInputPort("valve"))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(steps * 0.35 - 0.01)

    assert len(in_diagram.answered) == len(in_env.answered) == steps
    np.testing.assert_array_equal(np.array(in_diagram.asked), np.array(in_env.asked))
    np.testing.assert_array_equal(np.array(in_diagram.answered),
                                  np.array(in_env.answered))
    assert len({tuple(a) for a in in_env.answered}) > 1  # it did change its mind


SMALL = MbrlSettings(iterations=2, random_episodes=4, episodes_per_iteration=2,
                     episode_steps=30, sequences=1000, horizon=10, epochs=30)


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("mbrl") / "run"
    return out, TrainMbrl(out, SMALL)


def test_two_iterations_walk_forward_where_the_random_policy_does_not(small_run):
    _, summary = small_run
    random_, *iterations = summary["iterations"]
    assert random_["iteration"] == -1 and len(iterations) == 2
    assert abs(random_["mean"]) < 40.0  # Σ mm/s over 30 steps: a random walk
    assert iterations[-1]["mean"] > random_["mean"] + 40.0
    assert min(iterations[-1]["returns"]) > max(random_["returns"]) - 80.0


def test_a_warm_started_run_keeps_the_first_fits_normalisers(tmp_path):
    """--warm-start: iteration 1's model carries iteration 0's normalisers (a
    fresh fit would take them of all the data so far, as the default run does)."""
    tiny = dict(iterations=2, random_episodes=2, episodes_per_iteration=1,
                episode_steps=10, sequences=50, horizon=3, epochs=2)
    def Inputs(out, iteration):
        return json.loads((out / f"iteration_{iteration:02d}" / "model" /
                           "model.json").read_text())["inputs"]
    for warm in (True, False):
        out = tmp_path / str(warm)
        TrainMbrl(out, MbrlSettings(**tiny, warm_start=warm))
        assert (Inputs(out, 1) == Inputs(out, 0)) is warm
    assert json.loads((tmp_path / "True" / "run.json").read_text())["warm_start"] is True


def test_a_run_killed_after_its_first_fit_resumes_to_the_same_result(small_run,
                                                                     tmp_path):
    _, uninterrupted = small_run
    out = tmp_path / "run"
    code = ("import sys; from drakeloop.learning.mbrl.train import MbrlSettings, "
            f"TrainMbrl; TrainMbrl(sys.argv[1], MbrlSettings(**{SMALL.Record()!r}, "
            "iterations=2))")
    child = subprocess.Popen([sys.executable, "-c", code, str(out)],
                             stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while not (out / "iteration_00" / "fit.json").exists():
        assert child.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    assert json.loads((out / "status.json").read_text())["state"] == "partial"
    assert not (out / "iteration_00" / "summary.json").exists()
    resumed = TrainMbrl(out, SMALL, resume=True)
    for a, b in zip(resumed["iterations"], uninterrupted["iterations"]):
        assert a["returns"] == b["returns"]
    assert json.loads((out / "status.json").read_text())["state"] == "complete"
