"""The plotting backend for the whole suite, chosen here as the CLI chooses it at
its entry point: files only, no display."""

import matplotlib

matplotlib.use("Agg")
