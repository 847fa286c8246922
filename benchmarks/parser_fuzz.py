"""More generated inputs for the parsers than CI draws: the property-based tests of
`tests/test_parsers_never_crash.py` (CSV, Parquet, .npz and .mat logs, sidecars,
ROS 2 bag sidecars and whole bags, scenario overrides and text, effects overlays, actuator-net model
files), each with `--examples` inputs drawn at random (CI: 2,000 each, the same every run).
Prints each parser's inputs and wall time; a crash fails with the input that made it.

    .venv/bin/python benchmarks/parser_fuzz.py [--examples 20000]
"""

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=20000)
    args = parser.parse_args()
    env = dict(os.environ, DRAKELOOP_FUZZ_EXAMPLES=str(args.examples),
               DRAKELOOP_FUZZ_RANDOM="1")
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
         "--durations=0", str(ROOT / "tests" / "test_parsers_never_crash.py")],
        cwd=ROOT, env=env)
    print(f"{args.examples} random inputs per parser; exit {done.returncode}")
    return done.returncode


if __name__ == "__main__":
    sys.exit(main())
