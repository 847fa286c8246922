"""What `drakeloop gap` writes: gap_report.json, effects_overlay.yaml, plots and
report.html (self-contained: the plots are embedded)."""

import base64
import html
import io
import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from drakeloop.diagrams.effects_overlay import WriteEffectsOverlay
from drakeloop.optimisation.gap import fit as gapfit

VARIABLES = dict(velocity="v", position="q", acceleration="a")


def _Series(problem, effects, values, rows):
    """Measured and model effort (physical units), (R, m) each."""
    residual, measured = gapfit.PredictionResidual(problem, effects, values, rows)
    scale = problem.spread[problem.compared]
    return measured * scale, (measured - residual) * scale


def Png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buffer.getvalue()


def _OverlayPlot(result):
    p, rows = result.problem, np.concatenate([result.fit_rows, result.heldout_rows])
    s = result.structure
    if result.replay is not None:
        r = result.replay
        names = r["signals"]
        t, measured, before, after = r["t"], r["measured"], r["before"], r["after"]
        title = f"closed-loop replay ({r['kind']} loop)"
    else:
        names = [f"{p.joints[j]}/effort" for j in p.compared]
        t = p.t[rows]
        measured, before = _Series(p, [], [], rows)
        _, after = _Series(p, s.effects, s.values, rows)
        title = "inverse model of the measured motion"
    shown = list(range(len(names)))[:4]
    fig, axes = plt.subplots(len(shown), 1, figsize=(11, 2.6 * len(shown) + 0.6),
                             squeeze=False, sharex=True)
    split = p.t[result.heldout_rows[0]] - p.t[p.segments[-1][0]] \
        if result.replay is not None else p.t[result.heldout_rows[0]]
    for ax, i in zip(axes[:, 0], shown):
        ax.plot(t, measured[:, i], color="k", lw=1.0, label="measured")
        ax.plot(t, before[:, i], color="tab:red", lw=0.8, alpha=0.8,
                label="model before")
        ax.plot(t, after[:, i], color="tab:blue", lw=0.8, alpha=0.9,
                label="model after")
        ax.axvline(split, color="gray", ls="--", lw=0.8)
        ax.set_ylabel(names[i], fontsize=8)
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(f"{title}; dashed: start of the held-out block")
    axes[0, 0].legend(loc="upper right", fontsize=8, ncol=3)
    axes[-1, 0].set_xlabel("t (s)")
    return Png(fig)


def _ResidualPlot(result):
    """For each found effect, the residual of the repaired model without that
    effect (its signature) and with it, against the variable that exposes it."""
    p = result.problem
    rows = np.concatenate([result.fit_rows, result.heldout_rows])
    s = result.structure
    picks = list(range(len(s.effects))) or [None]
    fig, axes = plt.subplots(1, len(picks), figsize=(4.2 * len(picks), 3.4),
                             squeeze=False)
    measured, after = _Series(p, s.effects, s.values, rows)
    for ax, i in zip(axes[0], picks):
        effect = s.effects[i] if i is not None else None
        others = [k for k in range(len(s.effects)) if k != i]
        _, without = _Series(p, [s.effects[k] for k in others],
                             [s.values[k] for k in others], rows)
        # the compared joint whose effort the effect changes most: an effect's
        # target may be a joint, a sensed position or a body (a payload)
        c = int(np.argmax(np.sqrt(np.mean((without - after) ** 2, axis=0)))) \
            if effect is not None else 0
        j = p.compared[c]
        variable = effect.exposed_by if effect is not None else "velocity"
        if variable in VARIABLES:
            x = getattr(p.motion, VARIABLES[variable])[rows, j]
            label = f"{p.joints[j]} {variable}"
        elif variable == "effort":
            x, label = measured[:, c], f"{p.joints[j]} measured effort"
        elif variable == "effort_rate":
            x = np.gradient(p.effort[:, j], p.t)[rows]
            label = f"{p.joints[j]} effort rate"
        else:
            x, label = p.t[rows], "t (s)"
        name = effect.name if effect is not None else "any effect"
        ax.plot(x, measured[:, c] - without[:, c], ".", ms=1.5, color="tab:red",
                alpha=0.5, label=f"without {name}")
        ax.plot(x, measured[:, c] - after[:, c], ".", ms=1.5, color="tab:blue",
                alpha=0.5, label="repaired model")
        ax.set_xlabel(label)
        ax.set_ylabel(f"{p.joints[j]} effort residual")
        ax.set_title(effect.key if effect is not None else "no effect found",
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, markerscale=6)
    fig.tight_layout()
    return Png(fig)


def CandidatePlot(report):
    rounds = sorted({c["round"] for c in report["candidates"]})
    fig, axes = plt.subplots(1, len(rounds), figsize=(5.5 * len(rounds), 4),
                             squeeze=False) if len(rounds) <= 3 else \
        plt.subplots(1, 3, figsize=(16.5, 4), squeeze=False)
    for ax, k in zip(axes[0], rounds[:3]):
        rows = [c for c in report["candidates"]
                if c["round"] == k and c["score"] is not None]
        rows.sort(key=lambda c: c["score"])
        rows = rows[:15]
        ax.barh([f"{c['name']}@{c['target']}" for c in rows][::-1],
                [c["score"] for c in rows][::-1], color="tab:gray")
        ax.set_xlabel("held-out relative error (cross-validated)")
        ax.set_title(f"round {k}", fontsize=9)
        ax.tick_params(axis="y", labelsize=7)
    fig.tight_layout()
    return Png(fig)


