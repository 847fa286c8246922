"""What several verbs share: the output policy, progress bars, the command line
as run, PARAM=VALUE pairs."""

import argparse
import math
import os
import sys
import time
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


def NonNegativeFloat(text: str) -> float:
    """An argparse type: a finite number >= 0."""
    value = float(text)
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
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


def AddBackend(parser):
    """`--backend local|ray` and `--address` (a Ray cluster), for verbs whose
    evaluations run through `optimisation.executor`."""
    parser.add_argument("--backend", default="local", choices=["local", "ray"],
                        help="where the evaluations run: local processes or Ray")
    parser.add_argument("--address", help="HOST:PORT of a Ray cluster (default: a "
                                          "local one)")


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
    """Progress on stderr that appears with its first use (an update, or a read
    of its count), so that a verb whose checks fail prints only the error: a
    tqdm bar on a terminal, a few plain lines (`PlainProgress`) on a file or a
    pipe, where a bar's carriage returns would fill a log. A context manager:
    closes the bar if it appeared."""

    def __init__(self, **kwargs):
        self._kwargs, self._bar = kwargs, None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.close()

    def __getattr__(self, name):
        if self._bar is None:
            if sys.stderr.isatty():
                from tqdm import tqdm
                self._bar = tqdm(**self._kwargs)
            else:
                self._bar = PlainProgress(**self._kwargs)
        return getattr(self._bar, name)


class PlainProgress:
    """What a tqdm bar says, as plain lines for a log: one when work starts,
    one each time another tenth of `total` is done (or every `QUIET_S` s while
    the total is unknown), one at the end, each with the count, the rate and the
    bar's postfix. The subset of tqdm's interface the verbs use."""

    QUIET_S = 30.0

    def __init__(self, desc="progress", total=None, unit="it", **_):
        self.desc, self.total, self.unit, self.n = desc, total, unit, 0
        self._postfix, self._tenths, self._last = "", 0, None
        self._start = None

    def set_postfix_str(self, text, refresh=True):
        self._postfix = text

    def update(self, count=1):
        now = time.monotonic()
        if self._start is None:
            self._start, self._last = now, now
            self._Line("started")
        self.n += count
        if self.total:
            tenths = int(10 * self.n / self.total)
            if tenths > self._tenths and self.n < self.total:
                self._tenths = tenths
                self._Line(f"{self.n:g}/{self.total:g} {self.unit} ({self.n / self.total:.0%})")
        elif now - self._last >= self.QUIET_S:
            self._last = now
            self._Line(f"{self.n:g} {self.unit}")

    def close(self):
        if self._start is not None:
            self._Line(f"done, {self.n:g} {self.unit}")

    def _Line(self, what):
        elapsed = time.monotonic() - self._start
        rate = f", {self.n / elapsed:.3g} {self.unit}/s" if self.n and elapsed > 0 else ""
        postfix = f" [{self._postfix}]" if self._postfix else ""
        print(f"{self.desc}: {what} after {elapsed:.1f} s{rate}{postfix}",
              file=sys.stderr, flush=True)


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
