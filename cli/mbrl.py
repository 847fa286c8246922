"""`drakeloop mbrl train|eval`: model-based RL with a learned dynamics model on
the soft quadruped (`learning.mbrl`): data aggregation with a shooting or CEM
MPC, and the trained MPC against the open-loop benchmark gait."""

from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import (
    AddBackend,
    AddOutput,
    CheckOutput,
    NonNegativeInt,
    PositiveInt,
    ProgressBar,
)
from drakeloop.errors import InputError

# learning.mbrl.env.ENV_IDS, written out so that --help imports no Drake (tested)
ENVS = ("drakeloop/SoftQuadruped-v0", "drakeloop/SoftQuadrupedContinuous-v0")


def _Widths(text: str) -> tuple[int, ...]:
    """An argparse type: comma-separated layer widths >= 1."""
    import argparse
    try:
        widths = tuple(int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"give widths like 300 or 200,200, got '{text}'") from None
    if not widths or min(widths) < 1:
        raise argparse.ArgumentTypeError(f"widths must be >= 1, got '{text}'")
    return widths


def Register(verbs):
    parser = verbs.add_parser("mbrl", help="model-based RL: learn a dynamics model, "
                                           "plan with it (soft quadruped)")
    sub = parser.add_subparsers(dest="mbrl_verb", required=True)

    train = sub.add_parser("train", help="random episodes, then iterations of fitting "
                                         "the model and running its MPC (resumable)")
    train.add_argument("--env", default=ENVS[0], choices=ENVS,
                       help="binary valves (default) or duty cycles")
    train.add_argument("--scenario", help="a SoftQuadrupedStation scenario (default "
                                          "soft_quadruped)")
    _scenario_options.Add(train)
    train.add_argument("--iterations", type=NonNegativeInt, default=5,
                       help="model fits, each followed by MPC episodes (default 5)")
    train.add_argument("--planner", choices=("shooting", "cem"), default="shooting",
                       help="random shooting (default, the seed's) or the "
                            "cross-entropy method at equal model evaluations")
    train.add_argument("--model", choices=("mlp", "ensemble"), default="mlp",
                       help="one MLP (default) or a probabilistic ensemble of 5 (PETS)")
    train.add_argument("--random-episodes", type=PositiveInt, default=10,
                       help="episodes of the random policy first (default 10)")
    train.add_argument("--episodes", type=PositiveInt, default=5,
                       help="MPC episodes per iteration (default 5)")
    train.add_argument("--episode-steps", type=PositiveInt, default=300,
                       help="0.35 s control steps per episode (default 300)")
    train.add_argument("--sequences", type=PositiveInt, default=5000,
                       help="action sequences the planner rolls per step (default 5000)")
    train.add_argument("--horizon", type=PositiveInt, default=25,
                       help="steps each sequence looks ahead (default 25)")
    train.add_argument("--hidden", type=_Widths, default=(300,),
                       help="hidden layer widths, comma-separated (default 300)")
    train.add_argument("--epochs", type=PositiveInt, default=60,
                       help="passes over the data per fit (default 60)")
    train.add_argument("--warm-start", action="store_true",
                       help="train each iteration's model on from the last one's "
                            "weights and normalisers (Kahn et al.'s code), not afresh")
    train.add_argument("--seed", type=NonNegativeInt, default=0,
                       help="of the episodes and the model fits (default 0)")
    train.add_argument("--workers", type=PositiveInt, default=1,
                       help="episodes run at once, one process each")
    AddBackend(train)
    train.add_argument("--resume", action="store_true",
                       help="continue the run in --out (what it finished is kept)")
    AddOutput(train, resume=True)
    train.set_defaults(run=_Train)

    evaluate = sub.add_parser("eval", help="the trained MPC and the benchmark gait, "
                                           "episode by episode from the same seeds")
    evaluate.add_argument("--model", required=True, type=Path,
                          help="a run of 'mbrl train' (its last model) or a model folder")
    evaluate.add_argument("--episodes", type=PositiveInt, default=5,
                          help="episodes of each, the MPC and the gait (default 5)")
    evaluate.add_argument("--episode-steps", type=PositiveInt,
                          help="default: the run's")
    evaluate.add_argument("--planner", choices=("shooting", "cem"),
                          help="default: the run's")
    evaluate.add_argument("--sequences", type=PositiveInt, help="default: the run's")
    evaluate.add_argument("--horizon", type=PositiveInt, help="default: the run's")
    evaluate.add_argument("--seed", type=NonNegativeInt, default=1000,
                          help="of the first episode (default 1000, apart from "
                               "training's)")
    AddOutput(evaluate)
    evaluate.set_defaults(run=_Eval)


