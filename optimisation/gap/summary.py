"""What a gap report says of its result, the same for joint and diff-drive
problems: the effects named with their values (`EffectsReport`) and the summary
`drakeloop gap` prints (`FormatSummary`; the HTML report shows the same numbers)."""

import math

import numpy as np

from drakeloop.optimisation.gap import determinacy


def AtBounds(problem, effect, values) -> list[str]:
    """The effect's nonlinear parameters whose fitted value is at an end of its
    range (within 0.1 % of it, on the parameter's scale): the log did not
    determine them."""
    bounds = effect.Bounds(problem)
    out = []
    for p in effect.parameters:
        if p.linear:
            continue
        lo, hi = bounds[p.name]
        x = float(values[p.name])
        if p.log_scale and lo > 0:
            lo, hi, x = np.log(lo), np.log(hi), np.log(max(x, 1e-300))
        if min(x - lo, hi - x) <= 1e-3 * (hi - lo):
            out.append(p.name)
    return out


def EffectsReport(problem, effects, values, improvements, std=None,
                  undetermined=None) -> list[dict]:
    """One entry per effect: name, target, the signature that suggests it, each
    parameter's value and unit (and standard deviation where `std` gives one),
    the relative cut of the cross-validated error when it was added,
    `described` where the effect says in words what its values make
    (`Effect.Describe`: an arm's bodies, URDF → fitted), and `undetermined`:
    its nonlinear parameters left at an end of their range, and
    those `undetermined[i]` names (`determinacy.Undetermined`), with
    `undetermined_why` saying which ("range_end" or "flat_profile") for each."""
    out = []
    for i, (effect, value, gain) in enumerate(zip(effects, values, improvements)):
        why = dict.fromkeys(undetermined[i] if undetermined else (), "flat_profile")
        why |= dict.fromkeys(AtBounds(problem, effect, value), "range_end")
        units = effect.Units(problem)
        parameters = {p.name: dict(value=float(value[p.name]), unit=units[p.name])
                      for p in effect.parameters}
        if std is not None:
            for name, entry in parameters.items():
                entry["std"] = float(std[i].get(name, math.nan))
        entry = dict(name=effect.name, target=effect.target, parameters=parameters,
                     heldout_improvement=float(gain), signature=effect.signature,
                     undetermined=[p.name for p in effect.parameters if p.name in why],
                     undetermined_why={p.name: why[p.name] for p in effect.parameters
                                       if p.name in why})
        described = effect.Describe(problem, value)
        if described:
            entry["described"] = described
        out.append(entry)
    return out


def FormatSummary(report: dict) -> str:
    """The effects named with their values and units, and the relative error
    before → after on the fitted and the held-out data."""
    lines = [f"result: {report['result']}"]
    if report.get("known_effects"):
        lines.append("  beside the scenario's own effects, part of the model: " + "; ".join(
            f"{k['name']} on {k['target']} ({_Values(k)})" for k in report["known_effects"]))
    step = report.get("settings", {}).get("determinacy_step", determinacy.STEP)
    reasons = dict(range_end="at the end of its range", flat_profile=(
        f"moved {step:.0%} either way without a significant change in the held-out "
        "error"))
    for effect in report["effects"]:
        if effect.get("described"):  # many parameters: what they make, per part
            lines.append(f"  {effect['name']} on {effect['target']}:")
            lines.extend(f"    {part}: {text}"
                         for part, text in effect["described"].items())
        else:
            values = ", ".join(f"{k} = {v['value']:.4g} {v['unit']}"
                               for k, v in effect["parameters"].items())
            lines.append(f"  {effect['name']} on {effect['target']}: {values}")
        if effect.get("undetermined"):
            why = effect.get("undetermined_why", {})
            loose = ", ".join(f"{name} ({reasons[why.get(name, 'range_end')]})"
                              for name in effect["undetermined"])
            lines.append(
                f"    not determined by this log: {loose}; `drakeloop gap design "
                f"--effects {effect['name']}` designs an excitation that does")
    for entry in report.get("ambiguous", []):
        chosen = entry["chosen"]
        rivals = " or ".join(f"{a['name']} on {a['target']} ({_Values(a)}, "
                             f"held-out {a['cv_error']:.4f}, "
                             f"{_Compared(a['cv_error'], chosen['cv_error'])})"
                             for a in entry["alternatives"])
        lines.append(f"  ambiguous (round {entry['round']}): the folds cannot tell "
                     f"{chosen['name']} on {chosen['target']} (held-out "
                     f"{chosen['cv_error']:.4f}, named: fewer parameters or first in "
                     f"the library) from {rivals}; an experiment that excites where "
                     "they differ would tell them apart (drakeloop gap design)")
    e = report["relative_error"]
    lines.append(f"relative error: {e['before']:.3f} -> {e['after']:.3f} (fitted), "
                 f"{e['heldout_before']:.3f} -> {e['heldout_after']:.3f} (held out)")
    for log, conversions in (report.get("unit_conversions") or {}).items():
        lines.append(f"units converted on reading {log}: " + "; ".join(
            f"{column} {how}" for column, how in conversions.items()))
    if report.get("noise_floor"):
        floors = ", ".join(f"{joint} {value:.3g} ({report['effort_timing'][joint]})"
                           for joint, value in report["noise_floor"].items())
        lines.append(f"effort noise floor (and timing): {floors}")
    if report.get("timing_offset_samples"):
        lines.append(f"the commanded efforts fit best {report['timing_offset_samples']:+.2f} "
                     "samples from that timing (reported, not applied)")
    if report.get("stopped"):
        lines.append(f"stopped: {report['stopped']}")
    if report.get("unexplained"):
        lines.append(f"what is left: {report['unexplained']['statement']}")
    for other in report.get("heldout_logs", []):
        lines.append(f"  held-out log {other['log']} ({other['mode']}): "
                     f"{other['before']:.3f} -> {other['after']:.3f}")
    if "final_pose_error" in report:
        f = report["final_pose_error"]["heldout"]
        lines.append(
            f"held-out runs ({f['before']['runs']}): final position error "
            f"{f['before']['position']:.3f} -> {f['after']['position']:.3f} m, "
            f"yaw {f['before']['yaw']:.4f} -> {f['after']['yaw']:.4f} rad")
    return "\n".join(lines)


def _Compared(rival: float, chosen: float) -> str:
    """`rival`'s held-out error against the chosen one's, in words."""
    if rival < chosen:
        return f"{(chosen - rival) / chosen:.0%} lower"
    if rival > chosen:
        return f"{(rival - chosen) / chosen:.0%} higher"
    return "the same"


def _Values(entry) -> str:
    return ", ".join(f"{k} = {v:.4g}" for k, v in entry["parameters"].items())
