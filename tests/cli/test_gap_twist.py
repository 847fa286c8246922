"""`drakeloop gap twist` end to end on the KUKA KR300's recordings (read in
../shared/data): what it writes agrees with itself and with the library."""

import json
from pathlib import Path

import pytest

from drakeloop.cli import main

KR300 = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "kuka_kr300"


def test_gap_twist_writes_its_report_table_and_plot(tmp_path, capsys):
    if not KR300.exists():
        pytest.skip(f"{KR300} is not here (the shared data folder is missing)")
    out = tmp_path / "twist"
    logs = [str(KR300 / f"rec_FF_{run}_08ms.mat") for run in "ABC"]
    assert main(["gap", "twist", "--fit", logs[0], "--held-out", *logs[1:],
                 "--out", str(out)]) == 0
    report = json.loads((out / "twist_report.json").read_text())
    axes = report["axes"]
    assert [a["observable"] for a in axes] == [True] * 3 + [False] * 3
    for axis in axes[:3]:
        assert set(axis["rigid"]) == {"rec_FF_B_08ms", "rec_FF_C_08ms"}
        assert all(after < 0.2 for after in axis["named"]["held_out"].values())
        assert len(axis["tried"]) == 7  # every combination of the three effects
    table = (out / "twist.md").read_text()
    assert table.count("not observable") == 3 and "link_channel_delay" in table
    assert table in capsys.readouterr().out
    assert (out / "twist.png").stat().st_size > 20_000
