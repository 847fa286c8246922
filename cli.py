"""`drakeloop <verb>`: a thin command line over the library.

Imports of Drake, torch and friends happen inside the verbs, so `drakeloop --help`
stays fast.
"""

import argparse
import json
import sys
from pathlib import Path


def _Parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="drakeloop",
        description="Model-based control, learning and optimisation of robots, "
                    "built on Drake.")
    verbs = parser.add_subparsers(dest="verb", required=True)

    simulate = verbs.add_parser(
        "simulate", help="run a scenario (name in assets/scenarios or a .yaml)")
    simulate.add_argument("scenario")
    simulate.add_argument("--duration", type=float, help="s, overrides the scenario")
    simulate.add_argument("--meshcat", action="store_true",
                          help="also serve the scene live on localhost")
    simulate.add_argument("--out", required=True, type=Path)

    simulate.add_argument("--effects", type=Path,
                          help="effects overlay (YAML) to add to the scenario")

    gap = verbs.add_parser(
        "gap", help="find where a scenario and a measured log disagree, name the "
                    "missing effect, add it, show the gap shrink")
    gap.add_argument("--scenario", required=True,
                     help="joint or diff-drive scenario: a name in assets/scenarios "
                          "or a .yaml")
    gap.add_argument("--log", required=True, action="append", type=Path,
                     help="measured log (.parquet, .csv, .mat, .npz); repeat to "
                          "fit several")
    gap.add_argument("--sidecar", type=Path,
                     help="sidecar YAML for the logs (default: next to each log)")
    gap.add_argument("--heldout-log", action="append", type=Path, default=[],
                     help="a log scored with the fitted effects, never fitted")
    gap.add_argument("--mode", choices=["inverse", "replay"], default="inverse")
    gap.add_argument("--effects", help="comma-separated effect names to try "
                                       "(default: the whole library)")
    gap.add_argument("--filter-cutoff", type=float, help="Hz (default 20)")
    gap.add_argument("--workers", type=int, default=1,
                     help="processes fitting candidates in parallel")
    gap.add_argument("--out", required=True, type=Path)

    demo = verbs.add_parser(
        "demo", help="the gap workflow on a log generated with hidden friction")
    demo.add_argument("name", choices=["gap"])
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--workers", type=int, default=2)
    demo.add_argument("--out", required=True, type=Path)

    net = verbs.add_parser("actuator-net", help="collect actuator logs, train an "
                                                "actuator net, evaluate it")
    net_verbs = net.add_subparsers(dest="net_verb", required=True)
    collect = net_verbs.add_parser(
        "collect", help="log an actuator model: on the test stand, or on every "
                        "joint of a joint scenario's robot (--scenario)")
    collect.add_argument("--scenario",
                         help="joint scenario with an actuator (e.g. arm6_sea); "
                              "default: the single-joint test stand")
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
    collect.add_argument("--amplitude", type=float, default=0.4,
                         help="with --scenario: programme amplitude as a fraction "
                              "of the scenario's reference amplitude")
    collect.add_argument("--duration", type=float, default=240.0, help="s")
    collect.add_argument("--rate", type=float, default=400.0, help="Hz")
    collect.add_argument("--seed", type=int, default=0)
    collect.add_argument("--out", required=True, type=Path, help="log file")
    fidelity = net_verbs.add_parser(
        "fidelity", help="drive a robot with its true SEA, the ideal actuator and "
                         "the net; compare their joint motion")
    fidelity.add_argument("--model", required=True, type=Path)
    fidelity.add_argument("--scenario", default="arm6_sea",
                          help="joint scenario whose actuator is the true SEA")
    fidelity.add_argument("--duration", type=float, help="s, overrides the scenario")
    fidelity.add_argument("--out", required=True, type=Path)
    for sub in (net_verbs.add_parser("train", help="train on logs"),
                net_verbs.add_parser("eval", help="evaluate a model on a log")):
        sub.add_argument("--log", action="append", type=Path, default=[],
                         help="actuator log (with sidecar); repeat for several")
        sub.add_argument("--sidecar", type=Path)
        sub.add_argument("--anymal", type=Path,
                         help="a folder of ANYmal windows instead of --log")
        sub.add_argument("--out", required=True, type=Path)
        if sub.prog.endswith("train"):
            sub.add_argument("--history", default="0,0.01,0.02",
                             help="s, comma-separated delays")
            sub.add_argument("--hidden", default="32,32,32",
                             help="units per hidden layer, comma-separated")
            sub.add_argument("--epochs", type=int, default=400)
            sub.add_argument("--batch-size", type=int, default=256)
            sub.add_argument("--seed", type=int, default=0)
        else:
            sub.add_argument("--model", required=True, type=Path)
            sub.add_argument("--joint", help="the joint to evaluate in a log of "
                                             "several")
            sub.add_argument("--tail", type=float, default=0.0,
                             help="evaluate on this last fraction of the log only")
            sub.add_argument("--nominal-kp", type=float, help="N·m/rad")
            sub.add_argument("--nominal-kd", type=float, help="N·m·s/rad")

    compare = verbs.add_parser(
        "compare", help="the impedance loop against the QP baseline: contact "
                        "experiment and tracking task")
    compare.add_argument("name", choices=["contact-1d"])
    compare.add_argument("--controllers", default="impedance,qp",
                         help="comma-separated: impedance, qp")
    compare.add_argument("--duration", type=float,
                         help="s, of the contact experiment (default 15)")
    compare.add_argument("--out", required=True, type=Path)

    tune = verbs.add_parser(
        "tune", help="Bayesian-optimisation tuning of the contact experiment's gains")
    tune.add_argument("name", choices=["contact-1d"])
    tune.add_argument("--controller", default="impedance", choices=["impedance", "qp"])
    tune.add_argument("--budget", type=int, default=30, help="evaluations")
    tune.add_argument("--initial", type=int, default=10, help="Sobol points first")
    tune.add_argument("--batch", type=int, default=1, help="points per round")
    tune.add_argument("--repeats", type=int, default=1, help="evaluations per point")
    tune.add_argument("--acquisition", default="ucb", choices=["ucb", "qlognei"])
    tune.add_argument("--beta", type=float, default=2.0, help="UCB's β")
    tune.add_argument("--seed", type=int, default=0)
    tune.add_argument("--backend", default="local", choices=["local", "ray"])
    tune.add_argument("--address", help="HOST:PORT of a Ray cluster (default: a "
                                        "local one)")
    tune.add_argument("--workers", type=int, default=1,
                      help="local processes (or Ray CPUs of a local cluster)")
    tune.add_argument("--duration", type=float, help="s per run (default 15)")
    tune.add_argument("--recheck", type=int, default=5,
                      help="fresh seeds to re-check the best point on")
    tune.add_argument("--resume", action="store_true",
                      help="continue the run stored in --out")
    tune.add_argument("--out", required=True, type=Path)

    crawler = verbs.add_parser("crawler", help="the magnetic crawler: PPO velocity "
                                               "control and its evaluation")
    crawler_verbs = crawler.add_subparsers(dest="crawler_verb", required=True)
    train = crawler_verbs.add_parser("train", help="train PPO (resumes from the "
                                                   "latest checkpoint in --out)")
    train.add_argument("--env", default="ideal",
                       help="variant: ideal, noisy, wall-noisy, tether-constant, "
                            "tether-impulse, tether-sinusoidal")
    train.add_argument("--residual", action="store_true",
                       help="learn a correction to IVK")
    train.add_argument("--steps", type=int, required=True, help="environment steps")
    train.add_argument("--workers", type=int, default=1,
                       help="subprocess envs (on 2 cores one is faster: benchmarks/"
                            "crawler_env_cost.py)")
    train.add_argument("--checkpoint-every", type=int, default=10_000)
    train.add_argument("--seed", type=int, default=0)
    train.add_argument("--gamma", type=float,
                       help="discount (default 0.9; the seed's: 0.99; a resumed run "
                            "keeps its own)")
    train.add_argument("--lr-schedule", default="linear", choices=["linear", "constant"],
                       help="learning rate 1e-3 decaying to 0 over --steps, or held "
                            "(the seed's)")
    train.add_argument("--out", required=True, type=Path)
    log = crawler_verbs.add_parser("log", help="drive the crawler under IVK through "
                                               "random commands and log it")
    log.add_argument("--env", default="tether-constant",
                     help="the variant whose crawler drives (its tether, noise...)")
    log.add_argument("--duration", type=float, default=120.0, help="s")
    log.add_argument("--seed", type=int, default=0)
    log.add_argument("--out", required=True, type=Path, help=".csv or .parquet")
    export = crawler_verbs.add_parser("export", help="write a trained policy's actor "
                                                     "as policy.onnx in its folder")
    export.add_argument("--policy", required=True, type=Path)
    reward = crawler_verbs.add_parser("reward", help="the deterministic mean reward of "
                                                     "each checkpoint of a training")
    reward.add_argument("--policy", required=True, type=Path, help="a trained folder")
    reward.add_argument("--env", default="ideal")
    reward.add_argument("--steps", type=int, default=10_000,
                        help="environment steps per checkpoint (a command every 250)")
    reward.add_argument("--seed", type=int, default=0)
    reward.add_argument("--threshold", type=float, default=0.9,
                        help="report the first checkpoint at this mean reward")
    reward.add_argument("--out", required=True, type=Path, help=".csv")
    evaluate = crawler_verbs.add_parser("eval", help="RMSE over a grid of commands")
    evaluate.add_argument("--policy", required=True, help="a trained folder or 'ivk'")
    evaluate.add_argument("--env", default="ideal")
    evaluate.add_argument("--grid", type=int, default=21)
    evaluate.add_argument("--settle", type=int, default=50)
    evaluate.add_argument("--steps", type=int, default=200)
    evaluate.add_argument("--checkpoint", type=int,
                          help="steps of one of the policy's checkpoints to evaluate "
                               "instead of its final policy")
    evaluate.add_argument("--seed", type=int, default=0,
                          help="the first cell's seed (headings, caster, noise)")
    evaluate.add_argument("--against", type=Path,
                          help="another eval's folder: comparison.png on shared scales")
    evaluate.add_argument("--out", required=True, type=Path)

    experiment = verbs.add_parser("experiment", help="run a named experiment")
    experiment.add_argument("name", choices=["contact-1d"])
    experiment.add_argument("--params", type=Path,
                            help="YAML of scenario fields to override")
    experiment.add_argument("--duration", type=float, help="s (default 15)")
    experiment.add_argument("--controller", default="impedance",
                            choices=["impedance", "qp"],
                            help="the seed's impedance loop or the QP baseline")
    experiment.add_argument("--no-braking", action="store_true",
                            help="the vanilla regulator of eq. 2.17")
    experiment.add_argument("--meshcat", action="store_true",
                            help="also serve the scene live on localhost")
    experiment.add_argument("--out", required=True, type=Path)
    return parser


