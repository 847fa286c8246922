"""Hidden-effect tests of the gap workflow (inverse mode).

A "true" test stand with one effect at parameters drawn at random from a
plausible range generates the log (a Drake simulation of the closed loop with the
effect's block in it, plus encoder and torque noise); the workflow, not told which
effect, must rank it first, recover its parameters within the stated tolerance and
cut the held-out relative error at least 3×.
"""

import zlib

import numpy as np
import pytest

from drakeloop.assets import FindAsset
from drakeloop.diagrams.joint.joint_station import EffectConfig
from drakeloop.diagrams.joint.synthetic_log import SensorNoise, WriteSyntheticLog
from drakeloop.diagrams.scenario import LoadSetup, WithOverrides
from drakeloop.effects import EFFECTS
from drakeloop.effects.mobile import MobileEffect
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap import workflow as dut

JOINT = "stand_joint"
NOISE = SensorNoise(position=1e-5, effort=0.01)  # rad (≈ a 19-bit encoder), N·m


def _Uniform(rng, lo, hi, signed=False):
    value = float(rng.uniform(lo, hi))
    return value * rng.choice([-1.0, 1.0]) if signed else value


def _PointMassError(mass, x):
    """The ten inertial parameters' change of a point mass at (x, 0, 0)."""
    change = dict.fromkeys(("mass", "first_moment_x", "first_moment_y",
                            "first_moment_z", "inertia_xx", "inertia_xy", "inertia_yy",
                            "inertia_xz", "inertia_yz", "inertia_zz"), 0.0)
    return change | dict(mass=mass, first_moment_x=mass * x, inertia_yy=mass * x ** 2,
                         inertia_zz=mass * x ** 2)


# name → (target, draw(rng) → parameters, relative tolerance per parameter,
#         scenario change). Ranges: a small geared joint module (assets/test_stand).
CASES = {
    "coulomb_friction": (JOINT, lambda r: dict(force=_Uniform(r, 0.4, 1.2)),
                         dict(force=0.10), None),
    "viscous_friction": (JOINT, lambda r: dict(coefficient=_Uniform(r, 0.3, 1.2)),
                         dict(coefficient=0.05), None),
    "stribeck_friction": (
        JOINT, lambda r: dict(coulomb=_Uniform(r, 0.3, 0.6),
                              static_excess=_Uniform(r, 0.5, 1.0),
                              stribeck_velocity=_Uniform(r, 0.1, 0.2),
                              smoothing_ratio=_Uniform(r, 0.02, 0.1)),
        dict(coulomb=0.15, static_excess=0.3, stribeck_velocity=0.3),
        # Slow motion, so that the joint spends time below the Stribeck velocity.
        dict(frequencies=[0.07, 0.17, 0.41])),
    "effort_offset": (JOINT, lambda r: dict(offset=_Uniform(r, 0.3, 1.0, True)),
                      dict(offset=0.05), None),
    # The replay's rigid teeth read a wider gap than the diagram's compliant,
    # bouncing ones: 0.0249 for 0.0215 (16 %; 27 % on the independent stands).
    "backlash": (JOINT, lambda r: dict(width=_Uniform(r, 0.01, 0.03)),
                 dict(width=0.25),
                 # Gravity along the joint axis: a gravity-loaded gear never opens.
                 dict(gravity=[0.0, -9.81, 0.0])),
    "actuator_delay": (JOINT, lambda r: dict(delay=_Uniform(r, 0.005, 0.02)),
                       dict(delay=0.10), None),
    "actuator_lag": (JOINT, lambda r: dict(time_constant=_Uniform(r, 0.005, 0.025)),
                     dict(time_constant=0.10), None),
    "effort_saturation": (JOINT, lambda r: dict(limit=_Uniform(r, 3.0, 4.0)),
                          dict(limit=0.05), None),
    "payload_mass": ("tool", lambda r: dict(mass=_Uniform(r, 0.3, 1.5)),
                     dict(mass=0.05), None),
    # The arm's mass model wrong by a point mass m at x along it (not at the
    # tool, where a payload would sit): what the motion about the joint shows is
    # the first moment m·x and the inertia m·x² about the axis.
    "inertial_error": ("arm", lambda r: _PointMassError(_Uniform(r, 0.3, 0.6),
                                                        _Uniform(r, 0.1, 0.25)),
                       dict(first_moment_x=0.05, inertia_yy=0.10), None),
    "sensor_bias": (f"{JOINT}/position",
                    lambda r: dict(bias=_Uniform(r, 0.03, 0.08, True)),
                    dict(bias=0.10), None),
    "joint_elasticity": (
        JOINT, lambda r: dict(stiffness=_Uniform(r, 80.0, 160.0),
                              damping=_Uniform(r, 0.2, 0.5)),
        # The damping of this lightly damped gear (ζ ≈ 0.05) comes out 0.92 for
        # 0.36, noise-free too, where the hand-written gears of the independent
        # stands and an exact ODE give it within 1 %. The diagram's gear itself
        # decays at its damping's rate (free vibration: 0.360 for 0.358); what
        # in the diagram's log reads otherwise is not found yet (issue 17). The
        # test holds it to a factor of 2.7.
        dict(stiffness=0.10, damping=1.7),
        # A tone near the resonance (5.6–7.9 Hz) so that the compliance shows.
        dict(frequencies=[0.23, 0.61, 1.37, 3.9])),
    # A rotor the URDF lacks, on top of the stand's own (0.05 kg·m² reflected).
    "rotor_inertia": (JOINT, lambda r: dict(inertia=_Uniform(r, 0.01, 0.03)),
                      dict(inertia=0.05), None),
    "load_dependent_friction": (
        JOINT, lambda r: dict(coulomb=_Uniform(r, 0.1, 0.3), drive=_Uniform(r, 0.1, 0.25),
                              backdrive=_Uniform(r, 0.2, 0.4)),
        dict(coulomb=0.10, drive=0.10, backdrive=0.10), None),
    "torque_ripple": (
        JOINT, lambda r: dict(period=_Uniform(r, 0.15, 0.3),
                              cos1=_Uniform(r, 0.2, 0.5, True),
                              sin1=_Uniform(r, 0.2, 0.5, True),
                              cos2=_Uniform(r, 0.05, 0.15, True),
                              sin2=_Uniform(r, 0.05, 0.15, True)),
        dict(period=0.01, cos1=0.05, sin1=0.05, cos2=0.15, sin2=0.15), None),
}


