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

    experiment = verbs.add_parser("experiment", help="run a named experiment")
    experiment.add_argument("name", choices=["contact-1d"])
    experiment.add_argument("--params", type=Path,
                            help="YAML of scenario fields to override")
    experiment.add_argument("--duration", type=float, help="s (default 15)")
    experiment.add_argument("--no-braking", action="store_true",
                            help="the vanilla regulator of eq. 2.17")
    experiment.add_argument("--meshcat", action="store_true",
                            help="also serve the scene live on localhost")
    experiment.add_argument("--out", required=True, type=Path)
    return parser


def _Run(scenario, args):
    from tqdm import tqdm

    from drakeloop.diagrams.contact_experiment import RunContact1d
    from drakeloop.diagrams.outputs import WriteContactOutputs

    from pydrake.geometry import Meshcat, MeshcatParams
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    if args.meshcat:
        print(f"Meshcat is live at {meshcat.web_url()}", flush=True)
    with tqdm(total=scenario.duration, unit="sim s", desc="contact-1d",
              bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}]") as bar:
        run = RunContact1d(
            scenario, meshcat=meshcat,
            progress=lambda t: bar.update(t - bar.n))
    written = WriteContactOutputs(run, args.out, meshcat=meshcat)
    print(json.dumps(run.metrics.AsDict() | {"cost": run.cost}, indent=2))
    print(f"outputs in {args.out.resolve()}:")
    for path in written:
        print(f"  {path.name}")
    if args.meshcat:
        input("Meshcat stays up; press Enter to quit. ")


def main(argv=None) -> int:
    args = _Parser().parse_args(argv)
    from drakeloop.diagrams.contact_experiment import SimulationDiverged
    from drakeloop.diagrams.scenario import (
        FindScenario,
        LoadScenario,
        ScenarioError,
        ValidateScenario,
    )
    try:
        if args.verb == "simulate":
            scenario = FindScenario(args.scenario)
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
    except (ScenarioError, FileNotFoundError) as e:
        print(f"drakeloop: error: {e}", file=sys.stderr)
        return 2
    except SimulationDiverged as e:
        print(f"drakeloop: {e}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
