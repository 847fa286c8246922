"""The tuning run's trial store: one JSON object per line, appended and flushed
to disk as each record is made, so a run killed at any moment loses at most the
evaluations still running.

Two kinds of record: `{"kind": "round", "round", "candidates"}` (the unit-cube
points proposed for a round, written before any of them runs) and
`{"kind": "trial", "round", "candidate", "repeat", "theta", "gains", "seed",
"status" ("ok" | "failed"), "cost", "metrics", "reason", "duration",
"timestamp"}`. A line cut short by a kill is ignored on reading (and said so).
"""

import json
import os
from pathlib import Path

from drakeloop.errors import InputError, OutputExists

STORE = "trials.jsonl"


class TrialStore:
    def __init__(self, folder, *, resume: bool):
        self.path = Path(folder) / STORE
        self.records, self.dropped = [], 0
        if self.path.exists():
            if not resume:
                raise OutputExists(
                    f"{self.path} exists: pass --resume to continue that run, or "
                    "choose another --out (nothing is overwritten)")
            self._Read()
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)

    def _Read(self):
        lines = self.path.read_text().splitlines()
        for number, line in enumerate(lines, start=1):
            try:
                self.records.append(json.loads(line))
            except json.JSONDecodeError:
                if number != len(lines):
                    raise InputError(f"{self.path}:{number}: not a JSON record "
                                     "(only a last line cut short is tolerated)") from None
                self.dropped += 1
        if self.dropped:
            # rewrite without the torn line so that appends start on a fresh line
            self.path.write_text("".join(json.dumps(r) + "\n" for r in self.records))

    def Append(self, record: dict):
        self.records.append(record)
        with open(self.path, "a") as f:
            f.write(json.dumps(record) + "\n")
            f.flush()
            os.fsync(f.fileno())

    def Rounds(self) -> dict[int, list]:
        return {r["round"]: r["candidates"] for r in self.records
                if r["kind"] == "round"}

    def Trials(self) -> list[dict]:
        return [r for r in self.records if r["kind"] == "trial"]
