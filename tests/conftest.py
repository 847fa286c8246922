"""The plotting backend for the whole suite, chosen here as the CLI chooses it at
its entry point: files only, no display; and the suite's own helpers
(`independent_stands`) importable from every test folder."""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))
