"""How often the gap workflow names the effect hidden in a log it has never seen.

Cases come from `tests/independent_stands.py`, a generator that shares no code
with the effect library: per effect, N cases with random parameters over the
ranges stated there, on the stands the effect applies to, at the noise levels
asked; plus N clean logs per stand and noise level. For each case the workflow
(inverse mode, default settings) names its first effect; the benchmark prints

- the confusion matrix, true effect × named effect ("none" and "ambiguous" as
  columns), and top-1 naming over all effects; a log the report calls
  ambiguous is followed up as the report says: `gap design` makes the
  excitation that separates the hypotheses, a new log is recorded under it
  (same generator, stand, noise and seed) and what its report names counts
  (an ambiguity the design does not resolve stays a miss);
- the parameter errors of the correctly named cases (the share within 10 %);
  where the report says a parameter is undetermined by the log (at the end of
  its range) and points to `gap design`, the benchmark follows it the same
  way, with the D-optimal excitation for the named effect's parameters (both
  the first and the designed errors are kept);
- the false-effect rate on clean logs per noise level;
- the held-out error ratio (before / after) where an effect was hidden,

With `--combined N`, N logs of the two-link arm with two to four effects at
once on different joints, as a real arm has (each joint's friction, Coulomb or
viscous, and a payload, a delay or a rotor the URDF lacks), and, one log in
four, a tight spot in a gear (1 N·m more dry friction over 0.1 rad of one
joint's travel), which the library has no form for: per effect class the share
of its occurrences named (right target), the false effects named (in how many
logs), the parameters within 10 %, and whether `unexplained` was reported on
the logs that hold the tight spot (and not on the others); written to
combined.json.

With `--generator mujoco` the logs come from the second independent generator,
`benchmarks/mujoco_arm.py` (MuJoCo, a three-joint arm the tests do not use, the
model read from its MJCF): its single effects (joint damping, frictionloss,
armature, the motors' gear, a payload) and clean logs, or with `--combined N`
every joint's friction at once with a payload or a rotor, and one log in four a
spring on the base joint, which the library has no form for.

and writes them to `--out` (confusion.json, confusion.png). Cases run on
`--workers` processes. Wall time: about 6 s per case on one core of the
development machine (2 cores), plus 15–90 s for a case that needs a design.

    .venv/bin/python benchmarks/gap_confusion.py --cases 4 --out out/confusion
"""

import argparse
import json
import math
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import independent_stands as stands  # noqa: E402

NONE, AMBIGUOUS = "none", "ambiguous"


def _Cases(count, noises, seed):
    rng = np.random.default_rng(seed)
    cases = []
    for name in stands.DRAWS:
        for i in range(count):
            options = stands.STANDS_FOR.get(name) or [
                s for s, v in stands.STANDS.items()
                if not (name in stands.REVOLUTE_ONLY and v.kind != "revolute")]
            stand = options[i % len(options)]
            noise = noises[i % len(noises)]
            cases.append(dict(effect=name, stand=stand, noise=noise,
                              hidden=stands.DrawCase(name, stand, rng),
                              seed=int(rng.integers(1 << 30))))
    for stand in stands.STANDS:
        for noise in noises:
            for _ in range(count):
                cases.append(dict(effect=NONE, stand=stand, noise=noise, hidden=None,
                                  seed=int(rng.integers(1 << 30))))
    return cases


# What a combined log may hold beside each joint's friction, and the effect the
# library has no form for: a tight spot, dry friction over part of the travel.
EXTRAS = ("payload_mass", "actuator_delay", "rotor_inertia")
INEXPRESSIBLE = dict(force=1.0, width=0.05)


def _CombinedCases(count, noises, seed):
    rng = np.random.default_rng(seed + 1)
    cases = []
    for i in range(count):
        hidden = [stands.Hidden(name, j, stands.DRAWS[name](rng, 1.0)) for j, name in
                  enumerate(rng.choice(["coulomb_friction", "viscous_friction"], 2))]
        for name in rng.choice(EXTRAS, int(rng.integers(0, 3)), replace=False):
            joint = "tool" if name == "payload_mass" else int(rng.integers(2))
            hidden.append(stands.Hidden(name, joint, stands.DRAWS[name](rng, 1.0)))
        outside = i % 4 == 3
        if outside:
            joint = int(rng.integers(2))
            centre = stands.STANDS["two_link"].offset[joint]  # where the joint dwells
            hidden.append(stands.Hidden("tight_spot", joint,
                                        INEXPRESSIBLE | dict(centre=centre)))
        cases.append(dict(stand="two_link", noise=noises[i % len(noises)],
                          hidden=hidden, outside=outside,
                          seed=int(rng.integers(1 << 30))))
    return cases


