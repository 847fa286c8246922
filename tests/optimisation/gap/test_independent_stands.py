"""The gap workflow on logs from `tests/independent_stands.py`: stands and effects
written out by hand and integrated with RK4, sharing no code with the effect
library (issue 17, item 5). Each case's truth is in the generator's own terms."""

import independent_stands as stands
import numpy as np
import pytest

from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap import workflow as dut
from drakeloop.optimisation.gap.inverse import (
    AlignedEffort,
    InverseDynamicsModel,
    Motion,
)


def _Gap(tmp_path, stand, hidden=(), **kwargs):
    scenario, log = stands.WriteStand(tmp_path, stand, list(hidden), **kwargs)
    return dut.RunGap(LoadSetup(scenario), ReadLog(log)).report


@pytest.mark.parametrize("stand", sorted(stands.STANDS))
def test_generator_dynamics_agree_with_pinocchio_on_its_urdf(tmp_path, stand):
    """The hand-written M(q)q̈ + h(q, v) (plus the rotor) against RNEA on the URDF
    the generator writes: two independent derivations of the same stand."""
    path = tmp_path / "stand.urdf"
    path.write_text(stands.Urdf(stand))
    s = stands.STANDS[stand]
    gravity = (0.0, -stands.G, 0.0) if s.vertical_axis else (0.0, 0.0, -stands.G)
    model = InverseDynamicsModel(path, gravity)
    rng = np.random.default_rng(1)
    n = len(s.links)
    q, v, a = rng.normal(size=(3, 6, n))
    dynamics = stands._Dynamics(s, 0.0)
    mine = []
    for i in range(6):
        M, h = dynamics.MassAndBias(list(q[i]), list(v[i]))
        mine.append([sum(M[j][k] * a[i, k] for k in range(n)) + h[j]
                     + s.links[j].rotor * a[i, j] for j in range(n)])
    np.testing.assert_allclose(model.Effort(Motion(q, v, a)), mine, atol=1e-12)


def test_held_command_is_seen_half_a_sample_late():
    u = np.array([0.0, 2.0, 2.0, 6.0])
    np.testing.assert_allclose(AlignedEffort(u, "held"), [0.0, 1.0, 2.0, 4.0])
    np.testing.assert_allclose(AlignedEffort(u, "preceding"), [1.0, 2.0, 4.0, 6.0])
    np.testing.assert_allclose(AlignedEffort(u, "sample"), u)


@pytest.mark.parametrize("noise,velocity", [("none", True), ("low", True),
                                            ("high", True), ("low", False)])
def test_clean_log_names_nothing(tmp_path, noise, velocity):
    """No effect, at any noise level, with or without a velocity column: the held
    command's half sample is not a delay."""
    report = _Gap(tmp_path, "pendulum", noise=noise, velocity=velocity)
    assert report["effects"] == [], dut.FormatSummary(report)
    assert report["result"] == dut.NO_EFFECT


@pytest.mark.parametrize("name,parameters", [
    ("actuator_delay", dict(delay=0.01337)),  # 13.37 samples
    ("actuator_lag", dict(time_constant=0.0113)),
])
def test_delay_and_lag_are_told_apart_and_exact(tmp_path, name, parameters):
    report = _Gap(tmp_path, "pendulum", [stands.Hidden(name, 0, parameters)],
                  noise="none")
    assert [e["name"] for e in report["effects"]] == [name], \
        dut.FormatSummary(report)
    (key, value), = parameters.items()
    found = report["effects"][0]["parameters"][key]["value"]
    assert found == pytest.approx(value, rel=0.01)
    assert report["ambiguous"] == []


def test_stribeck_peak_is_recovered_under_slow_excitation(tmp_path):
    """Slow tones (to 0.4 Hz), so that the joint dwells near its reversals: the
    peak and the generator's creep (its tanh over 0.005 rad/s: 0.0625 of vs) are
    determined. (Under the default tones they are not: test_design.py.)"""
    truth = dict(coulomb=0.7, static_excess=1.2, stribeck_velocity=0.08)
    report = _Gap(tmp_path, "pendulum",
                  [stands.Hidden("stribeck_friction", 0, truth)], noise="low",
                  frequencies=(0.1, 0.2, 0.4))
    effect = report["effects"][0]
    assert effect["name"] == "stribeck_friction", dut.FormatSummary(report)
    for key, value in (truth | dict(smoothing_ratio=0.005 / 0.08)).items():
        assert effect["parameters"][key]["value"] == pytest.approx(value, rel=0.05), key


