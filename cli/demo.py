"""`drakeloop demo gap --out DIR`: the gap workflow on a log generated from the
arm with friction its model lacks (seeded), found and reported."""

from drakeloop.cli._common import (
    AddOutput,
    CheckOutput,
    PositiveInt,
)
from drakeloop.cli.gap import RunJointGap


def Register(verbs):
    parser = verbs.add_parser(
        "demo", help="the gap workflow on a log generated with hidden friction")
    parser.add_argument("name", choices=["gap"])
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the hidden effects' values and the noise")
    parser.add_argument("--workers", type=PositiveInt, default=2,
                        help="processes fitting candidates in parallel")
    AddOutput(parser)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    from drakeloop.diagrams.joint.gap_demo import MakeDemoLog
    from drakeloop.diagrams.scenario import LoadScenario
    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.workflow import GapSettings
    CheckOutput(args.out, force=args.force)
    demo = MakeDemoLog(args.out, seed=args.seed)
    print("hidden in the 'measured' log (the model does not know):")
    for effect in demo.hidden:
        print(f"  {effect.name} on {effect.target}: {effect.parameters}")
    station = LoadScenario(demo.scenario_path).setup
    return RunJointGap(station, [ReadLog(demo.log_path)],
                       GapSettings(workers=args.workers), args.out)
