"""The one log format of drakeloop (DESIGN.md rule 3).

A log is a table with a time column (s) and named signal columns, stored as CSV or
Parquet, or read from MATLAB .mat or numpy .npz (a 2-D array `x` gives the columns
`x[0]`, `x[1]`, ...), with a YAML sidecar next to it
(`run.parquet` → `run.yaml`) that says, for each column, which model signal it is,
its unit and its role:

    format: drakeloop-log/1
    time: t
    columns:
      qm:  {signal: cart_joint/position, unit: m, role: measurement}
      qg:  {signal: cart_joint/position_reference, unit: m, role: input}
      vir: {signal: cart_joint/effort, unit: N, role: measurement, scale: gtau}

`scale` (optional) multiplies the column on reading: a number, or in a .mat file the
name of a scalar stored beside the columns; `unit` is the unit after scaling. A
top-level `sample_period: h` (s) makes time the row index × h, for logs sampled
uniformly whose stamps jitter (repeated or skipped by rounding).

A measurement that exists only at some instants (a pose measured at the start
and the end of a run) names an element of a short vector and `at: first` or
`at: last`: its signal is NaN at every other row (`Log.Instants`), and one signal
may be given by several such columns. `over: preceding` says a column's value is
its mean over the interval that ends at its stamp (a speed differenced from
encoder counts), not a value held until the next stamp (the default).
A top-level `record: NAME` reads a MATLAB struct array NAME, one run per element
(its fields the columns): `ReadRuns`. A folder of text files with one value a line
is a log too: the sidecar's `text` maps a name to `{file, per_sample}`, and a file
of `per_sample: n` values per sample gives the columns `name[0]` … `name[n-1]`
(the Panda's exciting trajectory: `positions: {file: exciting_traj_positions.txt,
per_sample: 7}`). A ROS 2 bag (a rosbag2 folder, sqlite3 or
MCAP) is a log too: its sidecar maps a topic and a field to each column (bags.py).
Signals are `<target>/<kind>`; the model that reads the log says which it knows and
in which units (`CheckSignals`). Simulated logs are written in the same format, so
they can stand in for measured ones. Reading never writes to the input files.
"""

import functools
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from drakeloop.bags import IsBag, ParseBagSettings, ReadBag
from drakeloop.errors import DidYouMean, LogError

FORMAT = "drakeloop-log/1"
ROLES = ("input", "measurement", "reference", "internal")
TABLE_SUFFIXES = (".parquet", ".csv", ".mat", ".npz")


AT = ("first", "last")
OVER = ("held", "preceding")


@dataclass(frozen=True)
class ColumnSpec:
    signal: str
    unit: str
    role: str
    scale: float | str = 1.0
    at: str | None = None  # "first" | "last": a value at that row only
    over: str = "held"  # "preceding": the mean over the interval before the stamp





@dataclass(frozen=True)
class Log:
    """A log read from disk: `table` holds `t` (s) and the scaled columns."""

    table: pd.DataFrame
    columns: dict[str, ColumnSpec]
    path: Path
    # column → how its unit was converted on reading ("deg → rad, × 0.01745")
    conversions: dict[str, str] = field(default_factory=dict)

    @property
    def t(self) -> np.ndarray:
        return self.table["t"].to_numpy()

    def Column(self, signal: str) -> str:
        """The column that holds `signal` (the first, for a signal given at
        instants by several); LogError when none does."""
        for name, spec in self.columns.items():
            if spec.signal == signal:
                return name
        raise LogError(f"{self.path}: no column holds signal '{signal}'")

    def Has(self, signal: str) -> bool:
        return any(spec.signal == signal for spec in self.columns.values())

    def Signal(self, signal: str) -> np.ndarray:
        """The signal's values, NaN where it was not measured."""
        names = [n for n, spec in self.columns.items() if spec.signal == signal]
        if len(names) <= 1:
            return self.table[self.Column(signal)].to_numpy()
        values = np.full(len(self.table), np.nan)
        for name in names:
            column = self.table[name].to_numpy()
            values = np.where(np.isfinite(column), column, values)
        return values

    def Instants(self, signal: str) -> np.ndarray:
        """The rows at which `signal` was measured."""
        return np.flatnonzero(np.isfinite(self.Signal(signal)))

    def Signals(self, role: str | None = None) -> list[str]:
        return [s.signal for s in self.columns.values()
                if role is None or s.role == role]


