"""`drakeloop insertion train|eval|compare`: a residual policy for the
peg-in-hole insertion trained with PPO (`learning.insertion.train`), and
episodes of the nominal insertion or of a trained policy on it
(`learning.insertion.evaluation`, in worker processes or on Ray with `--workers`,
`--backend`) with the scenario's randomisation drawn for each: their success
rate, insertion time and peak force in episodes.csv (kept as it goes),
summary.json, episodes.png and Meshcat recordings of the first success and the
first failure. Two such runs over the same draws are compared episode by
episode with `compare` (`learning.insertion.comparison`)."""

from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import (
    AddBackend,
    AddOutput,
    CheckOutput,
    NonNegativeFloat,
    NonNegativeInt,
    PositiveFloat,
    PositiveInt,
    ProgressBar,
)


def Register(verbs):
    parser = verbs.add_parser("insertion", help="peg-in-hole insertion on the "
                                                "impedance loop (arm6, hydroelastic)")
    sub = parser.add_subparsers(dest="insertion_verb", required=True)
    train = sub.add_parser("train", help="PPO of a residual policy on the nominal "
                                         "insertion (resumes from --out's latest "
                                         "checkpoint)")
    train.add_argument("--steps", type=NonNegativeInt, required=True,
                       help="PPO's environment steps (0.1 s each); 0 with "
                            "--demonstrator: its clone alone")
    train.add_argument("--scenario", default="insertion",
                       help="an InsertionStation scenario (default insertion, the "
                            "peg; insertion_gear the gear stage); a resumed run must "
                            "ask for what it had")
    train.add_argument("--no-randomise", action="store_true",
                       help="train at the scenario's nominal values (default: its "
                            "randomisation at each reset)")
    train.add_argument("--curriculum", action="store_true",
                       help="widen the randomisation as training goes on "
                            "(k = 0.3^(r^i), i = steps // 256)")
    train.add_argument("--curriculum-rate", type=PositiveFloat,
                       help="r in (0, 1] (default 0.997, the ANYmal slides'; 0.95 "
                            "reaches k = 0.9 at i = 48); a resumed run keeps its own")
    train.add_argument("--curriculum-exempt", type=_Paths, default=[],
                       metavar="PATH[,PATH]",
                       help="with --curriculum: randomise paths it leaves at their "
                            "full range (e.g. hole.offset_x,hole.offset_y: the "
                            "task's own uncertainty); a resumed run keeps its own")
    train.add_argument("--curriculum-penalties", choices=("scaled", "fixed"),
                       help="with --curriculum: the end's force penalties times k "
                            "too (default, as the ANYmal slides' constraints), or at "
                            "their full weight throughout; a resumed run keeps its own")
    train.add_argument("--force-penalty", type=NonNegativeFloat, default=1.0,
                       metavar="W",
                       help="the end's penalty per N of the episode's mean force "
                            "(default 1, the cobot thesis' eq. 4.4); a resumed run "
                            "keeps its own")
    train.add_argument("--peak-force-penalty", type=NonNegativeFloat, default=0.0,
                       metavar="W",
                       help="the end's penalty per N of the episode's peak force "
                            "(its largest 10 ms mean, as eval reports it; default 0); "
                            "a resumed run keeps its own")
    train.add_argument("--variable-impedance", action="store_true",
                       help="the policy also sets the translational stiffness "
                            "(×1/2 to ×2 per axis, the damping ratio kept); a "
                            "resumed run must ask for what it had")
    train.add_argument("--lr-schedule", choices=("success", "constant"),
                       default="success",
                       help="PPO's learning rate: from 3e-4 falling as the last "
                            "100 episodes succeed (default; the cobot thesis' "
                            "4.4.2), or constant 3e-4; a resumed run keeps its own")
    train.add_argument("--demonstrator", choices=("slow-landing",),
                       help="clone this scripted residual (the policy's mean and its "
                            "value) before PPO: slow-landing halves the descent over "
                            "the last 4 mm; a resumed run must ask for what it had")
    train.add_argument("--demonstration-episodes", type=PositiveInt, metavar="N",
                       help="with --demonstrator: its episodes to clone (default 32)")
    train.add_argument("--exploration-std", type=PositiveFloat, metavar="S",
                       help="PPO's initial std of each action, of its ±1 range "
                            "(default e^-2 = 0.135; a clone's fine-tuning may want "
                            "less); a resumed run must ask for what it had")
    train.add_argument("--workers", type=PositiveInt, default=1,
                       help="environments, in subprocesses or Ray actors")
    AddBackend(train)
    train.add_argument("--checkpoint-every", type=PositiveInt, default=2048,
                       help="environment steps between checkpoints")
    train.add_argument("--seed", type=NonNegativeInt, default=0,
                       help="seed of the policy's weights and the environments")
    AddOutput(train, resume=True, help="output folder; a folder of an earlier run "
              "is resumed from its latest checkpoint")
    train.set_defaults(run=_Train)
    evaluate = sub.add_parser("eval", help="episodes with the scenario's randomisation "
                                           "drawn for each; success, time, peak force")
    evaluate.add_argument("--scenario", default="insertion",
                          help="an InsertionStation scenario (default insertion)")
    _scenario_options.Add(evaluate)
    evaluate.add_argument("--policy", default="nominal",
                          help="'nominal' (the search and insertion alone) or a "
                               "folder of 'insertion train' (its residual on top)")
    evaluate.add_argument("--episodes", type=PositiveInt, default=20,
                          help="how many (default 20; about 10 s each here)")
    evaluate.add_argument("--seed", type=NonNegativeInt, default=0,
                          help="episode i draws with seed + i")
    evaluate.add_argument("--stiffness-scale", type=PositiveFloat, default=1.0,
                          help="multiplies the fixture's hydroelastic modulus as drawn")
    evaluate.add_argument("--friction", type=float,
                          help="the fixture's friction, instead of the drawn one")
    evaluate.add_argument("--no-randomise", action="store_true",
                          help="every episode at the scenario's own values")
    evaluate.add_argument("--workers", type=PositiveInt, default=1,
                          help="episodes run at once (local processes or Ray CPUs)")
    AddBackend(evaluate)
    evaluate.add_argument("--no-recordings", action="store_true",
                          help="skip the Meshcat recordings (success.html and "
                               "failure.html: the first of each, run again)")
    AddOutput(evaluate)
    evaluate.add_argument("--resume", action="store_true",
                          help="continue a stopped evaluation in --out (its run.json, "
                               "episodes.csv and logs/): only the episodes it lacks "
                               "are run; the settings must be its own, --episodes may "
                               "be more")
    evaluate.set_defaults(run=_Evaluate)
    compare = sub.add_parser("compare", help="two eval runs over the same draws, "
                                             "episode by episode: success and peak "
                                             "force, with paired tests")
    compare.add_argument("--baseline", type=Path, required=True,
                         help="a folder of 'insertion eval' (e.g. the nominal's)")
    compare.add_argument("--candidate", type=Path, required=True,
                         help="a folder of 'insertion eval' over the same draws "
                              "(e.g. a policy's)")
    AddOutput(compare)
    compare.set_defaults(run=_Compare)


