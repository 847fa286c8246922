"""Scenario loading and validation: bad input names the field, file or name."""

import pytest

from drakeloop.diagrams import scenario as dut


def test_defaults_are_valid_and_named_scenario_loads():
    dut.ValidateScenario(dut.Scenario())
    s = dut.FindScenario("contact_1d")
    assert s.start_height == 0.05 and s.reference_depth == 0.02


def test_params_file_overrides_only_its_fields(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("impedance:\n  stiffness: [1, 2, 3, 4, 5, 6]\n")
    base = dut.Scenario()
    s = dut.LoadScenario(path, base=base)
    assert s.impedance.stiffness == [1, 2, 3, 4, 5, 6]
    assert s.impedance.damping == base.impedance.damping
    assert base.impedance.stiffness[0] == 5000.0   # the base is not modified


@pytest.mark.parametrize("text, message", [
    ("impedance:\n  stiffness: [1, 2, -5, 4, 5, 6]\n",
     r"impedance.stiffness\[2\] must be >= 0, got -5"),
    ("impedance:\n  damping: [1, .nan, 3, 4, 5, 6]\n",
     r"impedance.damping\[1\] must be a finite number"),
    ("impedance:\n  stiffness: [1, 2]\n",
     r"impedance.stiffness must have 6 entries"),
    ("contact:\n  stiffness: -1.0\n", r"contact.stiffness must be > 0"),
    ("robot: arm7\n", r"robot: unknown robot 'arm7'"),
    ("impedance:\n  stifness: [1, 2, 3, 4, 5, 6]\n", r"stifness"),
])
def test_bad_fields_are_named(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(dut.ScenarioError, match=message) as error:
        dut.LoadScenario(path)
    assert str(path) in str(error.value)


def test_unknown_scenario_name_and_missing_file(tmp_path):
    with pytest.raises(dut.ScenarioError, match="unknown scenario 'contact_2d'"):
        dut.FindScenario("contact_2d")
    with pytest.raises(dut.ScenarioError, match="scenario file not found"):
        dut.LoadScenario(tmp_path / "nope.yaml")


def test_missing_asset_is_named(monkeypatch):
    monkeypatch.setitem(dut.WORLDS, "ghost", dut.WorldSpec(
        urdf="worlds/ghost.urdf", surface_body="b", surface_geometry="g"))
    with pytest.raises(FileNotFoundError, match="worlds/ghost.urdf"):
        dut.ValidateScenario(dut.Scenario(world="ghost"))


def test_an_effects_overlay_next_to_the_scenario_is_loaded(tmp_path):
    (tmp_path / "found.yaml").write_text(
        "effects:\n  - {name: coulomb_friction, target: elbow_joint, "
        "parameters: {force: 3.5}}\n")
    (tmp_path / "run.yaml").write_text("duration: 2.0\neffects_overlay: found.yaml\n")
    scenario = dut.LoadScenario(tmp_path / "run.yaml")
    (effect,) = scenario.effects
    assert (effect.name, effect.target, effect.parameters) == (
        "coulomb_friction", "elbow_joint", {"force": 3.5})
    (tmp_path / "bad.yaml").write_text("duration: 2.0\neffects_overlay: missing.yaml\n")
    with pytest.raises(dut.ScenarioError, match="effects overlay not found"):
        dut.LoadScenario(tmp_path / "bad.yaml")
