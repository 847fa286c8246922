"""`drakeloop actuator-net collect|train|eval|fidelity`: actuator logs, an
actuator net trained on them (Hwangbo et al. 2019), its evaluation on a log and
in a robot's closed loop."""

import json
from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import (
    AddOutput,
    CheckOutput,
    CommaList,
    KeyValues,
    PositiveFloat,
    PositiveInt,
    ProgressBar,
)
from drakeloop.errors import InputError


def Register(verbs):
    parser = verbs.add_parser("actuator-net", help="collect actuator logs, train an "
                                                   "actuator net, evaluate it")
    sub = parser.add_subparsers(dest="net_verb", required=True)
    collect = sub.add_parser(
        "collect", help="log an actuator model: on the test stand, or on every "
                        "joint of a joint scenario's robot (--scenario)")
    collect.add_argument("--scenario",
                         help="joint scenario with an actuator (e.g. arm6_sea); "
                              "default: the single-joint test stand")
    _scenario_options.Add(collect)
    collect.add_argument("--actuator", default="sea",
                         choices=["ideal", "pd", "dc_motor", "sea"],
                         help="the stand's actuator (a scenario names its own)")
    collect.add_argument("--sea", action="append", default=[],
                         help="PARAM=VALUE of the stand's SEA (e.g. "
                              "spring_stiffness=150)")
    collect.add_argument("--programme",
                         choices=["chirp", "multisine", "random_steps", "gait",
                                  "mixed"],
                         help="default: gait on the stand, mixed on a robot")
    collect.add_argument("--amplitude", type=PositiveFloat, default=0.4,
                         help="with --scenario: programme amplitude as a fraction "
                              "of the scenario's reference amplitude")
    collect.add_argument("--duration", type=PositiveFloat, default=240.0, help="s")
    collect.add_argument("--rate", type=PositiveFloat, default=400.0, help="Hz")
    collect.add_argument("--seed", type=int, default=0,
                         help="seed of the excitation and the noise")
    AddOutput(collect, file=True, help="log file (.parquet or .csv; its sidecar "
              ".yaml is written beside it)")
    collect.set_defaults(run=_Collect)

    fidelity = sub.add_parser(
        "fidelity", help="drive a robot with its true SEA, the ideal actuator and "
                         "the net; compare their joint motion")
    fidelity.add_argument("--model", required=True, type=Path,
                          help="a trained actuator-net folder (weights + JSON)")
    fidelity.add_argument("--scenario", default="arm6_sea",
                          help="joint scenario whose actuator is the true SEA")
    _scenario_options.Add(fidelity)
    fidelity.add_argument("--duration", type=PositiveFloat, help="s, overrides the scenario")
    AddOutput(fidelity)
    fidelity.set_defaults(run=_Fidelity)

    for name, run, text in (("train", _Train, "train on logs"),
                            ("eval", _Evaluate, "evaluate a model on a log")):
        verb = sub.add_parser(name, help=text)
        verb.add_argument("--log", action="append", type=Path, default=[],
                          help="actuator log or ROS 2 bag folder (with sidecar); "
                               "repeat for several")
        verb.add_argument("--sidecar", type=Path,
                          help="sidecar YAML of the log (default: next to it)")
        verb.add_argument("--anymal", type=Path,
                          help="a folder of ANYmal windows instead of --log")
        AddOutput(verb)
        verb.set_defaults(run=run)
        if name == "train":
            verb.add_argument("--history", default="0,0.01,0.02",
                              help="s, comma-separated delays")
            verb.add_argument("--hidden", default="32,32,32",
                              help="units per hidden layer, comma-separated")
            verb.add_argument("--epochs", type=PositiveInt, default=400,
                              help="passes over the training data")
            verb.add_argument("--batch-size", type=PositiveInt, default=256,
                              help="samples per gradient step")
            verb.add_argument("--seed", type=int, default=0,
                              help="seed of the initial weights and the batches")
        else:
            verb.add_argument("--model", required=True, type=Path,
                              help="a trained actuator-net folder (weights + JSON)")
            verb.add_argument("--joint", help="the joint to evaluate in a log of "
                                              "several")
            verb.add_argument("--tail", type=float, default=0.0,
                              help="evaluate on this last fraction of the log only")
            verb.add_argument("--nominal-kp", type=float, help="N·m/rad")
            verb.add_argument("--nominal-kd", type=float, help="N·m·s/rad")


