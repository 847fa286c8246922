"""`DesignExcitation`: an excitation under which rival hypotheses give different
logs, or under which one hypothesis' parameters are best determined.

When the gap workflow cannot tell two explanations apart (a delay and a lag under
slow excitation: `ambiguous` in its report), or cannot see an effect at all, the
remedy is an experiment where they differ. Identification tools design
excitations for the parameters of one fixed structure (FloBaRoID's, Drake-based
payload identification); this designs one that separates structures: each
candidate multisine reference (the scenario's `reference:` fields: tones shared by
the joints, one amplitude per joint, phases from the seed) is scaled to the
joints' position, velocity and effort limits, each hypothesis is simulated in the
scenario's closed loop under it (`diagrams.joint.synthetic_log.SimulateLog`), and the
reference whose commanded efforts differ most between the closest pair of
hypotheses, relative to the log's effort noise floor, wins.

With one hypothesis the design is D-optimal for its parameters: each candidate
is simulated once, the gap workflow's own inverse problem is built on the
simulated log, and the Fisher information of the parameters (the Jacobian of the
workflow's residual in the analysis band, weighted by the log's noise floor, its
correlation inflated as the fit's own standard deviations are) ranks the
candidates by log det per parameter, relative to the parameters' values. It
reports each parameter's predicted relative standard deviation (the Cramér–Rao
bound). A Stribeck peak is best seen at low speed: among these multisines the
D-optimal one is slow, and the joint dwells near its reversals.

The family searched is multisines (`TONES` log-spaced tones up to a top
frequency, `TOPS` of them from 0.2 to 5 Hz); what the family cannot do it does
not (a constant-velocity sweep, a Fourier series per joint).
"""

import itertools
from dataclasses import dataclass, replace

import numpy as np

from drakeloop.diagrams.joint.joint_loop import MultisineReference
from drakeloop.diagrams.joint.joint_station import EffectConfig, JointStation, RobotUrdf
from drakeloop.diagrams.joint.synthetic_log import SimulateLog
from drakeloop.effects import CheckEffectValues
from drakeloop.errors import InputError
from drakeloop.optimisation.gap.inverse import InverseDynamicsModel, Motion
from drakeloop.systems.robot_dynamics import PinocchioRobot

TONES = 4  # per candidate multisine
TOPS = np.geomspace(0.2, 5.0, 8)  # Hz, the candidates' top tones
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
    # Separation (two hypotheses or more): the closest pair's effort difference,
    # in noise floors. D-optimality (one): log det of the relative Fisher
    # information, per parameter.
    score: float
    limited_by: str  # what capped the amplitude
    # D-optimality: "effect@target.parameter" → predicted std / |value| (the
    # std itself for a parameter whose value is 0).
    relative_std: dict | None = None


