"""The command line, end to end, as a user runs it."""

import json
import subprocess
import sys

import pandas as pd
import yaml

from drakeloop import cli as dut


def test_help_does_not_import_drake_or_torch():
    code = ("import sys\nfrom drakeloop import cli\n"
            "try:\n    cli.main(['--help'])\nexcept SystemExit:\n    pass\n"
            "assert 'pydrake' not in sys.modules and 'torch' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True,
                   capture_output=True)


def test_experiment_writes_its_outputs(tmp_path):
    out = tmp_path / "run"
    assert dut.main(["experiment", "contact-1d", "--duration", "3",
                     "--out", str(out)]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics) == {"peak_force", "settling_time", "contact_loss_time",
                            "transient_quality", "settling_quality", "cost"}
    assert 10 < metrics["peak_force"] < 1000
    log = pd.read_parquet(out / "log.parquet")
    sidecar = yaml.safe_load((out / "log.yaml").read_text())
    assert log["t"].iloc[-1] > 2.9
    assert set(sidecar["columns"]) == set(log.columns) - {"t"}
    assert sidecar["columns"]["ft_fz"]["unit"] == "N"
    html = (out / "recording.html").read_text()
    assert "<html" in html.lower() and len(html) > 100_000
    assert (out / "force.png").read_bytes()[:4] == b"\x89PNG"


def test_bad_params_file_is_an_error_naming_the_field(tmp_path, capsys):
    params = tmp_path / "params.yaml"
    params.write_text("impedance:\n  stiffness: [1, 2, -3, 4, 5, 6]\n")
    code = dut.main(["experiment", "contact-1d", "--params", str(params),
                     "--out", str(tmp_path / "o")])
    assert code == 2
    assert "impedance.stiffness[2] must be >= 0" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_unknown_scenario_name(tmp_path, capsys):
    assert dut.main(["simulate", "nowhere", "--out", str(tmp_path)]) == 2
    assert "unknown scenario 'nowhere'" in capsys.readouterr().err
