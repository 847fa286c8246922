"""`drakeloop compare contact-1d --out DIR`: the impedance loop against the QP
baseline on the contact experiment and a tracking task, and three velocity IKs."""

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import AddOutput, CheckOutput, CommaList


def Register(verbs):
    parser = verbs.add_parser(
        "compare", help="the impedance loop against the QP baseline: contact "
                        "experiment and tracking task")
    parser.add_argument("name", choices=["contact-1d"])
    _scenario_options.Add(parser)
    parser.add_argument("--controllers", default="impedance,qp",
                        help="comma-separated: impedance, qp")
    parser.add_argument("--duration", type=float,
                        help="s, of the contact experiment (default 15)")
    AddOutput(parser)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    from drakeloop.diagrams.contact.controller_comparison import (
        CompareControllers,
        IkTable,
        MarkdownTable,
        WriteComparison,
    )
    from drakeloop.diagrams.contact.velocity_ik_comparison import CompareVelocityIk
    station = _scenario_options.Load(args, name="contact_1d",
                                     duration=args.duration).setup
    CheckOutput(args.out, force=args.force)
    results = CompareControllers(station, list(CommaList(args.controllers)),
                                 progress=lambda message: print(message, flush=True))
    print("velocity IK: a 1 m/s line with 1 rad/s joint limits", flush=True)
    ik = CompareVelocityIk(station, speed=1.0, duration=0.4)
    written = WriteComparison(results, args.out, ik)
    print(MarkdownTable({name: r.Row() for name, r in results.items()}))
    print(IkTable(ik))
    print(f"outputs: {', '.join(str(p.resolve()) for p in written)}")
    return 0