def SidecarPath(table_path) -> Path:
    return Path(table_path).with_suffix(".yaml")


# A joint signal's kind (the part after `<joint>/`) → the units the models use for
# it (a revolute joint's, a prismatic one's). A sidecar may log it in any unit of
# the same dimension (deg, mm, rpm, N·mm, mN·m...): it is converted on reading.
SIGNAL_UNITS = {
    **dict.fromkeys(("position", "position_reference", "position_command",
                     "link_position"), ("rad", "m")),
    **dict.fromkeys(("velocity", "velocity_reference", "velocity_command",
                     "link_velocity"), ("rad/s", "m/s")),
    "acceleration": ("rad/s²", "m/s²"),
    **dict.fromkeys(("effort", "sensed_effort"), ("N·m", "N")),
}


def _PintText(unit: str) -> str:
    return (unit.replace("·", "*").replace("²", "**2").replace("³", "**3")
            .replace("^", "**"))


def ConvertedUnit(unit: str, signal: str, where: str) -> tuple[str, float]:
    """(the model's unit, the factor to it) for a column of `signal` logged in
    `unit`, through pint (a unit the models use, and any signal whose kind is not
    in SIGNAL_UNITS, as they are: factor 1).

    Raises:
        LogError: a unit pint does not know, or one of another dimension than the
            signal's (naming `where`, the unit and the units the signal takes).
    """
    unit = NormalUnit(unit)
    wanted = SIGNAL_UNITS.get(str(signal).rsplit("/", 1)[-1])
    if wanted is None or unit in wanted:
        return unit, 1.0
    import pint
    registry = _Registry()
    try:
        factor, root = registry.get_root_units(registry.parse_units(_PintText(unit)))
    except (pint.errors.PintError, AttributeError, TypeError, ValueError,
            SyntaxError) as e:
        raise LogError(f"{where}: unit '{unit}' is not a unit pint knows ({e}); "
                       f"{signal} is in {' or '.join(wanted)}") from None
    for target in wanted:
        target_factor, target_root = registry.get_root_units(
            registry.parse_units(_PintText(target)))
        if root == target_root:
            return target, factor / target_factor
    raise LogError(f"{where}: unit '{unit}' is not of {signal}'s dimension: it is in "
                   f"{' or '.join(wanted)}, or another unit of their dimension")


@functools.cache
def _Registry():
    import pint
    return pint.UnitRegistry()


def NormalUnit(unit: str) -> str:
    """`N*m`, `N m`, `Nm` and `N·m` are one unit; so are `1/s` and `s^-1`."""
    text = str(unit).strip().replace("*", "·").replace(" ", "·")
    aliases = {"Nm": "N·m", "Nm/rad": "N·m/rad", "Nms/rad": "N·m·s/rad",
               "s^-1": "1/s", "m/s^2": "m/s²", "rad/s^2": "rad/s²"}
    return aliases.get(text, text)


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


def _ReadTable(path: Path) -> tuple[pd.DataFrame, dict[str, float]]:
    """The raw columns, and (for .mat) the scalars stored beside them; a file
    its reader cannot parse is a `LogError` naming it."""
    try:
        return _ParseTable(path)
    except LogError:
        raise
    except Exception as e:  # each format's reader has its own exceptions
        raise LogError(f"{path}: cannot be read as a {path.suffix} log: "
                       f"{type(e).__name__}: {e}") from None


def _Unique(path: Path, names) -> None:
    """Refuses a table whose column names repeat (pandas would rename the
    second `x` to `x.1`, and which one the sidecar means is not known)."""
    names = [str(n) for n in names]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        where = {n: [i + 1 for i, m in enumerate(names) if m == n] for n in repeated}
        raise LogError(f"{path}: column name(s) given more than once: " + "; ".join(
            f"'{n}' (columns {', '.join(map(str, where[n]))})" for n in repeated)
            + "; rename them so that each column has its own name")


