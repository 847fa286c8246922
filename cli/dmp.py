"""`drakeloop dmp fit|rollout|improve`: movement primitives imitated from a log
in one shot, rolled out to new goals and durations, and improved by trial on a
task (`learning.primitives`)."""

import math
from pathlib import Path

from drakeloop.cli._common import AddOutput, CheckOutput, CommaList, PositiveFloat, PositiveInt
from drakeloop.errors import InputError


def Register(verbs):
    parser = verbs.add_parser("dmp", help="movement primitives: imitate a logged "
                                          "motion, roll it out, improve it by trial")
    sub = parser.add_subparsers(dest="dmp_verb", required=True)

    fit = sub.add_parser("fit", help="fit a discrete primitive to a logged demonstration")
    fit.add_argument("--log", required=True, type=Path, help="the demonstration (.csv, "
                                                             ".parquet or .mat)")
    fit.add_argument("--sidecar", type=Path,
                     help="its sidecar (default: the log's name with .yaml)")
    fit.add_argument("--signals", help="comma-separated signals to imitate (default: "
                                       "every measured …/position)")
    fit.add_argument("--weights", type=PositiveInt, default=30,
                     help="basis functions per signal (default 30)")
    fit.add_argument("--method", choices=("ridge", "lwr"), default="ridge",
                     help="regression of the forcing term: ridge over all basis "
                          "functions (default) or locally weighted, one per function")
    AddOutput(fit)
    fit.set_defaults(run=_Fit)

    rollout = sub.add_parser("rollout", help="the motion of a fitted primitive, as a "
                                             "log and a plot")
    rollout.add_argument("--dmp", required=True, type=Path,
                         help="a folder written by 'dmp fit'")
    rollout.add_argument("--goal", help="comma-separated goal, one number per signal "
                                        "(default: the demonstration's)")
    rollout.add_argument("--tau", type=PositiveFloat,
                         help="duration τ in s (default: the demonstration's)")
    rollout.add_argument("--span", type=PositiveFloat,
                         help="s of motion to write (default τ)")
    rollout.add_argument("--period", type=PositiveFloat, default=0.001,
                         help="sample period of the log in s (default 0.001)")
    AddOutput(rollout)
    rollout.set_defaults(run=_Rollout)


def _Numbers(text, option, count):
    values = []
    for item in CommaList(text):
        try:
            value = float(item)
        except ValueError:
            raise InputError(f"{option} '{item}' is not a number") from None
        if not math.isfinite(value):
            raise InputError(f"{option} '{item}' must be finite")
        values.append(value)
    if len(values) != count:
        raise InputError(f"{option} needs {count} comma-separated numbers (one per "
                         f"signal), got {len(values)}")
    return values


def _Fit(args) -> int:
    from drakeloop.learning.primitives.demonstration import FitLog, WriteFitted
    from drakeloop.logs import ReadLog
    log = ReadLog(args.log, args.sidecar)
    if args.weights < 2:
        raise InputError(f"--weights must be at least 2, got {args.weights}")
    CheckOutput(args.out, force=args.force)
    fitted = FitLog(log, CommaList(args.signals), args.weights, args.method)
    for path in WriteFitted(fitted, args.out):
        print(f"wrote {path}")
    for signal in fitted.signals:
        print(f"{signal}: reproduction RMSE {fitted.fit['rmse'][signal]:.3g}, "
              f"largest error {fitted.fit['max_error'][signal]:.3g} "
              f"{fitted.units[fitted.signals.index(signal)]}")
    return 0


def _Rollout(args) -> int:
    from drakeloop.learning.primitives.demonstration import ReadFitted, WriteRollout
    fitted = ReadFitted(args.dmp)
    goal = None if args.goal is None else _Numbers(args.goal, "--goal",
                                                   fitted.dmp.num_dofs)
    span = args.span or args.tau or fitted.dmp.duration
    if span / args.period > 1e7:
        raise InputError(f"--span {span:g} s at --period {args.period:g} s is over 10 "
                         "million samples")
    CheckOutput(args.out, force=args.force)
    for path in WriteRollout(fitted, args.out, goal=goal, duration=args.tau,
                             span=span, period=args.period):
        print(f"wrote {path}")
    return 0
