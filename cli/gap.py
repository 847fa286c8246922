"""`drakeloop gap --scenario S --log L --out DIR`: where a model and a measured
log disagree, which effect is missing, the model repaired, the gap shown shrinking."""

from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import (
    AddOutput,
    CheckOutput,
    CommaList,
    CommandLine,
    PositiveFloat,
    PositiveInt,
    ProgressBar,
)
from drakeloop.errors import InputError


def Register(verbs):
    parser = verbs.add_parser(
        "gap", help="find where a scenario and a measured log disagree, name the "
                    "missing effect, add it, show the gap shrink")
    parser.add_argument("--scenario", required=True,
                        help="joint or diff-drive scenario: a name in "
                             "assets/scenarios or a .yaml")
    _scenario_options.Add(parser)
    parser.add_argument("--log", required=True, action="append", type=Path,
                        help="measured log (.parquet, .csv, .mat, .npz, a ROS 2 bag "
                             "folder or a folder of text files); repeat to fit "
                             "several")
    parser.add_argument("--sidecar", type=Path,
                        help="sidecar YAML for the logs (default: next to each log)")
    parser.add_argument("--heldout-log", action="append", type=Path, default=[],
                        help="a log scored with the fitted effects, never fitted")
    parser.add_argument("--mode", choices=["inverse", "replay"], default="inverse",
                        help="compare through the inverse model (fast) or by "
                             "replaying the log in the closed loop")
    parser.add_argument("--effects", help="comma-separated effect names to try "
                                          "(default: the whole library)")
    parser.add_argument("--filter-cutoff", type=PositiveFloat, help="Hz (default 20)")
    parser.add_argument("--workers", type=PositiveInt, default=1,
                        help="processes fitting candidates in parallel")
    AddOutput(parser)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    from drakeloop.diagrams.scenario import DiffDriveBase, JointStation
    from drakeloop.optimisation.gap.workflow import GapSettings
    scenario = _scenario_options.Load(args)
    settings = GapSettings(mode=args.mode, workers=args.workers,
                           filter_cutoff=args.filter_cutoff,
                           library=CommaList(args.effects))
    if isinstance(scenario.setup, DiffDriveBase):
        return _DiffDrive(scenario.setup, args, settings)
    if not isinstance(scenario.setup, JointStation):
        raise _scenario_options.NotFor(scenario, "gap", (JointStation, DiffDriveBase))
    from drakeloop.logs import ReadLog
    logs = [ReadLog(p, args.sidecar) for p in args.log]
    heldout = [ReadLog(p, args.sidecar) for p in args.heldout_log]
    CheckOutput(args.out, force=args.force)
    return RunJointGap(scenario.setup, logs, settings, args.out, heldout=heldout)


def RunJointGap(station, logs, settings, out, *, heldout=()) -> int:
    """The gap workflow on a `JointStation` and its logs; writes and prints it."""
    from drakeloop.optimisation.gap.report import WriteGapOutputs
    from drakeloop.optimisation.gap.workflow import RunGap
    with ProgressBar(desc="fitting candidates", unit="fit", mininterval=1.0) as bar:
        def Progress(done, total, message):
            bar.total = total
            bar.set_postfix_str(message)
            bar.update(done - bar.n)
        result = RunGap(station, logs, settings, heldout_logs=list(heldout),
                        progress=Progress)
    written = WriteGapOutputs(result, out, command=CommandLine())
    print(result.Format())
    print(f"report: {written[-1].resolve()}")
    return 0


def _DiffDrive(base, args, settings) -> int:
    from drakeloop.logs import ReadRuns
    from drakeloop.optimisation.gap.diff_drive import RunDiffDriveGap
    from drakeloop.optimisation.gap.diff_drive_report import WriteDiffDriveOutputs
    if args.heldout_log or args.mode != "inverse":
        raise InputError("--heldout-log and --mode are for joint scenarios; a "
                         "diff-drive gap holds out its last runs or its log's tail")
    logs = [run for p in args.log for run in ReadRuns(p, args.sidecar)]
    CheckOutput(args.out, force=args.force)
    result = RunDiffDriveGap(base, logs, settings)
    written = WriteDiffDriveOutputs(result, args.out, command=CommandLine())
    print(result.Format())
    print(f"report: {written[-1].resolve()}")
    return 0