def _Run(scenario, args):
    from pydrake.geometry import Meshcat, MeshcatParams
    from tqdm import tqdm

    from drakeloop.diagrams.contact_experiment import RunContact1d
    from drakeloop.diagrams.outputs import WriteContactOutputs
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    if args.meshcat:
        print(f"Meshcat is live at {meshcat.web_url()}", flush=True)
    with tqdm(total=scenario.duration, unit="sim s", desc="contact-1d",
              bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}]") as bar:
        run = RunContact1d(
            scenario, meshcat=meshcat, controller=getattr(args, "controller",
                                                          "impedance"),
            progress=lambda t: bar.update(t - bar.n))
    written = WriteContactOutputs(run, args.out, meshcat=meshcat)
    print(json.dumps(run.metrics.AsDict() | {"cost": run.cost}, indent=2))
    print(f"outputs in {args.out.resolve()}:")
    for path in written:
        print(f"  {path.name}")
    if args.meshcat:
        input("Meshcat stays up; press Enter to quit. ")


def _FindJointScenario(name_or_path, overlay=None):
    from drakeloop.diagrams.joint_scenario import LoadJointScenario
    from drakeloop.diagrams.scenario import ScenarioPath
    return LoadJointScenario(ScenarioPath(name_or_path), overlay=overlay)


