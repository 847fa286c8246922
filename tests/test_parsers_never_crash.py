"""Parsers that no input crashes: every generated input either reads, or is
refused with one of the errors a user fixes (`USER_ERRORS`, which the CLI prints
as one line and exit 2); anything else escaping is a bug (hypothesis shows the
input). ROS 2 bags: sidecars against one bag, and whole bags generated (their
messages, stamps and storage), which reading never changes. 2,000 inputs each,
derandomised so that CI draws the same ones every run; `benchmarks/parser_fuzz.py`
draws more, at random."""

import json
import os
import string
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drakeloop.errors import USER_ERRORS

EXAMPLES = int(os.environ.get("DRAKELOOP_FUZZ_EXAMPLES", "2000"))
DERANDOMIZE = os.environ.get("DRAKELOOP_FUZZ_RANDOM", "") == ""
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=DERANDOMIZE,
                    suppress_health_check=list(HealthCheck), database=None)
FOLDER = Path(tempfile.mkdtemp(prefix="drakeloop-fuzz-"))

NAMES = st.sampled_from(["t", "q", "tau", "v", "time", "q ", "Q", "", "t.1", "é", "a,b"])
TOKENS = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr),
                   st.integers(-10**20, 10**20).map(str),
                   st.sampled_from(["", "nan", "inf", "-inf", "NaN", "1e400", "0x10",
                                    "1,5", " 3 ", "true", "None", "\"2\"", "'", "\x00"]),
                   st.text(string.printable, max_size=6))
SIDECAR = dict(time="t", columns=dict(
    q=dict(signal="stand_joint/position", unit="rad", role="measurement"),
    tau=dict(signal="stand_joint/effort", unit="N·m", role="measurement")))
YAML_SCALARS = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                         st.floats(allow_nan=True, allow_infinity=True),
                         st.text(string.printable, max_size=8))
YAML_VALUES = st.recursive(YAML_SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4),
    st.dictionaries(st.text(string.ascii_letters + "_./", max_size=10), inner,
                    max_size=4)), max_leaves=12)


def _Refused(read, *arguments):
    """Calls `read`; a user error is a refusal, anything else propagates."""
    try:
        read(*arguments)
    except USER_ERRORS:
        pass


def _File(name: str, data) -> Path:
    path = FOLDER / name
    if isinstance(data, bytes):
        path.write_bytes(data)
    else:
        path.write_text(data, encoding="utf-8", errors="surrogatepass")
    return path


@SETTINGS
@given(header=st.lists(NAMES, min_size=1, max_size=5),
       rows=st.lists(st.lists(TOKENS, min_size=0, max_size=6), max_size=30),
       separator=st.sampled_from([",", ";", "\t"]), bom=st.booleans())
def test_csv_logs(header, rows, separator, bom):
    from drakeloop.logs import ReadLog
    text = ("\ufeff" if bom else "") + "\n".join(
        separator.join(cells) for cells in [header, *rows]) + "\n"
    path = _File("log.csv", text)
    _File("log.yaml", yaml.safe_dump(SIDECAR, allow_unicode=True))
    _Refused(ReadLog, path)


COLUMN_ENTRIES = st.fixed_dictionaries({}, optional=dict(
    signal=st.one_of(YAML_SCALARS, st.sampled_from(
        ["stand_joint/position", "stand_joint/velocity", "stand_joint/effort", "x/y/z",
         "/"])),
    unit=st.one_of(YAML_SCALARS, st.sampled_from(
        ["rad", "deg", "mm", "rpm", "N·mm", "N", "1/0", "m**", "kg**1e9"])),
    role=st.one_of(YAML_SCALARS, st.sampled_from(["measurement", "input"])),
    scale=YAML_SCALARS, at=YAML_SCALARS, over=YAML_SCALARS))
SIDECARS = st.one_of(YAML_VALUES, st.fixed_dictionaries({}, optional=dict(
    time=YAML_SCALARS, format=YAML_SCALARS, record=YAML_SCALARS,
    columns=st.dictionaries(st.sampled_from(["q", "tau", "v", "x"]), COLUMN_ENTRIES,
                            max_size=3))))