def _ParseTable(path: Path) -> tuple[pd.DataFrame, dict[str, float]]:
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq
        _Unique(path, pq.read_schema(path).names)
        return pd.read_parquet(path), {}
    if path.suffix == ".csv":
        _Unique(path, pd.read_csv(path, header=None, nrows=1).iloc[0].tolist())
        return pd.read_csv(path), {}
    if path.suffix == ".mat":
        from scipy.io import loadmat
        return _Vectors({k: np.asarray(v) for k, v in loadmat(str(path)).items()
                         if not k.startswith("__")}, str(path))
    if path.suffix == ".npz":
        columns, scalars = {}, {}
        with np.load(path, allow_pickle=False) as archive:
            for name in archive.files:
                value = np.asarray(archive[name], float)
                if value.size == 1:
                    scalars[name] = float(value.item())
                elif value.ndim == 1:
                    columns[name] = value
                elif value.ndim == 2:
                    for i in range(value.shape[1]):
                        columns[f"{name}[{i}]"] = value[:, i]
        lengths = {len(v) for v in columns.values()}
        if len(lengths) > 1:
            raise LogError(f"{path}: arrays of different lengths")
        return pd.DataFrame(columns), scalars
    raise LogError(f"{path}: unknown log suffix '{path.suffix}' (use one of "
                   f"{TABLE_SUFFIXES}, or a ROS 2 bag's folder)")


def _ParseSidecar(sidecar: Path):
    """(time column, column entries, sample_period, record, BagSettings or None,
    text files or None)."""
    if not sidecar.is_file():
        raise LogError(f"sidecar not found: {sidecar} (every log needs one)")
    try:
        doc = yaml.safe_load(sidecar.read_text())
    except yaml.YAMLError as e:
        raise LogError(f"{sidecar}: not valid YAML: {e}") from e
    if not isinstance(doc, dict):
        raise LogError(f"{sidecar}: expected a mapping with 'columns'")
    unknown = set(doc) - {"format", "time", "sample_period", "columns",
                          "description", "record", "bag", "text"}
    if unknown:
        raise LogError(f"{sidecar}: unknown key(s) {sorted(unknown)}")
    if doc.get("format", FORMAT) != FORMAT:
        raise LogError(f"{sidecar}: format must be '{FORMAT}', "
                       f"got '{doc.get('format')}'")
    columns = doc.get("columns")
    if not isinstance(columns, dict) or not columns:
        raise LogError(f"{sidecar}: 'columns' must map column names to "
                       "{signal, unit, role}")
    for name, entry in columns.items():
        if not isinstance(entry, dict):
            raise LogError(f"{sidecar}: columns.{name} must be a mapping")
        for key in ("signal", "unit", "role"):
            if key not in entry:
                raise LogError(f"{sidecar}: columns.{name} has no '{key}'")
        extra = set(entry) - {"signal", "unit", "role", "scale", "description",
                              "at", "over", "topic", "field"}
        if extra:
            raise LogError(f"{sidecar}: columns.{name}: unknown key(s) "
                           f"{sorted(extra)}")
        if entry["role"] not in ROLES:
            raise LogError(f"{sidecar}: columns.{name}.role must be one of "
                           f"{ROLES}, got '{entry['role']}'")
        if entry.get("at", AT[0]) not in AT:
            raise LogError(f"{sidecar}: columns.{name}.at must be one of {AT}, got "
                           f"'{entry['at']}'")
        if entry.get("over", OVER[0]) not in OVER:
            raise LogError(f"{sidecar}: columns.{name}.over must be one of {OVER}, "
                           f"got '{entry['over']}'")
        if "/" not in str(entry["signal"]):
            raise LogError(f"{sidecar}: columns.{name}.signal must be "
                           f"'<target>/<kind>', got '{entry['signal']}'")
    period = doc.get("sample_period")
    if period is not None and not (isinstance(period, (int, float)) and period > 0):
        raise LogError(f"{sidecar}: sample_period must be a number > 0 (s), got "
                       f"{period!r}")
    bag = None
    if "bag" in doc or any("topic" in e or "field" in e for e in columns.values()):
        for key in ("time", "sample_period", "record"):
            if key in doc:
                raise LogError(f"{sidecar}: '{key}' is for tables; a bag's rows are "
                               "its bag.base topic's stamps")
        bag = ParseBagSettings(doc.get("bag"), columns, sidecar)
    text = _ParseTextFiles(doc["text"], sidecar) if "text" in doc else None
    if text is not None and (bag is not None or "record" in doc):
        raise LogError(f"{sidecar}: 'text' (a folder of text files) cannot go with "
                       f"{'a bag' if bag is not None else 'record'}")
    return (str(doc.get("time", "t")), columns, period, doc.get("record"), bag,
            text)