@dataclass(frozen=True)
class Design:
    hypotheses: tuple
    candidates: tuple  # Candidate, best first
    offset: tuple
    noise_floor: dict  # joint → effort noise floor (N·m or N)
    # The known masses the experiment fixes to the robot (EffectConfig of
    # payload_mass), where no motion alone separates the hypotheses.
    added: tuple = ()

    @property
    def criterion(self) -> str:
        return "separation" if len(self.hypotheses) > 1 else "d_optimality"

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
    the first ambiguous round's chosen effect and its alternatives. One name the
    report named gives one hypothesis, the report's whole named structure (a
    design for its parameters).

    Raises:
        InputError: a name the report never tried, no ambiguity and no names, a
            report without the fields a gap report has.
    """
    for key in ("effects", "candidates", "ambiguous"):
        if key not in report:
            raise InputError(f"report: no '{key}' field; is it a gap_report.json "
                             "of this version?")
    named = report["effects"]
    if len(names) == 1 and names[0] in {e["name"] for e in named}:
        effects = []
        for e in named:
            values = {k: v["value"] for k, v in e["parameters"].items()}
            CheckEffectValues(e["name"], values, e["target"])
            effects.append(EffectConfig(e["name"], e["target"], values))
        return (Hypothesis(" + ".join(f"{e.name}@{e.target}" for e in effects),
                           tuple(effects)),)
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
        CheckEffectValues(option["name"], option["parameters"], option["target"])
        effect = EffectConfig(option["name"], option["target"],
                              dict(option["parameters"]))
        out.append(Hypothesis(f"{option['name']}@{option['target']}",
                              common + (effect,)))
    if len(out) < 2 and len(names) != 1:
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


def Twins(hypotheses) -> list[tuple[str, str]]:
    """Pairs of hypotheses (labels) that differ only by effects no motion tells
    apart (`Effect.indistinguishable_from`: a drive gain and a mass-model scale)."""
    from drakeloop.effects import EffectClass
    out = []
    for a, b in itertools.combinations(hypotheses, 2):
        differ = {e.name for e in a.effects} ^ {e.name for e in b.effects}
        if differ and all(set(EffectClass(n).indistinguishable_from) & differ
                          for n in differ):
            out.append((a.label, b.label))
    return out


def _KnownMass(scenario: JointStation, twins) -> tuple:
    """The payload the experiment must fix to the robot (`design_mass`), where
    some hypotheses are `twins` (`Twins`); none otherwise.

    Raises:
        InputError: twins, and no known mass in the scenario.
    """
    if not twins:
        return ()
    mass = scenario.design_mass
    if not mass.mass > 0:
        names = " and ".join(sorted({h.split("@")[0] for pair in twins for h in pair}))
        raise InputError(
            f"design_mass: {names} predict the same efforts for every motion of the "
            "robot, so no excitation tells them apart; a known mass fixed to it does "
            "(the one scales it, the other does not): give one in the scenario, e.g. "
            "--set 'design_mass={body: tool, mass: 1.0}' (kg)")
    return (EffectConfig("payload_mass", mass.body, {"mass": float(mass.mass)}),)


def _Efforts(scenario, hypothesis):
    table, columns = SimulateLog(scenario, list(hypothesis.effects), plant_substeps=1)
    names = {spec.signal: name for name, spec in columns.items()}
    return table, names


def _Separation(designed, hypotheses, joints, noise_floor):
    """The closest pair of hypotheses' commanded-effort difference under
    `designed`, RMS over the run, in noise floors (the largest over joints)."""
    runs = [_Efforts(designed, h) for h in hypotheses]
    separation = np.inf
    for (ta, na), (tb, nb) in itertools.combinations(runs, 2):
        pair = 0.0
        for joint in joints:
            signal = f"{joint}/effort"
            if signal not in na:
                continue
            difference = ta[na[signal]].to_numpy() - tb[nb[signal]].to_numpy()
            floor = max(float(noise_floor.get(joint, 0.0)), 1e-6)
            pair = max(pair, float(np.sqrt(np.mean(difference ** 2))) / floor)
        separation = min(separation, pair)
    return float(separation), None


def _Precision(designed, hypothesis, joints, noise_floor):
    """(log det of the relative Fisher information per parameter, predicted
    relative std per parameter) of `hypothesis` under `designed`, from the gap
    workflow's inverse problem on a noise-free simulated log."""
    import tempfile
    from pathlib import Path

    from drakeloop.effects import MakeEffect
    from drakeloop.logs import ReadLog, WriteLog
    from drakeloop.optimisation.gap.fit import PredictionResidual
    from drakeloop.optimisation.gap.workflow import BuildInverseProblem, GapSettings

    table, columns = SimulateLog(designed, list(hypothesis.effects), velocity=True)
    with tempfile.TemporaryDirectory() as folder:
        log = ReadLog(WriteLog(table, Path(folder) / "candidate.parquet", columns))
        problem, rows, _ = BuildInverseProblem(designed, log, GapSettings(),
                                               split=False)
    effects = [MakeEffect(e.name, e.target) for e in hypothesis.effects]
    values = [dict(e.parameters) for e in hypothesis.effects]
    floor = np.array([max(float(noise_floor.get(joints[j], 0.0)), 1e-6)
                      for j in problem.compared]) / problem.spread[problem.compared]
    spacing = float(np.median(np.diff(problem.t[rows])))
    correlated = max(1.0, 1.0 / (2.0 * problem.cutoff * spacing))
    labels, jacobian = [], []
    for i, (effect, v) in enumerate(zip(effects, values)):
        for name in [p.name for p in effect.parameters]:
            scale = abs(v[name]) or 1.0
            step = 1e-3 * scale
            r = []
            for sign in (1.0, -1.0):
                trial = [dict(x) for x in values]
                trial[i][name] = v[name] + sign * step
                r.append(PredictionResidual(problem, effects, trial, rows)[0] / floor)
            jacobian.append(((r[0] - r[1]) / (2 * step) * scale).ravel())
            labels.append(f"{effect.name}@{effect.target}.{name}")
    J = np.stack(jacobian, axis=1)
    information = J.T @ J / correlated
    sign, logdet = np.linalg.slogdet(information)
    score = float(logdet) / len(labels) if sign > 0 else -np.inf
    std = np.sqrt(np.maximum(np.diag(np.linalg.pinv(information)), 0.0))
    return score, {k: float(x) for k, x in zip(labels, std)}


