"""The one log format of drakeloop (DESIGN.md rule 3).

A log is a table with a time column `t` (s) and named signal columns, stored as
CSV or Parquet (read also from MATLAB .mat), with a YAML sidecar next to it
(`run.parquet` → `run.yaml`) that says, for each column, which model signal it is,
its unit and its role (input or measurement):

    format: drakeloop-log/1
    time: t
    columns:
      q_elbow_joint: {signal: elbow_joint/position, unit: rad, role: measurement}
      vcmd_elbow_joint: {signal: elbow_joint/velocity_command, unit: rad/s, role: input}

Simulated logs are written in the same format, so they can stand in for measured ones.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

FORMAT = "drakeloop-log/1"
ROLES = ("input", "measurement", "reference", "internal")


@dataclass(frozen=True)
class ColumnSpec:
    signal: str
    unit: str
    role: str


class LogError(ValueError):
    """A log or sidecar that cannot be read as the drakeloop log format."""


def SidecarPath(table_path) -> Path:
    return Path(table_path).with_suffix(".yaml")


def WriteLog(table: pd.DataFrame, path, columns: dict[str, ColumnSpec]) -> Path:
    """Writes `table` (.parquet or .csv, by suffix) and its YAML sidecar.

    Every column but `t` needs a `ColumnSpec`; `t` must increase strictly.
    """
    path = Path(path)
    missing = [c for c in table.columns if c != "t" and c not in columns]
    if "t" not in table.columns:
        raise LogError("log table has no time column 't'")
    if missing:
        raise LogError(f"no sidecar entry for column(s) {missing}")
    if not np.all(np.diff(table["t"].to_numpy()) > 0):
        raise LogError("column 't' must increase strictly")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".parquet":
        table.to_parquet(path, index=False)
    elif path.suffix == ".csv":
        table.to_csv(path, index=False)
    else:
        raise LogError(f"{path}: unknown log suffix (use .parquet or .csv)")
    sidecar = dict(format=FORMAT, time="t", columns={
        name: dict(signal=spec.signal, unit=spec.unit, role=spec.role)
        for name, spec in columns.items() if name in table.columns})
    SidecarPath(path).write_text(yaml.safe_dump(sidecar, sort_keys=False))
    return path
