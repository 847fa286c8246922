"""What several verbs share: the output policy, progress bars, the command line
as run, PARAM=VALUE pairs."""

import argparse
import math
import os
import sys
from pathlib import Path

from drakeloop.errors import InputError, OutputExists


def PositiveInt(text: str) -> int:
    """An argparse type: an integer >= 1."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def NonNegativeInt(text: str) -> int:
    """An argparse type: an integer >= 0."""
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def PositiveFloat(text: str) -> float:
    """An argparse type: a finite number > 0."""
    value = float(text)
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return value


def AddOutput(parser, *, file=False, help=None, resume=False):
    """`--out` (a folder, or a `file`) and `--force` (unless the verb resumes
    instead: then a non-empty folder needs `--resume`)."""
    parser.add_argument("--out", required=True, type=Path,
                        help=help or ("output file" if file else "output folder; "
                                      "must be empty or new"))
    if not resume:
        parser.add_argument("--force", action="store_true",
                            help="write into a non-empty --out (files of the same "
                                 "name are replaced)" if not file else
                                 "replace an existing --out")


def CheckOutput(path: Path, *, force=False, file=False, also=(), resumable=False,
                suffixes=()):
    """Refuses, before any work, an output that holds earlier results (a
    non-empty folder, an existing file or any of `also`, the files written beside
    it) unless `force` (for a `resumable` verb: its `--resume`), and one that
    cannot be written (under a file, in a folder without write permission).
    Creates nothing."""
    path = Path(path)
    if suffixes and path.suffix not in suffixes:
        raise InputError(f"--out {path}: give a file name ending in one of "
                         f"{list(suffixes)}")
    taken = [p for p in (path, *also) if p.exists()]
    if file:
        if path.is_dir():
            raise InputError(f"--out {path} is a folder; give a file name")
        if taken and not force:
            raise OutputExists(f"--out {path}: {', '.join(map(str, taken))} exist(s); "
                               "not overwriting it (pass --force to replace)")
    elif path.exists():
        if not path.is_dir():
            raise InputError(f"--out {path} is a file; give a folder")
        if any(path.iterdir()) and not force:
            raise OutputExists(
                f"--out {path} is not empty; not overwriting it (pass "
                f"{'--resume to continue its run' if resumable else '--force'} or "
                "choose another folder)")
    parent = path if path.is_dir() else path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"--out {path}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"--out {path}: {parent} is not writable")


class ProgressBar:
    """A tqdm bar on stderr that appears with its first use (an update, or a
    read of its count), so that a verb whose checks fail prints only the error.
    A context manager: closes the bar if it appeared."""

    def __init__(self, **kwargs):
        self._kwargs, self._bar = kwargs, None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.close()

    def __getattr__(self, name):
        if self._bar is None:
            from tqdm import tqdm
            self._bar = tqdm(**self._kwargs)
        return getattr(self._bar, name)


def CommandLine() -> str:
    """The command as the user typed it, for the reports."""
    return "drakeloop " + " ".join(sys.argv[1:]) if sys.argv else ""


def KeyValues(pairs, option: str) -> dict[str, float]:
    """{PARAM: NUMBER} from "PARAM=NUMBER" strings given to `option`."""
    out = {}
    for pair in pairs:
        key, _, value = pair.partition("=")
        try:
            out[key] = float(value)
        except ValueError:
            raise InputError(f"{option} '{pair}' is not PARAM=NUMBER") from None
    return out


def CommaList(text: str | None) -> tuple[str, ...]:
    """("a", "b") from "a,b"; () from None or ""."""
    return tuple(x.strip() for x in text.split(",") if x.strip()) if text else ()