def JsonReady(value):
    if isinstance(value, dict):
        return {str(k): JsonReady(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [JsonReady(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return None if not np.isfinite(value) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


def _PerSignalTable(report) -> str:
    """Each compared signal's relative error before → after, on the fitted part,
    the held-out block and each held-out log (inverse model)."""
    if "per_signal" not in report:
        return ""
    columns = {"fitted": report["per_signal"]["fitted"],
               "held-out block": report["per_signal"]["heldout"]}
    for other in report["heldout_logs"]:
        if "per_signal" in other:
            columns[Path(other["log"]).name] = other["per_signal"]
    rows = []
    for signal in report["per_signal"]["fitted"]:
        row = dict(signal=signal)
        for name, table in columns.items():
            row[name] = f"{table[signal]['before']:.3f} → {table[signal]['after']:.3f}"
        rows.append(row)
    return "<h2>Per signal (relative error before → after)</h2>" + HtmlTable(
        rows, ["signal", *columns])


def _UnexplainedSection(report) -> str:
    """What the final model leaves: the statement, per joint against the noise
    floor, the bands and conditions of the worst joint."""
    left = report.get("unexplained")
    if not left:
        return ""
    rows = [dict(joint=joint, heldout_rms=left["heldout_rms"][joint],
                 ratio_to_noise_floor=left["ratio_to_noise_floor"][joint],
                 share_of_effort=left["share_of_effort"][joint])
            for joint in left["heldout_rms"]]
    mark = "<b>" if left["missing"] else ""
    return (f"<h2>What is left</h2><p>{mark}{html.escape(left['statement'])}"
            f"{'</b>' if mark else ''}</p>"
            + HtmlTable(rows, ["joint", "heldout_rms", "ratio_to_noise_floor",
                               "share_of_effort"])
            + f"<p>Its power on {html.escape(left['joint'])}, by band:</p>"
            + HtmlTable(left["bands"], ["low_hz", "high_hz", "share"])
            + (HtmlTable(left["where"], ["signal", "condition", "share", "lift"])
               if left["where"] else ""))


def HtmlTable(rows, keys):
    head = "".join(f"<th>{html.escape(k)}</th>" for k in keys)
    body = ""
    for row in rows:
        cells = []
        for k in keys:
            v = row.get(k)
            cells.append(f"{v:.4g}" if isinstance(v, float) else html.escape(str(v)))
        body += "<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>"
    return f"<table><tr>{head}</tr>{body}</table>"


def EmbeddedImages(images) -> str:
    """PNG bytes as <img> elements carrying their data (a self-contained page)."""
    return "".join(
        f'<p><img src="data:image/png;base64,{base64.b64encode(i).decode()}" '
        'style="max-width:100%"></p>' for i in images)


def HtmlPage(body: str) -> str:
    """A gap report page around `body` (HTML)."""
    return f"""<!DOCTYPE html><html><head><meta charset="utf-8">
<title>drakeloop gap report</title><style>
body{{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}}
table{{border-collapse:collapse;margin:1em 0;font-size:90%}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:left}}
.big{{font-size:130%}}</style></head><body>
{body}</body></html>"""


def WriteGapOutputs(result, out: Path, *, command="") -> list[Path]:
    """Writes the report files into `out` (created); returns their paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = JsonReady(result.report)
    paths = [out / "gap_report.json", out / "effects_overlay.yaml",
             out / "overlay.png", out / "residual.png", out / "candidates.png",
             out / "report.html"]
    paths[0].write_text(json.dumps(report, indent=2))
    WriteEffectsOverlay(result.overlay, paths[1], comment=(
        "Effects found by drakeloop gap; load with a scenario's effects_overlay\n"
        f"field or --effects. {report['result']}."))
    images = [_OverlayPlot(result), _ResidualPlot(result), CandidatePlot(report)]
    for path, image in zip(paths[2:5], images):
        path.write_bytes(image)
    e = report["relative_error"]
    effects = [dict(name=x["name"], target=x["target"],
                    parameters="; ".join(f"{part}: {text}" for part, text in
                                         x["described"].items())
                    if x.get("described") else ", ".join(
                        f"{k} = {v['value']:.4g} ± "
                        f"{v['std'] if v['std'] is not None else float('nan'):.2g} {v['unit']}"
                        for k, v in x["parameters"].items()),
                    heldout_improvement=x["heldout_improvement"],
                    undetermined=", ".join(x.get("undetermined", [])))
               for x in report["effects"]]
    heldout = "" if not report["heldout_logs"] else "<h2>Held-out logs</h2>" + HtmlTable(
        report["heldout_logs"], ["log", "mode", "before", "after"])
    heldout += _PerSignalTable(report)
    embedded = EmbeddedImages(images)
    page = HtmlPage(f"""
<h1>Gap report</h1>
<p>{html.escape(command)}</p>
<p>Mode <b>{report['mode']}</b>; logs {html.escape(', '.join(report['logs']))}.</p>
<p class="big">Result: <b>{html.escape(report['result'])}</b></p>
<pre>{html.escape(result.Format())}</pre>
<p>Relative error ‖measured − model‖/‖measured‖: fitted part
{e['before']:.4f} → {e['after']:.4f}; held-out block {e['heldout_before']:.4f} →
{e['heldout_after']:.4f}.</p>
<h2>Effects</h2>{HtmlTable(effects, ['name', 'target', 'parameters', 'heldout_improvement',
                                     'undetermined'])}
{heldout}
{_UnexplainedSection(report)}
<h2>Where the nominal model disagrees</h2>
{HtmlTable(report['where'], ['signal', 'condition', 't_start', 't_end', 'share', 'fraction',
                             'lift'])}
<h2>Plots</h2>{embedded}
<h2>Every candidate tried</h2>
{HtmlTable(report['candidates'], ['round', 'name', 'target', 'score', 'improvement'])}
""")
    paths[5].write_text(page)
    return paths