@SETTINGS
@given(sidecar=SIDECARS)
def test_sidecars(sidecar):
    from drakeloop.logs import ReadLog
    t = np.arange(50) * 0.001
    path = FOLDER / "sidecar_log.csv"
    if not path.exists():
        pd.DataFrame(dict(t=t, q=np.sin(t), tau=np.cos(t), v=t)).to_csv(path, index=False)
    _File("sidecar_log.yaml", yaml.safe_dump(sidecar, allow_unicode=True))
    _Refused(ReadLog, path)


@SETTINGS
@given(arrays=st.dictionaries(
    st.text(string.ascii_letters + "[]_", min_size=1, max_size=6),
    st.one_of(st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=20)
              .map(np.array),
              st.lists(st.lists(st.integers(-5, 5), min_size=2, max_size=2), max_size=8)
              .map(np.array),
              st.text(max_size=5).map(np.array),
              st.just(np.array([{"a": 1}], dtype=object))), max_size=4),
       suffix=st.sampled_from([".npz", ".mat", ".parquet"]))
def test_npz_mat_and_parquet_logs(arrays, suffix):
    from scipy.io import savemat

    from drakeloop.logs import ReadLog
    path = FOLDER / f"log{suffix}"
    try:
        if suffix == ".mat":
            savemat(path, arrays)
        elif suffix == ".npz":
            np.savez(path, **arrays)  # an object array is a pickle: refused on reading
        else:
            pd.DataFrame({k: v.ravel() for k, v in arrays.items()}).to_parquet(path)
    except (ValueError, TypeError, OverflowError):  # pyarrow's are ValueError's too
        return  # not a file these writers make
    path.with_suffix(".yaml").write_text(yaml.safe_dump(dict(
        SIDECAR, time=next(iter(arrays), "t")), allow_unicode=True))
    _Refused(ReadLog, path)


def _ScenarioKeys():
    import dataclasses

    from drakeloop.diagrams.joint.joint_station import JointStation
    keys = []

    def Walk(cls, prefix):
        for f in dataclasses.fields(cls):
            keys.append(prefix + f.name)
            if dataclasses.is_dataclass(f.type):
                Walk(f.type, f"{prefix}{f.name}.")
    Walk(JointStation, "")
    return keys


@SETTINGS
@given(data=st.data())
def test_scenario_overrides_and_text(data):
    from drakeloop.diagrams.scenario import LoadScenario
    keys = st.one_of(st.sampled_from(_ScenarioKeys()),
                     st.text(string.ascii_letters + "._[]0", max_size=12))
    overrides = data.draw(st.lists(st.tuples(keys, YAML_VALUES).map(
        lambda kv: f"{kv[0]}={yaml.safe_dump(kv[1], default_flow_style=True).strip()}"),
        max_size=3))
    raw = data.draw(st.lists(st.sampled_from(["=", "x", "duration=", "=3", "a=b=c",
                                              "duration=[", "duration=1e999"]),
                             max_size=1))
    text = data.draw(st.one_of(st.just(""), YAML_VALUES.map(
        lambda v: yaml.safe_dump(v, default_flow_style=True))))
    _Refused(lambda: LoadScenario("test_stand", text=text, overrides=[*overrides, *raw]))


@SETTINGS
@given(document=st.one_of(YAML_VALUES, st.fixed_dictionaries({"effects": st.lists(
    st.fixed_dictionaries({}, optional=dict(
        name=st.one_of(YAML_SCALARS, st.sampled_from(
            ["coulomb_friction", "viscous_friction", "actuator_delay", "backlash",
             "payload_mass", "mass_model_error", "sensor_bias"])),
        target=st.one_of(YAML_SCALARS, st.sampled_from(
            ["stand_joint", "stand_joint/position", "arm", "tool", "a,b"])),
        parameters=st.one_of(YAML_VALUES, st.dictionaries(
            st.sampled_from(["force", "coefficient", "delay", "width", "mass", "bias",
                             "x"]), YAML_SCALARS, max_size=3)))), max_size=3)})))
def test_effects_overlays(document):
    from drakeloop.diagrams.scenario import LoadScenario
    path = _File("overlay.yaml", yaml.safe_dump(document, allow_unicode=True))
    _Refused(lambda: LoadScenario("test_stand", overlay=str(path)))