def test_coulomb_friction_on_a_prismatic_axis(tmp_path):
    report = _Gap(tmp_path, "cart", [stands.Hidden("coulomb_friction", 0,
                                                   dict(force=8.0))], noise="high")
    assert [e["name"] for e in report["effects"]] == ["coulomb_friction"]
    assert report["effects"][0]["parameters"]["force"]["value"] == \
        pytest.approx(8.0, rel=0.05)


def test_two_effects_on_a_two_joint_arm(tmp_path):
    hidden = [stands.Hidden("viscous_friction", 1, dict(coefficient=0.5)),
              stands.Hidden("payload_mass", "tool", dict(mass=0.8))]
    report = _Gap(tmp_path, "two_link", hidden, noise="low")
    found = {(e["name"], e["target"]): e["parameters"] for e in report["effects"]}
    assert set(found) == {("viscous_friction", "joint2"), ("payload_mass", "tool")}, \
        dut.FormatSummary(report)
    assert found[("viscous_friction", "joint2")]["coefficient"]["value"] == \
        pytest.approx(0.5, rel=0.05)
    assert found[("payload_mass", "tool")]["mass"]["value"] == \
        pytest.approx(0.8, rel=0.05)
    e = report["relative_error"]
    assert e["heldout_after"] * 3 <= e["heldout_before"]
    # Per signal: RMS(measured − model) / RMS(measured), each joint on its own.
    per_signal = report["per_signal"]["heldout"]
    assert set(per_signal) == {"joint1/effort", "joint2/effort"}
    for signal, errors in per_signal.items():
        assert errors["after"] < errors["before"], signal


def test_elasticity_of_a_geared_joint(tmp_path):
    """The rotor (0.018 kg·m² reflected) drives the arm through a spring; the
    log holds the motor side."""
    truth = dict(stiffness=120.0, damping=1.5)
    report = _Gap(tmp_path, "pendulum",
                  [stands.Hidden("joint_elasticity", 0, truth)], noise="low")
    effect = report["effects"][0]
    assert effect["name"] == "joint_elasticity", dut.FormatSummary(report)
    assert effect["parameters"]["stiffness"]["value"] == pytest.approx(120.0, rel=0.02)
    assert effect["parameters"]["damping"]["value"] == pytest.approx(1.5, rel=0.03)


def test_loose_gear_on_a_turntable(tmp_path):
    """A gear with 0.02 rad of play whose load reverses (no gravity): named,
    its width within 30 % (the replay's rigid teeth read the generator's
    bouncing ones as a wider gap: 27 % here)."""
    report = _Gap(tmp_path, "turntable", [stands.Hidden("backlash", 0,
                                                        dict(width=0.02))])
    effect = report["effects"][0]
    assert effect["name"] == "backlash", dut.FormatSummary(report)
    assert effect["parameters"]["width"]["value"] == pytest.approx(0.02, rel=0.3)
    e = report["relative_error"]
    assert e["heldout_after"] * 3 <= e["heldout_before"]


def test_link_replay_crosses_the_gap_by_hand():
    """The motor runs at +1 rad/s until sample 101, then at −1 rad/s; the link,
    in contact on the + side (half the 0.0199 rad gap behind), is let go at
    sample 100 where its torque reverses and coasts at +1 rad/s: from sample 101
    the twist closes at 2 rad/s (2 mrad a sample) and reaches the other side at
    sample 111, where the link takes the motor's speed, half the gap ahead."""
    from drakeloop.effects.transmission import ReplayLink
    h, half = 0.001, 0.00995
    v_motor = np.where(np.arange(300) <= 100, 1.0, -1.0)
    q_motor = np.concatenate([[0.0], np.cumsum(v_motor[:-1]) * h])
    torque = np.where(np.arange(300) < 100, 1.0, -1.0)
    q, v = ReplayLink(q_motor, v_motor, torque, np.zeros(300), 1.0, 2 * half, h)
    np.testing.assert_allclose(q[:101], q_motor[:101] - half)
    np.testing.assert_allclose(v[101:111], 1.0)  # coasting
    np.testing.assert_allclose(v[111:], -1.0)
    np.testing.assert_allclose(q[111:], q_motor[111:] + half)


