"""What `drakeloop gap` writes for a diff-drive scenario: gap_report.json,
effects_overlay.yaml, fit.png (the held-out part, measured against the model
before and after), candidates.png and a self-contained report.html."""

import html
import json
from pathlib import Path

import matplotlib.pyplot as plt

from drakeloop.diagrams.effects_overlay import (
    EffectConfig,
    WriteEffectsOverlay,
)
from drakeloop.optimisation.gap.diff_drive import (
    IntegratePose,
    ModelDrive,
    ModelTwist,
)
from drakeloop.optimisation.gap.report import (
    CandidatePlot,
    EmbeddedImages,
    HtmlPage,
    HtmlTable,
    JsonReady,
    Png,
)


def _FitPlot(result):
    p, E, V = result.problem, result.effects, result.values
    if p.has_pose:  # the held-out runs' paths, with their fixes
        runs = [r for r, m in zip(p.runs, result.heldout.masks) if m.any()][:6]
        fig, ax = plt.subplots(figsize=(8, 7))
        for i, run in enumerate(runs):
            before = IntegratePose(run, *p.WheelTwist(run))
            after = IntegratePose(run, *ModelTwist(p, E, V, run))
            labels = ("model before", "model after", "measured fixes") if i == 0 \
                else (None, None, None)
            ax.plot(before[:, 0], before[:, 1], color="tab:red", lw=0.9,
                    label=labels[0])
            ax.plot(after[:, 0], after[:, 1], color="tab:blue", lw=0.9,
                    label=labels[1])
            ax.plot(run.pose[run.fixes, 0], run.pose[run.fixes, 1], "ko", ms=4,
                    label=labels[2])
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title("held-out runs: paths integrated from the first fix", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        return Png(fig)
    index = max(i for i, m in enumerate(result.heldout.masks) if m.any())
    run, mask = p.runs[index], result.heldout.masks[index]
    panels = []
    if p.has_twist:
        before, after = p.WheelTwist(run), ModelTwist(p, E, V, run)
        panels += [("v (m/s)", run.twist[:, 0], before[0], after[0]),
                   ("ω (rad/s)", run.twist[:, 1], before[1], after[1])]
    if p.has_drive:
        panels.append(("drive force (N)", run.drive, ModelDrive(p, [], [], run),
                       ModelDrive(p, E, V, run)))
    fig, axes = plt.subplots(len(panels), 1, figsize=(11, 2.6 * len(panels) + 0.6),
                             squeeze=False, sharex=True)
    t = run.t[mask]
    for ax, (label, measured, before, after) in zip(axes[:, 0], panels):
        ax.plot(t, measured[mask], color="k", lw=1.0, label="measured")
        ax.plot(t, before[mask], color="tab:red", lw=0.8, label="model before")
        ax.plot(t, after[mask], color="tab:blue", lw=0.8, label="model after")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, loc="upper right")
    axes[0, 0].set_title("held-out tail of the last log", fontsize=10)
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    return Png(fig)


def WriteDiffDriveOutputs(result, out: Path, *, command="") -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = JsonReady(result.report)
    paths = [out / "gap_report.json", out / "effects_overlay.yaml", out / "fit.png",
             out / "candidates.png", out / "report.html"]
    paths[0].write_text(json.dumps(report, indent=2))
    WriteEffectsOverlay(
        [EffectConfig(e.name, e.target, {k: float(x) for k, x in v.items()})
         for e, v in zip(result.effects, result.values)], paths[1],
        comment=f"Effects found by drakeloop gap (diff-drive). {report['result']}.")
    images = [_FitPlot(result), CandidatePlot(report)]
    for path, image in zip(paths[2:4], images):
        path.write_bytes(image)
    e = report["relative_error"]
    effects = [dict(name=x["name"], target=x["target"], parameters=", ".join(
        f"{k} = {v['value']:.4g} {v['unit']}" for k, v in x["parameters"].items()))
        for x in report["effects"]]
    pose = ""
    if "final_pose_error" in report:
        f = report["final_pose_error"]
        rows = [dict(part=part, runs=f[part]["before"]["runs"],
                     position_before=f[part]["before"]["position"],
                     position_after=f[part]["after"]["position"],
                     yaw_before=f[part]["before"]["yaw"],
                     yaw_after=f[part]["after"]["yaw"])
                for part in ("fitted", "heldout")]
        pose = "<h2>Final-pose error (m, rad), mean over runs</h2>" + HtmlTable(
            rows, ["part", "runs", "position_before", "position_after", "yaw_before",
                   "yaw_after"])
    repaired = "".join(
        f"<li>{html.escape(r['log'])}: t = "
        f"{', '.join(f'{t:.2f}' for t in r['times'])} s</li>"
        for r in report["repaired_spikes"])
    embedded = EmbeddedImages(images)
    page = HtmlPage(f"""
<h1>Gap report: differential drive ({html.escape(report['scenario'])})</h1>
<p>{html.escape(command)}</p>
<p>{len(report['logs'])} run(s); compared through: {', '.join(report['channels'])}.</p>
<p class="big">Result: <b>{html.escape(report['result'])}</b></p>
<pre>{html.escape(result.Format())}</pre>
<p>Relative error (each channel scaled by its spread): fitted {e['before']:.4f} →
{e['after']:.4f}; held out {e['heldout_before']:.4f} → {e['heldout_after']:.4f}.</p>
<h2>Effects</h2>{HtmlTable(effects, ['name', 'target', 'parameters'])}
{pose}
<h2>Speed spikes merged (mis-stamped encoder readings)</h2><ul>{repaired or '<li>none</li>'}</ul>
<h2>Plots</h2>{embedded}
<h2>Every candidate tried</h2>
{HtmlTable(report['candidates'], ['round', 'name', 'target', 'score', 'improvement'])}
""")
    paths[4].write_text(page)
    return paths