def _DiffDriveGap(args, path) -> int:
    from drakeloop.diagrams.diff_drive_scenario import LoadDiffDriveScenario
    from drakeloop.logs import ReadRuns
    from drakeloop.optimisation.gap.diff_drive import RunDiffDriveGap
    from drakeloop.optimisation.gap.diff_drive_report import WriteDiffDriveOutputs
    from drakeloop.optimisation.gap.workflow import GapSettings
    if args.heldout_log or args.mode != "inverse":
        raise ValueError("--heldout-log and --mode are for joint scenarios; a "
                         "diff-drive gap holds out its last runs or its log's tail")
    scenario = LoadDiffDriveScenario(path)
    logs = [run for p in args.log for run in ReadRuns(p, args.sidecar)]
    settings = GapSettings(library=tuple(args.effects.split(","))
                           if args.effects else ())
    result = RunDiffDriveGap(scenario, logs, settings)
    command = "drakeloop " + " ".join(sys.argv[1:]) if sys.argv else ""
    written = WriteDiffDriveOutputs(result, args.out, command=command)
    report = result.report
    print(f"result: {report['result']}")
    for effect in report["effects"]:
        values = ", ".join(f"{k} = {v['value']:.4g} {v['unit']}"
                           for k, v in effect["parameters"].items())
        print(f"  {effect['name']} on {effect['target']}: {values}")
    e = report["relative_error"]
    print(f"relative error: {e['before']:.3f} -> {e['after']:.3f} (fitted), "
          f"{e['heldout_before']:.3f} -> {e['heldout_after']:.3f} (held out)")
    if "final_pose_error" in report:
        f = report["final_pose_error"]["heldout"]
        print(f"held-out runs ({f['before']['runs']}): final position error "
              f"{f['before']['position']:.3f} -> {f['after']['position']:.3f} m, "
              f"yaw {f['before']['yaw']:.4f} -> {f['after']['yaw']:.4f} rad")
    print(f"report: {written[-1].resolve()}")
    return 0