def test_wrong_mass_model_is_named_and_physical(tmp_path):
    """The true arm has 2.4 kg, its centre of mass at 0.17 m and 0.025 kg·m²
    about it, where the URDF says 2 kg, 0.15 m and 0.02 kg·m²: the motion about
    the joint shows the first moment (+0.108 kg·m) and the inertia about the axis
    (+0.02936 kg·m²); what it cannot show is completed into a physical body."""
    from drakeloop.effects.inertial import INERTIAL_NAMES, PseudoInertia
    truth = dict(mass=2.4, com=0.17, inertia=0.025)
    report = _Gap(tmp_path, "pendulum", [stands.Hidden("inertial_error", 0, truth)])
    effect = report["effects"][0]
    assert (effect["name"], effect["target"]) == ("inertial_error", "link1"), \
        dut.FormatSummary(report)
    change = {k: v["value"] for k, v in effect["parameters"].items()}
    assert change["first_moment_x"] == pytest.approx(2.4 * 0.17 - 2.0 * 0.15, rel=0.02)
    assert change["inertia_yy"] == pytest.approx(
        0.025 + 2.4 * 0.17 ** 2 - 0.02 - 2.0 * 0.15 ** 2, rel=0.02)
    nominal = np.array([2.0, 0.3, 0, 0, 1e-4, 0, 0.065, 0, 0, 0.065])
    corrected = nominal + np.array([change[n] for n in INERTIAL_NAMES])
    assert np.min(np.linalg.eigvalsh(PseudoInertia(corrected))) > -1e-6


def test_a_mass_model_wrong_on_both_links_is_one_physical_correction(tmp_path):
    """Both links of the two-link arm differ from the URDF (link 1: 3.6 kg, centre
    of mass 0.22 m, 0.05 kg·m² about it, for 3, 0.2, 0.04; link 2: 1.2 kg, 0.12 m,
    0.008 kg·m² for 1.5, 0.15, 0.01). A planar arm's torques see four
    combinations of them (link 1 is 0.4 m long): m1·c1 + m2·0.4, link 1's
    inertia about its joint plus m2·0.4², m2·c2 and link 2's inertia about its
    joint. `mass_model_error` finds them, every body it leaves physical."""
    from drakeloop.effects.inertial import INERTIAL_NAMES, PseudoInertia
    truth = [dict(mass=3.6, com=0.22, inertia=0.05), dict(mass=1.2, com=0.12,
                                                          inertia=0.008)]
    report = _Gap(tmp_path, "two_link", [stands.Hidden("inertial_error", j, t)
                                         for j, t in enumerate(truth)])
    effect = report["effects"][0]
    assert (effect["name"], effect["target"]) == ("mass_model_error", "link1,link2"), \
        dut.FormatSummary(report)
    urdf = {"link1": np.array([3.0, 0.6, 0, 0, 1e-4, 0, 0.04 + 3.0 * 0.2 ** 2, 0, 0,
                               0.04 + 3.0 * 0.2 ** 2]),
            "link2": np.array([1.5, 0.225, 0, 0, 1e-4, 0, 0.01 + 1.5 * 0.15 ** 2, 0,
                               0, 0.01 + 1.5 * 0.15 ** 2])}
    fitted = {body: nominal + np.array([effect["parameters"][f"{body}.{n}"]["value"]
                                        for n in INERTIAL_NAMES])
              for body, nominal in urdf.items()}
    for body, theta in fitted.items():
        assert np.min(np.linalg.eigvalsh(PseudoInertia(theta))) > -1e-6, body
    (m1, c1, i1), (m2, c2, i2) = ([t["mass"], t["com"], t["inertia"]] for t in truth)
    one, two = fitted["link1"], fitted["link2"]
    seen = {"m1·c1 + m2·l1": (one[1] + two[0] * 0.4, m1 * c1 + m2 * 0.4),
            "I1 + m2·l1²": (one[6] + two[0] * 0.4 ** 2,
                            i1 + m1 * c1 ** 2 + m2 * 0.4 ** 2),
            "m2·c2": (two[1], m2 * c2), "I2": (two[6], i2 + m2 * c2 ** 2)}
    for name, (found, true) in seen.items():
        assert found == pytest.approx(true, rel=0.03), (name, dut.FormatSummary(report))
    # the report says per body what the URDF had (3 kg at 20 cm, 1.5 kg at 15 cm)
    assert effect["described"]["link1"].startswith("mass 3.000 → ")
    assert "(15.0, 0.0, 0.0) → " in effect["described"]["link2"]
    e = report["relative_error"]
    assert e["heldout_after"] * 3 <= e["heldout_before"]