def _Paths(text: str) -> list[str]:
    """A comma-separated list of scenario paths."""
    return [p for p in text.split(",") if p]


def _Train(args) -> int:
    from drakeloop.learning.insertion.train import Train
    CheckOutput(args.out, force=True)  # resumed, not refused: only writable
    with ProgressBar(total=args.steps, desc="training", unit="step") as bar:
        model = Train(args.out, args.steps, randomise=not args.no_randomise,
                      curriculum=args.curriculum,
                      curriculum_rate=args.curriculum_rate,
                      curriculum_exempt=args.curriculum_exempt,
                      curriculum_penalties=args.curriculum_penalties,
                      force_penalty=args.force_penalty,
                      peak_force_penalty=args.peak_force_penalty,
                      variable_impedance=args.variable_impedance,
                      workers=args.workers,
                      seed=args.seed, checkpoint_every=args.checkpoint_every,
                      learning_rate=args.lr_schedule, demonstrator=args.demonstrator,
                      demonstration_episodes=args.demonstration_episodes,
                      exploration_std=args.exploration_std,
                      backend=args.backend,
                      address=args.address, scenario=args.scenario,
                      progress=lambda n: bar.update(n - bar.n))
    print(f"policy after {model.num_timesteps} steps: {args.out.resolve()} "
          + ("(training.csv has each rollout's reward and successes)" if model.num_timesteps
             else "(the clone of its demonstrations: demonstrations.json)"))
    return 0


def _Evaluate(args) -> int:
    from drakeloop.diagrams.insertion.insertion_station import InsertionStation
    from drakeloop.errors import InputError
    from drakeloop.learning.insertion.evaluation_run import (
        EvaluateInsertion,
        SummaryLine,
    )
    scenario = _scenario_options.Load(args)
    if not isinstance(scenario.setup, InsertionStation):
        raise _scenario_options.NotFor(scenario, "insertion eval", (InsertionStation,))
    if args.friction is not None and not 0.0 <= args.friction < float("inf"):
        raise InputError(f"--friction must be a finite number >= 0, got {args.friction}")
    if args.force and args.resume:
        raise InputError("--force and --resume: give one (--force starts over, "
                         "--resume continues)")
    CheckOutput(args.out, force=args.force or args.resume)
    with ProgressBar(total=args.episodes, desc="insertion eval", unit="episode") as bar:
        def Started(done):
            if args.resume:
                print(f"resuming: {done} of {args.episodes} episodes done")
            bar.update(done)
        summary = EvaluateInsertion(
            scenario, args.policy, args.out, args.episodes, args.seed,
            randomise=not args.no_randomise, stiffness_scale=args.stiffness_scale,
            friction=args.friction, resume=args.resume, backend=args.backend,
            workers=args.workers, address=args.address,
            recordings=not args.no_recordings, on_start=Started,
            on_episode=lambda: bar.update(1))
    print(f"{SummaryLine(summary)}; {args.out.resolve()}")
    return 0


def _Compare(args) -> int:
    import json

    from drakeloop.learning.insertion.comparison import (
        ComparePeakForces,
        ComparisonLines,
        PairEpisodes,
        PlotComparison,
        ReadEpisodes,
    )
    tables = ReadEpisodes(args.baseline), ReadEpisodes(args.candidate)
    baseline, candidate = PairEpisodes(*tables, names=(str(args.baseline),
                                                       str(args.candidate)))
    CheckOutput(args.out, force=args.force)
    result = dict(baseline=str(args.baseline), candidate=str(args.candidate),
                  unpaired_episodes=[len(t) - len(baseline) for t in tables],
                  **ComparePeakForces(baseline, candidate))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "comparison.json").write_text(json.dumps(result, indent=2) + "\n")
    PlotComparison(baseline, candidate, args.out / "comparison.png")
    print("\n".join(ComparisonLines(result)))
    if any(result["unpaired_episodes"]):
        print(f"left out, in one run only: {result['unpaired_episodes'][0]} of the "
              f"baseline's, {result['unpaired_episodes'][1]} of the candidate's")
    print(f"outputs: {(args.out / 'comparison.json').resolve()}, "
          f"{(args.out / 'comparison.png').resolve()}")
    return 0
