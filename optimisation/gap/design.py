"""`DesignExcitation`: an excitation under which rival hypotheses give different logs.

When the gap workflow cannot tell two explanations apart (a delay and a lag under
slow excitation: `ambiguous` in its report), or cannot see an effect at all, the
remedy is an experiment where they differ. Identification tools design
excitations for the parameters of one fixed structure (FloBaRoID's, Drake-based
payload identification); this designs one that separates structures: each
candidate multisine reference (the scenario's `reference:` fields: tones shared by
the joints, one amplitude per joint, phases from the seed) is scaled to the
joints' position, velocity and effort limits, each hypothesis is simulated in the
scenario's closed loop under it (`diagrams.synthetic_log.SimulateLog`), and the
reference whose commanded efforts differ most between the closest pair of
hypotheses, relative to the log's effort noise floor, wins.

The family searched is multisines (`TONES` log-spaced tones up to a top
frequency); what the family cannot do it does not (a dwell at low speed for a
Stribeck peak, a D-optimal design of one structure's parameters).
"""

import itertools
from dataclasses import dataclass, replace

import numpy as np

from drakeloop.diagrams.joint_loop import MultisineReference
from drakeloop.diagrams.joint_station import EffectConfig, JointStation, RobotUrdf
from drakeloop.diagrams.synthetic_log import SimulateLog
from drakeloop.effects import CheckEffectValues
from drakeloop.errors import InputError
from drakeloop.optimisation.gap.inverse import InverseDynamicsModel, Motion
from drakeloop.systems.robot_dynamics import PinocchioRobot

TONES = 4  # per candidate multisine
MARGIN = 0.8  # of each velocity and effort limit a design may use
POSITION_MARGIN = 0.9  # of the room between the offset and each position limit


@dataclass(frozen=True)
class Hypothesis:
    """One explanation of a log: the effects the model needs under it."""

    label: str
    effects: tuple  # EffectConfig


@dataclass(frozen=True)
class Candidate:
    frequencies: tuple  # Hz
    amplitude: tuple  # per joint, rad or m
    separation: float  # the closest pair's effort difference, in noise floors
    limited_by: str  # what capped the amplitude


@dataclass(frozen=True)
class Design:
    hypotheses: tuple
    candidates: tuple  # Candidate, best first
    offset: tuple
    noise_floor: dict  # joint → effort noise floor (N·m or N)

    @property
    def best(self) -> Candidate:
        return self.candidates[0]

    def Reference(self) -> dict:
        """The `reference:` fields of a joint scenario that play the design."""
        return dict(offset=list(self.offset), amplitude=list(self.best.amplitude),
                    frequencies=list(self.best.frequencies))


def HypothesesFromReport(report: dict, names=()) -> tuple:
    """The hypotheses a gap report leaves open, each with the effects named
    before them: `names` (effect names) picks those candidates of the report's
    last round that tried them all, with the values fitted there; without names,
    the first ambiguous round's chosen effect and its alternatives.

    Raises:
        InputError: a name the report never tried, no ambiguity and no names, a
            report without the fields a gap report has.
    """
    for key in ("effects", "candidates", "ambiguous"):
        if key not in report:
            raise InputError(f"report: no '{key}' field; is it a gap_report.json "
                             "of this version?")
    named = report["effects"]
    if names:
        rounds = [r for r in sorted({c["round"] for c in report["candidates"]},
                                    reverse=True)
                  if set(names) <= {c["name"] for c in report["candidates"]
                                    if c["round"] == r and c.get("parameters")}]
        if not rounds:
            tried = sorted({c["name"] for c in report["candidates"]})
            raise InputError(f"--effects {','.join(names)}: the report did not try "
                             f"them all in one round; it tried {tried}")
        round_ = rounds[0]
        rows = [c for c in report["candidates"]
                if c["round"] == round_ and c["name"] in names and c.get("parameters")]
        options = [dict(name=c["name"], target=c["target"],
                        parameters=c["parameters"]) for c in rows]
    elif report["ambiguous"]:
        entry = report["ambiguous"][0]
        round_ = entry["round"]
        options = [entry["chosen"], *entry["alternatives"]]
    else:
        raise InputError("report: no ambiguity to resolve; name the hypotheses "
                         "with --effects a,b")
    common = tuple(EffectConfig(e["name"], e["target"],
                                {k: v["value"] for k, v in e["parameters"].items()})
                   for e in named[:round_ - 1])
    out = []
    for option in options:
        CheckEffectValues(option["name"], option["parameters"])
        effect = EffectConfig(option["name"], option["target"],
                              dict(option["parameters"]))
        out.append(Hypothesis(f"{option['name']}@{option['target']}",
                              common + (effect,)))
    if len(out) < 2:
        raise InputError("report: fewer than two hypotheses to separate")
    return tuple(out)