def test_wrong_first_moment_seen_by_gravity_alone_is_a_gravity_error(tmp_path):
    """The true arm's centre of mass is at 0.17 m, not the URDF's 0.15 m, and its
    inertia about the joint is the URDF's (0.02 + 2·0.15² = 0.065 kg·m², so 0.0072
    kg·m² about the true centre of mass): only gravity's torque differs, by the
    first moment 2 kg · 0.02 m = 0.04 kg·m. The four-parameter `gravity_error`
    explains it, not the ten of `inertial_error`."""
    truth = dict(com=0.17, inertia=0.02 + 2.0 * (0.15 ** 2 - 0.17 ** 2))
    report = _Gap(tmp_path, "pendulum", [stands.Hidden("inertial_error", 0, truth)])
    effect = report["effects"][0]
    assert (effect["name"], effect["target"]) == ("gravity_error", "link1"), \
        dut.FormatSummary(report)
    assert len(report["effects"]) == 1, dut.FormatSummary(report)
    assert effect["parameters"]["first_moment_x"]["value"] == pytest.approx(
        0.04, rel=0.02)
    e = report["relative_error"]
    assert e["heldout_after"] * 3 <= e["heldout_before"]


def _Named(report, name, target):
    (effect,) = [e for e in report["effects"] if (e["name"], e["target"]) == (name, target)]
    return {k: v["value"] for k, v in effect["parameters"].items()}


def test_a_rotor_the_urdf_lacks_is_named_on_its_joint(tmp_path):
    """Joint 2 of the two-link arm has 0.02 kg·m² more reflected rotor inertia
    than its URDF's 0.01 (the armature a hand-written URDF leaves out)."""
    report = _Gap(tmp_path, "two_link", [stands.Hidden("rotor_inertia", 1,
                                                       dict(inertia=0.02))])
    assert report["effects"][0]["name"] == "rotor_inertia", dut.FormatSummary(report)
    assert _Named(report, "rotor_inertia", "joint2")["inertia"] == \
        pytest.approx(0.02, rel=0.03)


def test_both_drives_off_by_one_torque_constant_is_one_shared_scale(tmp_path):
    """Both drives give 1.12× their command: one scale on both joints, not a
    lighter link and an offset."""
    hidden = [stands.Hidden("effort_scale", j, dict(scale=1.12)) for j in (0, 1)]
    report = _Gap(tmp_path, "two_link", hidden)
    assert [(e["name"], e["target"]) for e in report["effects"]] == [
        ("effort_scale", "joint1,joint2")], dut.FormatSummary(report)
    assert _Named(report, "effort_scale", "joint1,joint2")["scale"] == \
        pytest.approx(1.12, rel=0.005)


def test_a_gear_whose_friction_grows_with_its_load(tmp_path):
    truth = dict(coulomb=0.2, drive=0.15, backdrive=0.3)
    report = _Gap(tmp_path, "pendulum",
                  [stands.Hidden("load_dependent_friction", 0, truth)])
    assert report["effects"][0]["name"] == "load_dependent_friction", \
        dut.FormatSummary(report)
    found = _Named(report, "load_dependent_friction", "joint1")
    for key, value in truth.items():
        assert found[key] == pytest.approx(value, rel=0.08), key