def _Gap(args, logs=None, scenario=None) -> int:
    from tqdm import tqdm

    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.report import WriteGapOutputs
    from drakeloop.optimisation.gap.workflow import GapSettings, RunGap
    if scenario is None:
        from drakeloop.diagrams.diff_drive_scenario import IsDiffDriveScenario
        from drakeloop.diagrams.scenario import ScenarioPath
        if IsDiffDriveScenario(ScenarioPath(args.scenario)):
            return _DiffDriveGap(args, ScenarioPath(args.scenario))
    scenario = scenario or _FindJointScenario(args.scenario)
    logs = logs or [ReadLog(p, args.sidecar) for p in args.log]
    heldout = [ReadLog(p, args.sidecar) for p in getattr(args, "heldout_log", [])]
    settings = GapSettings(
        mode=getattr(args, "mode", "inverse"), workers=args.workers,
        filter_cutoff=getattr(args, "filter_cutoff", None),
        library=tuple(args.effects.split(",")) if getattr(args, "effects", None)
        else ())
    with tqdm(desc="fitting candidates", unit="fit", mininterval=1.0) as bar:
        def Progress(done, total, message):
            bar.total = total
            bar.set_postfix_str(message)
            bar.update(done - bar.n)
        result = RunGap(scenario, logs, settings, heldout_logs=heldout,
                        progress=Progress)
    command = "drakeloop " + " ".join(sys.argv[1:]) if sys.argv else ""
    written = WriteGapOutputs(result, args.out, command=command)
    e = result.report["relative_error"]
    print(f"result: {result.report['result']}")
    for effect in result.report["effects"]:
        values = ", ".join(f"{k} = {v['value']:.4g} {v['unit']}"
                           for k, v in effect["parameters"].items())
        print(f"  {effect['name']} on {effect['target']}: {values}")
    print(f"relative error: {e['before']:.3f} -> {e['after']:.3f} (fitted), "
          f"{e['heldout_before']:.3f} -> {e['heldout_after']:.3f} (held out)")
    for other in result.report["heldout_logs"]:
        print(f"  held-out log {other['log']} ({other['mode']}): "
              f"{other['before']:.3f} -> {other['after']:.3f}")
    print(f"report: {written[-1].resolve()}")
    return 0


