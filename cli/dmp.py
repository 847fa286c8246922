"""`drakeloop dmp fit|rollout|improve`: movement primitives imitated from a log
in one shot, rolled out to new goals and durations, and improved by trial on a
task (`learning.primitives`)."""

import math
from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import (
    AddBackend,
    AddOutput,
    CheckOutput,
    CommaList,
    PositiveFloat,
    PositiveInt,
    ProgressBar,
)
from drakeloop.errors import InputError

TASKS = {"strike": "arm6_strike"}  # task → its default scenario


def Register(verbs):
    parser = verbs.add_parser("dmp", help="movement primitives: imitate a logged "
                                          "motion, roll it out, improve it by trial")
    sub = parser.add_subparsers(dest="dmp_verb", required=True)

    fit = sub.add_parser("fit", help="fit a discrete primitive to a logged demonstration")
    fit.add_argument("--log", required=True, type=Path, help="the demonstration (.csv, "
                     ".parquet, .mat, .npz or a ROS 2 bag folder)")
    fit.add_argument("--sidecar", type=Path,
                     help="its sidecar (default: the log's name with .yaml)")
    fit.add_argument("--signals", help="comma-separated signals to imitate (default: "
                                       "every measured …/position)")
    fit.add_argument("--weights", type=PositiveInt, default=30,
                     help="basis functions per signal (default 30)")
    fit.add_argument("--method", choices=("ridge", "lwr"), default="ridge",
                     help="regression of the forcing term: ridge over all basis "
                          "functions (default) or locally weighted, one per function")
    fit.add_argument("--start-acceleration", action="store_true",
                     help="start with the demonstration's acceleration too (ridge only; "
                          "the fit is held at the first sample)")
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

    improve = sub.add_parser("improve", help="improve an imitated primitive on a task "
                                             "by trial (resumable)")
    improve.add_argument("--task", required=True, choices=sorted(TASKS),
                         help="strike: arm6 strikes a ball to land on a target")
    improve.add_argument("--scenario", help="the task's scenario (default "
                                            "arm6_strike for strike)")
    _scenario_options.Add(improve)
    improve.add_argument("--budget", type=PositiveInt, default=50,
                         help="rollouts (default 50; the demonstration's own is extra)")
    improve.add_argument("--method", choices=("pibb", "bo", "cmaes"), default="pibb",
                         help="PI^BB (default), BoTorch proposals, or CMA-ES (needs "
                              "the benchmarks extra)")
    improve.add_argument("--batch", type=PositiveInt, default=10,
                         help="rollouts per update (default 10)")
    improve.add_argument("--seed", type=int, default=0, help="of the search")
    improve.add_argument("--workers", type=PositiveInt, default=1,
                         help="rollouts run at once, one process each")
    AddBackend(improve)
    improve.add_argument("--no-recording", action="store_true",
                         help="skip best_strike.html (a Meshcat recording)")
    improve.add_argument("--resume", action="store_true",
                         help="continue the run in --out (its rollouts are kept)")
    AddOutput(improve, resume=True)
    improve.set_defaults(run=_Improve)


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
    if args.start_acceleration and args.method != "ridge":
        raise InputError(f"--start-acceleration is held by the ridge fit only, not by "
                         f"--method {args.method}")
    CheckOutput(args.out, force=args.force)
    fitted = FitLog(log, CommaList(args.signals), args.weights, args.method,
                    args.start_acceleration)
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


def _Improve(args) -> int:
    from drakeloop.diagrams.strike.strike_station import StrikeStation
    from drakeloop.learning.primitives.improvement import (
        BuildWorker,
        Improve,
        ImprovementSettings,
        RecordBestStrike,
    )
    from drakeloop.optimisation.executor import MakeBackendExecutor
    scenario = _scenario_options.Load(args, name=args.scenario or TASKS[args.task])
    if not isinstance(scenario.setup, StrikeStation):
        raise _scenario_options.NotFor(scenario, "dmp improve --task strike",
                                       (StrikeStation,))
    settings = ImprovementSettings(method=args.method, budget=args.budget,
                                   batch=args.batch, seed=args.seed)
    settings.Check()
    CheckOutput(args.out, force=args.resume, resumable=True)
    executor = MakeBackendExecutor(args.backend, args.workers, address=args.address,
                                   initializer=BuildWorker, initargs=(scenario.setup,))
    try:
        with ProgressBar(total=args.budget, desc=f"strike, {args.method}",
                         unit="rollout") as bar:
            summary = Improve(scenario.setup, args.out, settings=settings,
                              resume=args.resume, executor=executor,
                              progress=lambda done, total: bar.update(done - bar.n))
    finally:
        executor.close()
    print(f"demonstration lands {100 * summary['demonstration_error_m']:.1f} cm from "
          "the target")
    for row in summary["after_batches"]:
        print(f"after {row['rollouts']:4d} rollouts: best landing error "
              f"{100 * row['best_error_m']:.1f} cm")
    below = summary["first_below_2cm"]
    print("below 2 cm " + (f"first at rollout {below}" if below else "not reached"))
    written = [args.out / name for name in ("summary.json", "trials.jsonl",
                                            "learning_curve.png", "best/dmp.json")]
    if not args.no_recording:
        written.append(RecordBestStrike(scenario.setup, args.out))
    elif (args.out / "best_strike.html").exists():  # an earlier best's: not this one
        (args.out / "best_strike.html").unlink()
        print(f"removed {args.out / 'best_strike.html'} (of an earlier best)")
    for path in written:
        print(f"wrote {path}")
    return 0
