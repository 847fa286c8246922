"""`drakeloop experiment contact-1d --out DIR`: the seed's 1-D contact experiment
on the arm (impedance loop or QP baseline): metrics, log, plots, recording."""

import json
from pathlib import Path

from drakeloop.cli import _scenario_options
from drakeloop.cli._common import AddOutput, CheckOutput, ProgressBar


def Register(verbs):
    parser = verbs.add_parser("experiment", help="run a named experiment")
    parser.add_argument("name", choices=["contact-1d"])
    parser.add_argument("--params", type=Path,
                        help="YAML of scenario fields to override")
    _scenario_options.Add(parser)
    parser.add_argument("--duration", type=float, help="s (default 15)")
    parser.add_argument("--controller", default="impedance",
                        choices=["impedance", "qp"],
                        help="the seed's impedance loop or the QP baseline")
    parser.add_argument("--no-braking", action="store_true",
                        help="the vanilla regulator of eq. 2.17")
    parser.add_argument("--meshcat", action="store_true",
                        help="also serve the scene live on localhost")
    AddOutput(parser)
    parser.set_defaults(run=Run)


def Run(args) -> int:
    if args.params is not None and not args.params.is_file():
        raise FileNotFoundError(f"--params {args.params} does not exist")
    text = args.params.read_text() if args.params is not None else ""
    from drakeloop.diagrams.scenario import LoadScenario
    overrides = list(args.overrides)
    if args.no_braking:
        overrides.append("impedance.use_braking=false")
    if args.duration is not None:
        overrides.append(f"duration={_scenario_options.YamlNumber(args.duration)}")
    scenario = LoadScenario("contact_1d", text="\n".join(
        t for t in (text, args.scenario_text) if t), overrides=overrides,
        source=args.params)
    CheckOutput(args.out, force=args.force)
    return RunContact(scenario.setup, args.out, meshcat=args.meshcat,
                      controller=args.controller)


def RunContact(station, out, *, meshcat=False, controller="impedance") -> int:
    """Runs the contact experiment on `station` (a `ContactStation`) and writes
    its outputs to `out`."""
    from pydrake.geometry import Meshcat, MeshcatParams

    from drakeloop.diagrams.contact.contact_experiment import RunContact1d
    from drakeloop.diagrams.contact.outputs import WriteContactOutputs
    server = Meshcat(MeshcatParams(host="localhost"))
    if meshcat:
        print(f"Meshcat is live at {server.web_url()}", flush=True)
    with ProgressBar(total=station.duration, unit="sim s", desc="contact-1d",
                     bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s "
                                "[{elapsed}]") as bar:
        run = RunContact1d(station, meshcat=server, controller=controller,
                           progress=lambda t: bar.update(t - bar.n))
    written = WriteContactOutputs(run, out, meshcat=server)
    print(json.dumps(run.metrics.AsDict() | {"cost": run.cost}, indent=2))
    print(f"outputs in {Path(out).resolve()}:")
    for path in written:
        print(f"  {path.name}")
    if meshcat:
        input("Meshcat stays up; press Enter to quit. ")
    return 0
