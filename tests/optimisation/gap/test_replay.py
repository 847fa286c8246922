"""The replay comparison in open loop: the logged efforts drive the model."""

import pytest

from drakeloop.assets import FindAsset
from drakeloop.diagrams.joint.joint_station import EffectConfig
from drakeloop.diagrams.joint.synthetic_log import SimulateLog
from drakeloop.diagrams.scenario import LoadSetup, WithOverrides
from drakeloop.logs import ColumnSpec, ReadLog, WriteLog
from drakeloop.optimisation.gap import workflow as dut


def test_open_loop_replay_of_logged_efforts_recovers_hidden_damping(tmp_path):
    scenario = LoadSetup(FindAsset("scenarios/test_stand.yaml"))
    table, columns = SimulateLog(scenario, [EffectConfig(
        "viscous_friction", "stand_joint", {"coefficient": 0.5})],
        plant_substeps=1)  # the replay's own simulator
    # The log as an effort-driven machine would record it: efforts are inputs.
    columns = {name: ColumnSpec(spec.signal, spec.unit, "input")
               if spec.signal.endswith("/effort") else spec
               for name, spec in columns.items()
               if not spec.signal.endswith("/position_reference")}
    path = WriteLog(table[["t", *columns]], tmp_path / "open.parquet", columns)
    # no controller: efforts drive it
    open_loop = WithOverrides(scenario, {"controller.position_gain": []})
    result = dut.RunGap(open_loop, ReadLog(path), dut.GapSettings(mode="replay"))
    report = result.report
    assert report["replay"]["kind"] == "open"
    assert report["replay"]["compared"] == ["stand_joint/position"]
    (effect,) = report["effects"]
    assert effect["name"] == "viscous_friction"
    assert effect["parameters"]["coefficient"]["value"] == pytest.approx(0.5, rel=1e-3)
    e = report["relative_error"]
    # Undamped, the replayed arm drifts away from the logged one; repaired, it
    # follows it (the same simulator made the log).
    assert e["before"] > 1.0
    assert e["after"] < 1e-3 and e["heldout_after"] < 1e-3
