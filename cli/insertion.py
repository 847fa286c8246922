"""`drakeloop insertion eval`: episodes of the peg-in-hole insertion
(`diagrams.insertion_loop`) with the scenario's randomisation drawn for each,
their success rate, insertion time and peak force: episodes.csv (kept as it
goes), summary.json, episodes.png and Meshcat recordings of the first success
and the first failure."""

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import (
    AddOutput,
    CheckOutput,
    NonNegativeInt,
    PositiveFloat,
    PositiveInt,
    ProgressBar,
)


def Register(verbs):
    parser = verbs.add_parser("insertion", help="peg-in-hole insertion on the "
                                                "impedance loop (arm6, hydroelastic)")
    sub = parser.add_subparsers(dest="insertion_verb", required=True)
    evaluate = sub.add_parser("eval", help="episodes with the scenario's randomisation "
                                           "drawn for each; success, time, peak force")
    evaluate.add_argument("--scenario", default="insertion",
                          help="an InsertionStation scenario (default insertion)")
    _scenario_options.Add(evaluate)
    evaluate.add_argument("--policy", default="nominal", choices=("nominal",),
                          help="the reference: the nominal search and insertion (the "
                               "only one so far)")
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
    evaluate.add_argument("--no-recordings", action="store_true",
                          help="skip the Meshcat recordings (success.html and "
                               "failure.html: the first of each, run again)")
    AddOutput(evaluate)
    evaluate.set_defaults(run=Run)


def Run(args) -> int:
    import json

    import numpy as np
    import pandas as pd

    from drakeloop.diagrams.insertion_loop import RunInsertion
    from drakeloop.diagrams.insertion_station import InsertionStation
    from drakeloop.diagrams.scenario import DrawSetup, WithOverrides
    from drakeloop.errors import InputError
    from drakeloop.run_status import MarkRun
    scenario = _scenario_options.Load(args)
    if not isinstance(scenario.setup, InsertionStation):
        raise _scenario_options.NotFor(scenario, "insertion eval", (InsertionStation,))
    if args.friction is not None and not 0.0 <= args.friction < float("inf"):
        raise InputError(f"--friction must be a finite number >= 0, got {args.friction}")
    CheckOutput(args.out, force=args.force)
    setups = []  # every draw checked before the first episode runs
    for episode in range(args.episodes):
        setup, drawn = (scenario.setup, {}) if args.no_randomise else DrawSetup(
            scenario, np.random.default_rng(args.seed + episode))
        overrides = {"fixture.hydroelastic_modulus":
                     setup.fixture.hydroelastic_modulus * args.stiffness_scale}
        if args.friction is not None:
            overrides["fixture.friction"] = args.friction
        setup = WithOverrides(setup, overrides)
        setups.append((setup, {**drawn, **overrides}))
    args.out.mkdir(parents=True, exist_ok=True)
    MarkRun(args.out, "partial", episodes=0)
    rows, paths = [], []
    with ProgressBar(total=args.episodes, desc="insertion eval", unit="episode") as bar:
        for episode, (setup, values) in enumerate(setups):
            run = RunInsertion(setup)
            rows.append(dict(episode=episode, success=run.success,
                             time=run.time if run.success else np.nan,
                             peak_force=run.peak_force, depth=run.depth, **values))
            paths.append((setup, run))
            pd.DataFrame(rows).to_csv(args.out / "episodes.csv", index=False)
            MarkRun(args.out, "partial", episodes=episode + 1)
            bar.update(1)
    table = pd.DataFrame(rows)
    succeeded = table[table.success]
    summary = dict(
        policy=args.policy, episodes=len(table), successes=int(table.success.sum()),
        success_rate=float(table.success.mean()),
        time_median=float(succeeded.time.median()) if len(succeeded) else None,
        peak_force_median=float(table.peak_force.median()),
        peak_force_max=float(table.peak_force.max()))
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    _Plot(paths, args.out / "episodes.png")
    if not args.no_recordings:
        _Record(paths, args.out)
    MarkRun(args.out, "complete", episodes=len(table))
    time = (f", insertion time median {summary['time_median']:.2f} s"
            if summary["time_median"] is not None else "")
    print(f"{args.policy}: {summary['successes']} of {len(table)} episodes in "
          f"({100 * summary['success_rate']:.0f} %){time}, peak force median "
          f"{summary['peak_force_median']:.1f} N, largest "
          f"{summary['peak_force_max']:.1f} N; {args.out.resolve()}")
    return 0


def _Record(paths, out):
    """success.html and failure.html: the first episode of each, run again with
    Meshcat (self-contained recordings; a browser opens them)."""
    from pydrake.geometry import Meshcat, MeshcatParams

    from drakeloop.diagrams.insertion_loop import RunInsertion
    for name, wanted in (("success", True), ("failure", False)):
        setup = next((setup for setup, run in paths if run.success == wanted), None)
        if setup is None:
            continue
        meshcat = Meshcat(MeshcatParams(host="localhost"))
        RunInsertion(setup, meshcat=meshcat)
        (out / f"{name}.html").write_text(meshcat.StaticHtml())


def _Plot(paths, path):
    """The tip's path about the true hole centre (mm) and the interaction force
    over time, one line per episode, green if it succeeded."""
    import matplotlib.pyplot as plt
    import numpy as np

    from drakeloop.diagrams.insertion_station import PEG_RADIUS
    figure, (top, force) = plt.subplots(1, 2, figsize=(11, 4.5))
    for setup, run in paths:
        hole = setup.hole
        centre = np.asarray(hole.position) + [hole.offset_x, hole.offset_y]
        colour = "tab:green" if run.success else "tab:red"
        top.plot(1e3 * (run.log.tip_x - centre[0]), 1e3 * (run.log.tip_y - centre[1]),
                 color=colour, lw=0.8)
        ticked = run.log.t >= setup.controller_period  # as RunInsertion's peak
        force.plot(run.log.t[ticked], run.log.force[ticked], color=colour, lw=0.8)
    clearance = paths[0][0].hole.clearance
    top.add_patch(plt.Circle((0, 0), 1e3 * clearance, fill=False, ls="--",
                             label=f"the tip's centre fits: {1e3 * clearance:g} mm"))
    top.set(xlabel="tip x − hole x (mm)", ylabel="tip y − hole y (mm)",
            aspect="equal", title=f"tip paths (peg radius {1e3 * PEG_RADIUS:g} mm)")
    top.legend(loc="upper right", fontsize=8)
    force.set(xlabel="t (s)", ylabel="interaction force (N)",
              title="force (green: in, red: not in)")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
