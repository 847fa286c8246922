"""The command line, end to end, as a user runs it."""

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from drakeloop import cli as dut


def test_help_does_not_import_drake_or_torch():
    code = ("import sys\nfrom drakeloop import cli\n"
            "try:\n    cli.main(['--help'])\nexcept SystemExit:\n    pass\n"
            "assert 'pydrake' not in sys.modules and 'torch' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True,
                   capture_output=True)


def test_version_is_the_installed_distribution_s(capsys):
    import tomllib
    with pytest.raises(SystemExit) as exit:
        dut.main(["--version"])
    assert exit.value.code == 0
    pyproject = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml")
                              .read_text())
    assert capsys.readouterr().out == f"drakeloop {pyproject['project']['version']}\n"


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


def _SimulateThenGap(tmp_path, hidden_effect, effects) -> dict:
    """Simulates the test stand with `hidden_effect` (as an overlay) into
    tmp_path/true, runs `gap` on its log with the nominal scenario into
    tmp_path/gap trying `effects`; returns the gap report."""
    hidden = tmp_path / "hidden.yaml"
    hidden.write_text(yaml.safe_dump(dict(effects=[hidden_effect])))
    assert dut.main(["simulate", "test_stand", "--effects", str(hidden),
                     "--out", str(tmp_path / "true")]) == 0
    assert dut.main(["gap", "--scenario", "test_stand", "--log",
                     str(tmp_path / "true" / "log.parquet"), "--effects", effects,
                     "--out", str(tmp_path / "gap")]) == 0
    return json.loads((tmp_path / "gap" / "gap_report.json").read_text())


def test_simulate_then_gap_finds_the_hidden_offset_and_the_overlay_repairs_it(
        tmp_path, capsys):
    """A user's loop: simulate a 'true' machine (the scenario plus a hidden
    overlay), run `gap` on its log with the nominal scenario, then load the
    overlay `gap` wrote and see the gap close."""
    out = tmp_path / "gap"
    report = _SimulateThenGap(tmp_path, dict(
        name="effort_offset", target="stand_joint", parameters=dict(offset=0.6)),
        "effort_offset,coulomb_friction,payload_mass")
    assert {"mode", "where", "effects", "candidates", "relative_error"} <= set(report)
    assert set(report["relative_error"]) == {"before", "after", "heldout_before",
                                             "heldout_after"}
    (effect,) = report["effects"]
    assert effect["name"] == "effort_offset"
    assert effect["parameters"]["offset"]["value"] == \
        pytest.approx(0.6, rel=0.02)
    assert effect["parameters"]["offset"]["unit"] == "N·m"
    assert {"signal", "condition", "t_start", "t_end", "share"} <= set(
        report["where"][0])
    html = (out / "report.html").read_text()
    assert "data:image/png;base64" in html and "effort_offset" in html
    # the report shows the summary the CLI prints, and no empty held-out table
    assert "effort_offset on stand_joint: offset = " in html
    assert "Held-out logs" not in html
    # what the model leaves: nothing of size, said in the summary and the page
    assert not report["unexplained"]["missing"]
    assert "<h2>What is left</h2><p>nothing of size is left" in html
    # The repaired model reproduces the true machine's effort.
    assert dut.main(["simulate", "test_stand", "--effects",
                     str(out / "effects_overlay.yaml"),
                     "--out", str(tmp_path / "repaired")]) == 0
    true = pd.read_parquet(tmp_path / "true" / "log.parquet")
    repaired = pd.read_parquet(tmp_path / "repaired" / "log.parquet")
    nominal_gap = 0.6
    gap = (true["stand_joint/effort"] - repaired["stand_joint/effort"]).abs().max()
    assert gap < 0.05 * nominal_gap


