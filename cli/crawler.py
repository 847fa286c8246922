"""`drakeloop crawler train|log|export|reward|eval`: PPO velocity control of the
magnetic crawler (its six variants are scenario files `crawler_<variant>`), its
logs, its ONNX export and its evaluation against IVK."""

import json
from pathlib import Path

from drakeloop.cli._common import (
    AddOutput,
    CheckOutput,
    NonNegativeInt,
    PositiveFloat,
    PositiveInt,
    ProgressBar,
)
from drakeloop.errors import InputError

VARIANTS = ("ideal", "noisy", "wall-noisy", "tether-constant", "tether-impulse",
            "tether-sinusoidal", "randomised")  # = learning.crawler.env.VARIANTS
                                                 # (tests/test_cli.py)


def Register(verbs):
    parser = verbs.add_parser("crawler", help="the magnetic crawler: PPO velocity "
                                              "control and its evaluation")
    sub = parser.add_subparsers(dest="crawler_verb", required=True)
    env = dict(choices=VARIANTS, help="the variant (scenario assets/scenarios/"
                                      "crawler_<variant>.yaml)")

    train = sub.add_parser("train", help="train PPO (resumes from the latest "
                                         "checkpoint in --out)")
    train.add_argument("--env", default="ideal", **env)
    train.add_argument("--residual", action="store_true",
                       help="learn a correction to IVK")
    train.add_argument("--steps", type=PositiveInt, required=True, help="environment steps")
    train.add_argument("--workers", type=PositiveInt, default=1,
                       help="subprocess envs (on 2 cores one is faster: benchmarks/"
                            "crawler_env_cost.py)")
    train.add_argument("--checkpoint-every", type=PositiveInt, default=10_000,
                       help="environment steps between checkpoints")
    train.add_argument("--curriculum", action="store_true",
                       help="widen the variant's randomisation as training goes on "
                            "(k = 0.3^(0.997^i), i = steps // 512: the ANYmal "
                            "slides' rule)")
    train.add_argument("--seed", type=int, default=0,
                       help="seed of the policy's weights and the environments")
    train.add_argument("--gamma", type=PositiveFloat,
                       help="discount (default 0.9; the seed's: 0.99; a resumed run "
                            "keeps its own)")
    train.add_argument("--lr-schedule", default="linear",
                       choices=["linear", "constant"],
                       help="learning rate 1e-3 decaying to 0 over --steps, or held "
                            "(the seed's)")
    AddOutput(train, resume=True, help="output folder; a folder of an earlier run "
              "is resumed from its latest checkpoint")
    train.set_defaults(run=_Train)

    log = sub.add_parser("log", help="drive the crawler under IVK through random "
                                     "commands and log it")
    log.add_argument("--env", default="tether-constant", **env)
    log.add_argument("--duration", type=PositiveFloat, default=120.0, help="s")
    log.add_argument("--seed", type=int, default=0,
                     help="seed of the environment (heading, caster, noise)")
    AddOutput(log, file=True, help=".csv or .parquet (its sidecar .yaml beside it)")
    log.set_defaults(run=_Log)

    export = sub.add_parser("export", help="write a trained policy's actor as "
                                           "policy.onnx in its folder")
    export.add_argument("--policy", required=True, type=Path,
                        help="a folder written by 'crawler train'")
    export.set_defaults(run=_Export)

    reward = sub.add_parser("reward", help="the deterministic mean reward of each "
                                           "checkpoint of a training")
    reward.add_argument("--policy", required=True, type=Path, help="a trained folder")
    reward.add_argument("--env", default="ideal", **env)
    reward.add_argument("--steps", type=PositiveInt, default=10_000,
                        help="environment steps per checkpoint (a command every 250)")
    reward.add_argument("--seed", type=int, default=0,
                        help="seed of the first episode's environment")
    reward.add_argument("--threshold", type=float, default=0.9,
                        help="report the first checkpoint at this mean reward")
    AddOutput(reward, file=True, help=".csv")
    reward.set_defaults(run=_Reward)

    evaluate = sub.add_parser("eval", help="RMSE over a grid of commands")
    evaluate.add_argument("--policy", required=True, help="a trained folder or 'ivk'")
    evaluate.add_argument("--env", default="ideal", **env)
    evaluate.add_argument("--grid", type=PositiveInt, default=21,
                          help="commands per axis (v and ω)")
    evaluate.add_argument("--settle", type=NonNegativeInt, default=50,
                          help="steps before scoring each command")
    evaluate.add_argument("--steps", type=PositiveInt, default=200,
                          help="steps scored per command")
    evaluate.add_argument("--checkpoint", type=int,
                          help="steps of one of the policy's checkpoints to evaluate "
                               "instead of its final policy")
    evaluate.add_argument("--seed", type=int, default=0,
                          help="the first cell's seed (headings, caster, noise)")
    evaluate.add_argument("--against", type=Path,
                          help="another eval's folder: comparison.png on shared scales")
    AddOutput(evaluate)
    evaluate.set_defaults(run=_Evaluate)