def _MujocoCases(count, noises, seed):
    import mujoco_arm
    rng = np.random.default_rng(seed + 2)
    cases = []
    for name, draw in mujoco_arm.DRAWS.items():
        for i in range(count):
            joint = "tool" if name in mujoco_arm.ON_TOOL else i % len(mujoco_arm.JOINTS)
            cases.append(dict(generator="mujoco", effect=name, stand="mujoco_arm",
                              noise=noises[i % len(noises)],
                              hidden=mujoco_arm.Hidden(name, joint, draw(rng)),
                              seed=int(rng.integers(1 << 30))))
    for noise in noises:
        for _ in range(count):
            cases.append(dict(generator="mujoco", effect=NONE, stand="mujoco_arm",
                              noise=noise, hidden=None, seed=int(rng.integers(1 << 30))))
    return cases


# MuJoCo's form of an effect the library cannot express: a spring on the base.
SPRING = dict(stiffness=4.0)  # N·m/rad


def _MujocoCombinedCases(count, noises, seed):
    import mujoco_arm
    rng = np.random.default_rng(seed + 3)
    cases = []
    for i in range(count):
        hidden = [mujoco_arm.Hidden(name, j, mujoco_arm.DRAWS[name](rng)) for j, name in
                  enumerate(rng.choice(["coulomb_friction", "viscous_friction"], 3))]
        for name in rng.choice(["payload_mass", "rotor_inertia"], int(rng.integers(0, 3)),
                               replace=False):
            joint = "tool" if name == "payload_mass" else int(rng.integers(3))
            hidden.append(mujoco_arm.Hidden(name, joint, mujoco_arm.DRAWS[name](rng)))
        outside = i % 4 == 3
        if outside:
            hidden.append(mujoco_arm.Hidden("spring", 0, dict(SPRING)))
        cases.append(dict(generator="mujoco", stand="mujoco_arm",
                          noise=noises[i % len(noises)], hidden=hidden, outside=outside,
                          seed=int(rng.integers(1 << 30))))
    return cases


def _Write(case, folder, hidden, **kwargs):
    """(scenario, log) of `case`'s generator with `hidden`."""
    if case.get("generator") == "mujoco":
        import mujoco_arm
        return mujoco_arm.WriteArm(folder, hidden, noise=case["noise"], seed=case["seed"],
                                   **kwargs)
    return stands.WriteStand(folder, case["stand"], hidden, noise=case["noise"],
                             seed=case["seed"], **kwargs)


OUTSIDE = ("tight_spot", "spring")  # the effects outside the library, per generator


def _Target(case, h):
    if case.get("generator") == "mujoco":
        import mujoco_arm
        return mujoco_arm.TruthTarget(h)
    joints = stands.STANDS[case["stand"]].joints
    return "tool" if h.name == "payload_mass" else joints[h.joint]


def _RunCombined(case):
    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.workflow import RunGap

    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        scenario_path, log_path = _Write(case, folder, case["hidden"])
        report = RunGap(LoadSetup(scenario_path), ReadLog(log_path)).report
    truth = {}
    for h in case["hidden"]:
        if h.name in OUTSIDE:
            continue
        truth[(h.name, _Target(case, h))] = dict(h.parameters)
    found = {(e["name"], e["target"]): e for e in report["effects"]}
    named = {f"{k[0]}@{k[1]}": k in found for k in truth}
    errors = {f"{k[0]}@{k[1]}": max(_Errors(found[k], v).values())
              for k, v in truth.items() if k in found}
    return dict(noise=case["noise"], outside=case["outside"],
                truth=[f"{n}@{t}" for n, t in truth], named=named,
                parameter_errors=errors,
                false=[f"{n}@{t}" for n, t in found if (n, t) not in truth],
                unexplained=report["unexplained"]["missing"],
                statement=report["unexplained"]["statement"],
                relative_error=report["relative_error"],
                seconds=time.perf_counter() - started)


