"""The errors drakeloop raises on purpose, in one place.

`USER_ERRORS` are the user's to fix: a file, field, column or value at fault,
named in the message (`InputError` and its subclasses; a missing input file; an
output that exists). The CLI prints them as one line and exits 2. Anything else
escaping a verb is a bug of ours and keeps its traceback (exit 1).
"""

import difflib


class InputError(ValueError):
    """Bad input: the message names the file, field, column or option at fault."""


class ScenarioError(InputError):
    """A scenario or parameters file with a bad field, name or file."""


class OverlayError(InputError):
    """An effects overlay that cannot be read."""


class LogError(InputError):
    """A log or sidecar that cannot be read as the drakeloop log format."""


class ModelFileError(InputError):
    """A model folder that is not a drakeloop actuator net."""


class OutputExists(FileExistsError):
    """An output path that holds earlier results; nothing is overwritten."""


USER_ERRORS = (InputError, FileNotFoundError, FileExistsError)


def DidYouMean(name: str, options) -> str:
    """The hint ` (did you mean 'x'?)` for the option x closest to a misspelt
    `name`, or "" when none is close."""
    close = difflib.get_close_matches(name, list(options), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


class SimulationDiverged(RuntimeError):
    """A run stopped because a signal blew up; says when and which."""

    def __init__(self, time: float, signal: str, value: float):
        self.time, self.signal, self.value = time, signal, value
        super().__init__(
            f"simulation diverged at t = {time:.3f} s: {signal} reached "
            f"{value:.4g}")
