"""Scenario loading and validation: bad input names the field, file or name;
one schema for every kind, frozen, overridden by new validated copies."""

import dataclasses

import pytest

from drakeloop.diagrams import scenario as dut
from drakeloop.diagrams.contact import contact_station
from drakeloop.diagrams.crawler.crawler_loop import CrawlerStation
from drakeloop.diagrams.joint.joint_station import JointStation
from drakeloop.diagrams.mobile.diff_drive_base import DiffDriveBase
from drakeloop.errors import ScenarioError


def test_defaults_are_valid_and_named_scenario_loads():
    dut.ValidateScenario(dut.Scenario())
    s = dut.LoadSetup("contact_1d")
    assert s.start_height == 0.05 and s.reference_depth == 0.02


def test_params_file_overrides_only_its_fields(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("impedance:\n  stiffness: [1, 2, 3, 4, 5, 6]\n")
    base = dut.LoadSetup("contact_1d")
    s = dut.LoadSetup("contact_1d", text=path.read_text(), source=path)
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
        dut.LoadSetup("contact_2d")
    with pytest.raises(dut.ScenarioError, match="scenario file not found"):
        dut.LoadScenario(tmp_path / "nope.yaml")


def test_missing_asset_is_named(monkeypatch):
    monkeypatch.setitem(contact_station.WORLDS, "ghost", contact_station.WorldSpec(
        urdf="worlds/ghost.urdf", surface_body="b", surface_geometry="g"))
    with pytest.raises(FileNotFoundError, match="worlds/ghost.urdf"):
        dut.ValidateScenario(dut.Scenario(contact_station.ContactStation(
            world="ghost")))


def test_an_effects_overlay_next_to_the_scenario_is_loaded(tmp_path):
    (tmp_path / "found.yaml").write_text(
        "effects:\n  - {name: coulomb_friction, target: elbow_joint, "
        "parameters: {force: 3.5}}\n")
    (tmp_path / "run.yaml").write_text("duration: 2.0\neffects_overlay: found.yaml\n")
    scenario = dut.LoadSetup(tmp_path / "run.yaml")
    (effect,) = scenario.effects
    assert (effect.name, effect.target, effect.parameters) == (
        "coulomb_friction", "elbow_joint", {"force": 3.5})
    (tmp_path / "bad.yaml").write_text("duration: 2.0\neffects_overlay: missing.yaml\n")
    with pytest.raises(dut.ScenarioError, match="effects overlay not found"):
        dut.LoadScenario(tmp_path / "bad.yaml")


@pytest.mark.parametrize("name, kind", [
    ("contact_1d", contact_station.ContactStation), ("test_stand", JointStation),
    ("emps", JointStation), ("neato", DiffDriveBase), ("crawler_wall", DiffDriveBase),
    ("crawler_ideal", CrawlerStation), ("crawler_tether_impulse", CrawlerStation)])
def test_one_schema_loads_every_kind_by_its_tag(name, kind):
    assert type(dut.LoadSetup(name)) is kind


def test_the_crawler_variants_are_scenario_files():
    impulse = dut.LoadSetup("crawler_tether_impulse")
    assert (impulse.surface, impulse.tether, impulse.tether_force) == (
        "wall", "impulse", 40.0)
    assert impulse.noise_std == [0.005, 0.02]
    assert dut.LoadSetup("crawler_ideal") == CrawlerStation()


def test_the_earlier_layout_loads_as_its_tagged_setup(tmp_path):
    earlier = tmp_path / "earlier.yaml"
    earlier.write_text("# a comment\nkind: joint_loop\nrobot: test_stand/"
                       "test_stand.urdf\nduration: 3.0\n")
    tagged = tmp_path / "tagged.yaml"
    tagged.write_text("setup: !JointStation\n  robot: test_stand/test_stand.urdf\n"
                      "  duration: 3.0\n")
    assert dut.LoadSetup(earlier) == dut.LoadSetup(tagged)
    assert dut.LoadSetup(earlier).duration == 3.0
    (tmp_path / "odd.yaml").write_text("kind: walker\n")
    with pytest.raises(ScenarioError, match="kind 'walker'"):
        dut.LoadSetup(tmp_path / "odd.yaml")


def test_scenarios_are_frozen_and_overrides_make_validated_copies():
    stand = dut.LoadSetup("test_stand")
    with pytest.raises(dataclasses.FrozenInstanceError):
        stand.duration = 1.0
    shorter = dut.WithOverrides(stand, {"duration": 2.5,
                                        "controller.position_gain": [20.0]})
    assert (shorter.duration, shorter.controller.position_gain) == (2.5, [20.0])
    assert (stand.duration, stand.controller.position_gain) == (20.0, [40.0])
    with pytest.raises(ScenarioError, match="duration must be > 0, got -1"):
        dut.WithOverrides(stand, {"duration": -1.0})


@pytest.mark.parametrize("overrides, message", [
    (["duration=-1"], r"test_stand.yaml: duration must be > 0, got -1"),
    (["controller.velocity_gainz=[1]"], r"override controller.velocity_gainz: .*"
                                         r"velocity_gainz"),
    (["duration"], r"override 'duration' is not KEY=VALUE"),
    (["duration=[1, 2]"], r"override duration"),
])
def test_overrides_are_validated_like_the_file(overrides, message):
    with pytest.raises(ScenarioError, match=message):
        dut.LoadSetup("test_stand", overrides=overrides)


def test_text_then_overrides_apply_in_order():
    stand = dut.LoadSetup("test_stand", text="{duration: 4.0, seed: 3}",
                          overrides=["duration=5.0"])
    assert (stand.duration, stand.seed) == (5.0, 3)


def test_two_effects_that_set_one_body_s_inertia_are_refused():
    """A `gravity_error` on a body a `mass_model_error` also sets: each writes
    the body's inertia from the URDF's, so the later would overwrite the
    earlier; the scenario names both and the body."""
    from drakeloop.diagrams.joint.joint_station import EffectConfig, WithEffects
    from drakeloop.effects.inertial import GRAVITY_NAMES, INERTIAL_NAMES

    station = dut.LoadSetup("arm6_joints")
    model = EffectConfig("mass_model_error", "link_a,link_b", {
        f"{b}.{n}": 0.0 for b in ("link_a", "link_b") for n in INERTIAL_NAMES})
    gravity = EffectConfig("gravity_error", "link_b", dict.fromkeys(GRAVITY_NAMES, 0.0))
    other = EffectConfig("gravity_error", "link_c", dict.fromkeys(GRAVITY_NAMES, 0.0))
    dut.ValidateScenario(dut.Scenario(WithEffects(station, [model, other])))
    with pytest.raises(ScenarioError, match=r"effects\[2\] \(gravity_error\) and "
                       r"effects\[0\] \(mass_model_error\) both set the inertia of "
                       r"link_b"):
        dut.ValidateScenario(dut.Scenario(WithEffects(station, [model, other, gravity])))
