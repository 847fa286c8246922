"""`gap design` end to end on an independent stand (issue 17, item 4): a delay the
slow default excitation leaves unnamed is named, exactly and unambiguously, from
the log recorded under the designed excitation."""

import json

import independent_stands as stands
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
