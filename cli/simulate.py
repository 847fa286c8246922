"""`drakeloop simulate SCENARIO --out DIR`: one run of a scenario, its log (and,
for the arm's contact station, plots and a Meshcat recording) in DIR."""

from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import AddOutput, CheckOutput


def Register(verbs):
    parser = verbs.add_parser(
        "simulate", help="run a scenario (name in assets/scenarios or a .yaml)")
    parser.add_argument("scenario")
    _scenario_options.Add(parser)
    parser.add_argument("--duration", type=float, help="s, overrides the scenario")
    parser.add_argument("--meshcat", action="store_true",
                        help="also serve the scene live on localhost")
    parser.add_argument("--effects", type=Path,
                        help="effects overlay (YAML) to add to the scenario")
    AddOutput(parser)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    from drakeloop.diagrams.scenario import ContactStation, JointStation
    scenario = _scenario_options.Load(args, overlay=args.effects,
                                      duration=args.duration)
    CheckOutput(args.out, force=args.force)
    if isinstance(scenario.setup, JointStation):
        return _SimulateJoints(scenario.setup, args.out)
    if isinstance(scenario.setup, ContactStation):
        from drakeloop.cli.experiment import RunContact
        return RunContact(scenario.setup, args.out, meshcat=args.meshcat)
    raise _scenario_options.NotFor(scenario, "simulate",
                                   (JointStation, ContactStation))


def _SimulateJoints(scenario, out) -> int:
    from drakeloop.diagrams.joint.joint_loop import (
        CreateLoopContext,
        MakeJointLoop,
        MultisineReference,
        SimulateJointLoop,
    )
    from drakeloop.logs import WriteLog
    loop = MakeJointLoop(scenario)
    q0 = MultisineReference(scenario, len(loop.joints)).value(0.0).ravel()
    table, columns = SimulateJointLoop(
        loop, CreateLoopContext(loop, initial_position=q0), scenario.duration)
    path = WriteLog(table, out / "log.parquet", columns)
    effects = [e.name + "@" + e.target for e in scenario.effects] or "none"
    print(f"log: {path.resolve()} ({len(table)} samples, effects: {effects})")
    return 0