def _Demo(args) -> int:
    from drakeloop.diagrams.gap_demo import MakeDemoLog
    from drakeloop.logs import ReadLog
    demo = MakeDemoLog(args.out, seed=args.seed)
    print("hidden in the 'measured' log (the model does not know):")
    for effect in demo.hidden:
        print(f"  {effect.name} on {effect.target}: {effect.parameters}")
    args.scenario = str(demo.scenario_path)
    return _Gap(args, logs=[ReadLog(demo.log_path)])


def _SimulateJoints(args) -> int:
    from drakeloop.diagrams.joint_loop import (
        CreateLoopContext,
        MakeJointLoop,
        MultisineReference,
        SimulateJointLoop,
    )
    from drakeloop.logs import WriteLog
    scenario = _FindJointScenario(args.scenario, overlay=args.effects)
    if args.duration is not None:
        scenario.duration = args.duration
    loop = MakeJointLoop(scenario)
    q0 = MultisineReference(scenario, len(loop.joints)).value(0.0).ravel()
    table, columns = SimulateJointLoop(
        loop, CreateLoopContext(loop, initial_position=q0), scenario.duration)
    path = WriteLog(table, args.out / "log.parquet", columns)
    print(f"log: {path.resolve()} ({len(table)} samples, effects: "
          f"{[e.name + '@' + e.target for e in scenario.effects] or 'none'})")
    return 0


def _KeyValues(pairs) -> dict[str, float]:
    out = {}
    for pair in pairs:
        key, _, value = pair.partition("=")
        try:
            out[key] = float(value)
        except ValueError:
            raise ValueError(f"'{pair}' is not PARAM=NUMBER") from None
    return out


def _ActuatorSeries(args):
    from drakeloop.learning.actuator_net.data import JointSeries, LoadAnymalWindows
    from drakeloop.logs import ReadLog
    if args.anymal is not None:
        return [LoadAnymalWindows(args.anymal)]
    if not args.log:
        raise ValueError("give --log (repeatable) or --anymal")
    return [series for p in args.log for series in JointSeries(ReadLog(p, args.sidecar))]


def _Collect(args):
    if args.scenario is None:
        from drakeloop.diagrams.actuator_stand import CollectStandLog, MakeActuator
        parameters = _KeyValues(args.sea) if args.actuator == "sea" else {}
        return CollectStandLog(
            MakeActuator(args.actuator, 1.0 / args.rate, **parameters),
            programme=args.programme or "gait", duration=args.duration,
            rate=args.rate, seed=args.seed)
    if args.sea:
        raise ValueError("--sea sets the stand's SEA; a scenario's actuator is "
                         "set in its file (actuator.parameters)")
    from drakeloop.diagrams.actuator_excitation import ExciteJoints
    from drakeloop.diagrams.joint_scenario import LoadJointScenario
    from drakeloop.diagrams.scenario import ScenarioPath
    return ExciteJoints(LoadJointScenario(ScenarioPath(args.scenario)),
                        programme=args.programme or "mixed", duration=args.duration,
                        rate=args.rate, seed=args.seed, amplitude=args.amplitude)


def _OneSeries(series, joint):
    names = [s.source.rsplit(":", 1)[-1] for s in series]
    if joint is None and len(series) == 1:
        return series[0]
    if joint in names:
        return series[names.index(joint)]
    raise ValueError(f"--joint: give one of {names}")