def _Train(args) -> int:
    from drakeloop.diagrams.quadruped.soft_quadruped_loop import SoftQuadrupedStation
    from drakeloop.learning.mbrl.dynamics import LoadModel
    from drakeloop.learning.mbrl.evaluation import (
        PlotPredictionError,
        PlotRewards,
        PlotValves,
        PredictionError,
    )
    from drakeloop.learning.mbrl.train import (
        CheckRun,
        LoadEpisodes,
        MbrlSettings,
        TrainMbrl,
    )
    scenario = _scenario_options.Load(args, name=args.scenario or "soft_quadruped")
    if not isinstance(scenario.setup, SoftQuadrupedStation):
        raise _scenario_options.NotFor(scenario, "mbrl train", (SoftQuadrupedStation,))
    settings = MbrlSettings(
        env=args.env, iterations=args.iterations, random_episodes=args.random_episodes,
        episodes_per_iteration=args.episodes, episode_steps=args.episode_steps,
        planner=args.planner, model=args.model, sequences=args.sequences,
        horizon=args.horizon, hidden=tuple(args.hidden), epochs=args.epochs,
        warm_start=args.warm_start, seed=args.seed, workers=args.workers,
        backend=args.backend,
        address=args.address).Check()
    CheckOutput(args.out, force=args.resume, resumable=True)
    CheckRun(args.out, settings, scenario.setup, args.resume)
    with ProgressBar(total=settings.iterations + 1, desc="mbrl", unit="iteration") as bar:
        bar.update(0)  # the clock starts with the random episodes
        def Progress(text):
            bar.set_postfix_str(text)
            if "mean return" in text:
                bar.update(1)
        summary = TrainMbrl(args.out, settings, scenario.setup, resume=args.resume,
                            progress=Progress)
    rows = summary["iterations"]
    for row in rows:
        name = "random" if row["iteration"] < 0 else f"iteration {row['iteration']}"
        episodes = f"{row['episodes']} episode" + "s" * (row["episodes"] != 1)
        print(f"{name:>12}: mean return {row['mean']:8.1f} ± {row['std']:.1f} "
              f"({episodes}; fit {row['fit_s']:.0f} s, simulate "
              f"{row['simulate_s']:.0f} s, plan {row['plan_s']:.0f} s)")
    written = [args.out / "summary.json", args.out / "progress.csv"]
    PlotRewards(rows, args.out / "rewards.png")
    written.append(args.out / "rewards.png")
    last = rows[-1]["iteration"]
    folder = args.out / ("random" if last < 0 else f"iteration_{last:02d}")
    observations, actions, _ = LoadEpisodes(folder / "episodes.npz")
    PlotValves({f"{folder.name}, episode 0": actions[0]}, scenario.setup.control_period,
               args.out / "valves.png")
    written.append(args.out / "valves.png")
    if last >= 0:  # the last model on its own iteration's episodes, held out from its fit
        error = PredictionError(LoadModel(folder / "model"), observations, actions,
                                settings.horizon)
        PlotPredictionError(error, args.out / "prediction_error.png")
        written.append(args.out / "prediction_error.png")
        print(f"last model, open loop on its own iteration's episodes: forward "
              f"position error {1000 * error['forward_rms_m'][0]:.2f} mm after 1 step, "
              f"{1000 * error['forward_rms_m'][-1]:.1f} mm after {error['steps'][-1]}")
    for path in written:
        print(f"wrote {path}")
    return 0


def _Eval(args) -> int:
    import json

    from drakeloop.diagrams.quadruped.soft_quadruped_loop import SoftQuadrupedStation
    from drakeloop.learning.mbrl.dynamics import LoadModel
    from drakeloop.learning.mbrl.evaluation import (
        Evaluate,
        LatestModel,
        WriteEvaluation,
    )
    model = LatestModel(args.model)
    LoadModel(model)  # refused here, before any work, if it is not one
    run = model.parent.parent / "run.json"
    try:
        recorded = json.loads(run.read_text()) if run.exists() else {}
        params = SoftQuadrupedStation(**recorded["scenario"]) if "scenario" in recorded \
            else None
    except (json.JSONDecodeError, TypeError) as e:
        raise InputError(f"{run}: not a run record of 'drakeloop mbrl train': {e}") from None
    def Pick(name, default):
        given = getattr(args, name)
        return given if given is not None else recorded.get(name, default)
    episode_steps = Pick("episode_steps", 300)
    CheckOutput(args.out, force=args.force)
    with ProgressBar(total=2 * args.episodes, desc="mbrl eval", unit="episode") as bar:
        bar.update(0)
        def Progress(text):
            bar.set_postfix_str(text)
            bar.update(1)
        result = Evaluate(model, recorded.get("env", ENVS[0]), episodes=args.episodes,
                          episode_steps=episode_steps,
                          planner=Pick("planner", "shooting"),
                          sequences=Pick("sequences", 5000), horizon=Pick("horizon", 25),
                          particles=recorded.get("particles", 5), seed=args.seed,
                          params=params, progress=Progress)
    period = recorded.get("scenario", {}).get("control_period", 0.35)
    for name in ("mpc", "gait"):
        r = result[name]
        cov = "n/a" if r["cov"] is None else f"{r['cov']:.2f}"  # None: a zero mean
        print(f"{name:>5}: mean return {r['mean']:.1f} ± {r['std']:.1f} (COV "
              f"{cov}) over {args.episodes} episodes of {episode_steps} steps")
    if result["mpc_over_gait"] is not None:
        print(f"MPC / benchmark gait: {result['mpc_over_gait']:.2f}")
    for path in WriteEvaluation(result, args.out, period):
        print(f"wrote {path}")
    return 0