def _Train(args) -> int:
    from drakeloop.learning.crawler.checkpoints import StepsToReward
    from drakeloop.learning.crawler.train import Train
    CheckOutput(args.out, force=True)  # resumed, not refused: only writable
    with ProgressBar(total=args.steps, desc="training", unit="step") as bar:
        model = Train(args.env, args.out, args.steps, residual=args.residual,
                      workers=args.workers, seed=args.seed, gamma=args.gamma,
                      learning_rate=args.lr_schedule,
                      checkpoint_every=args.checkpoint_every,
                      curriculum=args.curriculum,
                      progress=lambda n: bar.update(n - bar.n))
    print(f"policy after {model.num_timesteps} steps: "
          f"{(args.out / 'policy.zip').resolve()}")
    reached = StepsToReward(args.out / "training.csv", 0.9)
    print("mean reward 0.9 " + (f"first reached after {reached[0]} steps, "
                                f"{reached[1]:.0f} s" if reached else
                                "not reached (training.csv has each rollout's)"))
    return 0


def _Log(args) -> int:
    from drakeloop.diagrams.crawler.crawler_log import DriveCrawler
    from drakeloop.learning.crawler.env import VARIANTS as PARAMS
    from drakeloop.logs import SidecarPath
    CheckOutput(args.out, force=args.force, file=True, also=[SidecarPath(args.out)],
                suffixes=(".parquet", ".csv"))
    path = DriveCrawler(PARAMS[args.env], args.out, duration=args.duration,
                        seed=args.seed)
    print(f"wrote {path.resolve()} (and its sidecar); compare it with "
          f"'drakeloop gap --scenario crawler_wall --log {path}'")
    return 0


def _Export(args) -> int:
    from drakeloop.learning.crawler.export import ExportOnnx
    print(f"wrote {ExportOnnx(args.policy).resolve()}")
    return 0


def _Reward(args) -> int:
    from drakeloop.learning.crawler.checkpoints import StepsToReward
    from drakeloop.learning.crawler.evaluation import MeanReward, RewardOverTraining
    from drakeloop.learning.crawler.policy import Policy
    CheckOutput(args.out, force=args.force, file=True, suffixes=(".csv",))
    if not (args.policy / "training.csv").is_file():
        raise FileNotFoundError(f"--policy {args.policy}: no training.csv in it")
    with ProgressBar(desc="checkpoints", unit="policy") as bar:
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


def _Evaluate(args) -> int:
    from drakeloop.learning.crawler.evaluation import EvaluateGrid
    from drakeloop.learning.crawler.plots import WriteComparison, WriteEvaluation
    from drakeloop.learning.crawler.policy import Policy
    other = None
    if args.against is not None:
        other = json.loads((args.against / "evaluation.json").read_text())
    policy = Policy(args.policy, args.checkpoint)
    CheckOutput(args.out, force=args.force)
    with ProgressBar(total=args.grid ** 2, desc="commands", unit="pair") as bar:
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
    if other is not None:
        if other["grid"]["v"] != summary["grid"]["v"] or \
                other["grid"]["w"] != summary["grid"]["w"]:
            raise InputError(f"--against {args.against}: another grid of commands")
        written.append(WriteComparison([other, summary], args.out))
        print(f"{other['title']}: linear {other['rmse_v']:.4g} m/s, angular "
              f"{other['rmse_w']:.4g} rad/s")
    print(f"outputs: {', '.join(str(p.resolve()) for p in written)}")
    return 0