def _ParseTextFiles(text, sidecar: Path) -> dict[str, tuple[str, int]]:
    """The sidecar's `text`: name → (file in the log's folder, values per sample)."""
    if not isinstance(text, dict) or not text:
        raise LogError(f"{sidecar}: 'text' must map names to {{file, per_sample}}")
    files = {}
    for name, entry in text.items():
        where = f"{sidecar}: text.{name}"
        if not isinstance(entry, dict) or not isinstance(entry.get("file"), str):
            raise LogError(f"{where} must be a mapping with a 'file'")
        extra = set(entry) - {"file", "per_sample"}
        if extra:
            raise LogError(f"{where}: unknown key(s) {sorted(extra)}")
        n = entry.get("per_sample", 1)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise LogError(f"{where}.per_sample must be an integer >= 1, got {n!r}")
        if Path(entry["file"]).name != entry["file"]:
            raise LogError(f"{where}.file must be a file name in the log's folder, "
                           f"got '{entry['file']}'")
        files[str(name)] = (entry["file"], n)
    return files


def _ReadTextFiles(folder: Path, files: dict[str, tuple[str, int]],
                   sidecar: Path) -> tuple[pd.DataFrame, dict[str, float]]:
    """The columns of a folder of text files, one value a line."""
    columns, length = {}, None
    for name, (file, n) in files.items():
        path = folder / file
        if not path.is_file():
            raise LogError(f"{path}: not found (named by {sidecar.name}'s "
                           f"text.{name}){DidYouMean(file, [p.name for p in folder.iterdir()])}")
        try:
            values = np.loadtxt(path, dtype=float, ndmin=1)
        except ValueError as e:
            raise LogError(f"{path}: {e}") from None
        if values.ndim != 1:
            raise LogError(f"{path}: expected one value a line, got {values.shape[1]}"
                           " a line")
        if len(values) % n:
            raise LogError(f"{path}: {len(values)} values are not a whole number of "
                           f"samples of {n} (text.{name}.per_sample)")
        samples = values.reshape(-1, n)
        if length is not None and len(samples) != length[1]:
            raise LogError(f"{path}: {len(samples)} samples, but {length[0]} has "
                           f"{length[1]}")
        length = length or (file, len(samples))
        if n == 1:
            columns[name] = samples[:, 0]
        else:
            columns |= {f"{name}[{i}]": samples[:, i] for i in range(n)}
    return pd.DataFrame(columns), {}


def _Vectors(fields: dict, where: str) -> tuple[pd.DataFrame, dict[str, float]]:
    """The columns of a .mat file or of one element of its struct array: the
    longest vectors as columns, shorter ones as `name[i]` elements and scalars
    aside (both for `at:` and `scale`)."""
    scalars = {k: float(v.item()) for k, v in fields.items() if v.size == 1}
    vectors = {k: v.ravel().astype(float) for k, v in fields.items()
               if v.size > 1 and (v.ndim == 1 or min(v.shape) == 1)}
    if not vectors:
        raise LogError(f"{where}: no vector to read as a column")
    length = max(len(v) for v in vectors.values())
    columns, elements = {}, {}
    for k, v in vectors.items():
        if len(v) == length:
            columns[k] = v
        else:
            elements |= {f"{k}[{i}]": x for i, x in enumerate(v)}
    table = pd.DataFrame(columns)
    return table, scalars | elements