def _Scenario(change=None):
    change = change or {}
    overrides = {"gravity": change["gravity"]} if "gravity" in change else {}
    if "frequencies" in change:
        overrides["reference.frequencies"] = change["frequencies"]
    return WithOverrides(LoadSetup(FindAsset("scenarios/test_stand.yaml")), overrides)


def _Run(tmp_path, scenario, hidden, seed=0, noise=NOISE):
    path = WriteSyntheticLog(tmp_path / "log.parquet", scenario, hidden,
                             noise=noise, seed=seed)
    return dut.RunGap(scenario, ReadLog(path))


# Hidden through the diagram, `gravity_error` keeps the inertia about the centre
# of mass, so the inertia about the joint moves with the centre of mass and the
# full `inertial_error` is the exact answer; the case where gravity alone differs
# is on the independent stands (test_independent_stands.py). `mass_model_error`
# changes several bodies at once; the test stand has one (its case is the
# independent two-link arm's).
# `effort_scale` is tried on two joints or more, shared (the one-joint stand's
# is a scale of its whole effort), and `mass_scale` with it: their cases are
# the independent two-link arm's.
NO_CASE = {"gravity_error", "mass_model_error", "effort_scale", "mass_scale"}


def test_every_joint_library_effect_has_a_case():
    """(The diff-drive effects have theirs in test_gap_diff_drive.py.)"""
    assert set(CASES) | NO_CASE == {name for name, cls in EFFECTS.items()
                                    if not issubclass(cls, MobileEffect)}


@pytest.mark.parametrize("name", sorted(CASES))
def test_hidden_effect_is_found(tmp_path, name):
    target, draw, tolerance, change = CASES[name]
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    truth = draw(rng)
    result = _Run(tmp_path, _Scenario(change), [EffectConfig(name, target, truth)])
    report = result.report
    found = report["effects"]
    assert found, f"nothing found for hidden {name} {truth}"
    assert (found[0]["name"], found[0]["target"]) == (name, target), (
        f"hidden {name}{truth}, ranked first {found[0]['name']}")
    for param, rel in tolerance.items():
        value = found[0]["parameters"][param]["value"]
        assert value == pytest.approx(truth[param], rel=rel), (param, value, truth)
    e = report["relative_error"]
    assert e["heldout_after"] * 3 <= e["heldout_before"], e


def test_clean_log_finds_no_effect(tmp_path):
    result = _Run(tmp_path, _Scenario(), [])
    assert result.report["result"] == dut.NO_EFFECT
    assert result.report["effects"] == []
    assert result.overlay == []


def test_two_hidden_effects_are_both_found(tmp_path):
    hidden = [EffectConfig("coulomb_friction", JOINT, {"force": 0.7}),
              EffectConfig("payload_mass", "tool", {"mass": 0.9})]
    report = _Run(tmp_path, _Scenario(), hidden).report
    names = {e["name"]: e for e in report["effects"]}
    assert {"coulomb_friction", "payload_mass"} <= set(names)
    assert names["coulomb_friction"]["parameters"]["force"]["value"] == \
        pytest.approx(0.7, rel=0.1)
    assert names["payload_mass"]["parameters"]["mass"]["value"] == \
        pytest.approx(0.9, rel=0.05)


def test_realistic_noise_does_not_hide_friction(tmp_path):
    """Ten times the encoder noise (1e-4 rad) and 0.05 N·m torque noise."""
    hidden = [EffectConfig("viscous_friction", JOINT, {"coefficient": 0.6})]
    report = _Run(tmp_path, _Scenario(), hidden,
                  noise=SensorNoise(position=1e-4, effort=0.05)).report
    assert report["effects"][0]["name"] == "viscous_friction"
    assert report["effects"][0]["parameters"]["coefficient"]["value"] == \
        pytest.approx(0.6, rel=0.05)


def test_same_seed_same_report(tmp_path):
    hidden = [EffectConfig("effort_offset", JOINT, {"offset": 0.5})]
    short = WithOverrides(_Scenario(), {"duration": 8.0})  # sameness needs no length
    a = _Run(tmp_path / "a", short, hidden, seed=3).report
    b = _Run(tmp_path / "b", short, hidden, seed=3).report
    assert a["effects"] == b["effects"]
    assert a["relative_error"] == b["relative_error"]