def test_a_torque_ripple_and_its_period_are_found(tmp_path):
    truth = dict(period=0.21, cos1=0.4, sin1=-0.3, cos2=0.1, sin2=0.08)
    report = _Gap(tmp_path, "pendulum", [stands.Hidden("torque_ripple", 0, truth)])
    assert report["effects"][0]["name"] == "torque_ripple", dut.FormatSummary(report)
    found = _Named(report, "torque_ripple", "joint1")
    assert found["period"] == pytest.approx(0.21, rel=0.005)
    for key in ("cos1", "sin1"):
        assert found[key] == pytest.approx(truth[key], rel=0.05), key
    for key in ("cos2", "sin2"):
        assert found[key] == pytest.approx(truth[key], abs=0.02), key


def test_what_the_library_cannot_express_is_reported_as_left(tmp_path):
    """A tight spot in the gear (1 N·m more dry friction within 0.05 rad of
    0.3 rad, where the joint dwells), which the library has no form for: the
    report says the model still misses something, on which joint, how far above
    the noise floor, and where (the positions around the spot); a clean log
    leaves nothing of size."""
    hidden = [stands.Hidden("tight_spot", 0, dict(force=1.0, width=0.05, centre=0.3))]
    report = _Gap(tmp_path / "spot", "pendulum", hidden)
    left = report["unexplained"]
    assert left["missing"] and left["joint"] == "joint1", dut.FormatSummary(report)
    assert any(w["condition"].startswith("position_range") for w in left["where"])
    assert left["ratio_to_noise_floor"]["joint1"] > 10 * left["threshold"]["ratio"]
    assert left["share_of_effort"]["joint1"] > left["threshold"]["share"]
    assert sum(b["share"] for b in left["bands"]) == pytest.approx(1.0, abs=0.05)
    summary = dut.FormatSummary(report)
    assert "what is left: the model still misses something the library does not " \
           "express: the held-out remainder on joint1 is" in summary
    clean = _Gap(tmp_path / "clean", "pendulum")["unexplained"]
    assert not clean["missing"]
    assert clean["ratio_to_noise_floor"]["joint1"] < clean["threshold"]["ratio"]


def test_a_model_repaired_with_its_report_s_overlay_is_told_nothing_more(tmp_path):
    """The pendulum with a viscous (0.8 N·m·s/rad) and a dry friction (0.6 N·m):
    the report names both; the scenario with the report's `effects_overlay.yaml`
    is compared with the same log as a model that has them (the scenario's own
    effects enter the inverse model, never fitted) and is told nothing more; a
    model that has only the viscous one is told of the dry one alone (as
    Coulomb's law or Stribeck's without a peak: the log cannot tell)."""
    from drakeloop.diagrams.effects_overlay import WriteEffectsOverlay
    hidden = [stands.Hidden("viscous_friction", 0, dict(coefficient=0.8)),
              stands.Hidden("coulomb_friction", 0, dict(force=0.6))]
    scenario, log = stands.WriteStand(tmp_path, "pendulum", hidden, noise="low")
    first = dut.RunGap(LoadSetup(scenario), ReadLog(log))
    named = {e["name"] for e in first.report["effects"]}
    dry = {"coulomb_friction", "stribeck_friction"}  # a peak fitted to nothing, or none
    assert "viscous_friction" in named and len(named & dry) == 1, \
        dut.FormatSummary(first.report)
    overlay = WriteEffectsOverlay(first.overlay, tmp_path / "effects_overlay.yaml")
    repaired = dut.RunGap(LoadSetup(scenario, overrides=[f"effects_overlay={overlay}"]),
                          ReadLog(log)).report
    assert repaired["effects"] == [], dut.FormatSummary(repaired)
    assert len(repaired["known_effects"]) == 2
    assert repaired["relative_error"]["heldout_before"] == pytest.approx(
        first.report["relative_error"]["heldout_after"], rel=1e-6)
    (viscous,) = [e for e in first.overlay if e.name == "viscous_friction"]
    only = "effects=[{name: viscous_friction, target: joint1, parameters: {coefficient: %r}}]"
    partly = dut.RunGap(LoadSetup(scenario, overrides=[
        only % viscous.parameters["coefficient"]]), ReadLog(log)).report
    (effect,) = partly["effects"]
    assert effect["name"] in dry, dut.FormatSummary(partly)
    level = effect["parameters"]["force" if effect["name"] == "coulomb_friction"
                                 else "coulomb"]["value"]
    assert level == pytest.approx(0.6, rel=0.05)