def SummariseCombined(results):
    by_class = {}
    for r in results:
        for key, hit in r["named"].items():
            name = key.split("@")[0]
            c = by_class.setdefault(name, dict(occurrences=0, named=0, within_10=0))
            c["occurrences"] += 1
            c["named"] += hit
            c["within_10"] += r["parameter_errors"].get(key, math.inf) <= 0.10
    outside = [r for r in results if r["outside"]]
    inside = [r for r in results if not r["outside"]]
    return dict(
        logs=len(results),
        by_class={k: v | dict(named_share=v["named"] / v["occurrences"],
                              within_10_share=v["within_10"] / max(v["named"], 1))
                  for k, v in by_class.items()},
        all_named_share=sum(all(r["named"].values()) for r in results) / max(len(results), 1),
        logs_with_a_false_effect=sum(bool(r["false"]) for r in results) / max(len(results), 1),
        unexplained_where_outside=sum(r["unexplained"] for r in outside) / max(len(outside), 1),
        unexplained_where_inside=sum(r["unexplained"] for r in inside) / max(len(inside), 1))


def _TruthTarget(case):
    h = case["hidden"]
    if h.name == "sensor_bias":
        return f"{stands.STANDS[case['stand']].joints[h.joint]}/position"
    return _Target(case, h)


def _Truth(case, peak=None):
    """The parameters as the library names them (saturation: an absolute limit)."""
    h = case["hidden"]
    return dict(h.parameters)


def _Named(report):
    """(what the report names first: an effect, NONE or AMBIGUOUS; its target)."""
    effects = report["effects"]
    if report.get("ambiguous"):
        return AMBIGUOUS, effects[0]["target"] if effects else None
    if effects:
        return effects[0]["name"], effects[0]["target"]
    return NONE, None


def _RunCase(case):
    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.design import HypothesesFromReport
    from drakeloop.optimisation.gap.workflow import RunGap

    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        hidden = [case["hidden"]] if case["hidden"] else []
        scenario_path, log_path = _Write(case, folder, hidden)
        scenario = LoadSetup(scenario_path)
        log = ReadLog(log_path)
        peak = None
        if case["hidden"] is not None and case["hidden"].name == "effort_saturation":
            clean = stands.Simulate(case["stand"], [], noise="none", seed=case["seed"],
                                    velocity=False)[0]
            peak = float(np.max(np.abs(clean[f"effort{case['hidden'].joint}"])))
        report = RunGap(scenario, log).report
        first, _ = _Named(report)
        if first == AMBIGUOUS:
            # The design simulates the scenario, whose URDF is in `folder`.
            report = _Recorded(case, scenario, report, HypothesesFromReport(report))
        named, target = _Named(report)
        effects = report["effects"]
        out = dict(effect=case["effect"], stand=case["stand"], noise=case["noise"],
                   first_named=first, named=named, named_target=target,
                   effects=[e["name"] for e in effects],
                   relative_error=report["relative_error"])
        if case["hidden"] is not None:
            truth = _Truth(case)
            if case["hidden"].name == "effort_saturation":
                truth = dict(limit=truth["limit"] * peak)
            out["truth"] = truth
            out["true_target"] = _TruthTarget(case)
            if named == case["effect"] and target == out["true_target"]:
                out["parameter_errors"] = _Errors(effects[0], truth)
                if effects[0]["undetermined"]:
                    out["undetermined"] = effects[0]["undetermined"]
                    out["first_parameter_errors"] = out["parameter_errors"]
                    again = _Recorded(case, scenario, report,
                                      HypothesesFromReport(report, [named]))
                    found = [e for e in again["effects"] if e["name"] == named]
                    out["parameter_errors"] = _Errors(found[0], truth) if found \
                        else dict.fromkeys(truth, math.inf)
    out["seconds"] = time.perf_counter() - started
    return out


def _Errors(effect, truth):
    found = effect["parameters"]
    return {k: abs(found[k]["value"] - v) / max(abs(v), 1e-12) for k, v in truth.items()}


KNOWN_MASS = 1.0  # kg fixed to the tool where the hypotheses are twins