def test_gap_with_a_bad_sidecar_names_the_column(tmp_path, capsys):
    log = tmp_path / "run.csv"
    pd.DataFrame(dict(t=[0.0, 0.001, 0.002], q=[0.0, 0.0, 0.0])).to_csv(
        log, index=False)
    (tmp_path / "run.yaml").write_text(yaml.safe_dump(dict(columns=dict(
        qq=dict(signal="stand_joint/position", unit="rad", role="measurement")))))
    assert dut.main(["gap", "--scenario", "test_stand", "--log", str(log),
                     "--out", str(tmp_path / "out")]) == 2
    assert "column 'qq'" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_bad_override_is_one_line_naming_the_field(tmp_path, capsys):
    assert dut.main(["simulate", "test_stand", "--duration", "-1",
                     "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "duration must be > 0, got -1" in err
    assert dut.main(["simulate", "test_stand", "--set", "controller.gain=3",
                     "--out", str(tmp_path / "o")]) == 2
    assert "override controller.gain" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_an_internal_error_keeps_its_traceback(monkeypatch, tmp_path):
    """A bug (here a KeyError inside the verb) is not turned into a user error."""
    from drakeloop.cli import simulate

    def Broken(*args, **kwargs):
        raise KeyError("a bug of ours")
    monkeypatch.setattr(simulate, "_SimulateJoints", Broken)
    with pytest.raises(KeyError, match="a bug of ours"):
        dut.main(["simulate", "test_stand", "--out", str(tmp_path / "o")])


def test_every_verb_is_a_module_with_register_and_run():
    assert {v.__name__.rsplit(".", 1)[1] for v in dut.VERBS} == {
        "simulate", "gap", "gap_design", "gap_twist", "demo", "actuator_net", "compare", "tune",
        "crawler", "experiment", "dmp", "mbrl", "insertion", "locomotion"}
    subcommands = dut.Parser()._subparsers._group_actions[0].choices
    assert set(subcommands) == {"simulate", "gap", "gap-design", "gap-twist", "demo",
                                "actuator-net", "compare", "tune", "crawler", "experiment",
                                "dmp", "mbrl", "insertion", "locomotion"}


def test_the_mbrl_verbs_offer_the_environments():
    from drakeloop.cli import mbrl
    from drakeloop.learning.mbrl.env import ENV_IDS
    assert set(mbrl.ENVS) == set(ENV_IDS)


def test_the_crawler_verbs_offer_the_environments_variants():
    from drakeloop.cli import crawler
    from drakeloop.learning.crawler.env import VARIANTS
    assert set(crawler.VARIANTS) == set(VARIANTS)


def test_a_payload_found_on_a_body_is_reported(tmp_path):
    """The report writer handles an effect whose target is a body (the stand's
    `tool`), not a joint: the hidden 0.8 kg is found and the report written."""
    out = tmp_path / "gap"
    report = _SimulateThenGap(tmp_path, dict(
        name="payload_mass", target="tool", parameters=dict(mass=0.8)),
        "payload_mass,effort_offset")
    (effect,) = report["effects"]
    assert (effect["name"], effect["target"]) == ("payload_mass", "tool")
    assert effect["parameters"]["mass"]["value"] == pytest.approx(0.8, rel=0.05)
    assert "data:image/png;base64" in (out / "report.html").read_text()


def test_an_overlay_with_a_body_that_cannot_exist_is_refused_in_one_line(tmp_path, capsys):
    """The arm's inertia about x raised by 0.05 kg·m² (central moments 0.052,
    0.02, 0.02 kg·m²: the first exceeds the other two together): `simulate`
    refuses the overlay naming the effect and the body, and writes nothing."""
    from drakeloop.effects.inertial import INERTIAL_NAMES
    overlay = tmp_path / "impossible.yaml"
    overlay.write_text(yaml.safe_dump(dict(effects=[dict(
        name="inertial_error", target="arm",
        parameters=dict.fromkeys(INERTIAL_NAMES, 0.0) | dict(inertia_xx=0.05))])))
    assert dut.main(["simulate", "test_stand", "--effects", str(overlay),
                     "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "effects: inertial_error on arm leaves it a body that cannot exist: mass 2 kg" \
        in err
    assert not (tmp_path / "run").exists() or not any((tmp_path / "run").iterdir())