def DesignExcitation(scenario: JointStation, hypotheses, *, noise_floor: dict,
                     top_frequencies=None, duration=6.0, progress=None) -> Design:
    """Searches the multisines whose top tone is each of `top_frequencies` (Hz;
    default `TOPS`) for the one that separates `hypotheses` most or, given one
    hypothesis, that determines its parameters best (D-optimal).

    Args:
        noise_floor: joint → effort noise floor of the log (N·m or N); a floor
            of zero (a noise-free log) counts as 1e-6.
        duration: s simulated per hypothesis and candidate.
    """
    if not hypotheses:
        raise InputError("a design needs a hypothesis")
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
    tops = TOPS if top_frequencies is None else np.asarray(top_frequencies, float)
    twins = Twins(hypotheses)
    added = _KnownMass(scenario, twins)
    if added and added[0].target not in model.Bodies():
        raise InputError(f"design_mass.body '{added[0].target}': not a link of the robot; "
                         f"its links: {model.Bodies()}")
    trial = replace(scenario, duration=float(min(duration, scenario.duration)),
                    effects=[*scenario.effects, *added])
    Score = _Separation if len(hypotheses) > 1 else \
        lambda d, h, j, f: _Precision(d, h[0], j, f)
    candidates = []
    twins_only = bool(twins) and len(twins) == len(hypotheses) * (len(hypotheses) - 1) // 2
    for i, top in enumerate([] if twins_only else tops):
        frequencies = tuple(float(f) for f in np.round(
            np.geomspace(top / 6.0, top, TONES), 4))
        amplitude, limited = _Scaled(trial, robot, model, frequencies)
        designed = replace(trial, reference=replace(
            trial.reference, amplitude=[float(a) for a in amplitude],
            frequencies=list(frequencies)))
        score, std = Score(designed, hypotheses, robot.joints, noise_floor)
        candidates.append(Candidate(frequencies, tuple(float(a) for a in amplitude),
                                    score, limited, std))
        if progress is not None:
            progress(i + 1, len(tops))
    if twins_only:
        # Twins only: the mass tells them apart under any motion, so the motion
        # the scenario already has is kept (the multisines' scaled to the
        # limits ran the MuJoCo arm, whose MJCF gives no speed limits, to its
        # ±3 rad, where other effects took the cut).
        own = trial.reference
        score, std = Score(trial, hypotheses, robot.joints, noise_floor)
        candidates = [Candidate(tuple(float(f) for f in own.frequencies),
                                tuple(float(a) for a in own.amplitude), score,
                                "the scenario's own reference (the known mass separates "
                                "them)", std)]
        if progress is not None:
            progress(1, 1)
    candidates.sort(key=lambda c: -c.score)
    return Design(tuple(hypotheses), tuple(candidates),
                  tuple(float(o) for o in scenario.reference.offset),
                  {j: float(noise_floor.get(j, 0.0)) for j in robot.joints}, added)


def Summary(design: Design) -> str:
    """One line: what the best candidate achieves."""
    best = design.best
    if design.criterion == "separation":
        added = "".join(f" with {e.parameters['mass']:g} kg fixed to {e.target}"
                        for e in design.added)
        return (f"separates {' | '.join(h.label for h in design.hypotheses)} by "
                f"{best.score:.3g} noise floors{added}")
    worst = max(best.relative_std, key=best.relative_std.get)
    return (f"determines {design.hypotheses[0].label} with a predicted relative "
            f"std of {best.relative_std[worst]:.2g} at most ({worst})")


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
    header = f"# drakeloop gap design: {Summary(design)} (amplitude limited by " \
        f"{best.limited_by})\n"
    fields = dict(reference=design.Reference())
    if design.added:
        # The scenario's effects and the known mass: the model of the new log.
        header += "".join(
            f"# fix {e.parameters['mass']:g} kg to {e.target} while this is recorded; "
            "the effects below are the model it is compared with\n" for e in design.added)
        fields["effects"] = [dict(name=e.name, target=e.target, parameters=dict(
            e.parameters)) for e in (*scenario.effects, *design.added)]
    excitation = out / "excitation.yaml"
    excitation.write_text(header + yaml.safe_dump(fields, sort_keys=False))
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
        criterion=design.criterion,
        candidates=[dict(frequencies=list(c.frequencies), amplitude=list(c.amplitude),
                         limited_by=c.limited_by, **{design.criterion: c.score},
                         **({} if c.relative_std is None
                            else dict(relative_std=c.relative_std)))
                    for c in design.candidates]), indent=1))
    return [excitation, csv, record]