@pytest.mark.parametrize("truth", ["effort_scale", "mass_scale"])
def test_a_drive_gain_and_a_mass_model_scale_are_ambiguous_until_a_known_mass_is_added(
        tmp_path, truth):
    """Both drives 1.12× their command, or the whole arm (links and rotors)
    1/1.12 as heavy: the same efforts for every motion. The report names one
    and gives the other as ambiguous, with both fits (k and 1/k − 1). `gap design`
    with a known 1 kg at the tool (`design_mass`) proposes the experiment; the
    log recorded with that mass fixed there (the same generator, the mass its
    own payload), compared with the design's scenario (the mass a known
    effect), names the truth alone."""
    import yaml

    from drakeloop.optimisation.gap.design import (
        DesignExcitation,
        HypothesesFromReport,
        WriteDesign,
    )
    hidden = ([stands.Hidden("effort_scale", j, dict(scale=1.12)) for j in (0, 1)]
              if truth == "effort_scale" else
              [stands.Hidden("mass_scale", 0, dict(change=1 / 1.12 - 1))])
    scenario, log = stands.WriteStand(tmp_path / "first", "two_link", hidden)
    report = dut.RunGap(LoadSetup(scenario), ReadLog(log)).report
    (entry,) = report["ambiguous"]
    fits = {e["name"]: e["parameters"] for e in [entry["chosen"], *entry["alternatives"]]}
    assert fits["effort_scale"]["scale"] == pytest.approx(1.12, rel=0.01), \
        dut.FormatSummary(report)
    assert fits["mass_scale"]["change"] == pytest.approx(1 / 1.12 - 1, rel=0.05)

    setup = LoadSetup(scenario, overrides=["design_mass={body: tool, mass: 1.0}"])
    with pytest.raises(Exception, match=r"design_mass: effort_scale and mass_scale "
                       r"predict the same efforts"):
        DesignExcitation(LoadSetup(scenario), HypothesesFromReport(report), noise_floor=
                         report["noise_floor"], top_frequencies=[1.0], duration=4.0)
    design = DesignExcitation(setup, HypothesesFromReport(report),
                              noise_floor=report["noise_floor"], duration=4.0)
    assert design.best.score > 10.0  # noise floors apart, with the mass
    written = WriteDesign(design, setup, tmp_path / "design")
    excitation = yaml.safe_load(written[0].read_text())
    assert excitation["effects"] == [dict(name="payload_mass", target="tool",
                                          parameters=dict(mass=1.0))]
    # Twins only: the design keeps the scenario's own motion (the mass is the
    # experiment), and the log is recorded under it with the mass fixed.
    reference = excitation["reference"]
    assert reference["amplitude"] == list(setup.reference.amplitude)
    scenario2, log2 = stands.WriteStand(
        tmp_path / "second", "two_link",
        [*hidden, stands.Hidden("payload_mass", "tool", dict(mass=1.0))],
        frequencies=reference["frequencies"], amplitude=reference["amplitude"])
    again = dut.RunGap(LoadSetup(scenario2, overrides=[
        f"effects={excitation['effects']}"]), ReadLog(log2)).report
    assert [e["name"] for e in again["effects"]] == [truth], dut.FormatSummary(again)
    assert again["ambiguous"] == [], dut.FormatSummary(again)


def test_an_elastic_gear_shows_from_the_link_side_through_the_rotor(tmp_path):
    """The pendulum's gear a 120 N·m/rad spring (damping 1.5 N·m·s/rad), its
    encoder on the link, the drive's commanded torque logged: the twist
    (τ_link)/k shows only through the rotor's 0.018 kg·m² as J·δ̈, and the
    workflow names the elasticity with its stiffness."""
    truth = dict(stiffness=120.0, damping=1.5)
    report = _Gap(tmp_path, "pendulum", [stands.Hidden("joint_elasticity", 0, truth)],
                  link_side=True)
    assert report["effects"][0]["name"] == "joint_elasticity", dut.FormatSummary(report)
    found = _Named(report, "joint_elasticity", "joint1")
    assert found["stiffness"] == pytest.approx(120.0, rel=0.1), dut.FormatSummary(report)
