"""`drakeloop tune contact-1d --out DIR`: Bayesian-optimisation tuning (BoTorch)
of the contact experiment's gains, resumable, re-checked on fresh seeds."""

from drakeloop.cli._common import (
    AddBackend,
    AddOutput,
    CheckOutput,
    PositiveFloat,
    PositiveInt,
    ProgressBar,
)
from drakeloop.errors import InputError, ScenarioError


def Register(verbs):
    parser = verbs.add_parser(
        "tune", help="Bayesian-optimisation tuning of the contact experiment's gains")
    parser.add_argument("name", choices=["contact-1d"])
    parser.add_argument("--controller", default="impedance",
                        choices=["impedance", "qp"],
                        help="the controller whose gains are tuned")
    parser.add_argument("--budget", type=PositiveInt, default=30, help="evaluations")
    parser.add_argument("--initial", type=PositiveInt, default=10, help="Sobol points first")
    parser.add_argument("--batch", type=PositiveInt, default=1, help="points per round")
    parser.add_argument("--repeats", type=PositiveInt, default=1,
                        help="evaluations per point")
    parser.add_argument("--acquisition", default="ucb", choices=["ucb", "qlognei"],
                        help="BoTorch acquisition: upper confidence bound or "
                             "log noisy expected improvement")
    parser.add_argument("--beta", type=float, default=2.0, help="UCB's β")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the Sobol points and the trials")
    AddBackend(parser)
    parser.add_argument("--workers", type=PositiveInt, default=1,
                        help="local processes (or Ray CPUs of a local cluster)")
    parser.add_argument("--duration", type=PositiveFloat, help="s per run (default 15)")
    parser.add_argument("--recheck", type=PositiveInt, default=5,
                        help="fresh seeds to re-check the best point on")
    parser.add_argument("--randomise", metavar="SCENARIO",
                        help="tune the expected cost over draws of this scenario's "
                             "`randomise` entries (a name, e.g. contact_1d_randomised, "
                             "or a YAML file), one draw per repeat")
    parser.add_argument("--resume", action="store_true",
                        help="continue the run stored in --out")
    AddOutput(parser, resume=True)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    from drakeloop.optimisation.bayes_tuner import TunerSettings
    from drakeloop.optimisation.tuning_run import TuneContact
    settings = TunerSettings(budget=args.budget, initial=args.initial,
                             batch=args.batch, repeats=args.repeats,
                             acquisition=args.acquisition, beta=args.beta,
                             seed=args.seed)
    settings.Check()
    randomise = None
    if args.randomise is not None:
        from drakeloop.diagrams.scenario import (
            LoadScenario,
            Scenario,
            ScenarioPath,
            ValidateScenario,
        )
        from drakeloop.optimisation.contact_tuning import TuningScenario
        randomise = LoadScenario(args.randomise).randomise
        where = f"--randomise {ScenarioPath(args.randomise)}"
        if not randomise:
            raise InputError(f"{where}: the scenario has no randomise entries")
        try:  # its entries must name the tuning scenario's fields
            ValidateScenario(Scenario(TuningScenario(args.duration), randomise))
        except ScenarioError as e:
            raise ScenarioError(f"{where}: {e}") from None
    CheckOutput(args.out, force=args.resume, resumable=True)
    with ProgressBar(total=args.budget, desc="tuning", unit="eval") as bar:
        def Progress(record):
            cost = "failed" if record["status"] != "ok" else f"{record['cost']:.0f}"
            bar.set_postfix_str(f"last {cost}")
            bar.update(1)
        summary = TuneContact(
            args.out, controller=args.controller, settings=settings,
            backend=args.backend, workers=args.workers, address=args.address,
            duration=args.duration, resume=args.resume, recheck=args.recheck,
            randomise=randomise, progress=Progress)
    best, check, default = (summary["best"], summary["recheck"],
                            summary["default_gains"])
    print(f"best: mean cost {best['mean_cost']:.1f} (evaluations "
          f"{summary['evaluations']}, failed {summary['failed']})")
    fresh = "fresh seeds and scenario draws" if randomise else "fresh seeds"
    print(f"re-check over {check['runs']} {fresh}: {check['mean']:.1f} ± "
          f"{check['std']:.1f}; default gains on the same seeds: "
          f"{default['mean']:.1f} ± {default['std']:.1f}")
    print(f"outputs: {args.out.resolve()}")
    return 0