def _Given(limits) -> np.ndarray:
    """Limits, with those a URDF leaves out (0 or infinite) as infinite."""
    limits = np.asarray(limits, float)
    return np.where((limits > 0) & np.isfinite(limits), limits, np.inf)


def _Scaled(scenario, robot, model, frequencies):
    """The largest amplitudes (per joint) of a multisine with these tones that
    keep the reference within the position limits and its speed and nominal
    effort within `MARGIN` of their limits; and what capped them."""
    n = robot.n
    offset = np.asarray(scenario.reference.offset, float)
    room = np.minimum(offset - robot.lower, robot.upper - offset) * POSITION_MARGIN
    # Unit amplitude: the multisine's peak speed and the effort it takes.
    unit = replace(scenario, reference=replace(scenario.reference,
                                               amplitude=[1.0] * n,
                                               frequencies=list(frequencies)))
    reference = MultisineReference(unit, n)
    t = np.arange(0.0, scenario.duration, 0.01)
    q = np.hstack([reference.value(s) for s in t]).T - offset
    v = np.gradient(q, t, axis=0)
    a = np.gradient(v, t, axis=0)
    speed = np.max(np.abs(v), axis=0)
    # Where nothing limits a joint, the scenario's own amplitude stays.
    room = _Given(room)
    by_speed = MARGIN * _Given(robot.velocity_limit) / speed
    amplitude = np.minimum(room, by_speed)
    limited = np.where(room <= by_speed, "position", "velocity")
    unlimited = ~np.isfinite(amplitude)
    amplitude = np.where(unlimited, np.asarray(scenario.reference.amplitude, float),
                         amplitude)
    limited = np.where(unlimited, "the scenario (no limits given)", limited)
    effort_limit = _Given(robot.effort_limit)
    for _ in range(30):
        effort = np.max(np.abs(model.Effort(Motion(offset + q * amplitude,
                                                   v * amplitude, a * amplitude))),
                        axis=0)
        over = effort > MARGIN * effort_limit
        if not np.any(over):
            break
        amplitude = np.where(over, 0.85 * amplitude, amplitude)
        limited = np.where(over, "effort", limited)
    return amplitude, ", ".join(f"{j}: {w}" for j, w in zip(robot.joints, limited))


def _Efforts(scenario, hypothesis):
    table, columns = SimulateLog(scenario, list(hypothesis.effects), plant_substeps=1)
    names = {spec.signal: name for name, spec in columns.items()}
    return table, names