def _Recorded(case, scenario, report, hypotheses):
    """The gap report of a log recorded under the excitation `gap design`
    makes for `hypotheses` (two or more: one that separates them; one: D-optimal
    for its parameters), from the same generator, stand, noise and seed. Twins
    (a drive gain and a mass-model scale) are separated by a known mass at the
    tool: the log is recorded with it, and compared with it as a known effect."""
    from dataclasses import replace

    from drakeloop.diagrams.joint.joint_station import DesignMass
    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.design import DesignExcitation, Twins
    from drakeloop.optimisation.gap.workflow import RunGap

    twins = bool(Twins(hypotheses))
    if twins:
        scenario = replace(scenario, design_mass=DesignMass("tool", KNOWN_MASS))
    design = DesignExcitation(
        scenario, hypotheses, noise_floor=report["noise_floor"],
        duration=6.0 if len(hypotheses) > 1 else scenario.duration)
    reference = design.Reference()
    hidden = [case["hidden"]] if case["hidden"] else []
    Hidden = type(case["hidden"]) if case["hidden"] else stands.Hidden
    if twins:
        hidden.append(Hidden("payload_mass", "tool", dict(mass=KNOWN_MASS)))
    with tempfile.TemporaryDirectory() as folder:
        scenario_path, log_path = _Write(
            case, folder, hidden,
            frequencies=reference["frequencies"], amplitude=reference["amplitude"])
        setup = LoadSetup(scenario_path)
        if twins:
            setup = replace(setup, effects=[*setup.effects, *design.added])
        return RunGap(setup, ReadLog(log_path)).report


def Summarise(results, names):
    columns = [*names, NONE, AMBIGUOUS]
    rows = [*names, NONE]
    matrix = np.zeros((len(rows), len(columns)), int)
    for r in results:
        named = r["named"] if r["named"] in columns else r["named"]
        if named not in columns:
            columns.append(named)
            matrix = np.pad(matrix, ((0, 0), (0, 1)))
        right_target = r["effect"] == NONE or r.get("named_target") == r.get("true_target")
        col = columns.index(named) if (right_target or named in (NONE, AMBIGUOUS)) \
            else columns.index(named)
        matrix[rows.index(r["effect"]), col] += 1
    hidden = [r for r in results if r["effect"] != NONE]
    correct = [r for r in hidden if r["named"] == r["effect"]
               and r["named_target"] == r["true_target"]]
    ambiguous_first = [r for r in results if r["first_named"] == AMBIGUOUS]
    errors = [max(r["parameter_errors"].values()) for r in correct
              if "parameter_errors" in r]
    within = sum(e <= 0.10 for e in errors)
    first = [max(r.get("first_parameter_errors", r["parameter_errors"]).values())
             for r in correct if "parameter_errors" in r]
    clean = {}
    for r in results:
        if r["effect"] == NONE:
            c = clean.setdefault(r["noise"], [0, 0])
            c[0] += r["named"] != NONE
            c[1] += 1
    ratios = [r["relative_error"]["heldout_before"]
              / max(r["relative_error"]["heldout_after"], 1e-12) for r in correct]
    return dict(
        columns=columns, rows=rows, matrix=matrix.tolist(),
        top1=len(correct) / max(len(hidden), 1), cases=len(hidden),
        ambiguous_first=len(ambiguous_first),
        resolved_by_design=sum(r["named"] not in (AMBIGUOUS, NONE)
                               for r in ambiguous_first),
        parameters_within_10_percent=within / max(len(correct), 1),
        parameters_within_10_percent_first=sum(e <= 0.10 for e in first)
        / max(len(correct), 1),
        designed=sum("undetermined" in r for r in correct),
        parameter_error_quantiles=(np.quantile(errors, [0.5, 0.9, 1.0]).tolist()
                                   if errors else []),
        false_effect_rate={k: v[0] / v[1] for k, v in clean.items()},
        heldout_ratio_median=float(np.median(ratios)) if ratios else math.nan,
        heldout_ratio_min=float(np.min(ratios)) if ratios else math.nan)


