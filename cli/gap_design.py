"""`drakeloop gap design --scenario S --report R/gap_report.json --out D`: an
excitation under which the hypotheses a gap report leaves open give different
logs (`optimisation.gap.design`); `--effects a,b` names them, and one effect the
report named asks for the excitation that determines its parameters best."""

import json
from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import (
    AddOutput,
    CheckOutput,
    CommaList,
    PositiveFloat,
    ProgressBar,
)
from drakeloop.errors import InputError


def Register(verbs):
    parser = verbs.add_parser(
        "gap-design", help="(also `gap design`) an excitation that tells apart the "
                           "effects a gap report could not")
    parser.add_argument("--scenario", required=True,
                        help="the joint scenario the report was made with")
    _scenario_options.Add(parser)
    parser.add_argument("--report", required=True, type=Path,
                        help="gap_report.json of `drakeloop gap`")
    parser.add_argument("--effects",
                        help="comma-separated effect names to separate, with the "
                             "values the report fitted them to (default: the "
                             "report's first ambiguous round); one effect the "
                             "report named: a D-optimal design of its parameters")
    parser.add_argument("--duration", type=PositiveFloat,
                        help="s simulated per hypothesis and candidate (default 6 "
                             "to separate hypotheses, the scenario's duration for "
                             "a D-optimal design)")
    AddOutput(parser)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    from drakeloop.diagrams.scenario import JointStation
    from drakeloop.optimisation.gap.design import (
        DesignExcitation,
        HypothesesFromReport,
        Summary,
        WriteDesign,
    )
    scenario = _scenario_options.Load(args)
    if not isinstance(scenario.setup, JointStation):
        raise _scenario_options.NotFor(scenario, "gap design", (JointStation,))
    if not args.report.is_file():
        raise FileNotFoundError(f"--report {args.report}: no such file")
    try:
        report = json.loads(args.report.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"--report {args.report}: not JSON ({e})") from None
    if not isinstance(report, dict):
        raise InputError(f"--report {args.report}: not a gap report")
    hypotheses = HypothesesFromReport(report, CommaList(args.effects))
    CheckOutput(args.out, force=args.force)
    with ProgressBar(desc="simulating candidates", unit="design") as bar:
        def Progress(done, total):
            bar.total = total
            bar.update(done - bar.n)
        duration = args.duration or (6.0 if len(hypotheses) > 1
                                     else scenario.setup.duration)
        design = DesignExcitation(scenario.setup, hypotheses,
                                  noise_floor=report.get("noise_floor", {}),
                                  duration=duration, progress=Progress)
    written = WriteDesign(design, scenario.setup, args.out)
    best = design.best
    print(f"{Summary(design)} (the best of {len(design.candidates)} multisines)")
    print(f"reference: frequencies {list(best.frequencies)} Hz, amplitude "
          f"{[round(a, 4) for a in best.amplitude]} (limited by {best.limited_by})")
    for path in written:
        print(f"wrote {path}")
    return 0