@SETTINGS
@given(meta=st.one_of(YAML_VALUES, st.fixed_dictionaries(
           {}, optional={k: st.one_of(YAML_SCALARS, st.lists(YAML_SCALARS, max_size=3))
                         for k in ("format", "activation", "inputs", "sample_period",
                                   "effort_limit", "history", "hidden", "scales",
                                   "units", "input_mean", "input_std")})),
       arrays=st.dictionaries(st.sampled_from(["w0", "b0", "w1", "b1", "x", "input_mean"]),
                              st.lists(st.floats(allow_nan=True), max_size=6)
                              .map(np.array), max_size=4),
       broken_json=st.booleans())
def test_actuator_net_model_files(meta, arrays, broken_json):
    from drakeloop.systems.actuators.actuator_net_model import LoadModel
    folder = FOLDER / "model"
    folder.mkdir(exist_ok=True)
    (folder / "metadata.json").write_text(
        "{" if broken_json else json.dumps(meta, allow_nan=True))
    np.savez(folder / "weights.npz", **arrays)
    _Refused(LoadModel, folder)


def _Bag() -> Path:
    """One small rosbag2 folder (sqlite3), written once (`_WriteBag`):
    /joint_states (JointState of joints a, b) and /odom_yaw (a Float64), 50
    messages each, 1 ms apart."""
    folder = FOLDER / "bag"
    if folder.exists():
        return folder
    messages = []
    for i in range(50):
        ns = 10**18 + i * 10**6
        messages.append(dict(receive=ns, sec=ns // 10**9, nanosec=ns % 10**9,
                             names=["a", "b"], position=[0.1 * i, -0.1 * i],
                             velocity=[0.1, -0.1], effort=[1.0, 2.0], yaw=0.01 * i,
                             yaw_receive=ns + 3))
    _WriteBag(folder, messages)
    return folder


BAG_COLUMNS = st.fixed_dictionaries(dict(
    topic=st.sampled_from(["/joint_states", "/odom_yaw", "/x", "joint_states"]),
    field=st.sampled_from(
        ["position[a]", "position[b]", "position[1]", "position[7]", "position[z]",
         "effort[a]", "velocity[b]", "data", "velocity", "name", "header.stamp.sec",
         "header", "position[a].x", "position[", "[0]", "data.yaw", ".", ""]),
    signal=st.sampled_from(["a/position", "a/effort", "b/velocity", "base/yaw", "a"]),
    unit=st.sampled_from(["rad", "N·m", "rad/s", "deg", "N"]),
    role=st.sampled_from(["measurement", "input"])),
    optional=dict(at=YAML_SCALARS, over=st.sampled_from(["held", "preceding", "x"])))
VALID_BAG = (dict(stamp="header", base="/joint_states"), dict(q=dict(
    topic="/joint_states", field="position[a]", signal="a/position", unit="deg",
    role="measurement"), yaw=dict(topic="/odom_yaw", field="data", signal="base/yaw",
                                  unit="rad", role="measurement")))
BAG_SETTINGS = st.one_of(
    st.just(VALID_BAG[0]),
    st.fixed_dictionaries(dict(
        stamp=st.sampled_from(["header", "receive", "x"]),
        base=st.sampled_from(["/joint_states", "/odom_yaw", "/none"])),
        optional=dict(align=st.sampled_from(["hold", "linear", "x"]))),
    YAML_VALUES)


@SETTINGS
@given(settings_=BAG_SETTINGS,
       columns=st.one_of(st.just(VALID_BAG[1]), st.dictionaries(
           st.sampled_from(["q", "tau", "yaw", "v"]), BAG_COLUMNS, max_size=3)))
def test_ros2_bag_sidecars(settings_, columns):
    from drakeloop.logs import ReadLog
    bag = _Bag()
    sidecar = _File("bag_sidecar.yaml", yaml.safe_dump(
        dict(format="drakeloop-log/1", bag=settings_, columns=columns), allow_unicode=True))
    _Refused(ReadLog, bag, sidecar)


FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)
JOINT_NAMES = st.lists(st.sampled_from(["a", "b", "", "a ", "é"]), max_size=3)
MESSAGE = st.fixed_dictionaries(dict(
    receive=st.integers(0, 2**63 - 1), sec=st.integers(0, 2**31 - 1),
    nanosec=st.integers(0, 10**9 - 1), names=JOINT_NAMES,
    position=st.lists(FLOATS, max_size=3), velocity=st.lists(FLOATS, max_size=3),
    effort=st.lists(FLOATS, max_size=3), yaw=st.one_of(st.none(), FLOATS)))
