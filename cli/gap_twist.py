"""`drakeloop gap twist --fit LOGS --held-out LOGS --out DIR`: the gap
between a gear's motor and link encoders (`optimisation.gap.gear_twist`), for
recordings of drives that measure both (the KUKA KR300's `rec_*.mat`).

Writes `twist_report.json` (per axis: observable, the rigid gear's and the
named model's held-out errors per log, the effects named and their values,
every model tried), `twist.md` (the table) and `twist.png` (per observable
axis, the measured twist of the first held-out log beside the rigid gear's and
the named model's)."""

import json
from pathlib import Path

from drakeloop.cli._common import AddOutput, CheckOutput


def Register(verbs):
    parser = verbs.add_parser(
        "gap-twist", help="(also `gap twist`) the gear's twist between motor and link "
                          "encoders: a late channel, elasticity or backlash")
    parser.add_argument("--fit", nargs="+", type=Path, required=True,
                        help="recordings the models are fitted on (KR300 rec_*.mat)")
    parser.add_argument("--held-out", nargs="+", type=Path, required=True,
                        help="recordings the models are scored on")
    AddOutput(parser)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    from drakeloop.optimisation.gap.gear_twist import CompareTwist, ReadKr300
    for path in [*args.fit, *args.held_out]:
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such recording")
    CheckOutput(args.out, force=args.force)
    fit = [ReadKr300(path) for path in args.fit]
    held_out = [ReadKr300(path) for path in args.held_out]
    axes = CompareTwist(fit, held_out)
    args.out.mkdir(parents=True, exist_ok=True)
    report = dict(fit=[str(p) for p in args.fit],
                  held_out=[str(p) for p in args.held_out],
                  axes=[_AxisReport(a) for a in axes])
    (args.out / "twist_report.json").write_text(json.dumps(report, indent=2) + "\n")
    table = _Table(axes)
    (args.out / "twist.md").write_text(table)
    _Plot(axes, held_out[0], args.out / "twist.png")
    print(table, end="")
    print(f"outputs: {args.out.resolve()}")
    return 0


def _AxisReport(axis) -> dict:
    def Model(m):
        return dict(effects=list(m.effects), values=m.values, held_out=m.held_out)
    return dict(axis=axis.axis + 1, observable=axis.observable, rigid=axis.rigid,
                named=Model(axis.named) if axis.named else None,
                tried=[Model(m) for m in axis.tried])


def _Describe(values: dict) -> str:
    units = dict(delay=(1e3, "ms"), stiffness=(1.0, "N·m/rad"), width=(57.2958, "°"))
    parts = []
    for effect, parameters in values.items():
        for name, value in parameters.items():
            if name in units:
                scale, unit = units[name]
                parts.append(f"{effect} {name} {scale * value:.4g} {unit}")
    return "; ".join(parts)


def _Table(axes) -> str:
    lines = ["| axis | rigid gear (held-out) | named | after (held-out) |",
             "|---|---|---|---|"]
    for a in axes:
        if not a.observable:
            lines.append(f"| {a.axis + 1} | not observable (the link encoder does not "
                         "move) | nothing | |")
            continue
        after = ", ".join(f"{v:.3f}" for v in a.named.held_out.values()) if a.named \
            else "—"
        named = _Describe(a.named.values) if a.named else "nothing"
        rigid = ", ".join(f"{v:.3f}" for v in a.rigid.values())
        lines.append(f"| {a.axis + 1} | {rigid} | {named} | {after} |")
    return "\n".join(lines) + "\n"


def _Plot(axes, log, path):
    import matplotlib.pyplot as plt
    import numpy as np

    from drakeloop.optimisation.gap.gear_twist import ModelTwist
    shown = [a for a in axes if a.observable]
    if not shown:
        return
    figure, panels = plt.subplots(len(shown), 1, figsize=(10, 2.6 * len(shown)),
                                  sharex=True, squeeze=False)
    for panel, a in zip(panels[:, 0], shown):
        t, measured, model = ModelTwist(log, a.axis, a.named)
        panel.plot(t, np.degrees(measured - measured.mean()), "k", lw=0.8,
                   label="measured")
        if a.named is not None:
            panel.plot(t, np.degrees(model - measured.mean()), "tab:blue", lw=0.8,
                       label=" + ".join(a.named.effects))
        panel.axhline(0.0, color="tab:red", lw=0.8, label="rigid gear")
        panel.set_ylabel(f"axis {a.axis + 1} twist (°)")
        panel.legend(fontsize=7, loc="upper right")
        panel.grid(alpha=0.3)
    panels[0, 0].set_title(f"{log.name}: motor − link encoder, held out")
    panels[-1, 0].set_xlabel("t (s)")
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
