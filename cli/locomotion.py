"""`drakeloop locomotion train|eval`: ANYmal C walking to velocity commands,
trained with the ideal actuator or the actuator net in the loop (the ANYmal
actuator-net slides' experiment), and evaluated on a grid of commands."""

from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import AddOutput, CheckOutput, PositiveInt, ProgressBar
from drakeloop.errors import InputError


def Register(verbs):
    parser = verbs.add_parser("locomotion", help="ANYmal C: a walking policy trained "
                                                 "with the actuator net in the loop")
    sub = parser.add_subparsers(dest="locomotion_verb", required=True)

    train = sub.add_parser("train", help="train PPO or TRPO (resumes from the latest "
                                         "checkpoint in --out)")
    train.add_argument("--actuator", required=True, choices=["ideal", "net"],
                       help="the actuator in the loop: ideal PD, or the net")
    train.add_argument("--actuator-model", type=Path,
                       help="with --actuator net: a folder of 'drakeloop actuator-net "
                            "train --anymal ...'")
    train.add_argument("--algorithm", default="ppo", choices=["ppo", "trpo"],
                       help="PPO (SB3) or TRPO (sb3-contrib, the slides'); a resumed "
                            "run must ask for what it had")
    train.add_argument("--steps", type=PositiveInt, required=True, help="environment steps")
    train.add_argument("--envs", type=PositiveInt, default=8,
                       help="environments stepped together (each update sees "
                            "256 steps of each)")
    train.add_argument("--workers", type=PositiveInt, default=1,
                       help="processes: 1 (every environment in this one) or --envs "
                            "(one each: subprocesses, or Ray actors)")
    train.add_argument("--backend", default="local", choices=["local", "ray"],
                       help="where the environments run")
    train.add_argument("--address", help="with --backend ray: the cluster's address "
                                         "(default: a fresh local instance)")
    train.add_argument("--checkpoint-every", type=PositiveInt, default=50_000,
                       help="environment steps between checkpoints")
    train.add_argument("--seed", type=int, default=0,
                       help="seed of the policy's weights and the environments")
    AddOutput(train, resume=True, help="output folder; a folder of an earlier run "
              "is resumed from its latest checkpoint")
    train.set_defaults(run=_Train)

    evaluate = sub.add_parser("eval", help="tracking errors, falls, torque and power "
                                           "over a grid of commands")
    evaluate.add_argument("--policy", required=True, type=Path,
                          help="a folder written by 'locomotion train'")
    evaluate.add_argument("--machine", default="anymal",
                          help="the scenario (a QuadrupedStation) to evaluate on: a name "
                               "in assets/scenarios or a file")
    _scenario_options.Add(evaluate)
    evaluate.add_argument("--episodes", type=PositiveInt, default=20,
                          help="episodes, each holding one command of the grid")
    evaluate.add_argument("--duration", type=float, default=10.0, help="s per episode")
    evaluate.add_argument("--seed", type=int, default=0,
                          help="seed of the first episode (machine, heading)")
    AddOutput(evaluate)
    evaluate.set_defaults(run=_Evaluate)


def _Train(args) -> int:
    from drakeloop.learning.locomotion.train import Train
    if args.address is not None and args.backend != "ray":
        raise InputError("--address is for --backend ray")
    if args.actuator == "net" and args.actuator_model is None:
        raise InputError("--actuator net needs --actuator-model DIR (a folder of "
                         "'drakeloop actuator-net train --anymal ...')")
    if args.actuator == "ideal" and args.actuator_model is not None:
        raise InputError("--actuator-model is for --actuator net")
    CheckOutput(args.out, force=True)  # resumed, not refused: only writable
    with ProgressBar(total=args.steps, desc="training", unit="step") as bar:
        model = Train(args.actuator, args.out, args.steps,
                      actuator_model=args.actuator_model, algorithm=args.algorithm,
                      envs=args.envs, workers=args.workers, seed=args.seed,
                      checkpoint_every=args.checkpoint_every, backend=args.backend,
                      address=args.address, progress=lambda n: bar.update(n - bar.n))
    print(f"policy after {model.num_timesteps} steps: "
          f"{(args.out / 'policy.onnx').resolve()}")
    return 0


def _Evaluate(args) -> int:
    from drakeloop.diagrams.quadruped.quadruped_station import QuadrupedStation
    from drakeloop.learning.locomotion.evaluation import (
        BestAndWorst,
        Evaluate,
        Record,
        Summary,
        WriteEvaluation,
    )
    from drakeloop.learning.locomotion.policy import Policy
    if not args.duration > 2.0:
        raise InputError(f"--duration must be > 2 s (the errors are scored after "
                         f"2 s), got {args.duration}")
    scenario = _scenario_options.Load(args, name=args.machine)
    if not isinstance(scenario.setup, QuadrupedStation):
        raise _scenario_options.NotFor(scenario, "locomotion eval", (QuadrupedStation,))
    policy = Policy(args.policy)
    CheckOutput(args.out, force=args.force)
    with ProgressBar(total=args.episodes, desc="episodes", unit="episode") as bar:
        episodes = Evaluate(policy, scenario.setup, args.episodes, args.duration,
                            args.seed, progress=lambda n: bar.update(n - bar.n))
    written = WriteEvaluation(episodes, args.out, title=f"{args.policy} on "
                              f"{args.machine}")
    best, worst = BestAndWorst(episodes)
    for name, episode in (("best", best), ("worst", worst)):
        written.append(Record(policy, scenario.setup, episode, args.duration,
                              args.out / f"{name}.html"))
    summary = Summary(episodes)["all"]
    print(f"{summary['falls']} falls in {summary['episodes']} episodes; speed error "
          f"{_Format(summary['speed_error'])} m/s, yaw-rate error "
          f"{_Format(summary['yaw_rate_error'])} rad/s (means over the episodes "
          "that did not fall)")
    print(f"outputs: {', '.join(str(p.resolve()) for p in written)}")
    return 0


def _Format(value):
    return "n/a" if value is None else f"{value:.3g}"
