"""`drakeloop <verb>`: a thin command line over the library.

One module per verb, each with `Register(verbs)` (its arguments) and `Run(args)`
(the library calls; it returns the exit status). Imports of Drake, torch and
friends happen inside `Run`, so `drakeloop --help` stays fast.

Errors (`Main`): a user error (`drakeloop.errors.USER_ERRORS`: a bad file, field,
column or value, an output that exists) is one line naming it, exit 2; a run
that diverged is one line with the time and the signal, exit 3; anything else
is a bug and keeps its traceback (exit 1).
"""

import argparse
import sys
from importlib import metadata

from drakeloop.cli import (
    actuator_net,
    compare,
    crawler,
    demo,
    dmp,
    experiment,
    gap,
    gap_design,
    gap_twist,
    insertion,
    locomotion,
    mbrl,
    simulate,
    tune,
)

VERBS = (simulate, gap, gap_design, gap_twist, demo, actuator_net, compare, tune, crawler,
         experiment, dmp, mbrl, insertion, locomotion)


def Parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="drakeloop",
        description="Model-based control, learning and optimisation of robots, "
                    "built on Drake.")
    parser.add_argument("--version", action="version",
                        version=f"drakeloop {metadata.version('drakeloop')}")
    verbs = parser.add_subparsers(dest="verb", required=True)
    for verb in VERBS:
        verb.Register(verbs)
    return parser


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:2] in (["gap", "design"], ["gap", "twist"]):  # the gap verb's steps
        argv = [f"gap-{argv[1]}", *argv[2:]]
    args = Parser().parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")  # files only; chosen here, at the entry point
    from drakeloop.errors import USER_ERRORS, SimulationDiverged
    try:
        return args.run(args)
    except USER_ERRORS as e:  # one line, however the message was wrapped
        print(f"drakeloop: error: {' '.join(str(e).split())}", file=sys.stderr)
        return 2
    except SimulationDiverged as e:
        print(f"drakeloop: {e}", file=sys.stderr)
        return 3
