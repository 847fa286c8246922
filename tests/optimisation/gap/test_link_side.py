"""Positions measured on the link, after the gear (`<joint>/link_position`): the
gear's twist cannot show in them, only in the effort the rotor's reflected
inertia takes (elasticity is tried there where the URDF gives a rotor; backlash
is not); the rest of the inverse comparison is the drive-side one's."""

import numpy as np
import pandas as pd
import pytest
import yaml

from drakeloop.assets import FindAsset
from drakeloop.diagrams.joint.synthetic_log import WriteSyntheticLog
from drakeloop.diagrams.scenario import LoadSetup, WithOverrides
from drakeloop.effects import EFFECTS
from drakeloop.errors import LogError
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap import fit as gapfit
from drakeloop.optimisation.gap import workflow as dut

GEAR = {"joint_elasticity", "backlash"}


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    """The test stand's log as the drive sees it, and the same columns declared
    link-side."""
    folder = tmp_path_factory.mktemp("link")
    scenario = WithOverrides(LoadSetup(FindAsset("scenarios/test_stand.yaml")),
                             {"duration": 6.0})
    drive = WriteSyntheticLog(folder / "drive.parquet", scenario)
    sidecar = yaml.safe_load(drive.with_suffix(".yaml").read_text())
    for entry in sidecar["columns"].values():
        kind = entry["signal"].split("/")[1]
        if kind in ("position", "velocity"):
            entry["signal"] = entry["signal"].replace(kind, f"link_{kind}")
    link_sidecar = folder / "link.yaml"
    link_sidecar.write_text(yaml.safe_dump(sidecar))
    return scenario, ReadLog(drive), ReadLog(drive, link_sidecar)


def _Problem(scenario, log):
    return dut.BuildInverseProblem(scenario, log, dut.GapSettings())[0]


def test_backlash_is_tried_only_where_the_drive_is_measured(logs):
    scenario, drive, link = logs
    on_drive = _Problem(scenario, drive)
    on_link = _Problem(scenario, link)
    assert on_drive.link_measured == [] and on_link.link_measured == [0]
    def names(p):
        return {e.name for e in gapfit.CandidateEffects(p, EFFECTS)}
    assert GEAR <= names(on_drive)
    assert names(on_link) == names(on_drive) - {"backlash"}  # the stand has a rotor
    # The same measured motion either way.
    np.testing.assert_array_equal(on_link.motion.q, on_drive.motion.q)
    np.testing.assert_array_equal(on_link.motion.v, on_drive.motion.v)


def test_a_joint_with_both_kinds_of_position_is_refused(logs, tmp_path):
    scenario, drive, _ = logs
    sidecar = yaml.safe_load(drive.path.with_suffix(".yaml").read_text())
    name, entry = next((n, e) for n, e in sidecar["columns"].items()
                       if e["signal"].endswith("/position"))
    table = tmp_path / "both.parquet"
    raw = pd.read_parquet(drive.path)
    raw["q_link"] = raw[name]  # the same column, once more as link-side
    raw.to_parquet(table)
    sidecar["columns"]["q_link"] = dict(entry, signal=entry["signal"].replace(
        "/position", "/link_position"))
    (tmp_path / "both.yaml").write_text(yaml.safe_dump(sidecar))
    with pytest.raises(LogError, match=r"both a 'position' \(at the drive\) and a "
                       r"'link_position'"):
        _Problem(scenario, ReadLog(table, tmp_path / "both.yaml"))


def test_replay_needs_the_drive_position(logs):
    scenario, _, link = logs
    with pytest.raises(LogError, match="replay compares the drive's position"):
        dut.RunGap(scenario, link, dut.GapSettings(mode="replay",
                                                   library=("viscous_friction",)))
