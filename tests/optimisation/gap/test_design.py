"""`gap design` end to end on an independent stand (issue 17, item 4): a delay the
slow default excitation leaves unnamed is named, exactly and unambiguously, from
the log recorded under the designed excitation; a Stribeck peak the default
excitation cannot determine is, under the D-optimal one."""

import json

import independent_stands as stands
import numpy as np
import pytest
import yaml

from drakeloop.cli import main
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.errors import InputError
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap import design as dut
from drakeloop.optimisation.gap.report import WriteGapOutputs
from drakeloop.optimisation.gap.workflow import RunGap

HIDDEN = [stands.Hidden("actuator_delay", 0, dict(delay=0.008))]
SLOW = [0.05, 0.11, 0.23]  # Hz


def test_designed_excitation_names_the_delay_the_slow_one_could_not(tmp_path):
    scenario, log = stands.WriteStand(tmp_path / "slow", "pendulum", HIDDEN,
                                      noise="high", seed=2, frequencies=SLOW)
    slow = RunGap(LoadSetup(scenario), ReadLog(log))
    assert [e["name"] for e in slow.report["effects"]] != ["actuator_delay"] or \
        slow.report["ambiguous"], slow.Format()
    WriteGapOutputs(slow, tmp_path / "gap")
    assert main(["gap", "design", "--scenario", str(scenario), "--report",
                 str(tmp_path / "gap" / "gap_report.json"), "--effects",
                 "actuator_delay,actuator_lag", "--duration", "3",
                 "--out", str(tmp_path / "design")]) == 0
    record = json.loads((tmp_path / "design" / "design.json").read_text())
    assert [h["label"] for h in record["hypotheses"]] == [
        "actuator_delay@joint1", "actuator_lag@joint1"]
    separations = [c["separation"] for c in record["candidates"]]
    assert separations == sorted(separations, reverse=True)
    reference = yaml.safe_load(
        (tmp_path / "design" / "excitation.yaml").read_text())["reference"]
    # Delay and lag part at high frequency: the design goes there, as fast as
    # the joint's speed limit lets it.
    assert max(reference["frequencies"]) > 5 * max(SLOW)
    csv = (tmp_path / "design" / "excitation.csv").read_text().splitlines()
    assert csv[0] == "t,joint1/position_reference,joint1/velocity_reference"
    scenario, log = stands.WriteStand(
        tmp_path / "designed", "pendulum", HIDDEN, noise="high", seed=2,
        frequencies=reference["frequencies"], amplitude=reference["amplitude"])
    designed = RunGap(LoadSetup(scenario), ReadLog(log)).report
    assert [e["name"] for e in designed["effects"]] == ["actuator_delay"]
    assert designed["effects"][0]["parameters"]["delay"]["value"] == \
        pytest.approx(0.008, rel=0.1)
    assert designed["ambiguous"] == []


STRIBECK = dict(coulomb=0.6, static_excess=1.3, stribeck_velocity=0.06)


def test_d_optimal_design_dwells_at_low_speed_and_recovers_the_stribeck_peak(tmp_path):
    hidden = [stands.Hidden("stribeck_friction", 0, STRIBECK)]
    scenario, log = stands.WriteStand(tmp_path / "default", "pendulum", hidden,
                                      noise="low", seed=3)
    first = RunGap(LoadSetup(scenario), ReadLog(log))
    effect, = first.report["effects"]
    assert effect["name"] == "stribeck_friction", first.Format()
    # The default multisine reverses in a few ms, faster than the 20 Hz band
    # resolves: how the joint creeps at a reversal is not determined.
    assert effect["undetermined"] == ["smoothing_ratio"], first.Format()
    assert "drakeloop gap design --effects stribeck_friction" in first.Format()
    WriteGapOutputs(first, tmp_path / "gap")
    assert "<td>smoothing_ratio</td>" in (tmp_path / "gap" / "report.html").read_text()
    # Each candidate simulated over 10 s, half the scenario's duration (the
    # default), to keep the test at a third of its time: the design it picks must
    # still dwell at low speed and recover the peak from a full-length log.
    assert main(["gap", "design", "--scenario", str(scenario), "--report",
                 str(tmp_path / "gap" / "gap_report.json"), "--effects",
                 "stribeck_friction", "--duration", "10", "--out",
                 str(tmp_path / "design")]) == 0
    record = json.loads((tmp_path / "design" / "design.json").read_text())
    assert record["criterion"] == "d_optimality"
    scores = [c["d_optimality"] for c in record["candidates"]]
    assert scores == sorted(scores, reverse=True)
    assert set(record["candidates"][0]["relative_std"]) == {
        f"stribeck_friction@joint1.{name}" for name in
        ("coulomb", "static_excess", "stribeck_velocity", "smoothing_ratio")}
    reference = yaml.safe_load(
        (tmp_path / "design" / "excitation.yaml").read_text())["reference"]
    scenario, designed_log = stands.WriteStand(
        tmp_path / "designed", "pendulum", hidden, noise="low", seed=3,
        frequencies=reference["frequencies"], amplitude=reference["amplitude"])
    # The design is slow: the joint spends twice the time below 2 vs.
    slow = [np.mean(np.abs(ReadLog(path).Signal("joint1/velocity")) <
                    2 * STRIBECK["stribeck_velocity"]) for path in (log, designed_log)]
    assert slow[1] > 2 * slow[0], slow
    second = RunGap(LoadSetup(scenario), ReadLog(designed_log))
    effect, = second.report["effects"]
    assert effect["name"] == "stribeck_friction", second.Format()
    assert effect["undetermined"] == []
    for key, value in STRIBECK.items():
        assert effect["parameters"][key]["value"] == pytest.approx(value, rel=0.1), key


def _Report(**fields):
    return dict(effects=[], candidates=[], ambiguous=[]) | fields


def test_hypotheses_come_from_the_first_ambiguous_round():
    chosen = dict(name="actuator_delay", target="j", parameters=dict(delay=0.01),
                  cv_error=0.1)
    other = dict(name="actuator_lag", target="j",
                 parameters=dict(time_constant=0.01), cv_error=0.1)
    named = dict(name="coulomb_friction", target="j",
                 parameters=dict(force=dict(value=0.5)))
    report = _Report(effects=[named, dict(chosen, parameters=dict(
        delay=dict(value=0.01)))], ambiguous=[dict(round=2, chosen=chosen,
                                                   alternatives=[other])])
    a, b = dut.HypothesesFromReport(report)
    assert (a.label, b.label) == ("actuator_delay@j", "actuator_lag@j")
    # What was named before the ambiguous round is common to both.
    assert [e.name for e in a.effects] == ["coulomb_friction", "actuator_delay"]
    assert [e.name for e in b.effects] == ["coulomb_friction", "actuator_lag"]
    assert b.effects[-1].parameters == dict(time_constant=0.01)


def test_hypotheses_need_an_ambiguity_or_names_the_report_tried():
    with pytest.raises(InputError, match="no ambiguity"):
        dut.HypothesesFromReport(_Report())
    with pytest.raises(InputError, match="did not try them all"):
        dut.HypothesesFromReport(_Report(candidates=[dict(
            round=1, name="actuator_delay", target="j",
            parameters=dict(delay=0.01))]), ["actuator_delay", "actuator_lag"])
    with pytest.raises(InputError, match="no 'ambiguous' field"):
        dut.HypothesesFromReport(dict(effects=[], candidates=[]))