def Plot(summary, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = np.array(summary["matrix"], float)
    share = m / np.maximum(m.sum(axis=1, keepdims=True), 1)
    fig, ax = plt.subplots(figsize=(1.0 + 0.55 * len(summary["columns"]),
                                    1.0 + 0.45 * len(summary["rows"])))
    ax.imshow(share, cmap="Blues", vmin=0, vmax=1)
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            if m[i, j]:
                ax.text(j, i, int(m[i, j]), ha="center", va="center",
                        color="white" if share[i, j] > 0.5 else "black", fontsize=8)
    ax.set_xticks(range(len(summary["columns"])), summary["columns"], rotation=60,
                  ha="right", fontsize=8)
    ax.set_yticks(range(len(summary["rows"])), summary["rows"], fontsize=8)
    ax.set_xlabel("named first")
    ax.set_ylabel("hidden")
    ax.set_title(f"top-1 {summary['top1']:.0%} of {summary['cases']} cases "
                 f"({summary['ambiguous_first']} ambiguous at first, "
                 f"{summary['resolved_by_design']} resolved by a designed log); "
                 f"parameters within 10 %: {summary['parameters_within_10_percent']:.0%}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=4, help="cases per effect")
    parser.add_argument("--noise", default="none,low,high",
                        help=f"noise levels, of {sorted(stands.NOISE)}")
    parser.add_argument("--effects", default="", help="only these effects (comma list)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--combined", type=int, default=0,
                        help="logs with several effects at once (then only those)")
    parser.add_argument("--generator", choices=("independent", "mujoco"),
                        default="independent",
                        help="tests/independent_stands.py, or benchmarks/mujoco_arm.py")
    parser.add_argument("--out", type=Path, default=Path("out/gap_confusion"))
    args = parser.parse_args()
    noises = args.noise.split(",")
    if args.combined:
        return _MainCombined(args, noises)
    if args.generator == "mujoco":
        import mujoco_arm
        cases, names = _MujocoCases(args.cases, noises, args.seed), list(mujoco_arm.DRAWS)
    else:
        cases, names = _Cases(args.cases, noises, args.seed), list(stands.DRAWS)
    if args.effects:
        keep = set(args.effects.split(","))
        cases = [c for c in cases if c["effect"] in keep]
    args.out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    results = []
    with ProcessPoolExecutor(args.workers) as pool:
        for r in pool.map(_RunCase, cases):
            results.append(r)
            print(f"{r['effect']:>18} {r['stand']:>9} {r['noise']:>5} -> "
                  f"{r['named']:<18} {r.get('named_target') or ''} "
                  f"{r.get('parameter_errors', '')}", flush=True)
            (args.out / "cases.json").write_text(json.dumps(results, indent=1))
    summary = Summarise(results, names)
    summary["generator"] = args.generator
    summary["wall_seconds"] = time.perf_counter() - started
    (args.out / "confusion.json").write_text(json.dumps(summary, indent=1))
    Plot(summary, args.out / "confusion.png")
    print(f"top-1 naming: {summary['top1']:.1%} of {summary['cases']} hidden cases; "
          f"{summary['ambiguous_first']} logs ambiguous at first, "
          f"{summary['resolved_by_design']} of them resolved under the designed "
          "excitation")
    print(f"parameters within 10 %: {summary['parameters_within_10_percent']:.1%} "
          f"(error quantiles 50/90/100 %: {summary['parameter_error_quantiles']}); "
          f"{summary['designed']} cases refitted under their designed excitation, "
          f"{summary['parameters_within_10_percent_first']:.1%} within 10 % before")
    print(f"false-effect rate on clean logs: {summary['false_effect_rate']}")
    print(f"held-out error ratio where found: median {summary['heldout_ratio_median']:.2f},"
          f" min {summary['heldout_ratio_min']:.2f}")
    print(f"wall time {summary['wall_seconds']:.0f} s on {args.workers} workers; "
          f"written to {args.out}")


def _MainCombined(args, noises):
    args.out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    results = []
    with ProcessPoolExecutor(args.workers) as pool:
        make = _MujocoCombinedCases if args.generator == "mujoco" else _CombinedCases
        for r in pool.map(_RunCombined, make(args.combined, noises, args.seed)):
            results.append(r)
            print(f"{r['noise']:>5} {', '.join(r['truth'])}"
                  f"{' + one outside the library' if r['outside'] else ''} -> missed "
                  f"{[k for k, v in r['named'].items() if not v]}, false {r['false']}, "
                  f"unexplained {r['unexplained']}", flush=True)
            (args.out / "combined_cases.json").write_text(json.dumps(results, indent=1))
    summary = SummariseCombined(results)
    summary["generator"] = args.generator
    summary["wall_seconds"] = time.perf_counter() - started
    (args.out / "combined.json").write_text(json.dumps(summary, indent=1))
    for name, c in summary["by_class"].items():
        print(f"{name:>18}: named in {c['named']} of {c['occurrences']} "
              f"({c['named_share']:.0%}), parameters within 10 % in "
              f"{c['within_10_share']:.0%} of those")
    print(f"every effect of a log named in {summary['all_named_share']:.0%} of "
          f"{summary['logs']} logs; a false effect in {summary['logs_with_a_false_effect']:.0%};"
          f" unexplained reported on {summary['unexplained_where_outside']:.0%} of the logs "
          f"with an effect outside the library, {summary['unexplained_where_inside']:.0%} of "
          f"the others; wall time {summary['wall_seconds']:.0f} s on {args.workers} workers")


if __name__ == "__main__":
    main()
