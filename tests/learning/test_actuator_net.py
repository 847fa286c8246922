"""Actuator nets: training on a known actuator, the block, the model files, and
the seed's own ANYmal data."""

import json
from pathlib import Path

import numpy as np
import pytest

from drakeloop.diagrams.actuator.actuator_stand import CollectStandLog, MakeActuator
from drakeloop.learning.actuator_net import data
from drakeloop.learning.actuator_net.train import (
    Evaluate,
    FitLinearPd,
    Train,
    TrainSettings,
)
from drakeloop.systems.actuators import actuator_net_model as model_io
from drakeloop.systems.actuators.actuator_net import ActuatorNet
from drakeloop.systems.compiled_function import Compiler

DATA = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
JOINT = "stand_joint"


def _Series(table, name):
    return data.ActuatorSeries(table["t"].to_numpy(), *(
        table[f"{JOINT}/{k}"].to_numpy()
        for k in ("position_command", "position", "velocity", "effort")), name)


@pytest.fixture(scope="module")
def sea_log():
    """A minute of the test stand driven by the series-elastic actuator
    (PD gains 50 N·m/rad, 3 N·m·s/rad on the motor), gait-like with pulses."""
    table, _ = CollectStandLog(MakeActuator("sea", 0.0025), duration=60.0, seed=2)
    return _Series(table, "sea")


@pytest.fixture(scope="module")
def sea_model(sea_log):
    return Train([sea_log], TrainSettings(epochs=20, seed=0))


def test_training_beats_both_baselines_on_a_known_actuator(sea_log, sea_model):
    settings = TrainSettings()
    tail = sea_log.Slice(int(len(sea_log.t) * 0.8), None)
    result = Evaluate(sea_model, tail, linear_pd=FitLinearPd([sea_log], settings),
                      nominal_gains=(50.0, 3.0))
    rms = result.rms
    assert rms["net"] == pytest.approx(sea_model.validation_rms, rel=1e-6)
    assert rms["net"] < 0.2 * rms["torque_std"]
    assert rms["net"] < 0.5 * rms["linear_pd"]
    assert rms["net"] < 0.5 * rms["nominal_pd"]


def test_same_seed_same_weights(sea_log):
    a = Train([sea_log], TrainSettings(epochs=3, seed=7))
    b = Train([sea_log], TrainSettings(epochs=3, seed=7))
    for wa, wb in zip(a.weights, b.weights):
        np.testing.assert_array_equal(wa, wb)


def test_history_in_seconds_needs_whole_samples():
    assert model_io.HistorySteps((0.0, 0.01, 0.02), 0.0025) == [0, 4, 8]
    with pytest.raises(ValueError, match="not a whole number"):
        model_io.HistorySteps((0.0, 0.003), 0.0025)


def _Block(model, n=2, compiled=False):
    block = ActuatorNet(model, n, model.sample_period, compiled=compiled)
    return block, block.CreateDefaultContext()


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=pytest.mark.skipif(
    Compiler() is None, reason="no C compiler to build the sample"))])
def test_block_history_and_batching_match_the_model(sea_model, compiled):
    block, context = _Block(sea_model, compiled=compiled)
    rng = np.random.default_rng(0)
    samples = rng.normal(0, 0.2, (12, 2, 2))  # step, joint, (e, v)
    feedforward = np.array([0.3, -0.2])
    for k, sample in enumerate(samples):
        command = np.concatenate([sample[:, 0], np.zeros(2), feedforward])
        block.GetInputPort("command").FixValue(context, command)
        block.GetInputPort("state").FixValue(context, np.concatenate(
            [np.zeros(2), sample[:, 1]]))  # q = 0, so e = q_des
        context.SetDiscreteState(block.EvalUniquePeriodicDiscreteUpdate(context))
        tau = block.GetOutputPort("effort").Eval(context)  # held after the sample
        if k >= 8:  # a full 20 ms history
            for j in range(2):  # each joint alone, through the model
                X = np.array([[samples[k, j, 0], samples[k - 4, j, 0],
                               samples[k - 8, j, 0], samples[k, j, 1],
                               samples[k - 4, j, 1], samples[k - 8, j, 1]]])
                assert tau[j] == pytest.approx(
                    sea_model.Predict(X)[0] + feedforward[j], rel=1e-12)


def test_block_refuses_another_period(sea_model):
    with pytest.raises(ValueError, match="trained at a sample period of 0.0025 s"):
        ActuatorNet(sea_model, 1, 0.001)


def test_save_load_round_trip_and_bad_files(sea_model, tmp_path):
    folder = sea_model.Save(tmp_path / "net")
    loaded = model_io.LoadModel(folder)
    X = np.random.default_rng(1).normal(0, 0.3, (50, 6))
    np.testing.assert_array_equal(loaded.Predict(X), sea_model.Predict(X))
    meta = json.loads((folder / "metadata.json").read_text())
    bad = dict(meta, inputs=["velocity", "position_error"])
    (folder / "metadata.json").write_text(json.dumps(bad))
    with pytest.raises(model_io.ModelFileError, match="inputs .* do not match"):
        model_io.LoadModel(folder)
    del meta["sample_period"]
    (folder / "metadata.json").write_text(json.dumps(meta))
    with pytest.raises(model_io.ModelFileError, match=r"missing field\(s\) \['sample_period'\]"):
        model_io.LoadModel(folder)
    sea_model.Save(folder)
    arrays = dict(np.load(folder / "weights.npz"))
    arrays["extra"] = np.zeros(3)
    np.savez(folder / "weights.npz", **arrays)
    with pytest.raises(model_io.ModelFileError, match="arrays .* expected"):
        model_io.LoadModel(folder)


def test_anymal_net_beats_the_best_linear_pd_fivefold():
    folder = DATA / "anymal_actuator"
    if not folder.exists():
        pytest.skip(f"{folder} is not here (the shared data folder is missing)")
    series = data.LoadAnymalWindows(folder)
    assert series.period == pytest.approx(1 / 400)
    assert len(series.t) == 2273 + 15
    settings = TrainSettings(validation_fraction=0.2)
    model = Train([series], settings)
    tail = series.Slice(int(len(series.t) * 0.8), None)
    rms = Evaluate(model, tail, linear_pd=FitLinearPd([series], settings)).rms
    assert rms["net"] * 5 <= rms["linear_pd"], rms