def ReadLog(path, sidecar=None) -> Log:
    """Reads a log and its sidecar (default: same name, .yaml) and checks it.

    Raises:
        LogError: naming the file and the column or key at fault: a missing or
            misspelt column, a bad sidecar entry, time stamps that are not strictly
            increasing, NaN or infinite values, an unknown scale name.
    """
    path = Path(path)
    if not path.exists():
        raise LogError(f"log not found: {path}")
    if path.suffix in (".mcap", ".db3") and IsBag(path.parent):
        raise LogError(f"{path}: a ROS 2 bag's storage file; give the bag's folder "
                       f"({path.parent}) as the log")
    sidecar = Path(sidecar) if sidecar is not None else SidecarPath(path)
    folder = path.is_dir() and not IsBag(path)
    if folder and not sidecar.is_file():
        raise LogError(f"{path}: a folder, but not a ROS 2 bag (no metadata.yaml)")
    time_name, entries, period, record, bag, text = _ParseSidecar(sidecar)
    if text is not None:
        if not path.is_dir():
            raise LogError(f"{sidecar}: 'text' reads a folder of text files, but "
                           f"{path} is not a folder")
        return _Log(path, sidecar, *_ReadTextFiles(path, text, sidecar), time_name,
                    entries, period)
    if folder:
        raise LogError(f"{path}: a folder, but not a ROS 2 bag (no metadata.yaml), "
                       f"and {sidecar.name} has no 'text' files to read in it")
    if record is not None:
        raise LogError(f"{sidecar}: 'record: {record}' holds several runs; read "
                       "them with ReadRuns")
    if IsBag(path) != (bag is not None):
        raise LogError(
            f"{sidecar}: maps each column to a topic and field, but {path} is not a "
            "ROS 2 bag folder" if bag is not None else
            f"{path} is a ROS 2 bag: each column of {sidecar.name} needs a topic "
            "and a field (see drakeloop/bags.py)")
    raw = (ReadBag(path, sidecar, entries, bag, time_name) if bag is not None
           else _ReadTable(path))
    return _Log(path, sidecar, *raw, time_name, entries, period)


def ReadRuns(path, sidecar=None) -> list[Log]:
    """The runs of a MATLAB struct array (the sidecar's `record`), one Log each
    (its `path` is `file.mat[k]`), or [ReadLog(...)] without a `record`."""
    path = Path(path)
    if not path.exists():
        raise LogError(f"log not found: {path}")
    sidecar = Path(sidecar) if sidecar is not None else SidecarPath(path)
    time_name, entries, period, record, *_ = _ParseSidecar(sidecar)
    if record is None:
        return [ReadLog(path, sidecar)]
    if path.suffix != ".mat":
        raise LogError(f"{sidecar}: 'record' needs a .mat file, not {path.name}")
    from scipy.io import loadmat
    content = loadmat(str(path))
    if record not in content:
        raise LogError(f"{path}: no variable '{record}' (named by {sidecar.name}'s "
                       f"record){DidYouMean(record, content)}")
    array = np.asarray(content[record]).ravel()
    if array.dtype.names is None:
        raise LogError(f"{path}: '{record}' is not a struct array")
    runs = []
    for k, element in enumerate(array):
        where = Path(f"{path}[{k}]")
        fields = {n: np.asarray(element[n], dtype=float) for n in array.dtype.names}
        runs.append(_Log(where, sidecar, *_Vectors(fields, str(where)), time_name,
                         entries, period))
    return runs


def _Numbers(raw, name, path) -> np.ndarray:
    """The column `name` as floats; a value that is not a number is a `LogError`
    naming the column and the row."""
    try:
        return raw[name].to_numpy(dtype=float)
    except (TypeError, ValueError):
        numbers = pd.to_numeric(raw[name], errors="coerce")
        row = int(np.argmax(numbers.isna().to_numpy() & raw[name].notna().to_numpy()))
        raise LogError(f"{path}: column '{name}' row {row}: {raw[name].iloc[row]!r} is "
                       "not a number") from None