def _ActuatorNet(args) -> int:
    if args.net_verb == "collect":
        from drakeloop.logs import WriteLog
        table, columns = _Collect(args)
        print(f"log: {WriteLog(table, args.out, columns).resolve()}")
        return 0
    if args.net_verb == "fidelity":
        from drakeloop.diagrams.joint_scenario import LoadJointScenario
        from drakeloop.diagrams.scenario import ScenarioPath
        from drakeloop.learning.actuator_net.fidelity import (
            CompareActuators,
            PlotFidelity,
        )
        scenario = LoadJointScenario(ScenarioPath(args.scenario))
        if args.duration is not None:
            scenario.duration = args.duration
        result = CompareActuators(scenario, args.model)
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "fidelity.json").write_text(json.dumps(dict(
            rms=result.rms, joints=result.joints,
            joint_rms={k: v.tolist() for k, v in result.joint_rms.items()}),
            indent=2))
        plot = PlotFidelity(result, args.out / "fidelity.png")
        print(f"joint motion against the true actuator: ideal "
              f"{result.rms['ideal']:.4g} rad, net {result.rms['net']:.4g} rad RMS "
              f"({result.rms['ideal'] / result.rms['net']:.2g}× closer)")
        print(f"plot: {plot.resolve()}")
        return 0
    series = _ActuatorSeries(args)
    if args.net_verb == "train":
        from tqdm import tqdm

        from drakeloop.learning.actuator_net.train import Train, TrainSettings
        settings = TrainSettings(
            history=tuple(float(x) for x in args.history.split(",")),
            hidden=tuple(int(x) for x in args.hidden.split(",")),
            epochs=args.epochs, batch_size=args.batch_size, seed=args.seed)
        with tqdm(total=settings.epochs, desc="training", unit="epoch",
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
    from drakeloop.learning.actuator_net.report import WriteEvaluation
    from drakeloop.learning.actuator_net.train import (
        Evaluate,
        FitLinearPd,
        TrainSettings,
    )
    from drakeloop.systems.actuators.actuator_net_model import LoadModel
    model = LoadModel(args.model)
    one = _OneSeries(series, args.joint)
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


def _Crawler(args) -> int:
    from drakeloop.learning.crawler.env import VARIANTS
    if args.crawler_verb == "export":
        from drakeloop.learning.crawler.export import ExportOnnx
        if not (args.policy / "policy.zip").is_file():
            raise FileNotFoundError(f"--policy {args.policy}: no policy.zip in it")
        print(f"wrote {ExportOnnx(args.policy).resolve()}")
        return 0
    if args.env not in VARIANTS:
        raise ValueError(f"--env '{args.env}': known are {sorted(VARIANTS)}")
    if args.crawler_verb == "log":
        from drakeloop.diagrams.crawler_log import DriveCrawler
        if args.out.exists():
            raise FileExistsError(f"--out {args.out} exists; not overwriting it")
        path = DriveCrawler(VARIANTS[args.env], args.out, duration=args.duration,
                            seed=args.seed)
        print(f"wrote {path.resolve()} (and its sidecar); compare it with "
              f"'drakeloop gap --scenario crawler_wall --log {path}'")
        return 0
    if args.crawler_verb == "train":
        from tqdm import tqdm

        from drakeloop.learning.crawler.checkpoints import StepsToReward
        from drakeloop.learning.crawler.train import Train
        with tqdm(total=args.steps, desc="training", unit="step") as bar:
            model = Train(args.env, args.out, args.steps, residual=args.residual,
                          workers=args.workers, seed=args.seed, gamma=args.gamma,
                          learning_rate=args.lr_schedule,
                          checkpoint_every=args.checkpoint_every,
                          progress=lambda n: bar.update(n - bar.n))
        print(f"policy after {model.num_timesteps} steps: "
              f"{(args.out / 'policy.zip').resolve()}")
        reached = StepsToReward(args.out / "training.csv", 0.9)
        print("mean reward 0.9 " + (f"first reached after {reached[0]} steps, "
                                    f"{reached[1]:.0f} s" if reached else
                                    "not reached (training.csv has each rollout's)"))
        return 0
    if args.crawler_verb == "reward":
        from tqdm import tqdm

        from drakeloop.learning.crawler.checkpoints import StepsToReward
        from drakeloop.learning.crawler.evaluation import MeanReward, RewardOverTraining
        from drakeloop.learning.crawler.policy import Policy
        if args.out.exists():
            raise FileExistsError(f"--out {args.out} exists; not overwriting it")
        if not (args.policy / "training.csv").is_file():
            raise FileNotFoundError(f"--policy {args.policy}: no training.csv in it")
        with tqdm(desc="checkpoints", unit="policy") as bar:
            def Progress(done, total):
                bar.total = total
                bar.update(done - bar.n)
            table = RewardOverTraining(args.policy, args.env, steps=args.steps,
                                       seed=args.seed, progress=Progress)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        table.to_csv(args.out, index=False)
        print(table.to_string(index=False))
        ivk = MeanReward(Policy("ivk"), args.env, steps=args.steps, seed=args.seed)
        print(f"IVK on the same commands: {ivk:.4f}")
        reached = StepsToReward(args.out, args.threshold)
        print(f"mean reward {args.threshold} " + (
            f"first reached by the policy after {reached[0]} steps, {reached[1]:.0f} s "
            "of training" if reached else "not reached") + f"; wrote {args.out.resolve()}")
        return 0
    from tqdm import tqdm

    from drakeloop.learning.crawler.evaluation import EvaluateGrid
    from drakeloop.learning.crawler.plots import WriteComparison, WriteEvaluation
    from drakeloop.learning.crawler.policy import Policy
    policy = Policy(args.policy, args.checkpoint)
    with tqdm(total=args.grid ** 2, desc="commands", unit="pair") as bar:
        result = EvaluateGrid(policy, args.env, grid=args.grid, settle=args.settle,
                              steps=args.steps, seed=args.seed,
                              progress=lambda done, total: bar.update(done - bar.n))
    name = "ivk" if policy.variant is None else f"PPO ({policy.variant})"
    if policy.variant not in (None, args.env):  # the seed's section 5.3.3
        name = f"PPO trained on {policy.variant}, cross-evaluated"
    written = WriteEvaluation(result, args.out, f"{name} on {args.env}",
                              dict(policy=str(args.policy), env=args.env,
                                   trained_on=policy.variant,
                                   checkpoint=args.checkpoint, seed=args.seed))
    summary = json.loads(written[0].read_text())
    print(f"RMSE over the grid: linear {summary['rmse_v']:.4g} m/s, angular "
          f"{summary['rmse_w']:.4g} rad/s")
    if args.against is not None:
        other = json.loads((args.against / "evaluation.json").read_text())
        if other["grid"]["v"] != summary["grid"]["v"] or \
                other["grid"]["w"] != summary["grid"]["w"]:
            raise ValueError(f"--against {args.against}: another grid of commands")
        written.append(WriteComparison([other, summary], args.out))
        print(f"{other['title']}: linear {other['rmse_v']:.4g} m/s, angular "
              f"{other['rmse_w']:.4g} rad/s")
    print(f"outputs: {', '.join(str(p.resolve()) for p in written)}")
    return 0


def _Tune(args) -> int:
    from tqdm import tqdm

    from drakeloop.optimisation.bayes_tuner import TunerSettings
    from drakeloop.optimisation.tuning_run import TuneContact
    settings = TunerSettings(budget=args.budget, initial=args.initial,
                             batch=args.batch, repeats=args.repeats,
                             acquisition=args.acquisition, beta=args.beta,
                             seed=args.seed)
    settings.Check()
    with tqdm(total=args.budget, desc="tuning", unit="eval") as bar:
        def Progress(record):
            cost = "failed" if record["status"] != "ok" else f"{record['cost']:.0f}"
            bar.set_postfix_str(f"last {cost}")
            bar.update(1)
        summary = TuneContact(
            args.out, controller=args.controller, settings=settings,
            backend=args.backend, workers=args.workers, address=args.address,
            duration=args.duration, resume=args.resume, recheck=args.recheck,
            progress=Progress)
    best, check, default = (summary["best"], summary["recheck"],
                            summary["default_gains"])
    print(f"best: mean cost {best['mean_cost']:.1f} (evaluations "
          f"{summary['evaluations']}, failed {summary['failed']})")
    print(f"re-check over {check['runs']} fresh seeds: {check['mean']:.1f} ± "
          f"{check['std']:.1f}; default gains on the same seeds: "
          f"{default['mean']:.1f} ± {default['std']:.1f}")
    print(f"outputs: {args.out.resolve()}")
    return 0


def _Compare(args) -> int:
    from drakeloop.diagrams.controller_comparison import (
        CompareControllers,
        IkTable,
        MarkdownTable,
        WriteComparison,
    )
    from drakeloop.diagrams.scenario import FindScenario
    scenario = FindScenario("contact_1d")
    if args.duration is not None:
        scenario.duration = args.duration
    from drakeloop.diagrams.velocity_ik_comparison import CompareVelocityIk
    results = CompareControllers(
        scenario, [c.strip() for c in args.controllers.split(",")],
        progress=lambda message: print(message, flush=True))
    print("velocity IK: a 1 m/s line with 1 rad/s joint limits", flush=True)
    ik = CompareVelocityIk(scenario, speed=1.0, duration=0.4)
    written = WriteComparison(results, args.out, ik)
    print(MarkdownTable({name: r.Row() for name, r in results.items()}))
    print(IkTable(ik))
    print(f"outputs: {', '.join(str(p.resolve()) for p in written)}")
    return 0


def _IsJointScenario(name_or_path) -> bool:
    from drakeloop.diagrams.joint_scenario import IsJointScenarioFile
    from drakeloop.diagrams.scenario import ScenarioPath
    path = ScenarioPath(name_or_path)
    return path.is_file() and IsJointScenarioFile(path)


def main(argv=None) -> int:
    args = _Parser().parse_args(argv)
    from drakeloop.errors import LogError, ScenarioError, SimulationDiverged
    try:
        if args.verb == "gap":
            return _Gap(args)
        if args.verb == "demo":
            return _Demo(args)
        if args.verb == "actuator-net":
            return _ActuatorNet(args)
        if args.verb == "compare":
            return _Compare(args)
        if args.verb == "tune":
            return _Tune(args)
        if args.verb == "crawler":
            return _Crawler(args)
        if args.verb == "simulate" and _IsJointScenario(args.scenario):
            return _SimulateJoints(args)
    except (ScenarioError, LogError, FileNotFoundError, ValueError) as e:
        print(f"drakeloop: error: {e}", file=sys.stderr)
        return 2
    except SimulationDiverged as e:
        print(f"drakeloop: {e}", file=sys.stderr)
        return 3
    return _MainContact(args)


def _MainContact(args) -> int:
    from drakeloop.diagrams.scenario import (
        FindScenario,
        LoadScenario,
        ValidateScenario,
    )
    from drakeloop.errors import ScenarioError, SimulationDiverged
    try:
        if args.verb == "simulate":
            scenario = FindScenario(args.scenario)
            if args.effects is not None:
                from drakeloop.diagrams.effects_overlay import LoadEffectsOverlay
                scenario.effects = [*scenario.effects,
                                    *LoadEffectsOverlay(args.effects)]
        else:
            scenario = FindScenario("contact_1d")
            if args.params is not None:
                scenario = LoadScenario(args.params, base=scenario)
            if args.no_braking:
                scenario.impedance.use_braking = False
        if args.duration is not None:
            scenario.duration = args.duration
        ValidateScenario(scenario)
        _Run(scenario, args)
    except (ScenarioError, FileNotFoundError, ValueError) as e:
        print(f"drakeloop: error: {e}", file=sys.stderr)
        return 2
    except SimulationDiverged as e:
        print(f"drakeloop: {e}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