PAIR = st.lists(st.floats(-10, 10), min_size=2, max_size=2)


@st.composite
def WELL_FORMED(draw):
    """Messages a robot would log: joints a and b, stamps 1 ms apart (header and
    receive), finite values; the odometry sometimes missing."""
    count = draw(st.integers(1, 6))
    start = draw(st.integers(0, 2**40)) * 10**6
    return [dict(receive=start + i * 10**6, sec=(start + i * 10**6) // 10**9,
                 nanosec=(start + i * 10**6) % 10**9, names=["a", "b"],
                 position=draw(PAIR), velocity=draw(PAIR), effort=draw(PAIR),
                 yaw=draw(st.one_of(st.floats(-3, 3), st.floats(-3, 3), st.none())))
            for i in range(count)]


# Undamaged three times in six.
CORRUPTION = st.one_of(st.none(), st.none(), st.none(),
                       st.tuples(st.just("metadata"), st.text(max_size=40)),
                       st.tuples(st.just("truncate"), st.integers(0, 4096)),
                       st.just(("no database", None)))


def _WriteBag(folder: Path, messages) -> None:
    """A rosbag2 folder (sqlite3) of `messages` on /joint_states and /odom_yaw,
    written with rosbags' own writer, as they are drawn (any stamps, any order,
    names and arrays of any lengths; the yaw received at `yaw_receive` where
    given, else with the joint states)."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    with Writer(folder, version=9, storage_plugin=StoragePlugin.SQLITE3) as writer:
        states = writer.add_connection("/joint_states", "sensor_msgs/msg/JointState",
                                       typestore=store)
        yaw = writer.add_connection("/odom_yaw", "std_msgs/msg/Float64", typestore=store)
        for m in messages:
            header = types["std_msgs/msg/Header"](stamp=types["builtin_interfaces/msg/Time"](
                sec=m["sec"], nanosec=m["nanosec"]), frame_id="")
            state = types["sensor_msgs/msg/JointState"](
                header=header, name=m["names"], position=np.array(m["position"], float),
                velocity=np.array(m["velocity"], float), effort=np.array(m["effort"], float))
            writer.write(states, m["receive"], store.serialize_cdr(
                state, "sensor_msgs/msg/JointState"))
            if m["yaw"] is not None:
                writer.write(yaw, m.get("yaw_receive", m["receive"]), store.serialize_cdr(
                    types["std_msgs/msg/Float64"](data=m["yaw"]), "std_msgs/msg/Float64"))


def _Corrupt(folder: Path, corruption) -> None:
    if corruption is None:
        return
    kind, value = corruption
    database = next(folder.glob("*.db3"))
    if kind == "metadata":
        (folder / "metadata.yaml").write_text(value, encoding="utf-8", errors="surrogatepass")
    elif kind == "truncate":
        data = database.read_bytes()
        database.write_bytes(data[:value])
    else:
        database.unlink()


def _Contents(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


BAG_COUNT = iter(range(10**9))


@SETTINGS
@given(messages=st.one_of(WELL_FORMED(), st.lists(MESSAGE, max_size=6)),
       corruption=CORRUPTION,
       sidecar=st.one_of(st.just((dict(stamp="receive", base="/joint_states"), VALID_BAG[1])),
                         st.just(VALID_BAG), st.tuples(BAG_SETTINGS, st.dictionaries(
           st.sampled_from(["q", "tau", "yaw"]), BAG_COLUMNS, max_size=3))))
def test_generated_ros2_bags(messages, corruption, sidecar):
    from drakeloop.logs import ReadLog
    bag = FOLDER / f"generated_bag_{next(BAG_COUNT)}"
    _WriteBag(bag, messages)
    _Corrupt(bag, corruption)
    settings_, columns = sidecar
    path = _File("generated_bag_sidecar.yaml", yaml.safe_dump(dict(
        format="drakeloop-log/1", bag=settings_, columns=columns), allow_unicode=True))
    before = _Contents(bag)
    _Refused(ReadLog, bag, path)
    assert _Contents(bag) == before