def _Log(path, sidecar, raw, scalars, time_name, entries, period) -> Log:
    signals = [e["signal"] for e in entries.values() if "at" not in e]
    instants = [(e["signal"], e["at"]) for e in entries.values() if "at" in e]
    repeated = sorted({s for s in signals if signals.count(s) > 1}
                      | {s for s, _ in instants if s in signals}
                      | {f"{s} (at {a})" for s, a in instants
                         if instants.count((s, a)) > 1})
    if repeated:
        raise LogError(f"{sidecar}: signal(s) {repeated} mapped more than once")
    if not period and time_name not in raw.columns:
        raise LogError(f"{path}: no time column '{time_name}' (the sidecar's `time`)"
                       f"{DidYouMean(time_name, raw.columns)}; columns: "
                       f"{sorted(raw.columns)}")
    t = np.arange(len(raw)) * float(period) if period else _Numbers(
        raw, time_name, path)
    table = {"t": t}
    columns, conversions = {}, {}
    elements = {}
    for name, entry in entries.items():
        if "at" in entry:
            if name not in scalars:
                raise LogError(f"{path}: columns.{name} (at: {entry['at']}) must "
                               "name one element, e.g. 'pose[0]', of a short vector")
            elements[name] = scalars.pop(name)
    for name in [*([] if period else [time_name]), *entries]:
        if name not in raw.columns and name not in elements:
            raise LogError(f"{path}: column '{name}' named in {sidecar.name} is "
                           f"not in the log{DidYouMean(name, raw.columns)}; columns: "
                           f"{sorted(raw.columns)}")
    for name, entry in entries.items():
        scale = entry.get("scale", 1.0)
        if isinstance(scale, str):
            if scale not in scalars:
                raise LogError(f"{sidecar}: columns.{name}.scale names '{scale}',"
                               f" which is not a scalar in {path.name}"
                               f"{DidYouMean(scale, scalars)}")
            factor = scalars[scale]
        else:
            factor = float(scale)
        if name in elements:
            values = np.full(len(t), np.nan)
            values[0 if entry["at"] == "first" else -1] = elements[name] * factor
        else:
            values = _Numbers(raw, name, path) * factor
        unit, to_model = ConvertedUnit(entry["unit"], entry["signal"],
                                       f"{sidecar}: columns.{name}")
        if to_model != 1.0 or unit != NormalUnit(entry["unit"]):
            conversions[name] = (f"{NormalUnit(entry['unit'])} → {unit}, "
                                 f"× {to_model:.6g}")
        table[name] = values * to_model
        columns[name] = ColumnSpec(str(entry["signal"]), unit, entry["role"], scale,
                                   entry.get("at"), entry.get("over", "held"))
    for name, values in table.items():
        if name in elements:
            continue
        bad = ~np.isfinite(values)
        if bad.any():
            first = int(np.argmax(bad))
            raise LogError(
                f"{path}: column '{time_name if name == 't' else name}' has "
                f"{int(bad.sum())} NaN/infinite value(s), the first at row {first}"
                + ("" if name == "t" else f" (t = {t[first]:.6g} s)"))
    steps = np.diff(t)
    if len(t) < 2:
        raise LogError(f"{path}: fewer than two samples")
    if np.any(steps <= 0):
        row = int(np.argmax(steps <= 0)) + 1
        kind = "repeated" if steps[row - 1] == 0 else "decreasing"
        raise LogError(f"{path}: time column '{time_name}' is not strictly "
                       f"increasing: {kind} stamp at row {row} "
                       f"(t = {t[row]:.6g} s after {t[row - 1]:.6g} s)")
    return Log(pd.DataFrame(table), columns, path, conversions)


def CheckSignals(log: Log, known: dict[str, str]) -> None:
    """Checks every signal of `log` against a model's signals and their units.

    Args:
        known: signal name → unit the model uses for it.

    Raises:
        LogError: a signal the model does not have, or a unit that differs.
    """
    for name, spec in log.columns.items():
        if spec.signal not in known:
            raise LogError(
                f"{log.path}: column '{name}' maps to signal '{spec.signal}', "
                f"which the model does not have{DidYouMean(spec.signal, known)}; "
                f"known signals: {sorted(known)}")
        want = NormalUnit(known[spec.signal])
        if spec.unit != want:
            raise LogError(
                f"{log.path}: column '{name}' ({spec.signal}) is in '{spec.unit}' "
                f"but the model uses '{want}'")


def SamplePeriod(t: np.ndarray) -> float:
    """Median sample period (s) of a time column."""
    step = float(np.median(np.diff(t)))
    if not math.isfinite(step) or step <= 0:
        raise LogError("cannot find a sample period")
    return step
