"""What several verbs share: progress bars, the command line as run, the effect
lines of a gap result, PARAM=VALUE pairs."""

import sys

from drakeloop.errors import InputError


def ProgressBar(**kwargs):
    """A tqdm bar on stderr (imported only when a verb runs)."""
    from tqdm import tqdm
    return tqdm(**kwargs)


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
