"""Whether a long run's output folder holds its whole result: `status.json`
says `"state": "partial"` from the moment the run first writes there (and again
while a resumed run goes on) and `"complete"` once its last output is written.
A run killed or stopped by an error leaves "partial", with its partial results
(trial stores, checkpoints) kept beside it for `--resume`."""

import json
import time
from pathlib import Path

STATUS = "status.json"
STATES = ("partial", "complete")


def MarkRun(out, state: str, **facts) -> Path:
    """Writes `out/status.json`: `state`, the time (UTC, ISO 8601) and `facts`
    (JSON-serialisable, e.g. how many evaluations are done). Written whole
    through a temporary file, so a kill never leaves it torn."""
    if state not in STATES:
        raise ValueError(f"state '{state}': one of {STATES}")
    path = Path(out) / STATUS
    record = dict(state=state, time=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                  **facts)
    WriteAtomically(path, lambda partial: partial.write_text(
        json.dumps(record, indent=2) + "\n"))
    return path


def WriteAtomically(path, write) -> None:
    """`write(partial)` to `path` + ".tmp", then that file renamed to `path`:
    a kill leaves the old file or the new one, never a torn one."""
    path = Path(path)
    partial = path.with_name(path.name + ".tmp")
    write(partial)
    partial.replace(path)
