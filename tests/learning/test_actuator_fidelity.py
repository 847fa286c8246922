"""Sim to sim: a net trained on an arm's logs of a series-elastic actuator at
parameters it is not told moves the arm like that actuator, far closer than the
ideal actuator does."""

import dataclasses

import numpy as np
import pytest

from drakeloop.assets import FindAsset
from drakeloop.diagrams.actuator.actuator_excitation import ExciteJoints
from drakeloop.diagrams.actuator.excitation import Mixed
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.errors import ScenarioError
from drakeloop.learning.actuator_net.data import JointSeries
from drakeloop.learning.actuator_net.fidelity import CompareActuators
from drakeloop.learning.actuator_net.train import Train, TrainSettings
from drakeloop.logs import ReadLog, WriteLog


@pytest.fixture(scope="module")
def scenario():
    return LoadSetup(FindAsset("scenarios/arm6_sea.yaml"))


@pytest.fixture(scope="module")
def arm_log(scenario, tmp_path_factory):
    table, columns = ExciteJoints(scenario, duration=40.0, seed=1)
    return WriteLog(table, tmp_path_factory.mktemp("arm") / "arm_sea.parquet", columns)


def test_mixed_programme_holds_every_programme_in_its_blocks():
    t, q = Mixed(80.0, 100.0, np.random.default_rng(0), amplitude=0.3, offset=1.0)
    assert len(t) == len(q) == 8000
    assert np.all(np.abs(q - 1.0) <= 0.3 + 1e-9)
    # random steps are piecewise constant, the others are not: both kinds appear
    flat = [np.mean(np.diff(block) == 0.0) for block in np.split(q, 8)]
    assert max(flat) > 0.9 and min(flat) < 0.1


def test_robot_log_has_one_actuator_series_per_joint(scenario, arm_log):
    series = JointSeries(ReadLog(arm_log))
    assert [s.source.rsplit(":", 1)[-1] for s in series] == [
        f"{j}_joint" for j in ("elbow", "shoulder_lift", "shoulder_pan", "wrist_1",
                               "wrist_2", "wrist_3")]
    for s in series:
        assert s.period == pytest.approx(0.0025)
        # the SEA's torque is its spring's: bounded near its ±150 N·m limit
        assert np.max(np.abs(s.tau)) < 400.0
        assert np.std(s.q_des - s.q) > 1e-3


def test_collection_needs_an_actuator(scenario):
    controller = LoadSetup(FindAsset("scenarios/arm6_joints.yaml"))
    with pytest.raises(ScenarioError, match="actuator.kind"):
        ExciteJoints(controller, duration=1.0)


def test_net_moves_the_arm_like_the_true_actuator(scenario, arm_log, tmp_path):
    model = Train(JointSeries(ReadLog(arm_log)),
                  TrainSettings(epochs=40, patience=10, batch_size=1024, seed=0))
    model.Save(tmp_path / "net")
    run = dataclasses.replace(scenario, duration=6.0)
    fidelity = CompareActuators(run, tmp_path / "net")
    assert fidelity.positions["true"].shape == (len(fidelity.t), 6)
    # measured: 3.1 mrad against the ideal actuator's 11.4 (25 epochs were too few)
    assert fidelity.rms["net"] < 0.5 * fidelity.rms["ideal"]
