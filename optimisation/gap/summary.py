"""A gap report's summary as text, the same for joint and diff-drive results
(what `drakeloop gap` prints; the HTML report shows the same numbers)."""


def FormatSummary(report: dict) -> str:
    """The effects named with their values and units, and the relative error
    before → after on the fitted and the held-out data."""
    lines = [f"result: {report['result']}"]
    for effect in report["effects"]:
        values = ", ".join(f"{k} = {v['value']:.4g} {v['unit']}"
                           for k, v in effect["parameters"].items())
        lines.append(f"  {effect['name']} on {effect['target']}: {values}")
    e = report["relative_error"]
    lines.append(f"relative error: {e['before']:.3f} -> {e['after']:.3f} (fitted), "
                 f"{e['heldout_before']:.3f} -> {e['heldout_after']:.3f} (held out)")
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