def _Collect(args) -> int:
    from drakeloop.logs import SidecarPath, WriteLog
    station = None if args.scenario is None else _JointStation(args)
    CheckOutput(args.out, force=args.force, file=True, also=[SidecarPath(args.out)],
                suffixes=(".parquet", ".csv"))
    if args.scenario is None:
        from drakeloop.diagrams.actuator.actuator_stand import CollectStandLog, MakeActuator
        parameters = KeyValues(args.sea, "--sea") if args.actuator == "sea" else {}
        table, columns = CollectStandLog(
            MakeActuator(args.actuator, 1.0 / args.rate, **parameters),
            programme=args.programme or "gait", duration=args.duration,
            rate=args.rate, seed=args.seed)
    else:
        if args.sea:
            raise InputError("--sea sets the stand's SEA; a scenario's actuator is "
                             "set in its file (actuator.parameters)")
        from drakeloop.diagrams.actuator.actuator_excitation import ExciteJoints
        table, columns = ExciteJoints(
            station, programme=args.programme or "mixed", duration=args.duration,
            rate=args.rate, seed=args.seed, amplitude=args.amplitude)
    print(f"log: {WriteLog(table, args.out, columns).resolve()}")
    return 0


def _JointStation(args, duration=None):
    from drakeloop.diagrams.scenario import JointStation
    scenario = _scenario_options.Load(args, duration=duration)
    if not isinstance(scenario.setup, JointStation):
        raise _scenario_options.NotFor(scenario, "actuator-net", (JointStation,))
    return scenario.setup


def _Fidelity(args) -> int:
    from drakeloop.learning.actuator_net.fidelity import CompareActuators, PlotFidelity
    station = _JointStation(args, args.duration)
    CheckOutput(args.out, force=args.force)
    result = CompareActuators(station, args.model)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "fidelity.json").write_text(json.dumps(dict(
        rms=result.rms, joints=result.joints,
        joint_rms={k: v.tolist() for k, v in result.joint_rms.items()}), indent=2))
    plot = PlotFidelity(result, args.out / "fidelity.png")
    print(f"joint motion against the true actuator: ideal "
          f"{result.rms['ideal']:.4g} rad, net {result.rms['net']:.4g} rad RMS "
          f"({result.rms['ideal'] / result.rms['net']:.2g}× closer)")
    print(f"plot: {plot.resolve()}")
    return 0


def _Series(args):
    from drakeloop.learning.actuator_net.data import JointSeries, LoadAnymalWindows
    from drakeloop.logs import ReadLog
    if args.anymal is not None:
        return [LoadAnymalWindows(args.anymal)]
    if not args.log:
        raise InputError("give --log (repeatable) or --anymal")
    return [series for p in args.log for series in JointSeries(ReadLog(p, args.sidecar))]


def _Numbers(text, option, kind):
    try:
        return tuple(kind(x) for x in CommaList(text))
    except ValueError:
        raise InputError(f"{option} '{text}': comma-separated numbers") from None


def _Train(args) -> int:
    from drakeloop.learning.actuator_net.train import Train, TrainSettings
    settings = TrainSettings(history=_Numbers(args.history, "--history", float),
                             hidden=_Numbers(args.hidden, "--hidden", int),
                             epochs=args.epochs, batch_size=args.batch_size,
                             seed=args.seed)
    series = _Series(args)
    CheckOutput(args.out, force=args.force)
    with ProgressBar(total=settings.epochs, desc="training", unit="epoch",
                     mininterval=1.0) as bar:
        def Progress(epoch, train, val):
            bar.set_postfix_str(f"train {train:.3g}, validation {val:.3g} N·m")
            bar.update(1)
        model = Train(series, settings, progress=Progress)
    folder = model.Save(args.out)
    print(f"train RMS {model.train_rms:.4g} N·m, validation RMS "
          f"{model.validation_rms:.4g} N·m (best epoch {model.epochs})")
    print(f"model: {folder.resolve()}")
    return 0


def _OneSeries(series, joint):
    names = [s.source.rsplit(":", 1)[-1] for s in series]
    if joint is None and len(series) == 1:
        return series[0]
    if joint in names:
        return series[names.index(joint)]
    raise InputError(f"--joint: give one of {names}")


def _Evaluate(args) -> int:
    from drakeloop.learning.actuator_net.report import WriteEvaluation
    from drakeloop.learning.actuator_net.train import (
        Evaluate,
        FitLinearPd,
        TrainSettings,
    )
    from drakeloop.systems.actuators.actuator_net_model import LoadModel
    model = LoadModel(args.model)
    one = _OneSeries(_Series(args), args.joint)
    CheckOutput(args.out, force=args.force)
    start = int(len(one.t) * (1 - args.tail)) if args.tail else 0
    linear = FitLinearPd([one.Slice(start, None)],
                         TrainSettings(validation_fraction=1e-9))
    gains = None if args.nominal_kp is None else (args.nominal_kp,
                                                  args.nominal_kd or 0.0)
    evaluation = Evaluate(model, one.Slice(start, None), linear_pd=linear,
                          nominal_gains=gains)
    written = WriteEvaluation(evaluation, args.out, title=one.source)
    for name, value in evaluation.rms.items():
        print(f"  {name}: {value:.4g} N·m")
    print(f"outputs: {', '.join(str(p.resolve()) for p in written)}")
    return 0