def DesignExcitation(scenario: JointStation, hypotheses, *, noise_floor: dict,
                     top_frequencies=None, duration=6.0, progress=None) -> Design:
    """Searches the multisines whose top tone is each of `top_frequencies` (Hz;
    default six from 0.5 to 5 Hz) for the one that separates `hypotheses` most.

    Args:
        noise_floor: joint → effort noise floor of the log (N·m or N); a floor
            of zero (a noise-free log) counts as 1e-6.
        duration: s simulated per hypothesis and candidate.
    """
    if len(hypotheses) < 2:
        raise InputError("a design needs at least two hypotheses")
    urdf = RobotUrdf(scenario)
    robot = PinocchioRobot(urdf, scenario.gravity)
    model = InverseDynamicsModel(urdf, scenario.gravity)
    n = robot.n
    if len(scenario.reference.offset) != n:
        raise InputError(f"reference.offset: the design needs one offset per joint "
                         f"({n})")
    unknown = set(noise_floor) - set(robot.joints)
    if unknown:
        raise InputError(f"noise floor for unknown joint(s) {sorted(unknown)}")
    tops = np.geomspace(0.5, 5.0, 6) if top_frequencies is None \
        else np.asarray(top_frequencies, float)
    trial = replace(scenario, duration=float(min(duration, scenario.duration)))
    candidates = []
    for i, top in enumerate(tops):
        frequencies = tuple(float(f) for f in np.round(
            np.geomspace(top / 6.0, top, TONES), 4))
        amplitude, limited = _Scaled(trial, robot, model, frequencies)
        designed = replace(trial, reference=replace(
            trial.reference, amplitude=[float(a) for a in amplitude],
            frequencies=list(frequencies)))
        runs = [_Efforts(designed, h) for h in hypotheses]
        separation = np.inf
        for (ta, na), (tb, nb) in itertools.combinations(runs, 2):
            pair = 0.0
            for joint in robot.joints:
                signal = f"{joint}/effort"
                if signal not in na:
                    continue
                difference = ta[na[signal]].to_numpy() - tb[nb[signal]].to_numpy()
                floor = max(float(noise_floor.get(joint, 0.0)), 1e-6)
                pair = max(pair, float(np.sqrt(np.mean(difference ** 2))) / floor)
            separation = min(separation, pair)
        candidates.append(Candidate(frequencies, tuple(float(a) for a in amplitude),
                                    float(separation), limited))
        if progress is not None:
            progress(i + 1, len(tops))
    candidates.sort(key=lambda c: -c.separation)
    return Design(tuple(hypotheses), tuple(candidates),
                  tuple(float(o) for o in scenario.reference.offset),
                  {j: float(noise_floor.get(j, 0.0)) for j in robot.joints})


def WriteDesign(design: Design, scenario: JointStation, out) -> list:
    """Writes to the folder `out`: `excitation.yaml` (the `reference:` fields,
    for `--scenario-text` or a scenario file), `excitation.csv` (t and each
    joint's position and velocity reference over the scenario's duration at its
    control period, for a real robot to follow) and `design.json` (every
    candidate with its separation). Returns the paths."""
    import json
    from pathlib import Path

    import pandas as pd
    import yaml

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    best = design.best
    header = (f"# drakeloop gap design: separates {' | '.join(h.label for h in design.hypotheses)}"
              f" by {best.separation:.3g} noise floors (amplitude limited by "
              f"{best.limited_by})\n")
    excitation = out / "excitation.yaml"
    excitation.write_text(header + yaml.safe_dump(dict(reference=design.Reference()),
                                                  sort_keys=False))
    played = replace(scenario, reference=replace(
        scenario.reference, **{k: v for k, v in design.Reference().items()}))
    reference = MultisineReference(played, len(design.offset))
    t = np.arange(0.0, scenario.duration + 0.5 * scenario.controller_period,
                  scenario.controller_period)
    table = {"t": t}
    joints = PinocchioRobot(RobotUrdf(scenario), scenario.gravity).joints
    for i, joint in enumerate(joints):
        table[f"{joint}/position_reference"] = [reference.value(s)[i, 0] for s in t]
        table[f"{joint}/velocity_reference"] = [
            reference.EvalDerivative(s, 1)[i, 0] for s in t]
    csv = out / "excitation.csv"
    pd.DataFrame(table).to_csv(csv, index=False)
    record = out / "design.json"
    record.write_text(json.dumps(dict(
        hypotheses=[dict(label=h.label, effects=[
            dict(name=e.name, target=e.target, parameters=e.parameters)
            for e in h.effects]) for h in design.hypotheses],
        noise_floor=design.noise_floor, reference=design.Reference(),
        candidates=[dict(frequencies=list(c.frequencies), amplitude=list(c.amplitude),
                         separation=c.separation, limited_by=c.limited_by)
                    for c in design.candidates]), indent=1))
    return [excitation, csv, record]
