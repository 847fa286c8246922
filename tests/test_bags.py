"""ROS 2 bags as logs: bags written here with rosbags' own writer, in both storage
formats, read through a sidecar; the gap workflow and the actuator net get the same
results from a bag as from the same data in Parquet; topics at different rates,
header against receive time, and the errors a wrong sidecar gets."""

import json
import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import yaml
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from drakeloop.cli import main
from drakeloop.errors import LogError
from drakeloop.logs import ReadLog

STORE = get_typestore(Stores.ROS2_HUMBLE)
EPOCH_NS = 1_734_000_000 * 10**9  # stamps are Unix times: t = 0 is far from 0 ns
JOINT_STATE_FIELDS = ("position", "velocity", "effort")


def _Stamp(ns):
    return STORE.types["builtin_interfaces/msg/Time"](
        sec=int(ns // 10**9), nanosec=int(ns % 10**9))


def _Header(ns):
    return STORE.types["std_msgs/msg/Header"](stamp=_Stamp(ns), frame_id="")


def _Write(path, storage, topics):
    """topics: name → (msgtype, [(receive ns, message)])."""
    with Writer(path, version=9, storage_plugin=storage) as writer:
        for topic, (msgtype, messages) in topics.items():
            connection = writer.add_connection(topic, msgtype, typestore=STORE)
            for received, message in messages:
                writer.write(connection, int(received),
                             STORE.serialize_cdr(message, msgtype))


def _JointState(ns, names, **arrays):
    return STORE.types["sensor_msgs/msg/JointState"](
        header=_Header(ns), name=list(names),
        **{f: np.asarray(arrays.get(f, []), float) for f in JOINT_STATE_FIELDS})


def WriteLogAsBag(table_path, bag_path, storage, *, latency_ns=0):
    """A Parquet log and its sidecar (read with pandas and yaml) as a bag:
    position, velocity and effort on /joint_states, any other kind K of signal as
    the position of a JointState on /K; and the sidecar that maps them back."""
    table = pd.read_parquet(table_path)
    columns = yaml.safe_load(table_path.with_suffix(".yaml").read_text())["columns"]
    topics, entries = {}, {}
    for name, entry in columns.items():
        joint, kind = entry["signal"].split("/")
        topic, field = (("/joint_states", kind) if kind in JOINT_STATE_FIELDS
                        else (f"/{kind}", "position"))
        topics.setdefault(topic, {}).setdefault(joint, {})[field] = table[name]
        entries[name] = dict(entry, topic=topic, field=f"{field}[{joint}]")
    messages = {}
    for topic, joints in topics.items():
        names = sorted(joints)
        messages[topic] = ("sensor_msgs/msg/JointState", [
            (EPOCH_NS + ns + latency_ns, _JointState(EPOCH_NS + ns, names, **{
                f: [joints[j][f].iloc[row] for j in names]
                for f in JOINT_STATE_FIELDS if f in joints[names[0]]}))
            for row, ns in enumerate(np.round(table["t"].to_numpy() * 1e9)
                                     .astype(np.int64))])
    _Write(bag_path, storage, messages)
    sidecar = dict(format="drakeloop-log/1",
                   bag=dict(stamp="header", base="/joint_states"), columns=entries)
    bag_path.with_suffix(".yaml").write_text(yaml.safe_dump(sidecar, sort_keys=False))
    return bag_path


STORAGES = pytest.mark.parametrize("storage", [StoragePlugin.SQLITE3, StoragePlugin.MCAP],
                                   ids=lambda storage: storage.name.lower())


@pytest.fixture(scope="module")
def friction_log(tmp_path_factory):
    """10 s of the test stand with a viscous friction its model lacks, in Parquet."""
    from drakeloop.diagrams.joint.joint_loop import (
        CreateLoopContext,
        MakeJointLoop,
        SimulateJointLoop,
    )
    from drakeloop.diagrams.joint.joint_station import EffectConfig, WithEffects
    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import WriteLog
    stand = LoadSetup("test_stand")
    hidden = [EffectConfig("viscous_friction", "stand_joint", {"coefficient": 0.6})]
    machine = replace(WithEffects(stand, hidden), time_step=stand.controller_period / 4)
    loop = MakeJointLoop(machine, log_period=stand.controller_period)
    context = CreateLoopContext(loop, initial_position=stand.reference.offset)
    table, columns = SimulateJointLoop(loop, context, 10.0)
    return WriteLog(table, tmp_path_factory.mktemp("stand") / "log.parquet", columns)


@STORAGES
def test_a_bag_reads_as_the_same_log_as_its_parquet(friction_log, tmp_path, storage):
    bag = WriteLogAsBag(friction_log, tmp_path / "run", storage)
    assert {p.suffix for p in bag.iterdir()} >= {".yaml", {"sqlite3": ".db3"}.get(
        storage.name.lower(), ".mcap")}
    from_table, from_bag = ReadLog(friction_log), ReadLog(bag)
    assert from_bag.columns == from_table.columns
    # t from integer nanoseconds after a Unix epoch, back to seconds from the start
    np.testing.assert_allclose(from_bag.t, from_table.t, rtol=0, atol=1e-12)
    for name in from_table.columns:
        np.testing.assert_array_equal(from_bag.table[name], from_table.table[name])


def _GapEffects(log, out):
    assert main(["gap", "--scenario", "test_stand", "--log", str(log),
                 "--out", str(out)]) == 0
    report = json.loads((out / "gap_report.json").read_text())
    return [(e["name"], e["target"], {k: p["value"] for k, p in
                                      e["parameters"].items()})
            for e in report["effects"]]


@pytest.fixture(scope="module")
def parquet_effects(friction_log):
    return _GapEffects(friction_log, friction_log.parent / "gap")


@STORAGES
def test_gap_names_the_same_effect_and_value_from_a_bag(
        friction_log, parquet_effects, tmp_path, storage):
    bag = WriteLogAsBag(friction_log, tmp_path / "run", storage)
    effects = _GapEffects(bag, tmp_path / "gap")
    assert [e[:2] for e in parquet_effects] == [("viscous_friction", "stand_joint")]
    assert parquet_effects[0][2]["coefficient"] == pytest.approx(0.6, rel=0.05)
    assert [e[:2] for e in effects] == [e[:2] for e in parquet_effects]
    assert effects[0][2]["coefficient"] == pytest.approx(
        parquet_effects[0][2]["coefficient"], rel=1e-9)


def test_actuator_net_trains_the_same_weights_from_a_bag(tmp_path):
    log = tmp_path / "stand.parquet"
    assert main(["actuator-net", "collect", "--duration", "8", "--out", str(log)]) == 0
    sources = dict(parquet=log, **{
        storage.name.lower(): WriteLogAsBag(log, tmp_path / f"bag_{storage.name}",
                                            storage)
        for storage in (StoragePlugin.SQLITE3, StoragePlugin.MCAP)})
    for name, source in sources.items():
        assert main(["actuator-net", "train", "--log", str(source), "--epochs", "3",
                     "--out", str(tmp_path / f"net_{name}")]) == 0
    for name in ("sqlite3", "mcap"):
        _SameWeights(tmp_path / "net_parquet", tmp_path / f"net_{name}")


def _SameWeights(a_folder, b_folder):
    with np.load(a_folder / "weights.npz") as a, np.load(b_folder / "weights.npz") as b:
        assert sorted(a.files) == sorted(b.files)
        for name in a.files:
            np.testing.assert_array_equal(a[name], b[name])


def _Float64(value):
    return STORE.types["std_msgs/msg/Float64"](data=value)


def _WrenchStamped(ns, fz):
    types = STORE.types
    vector = types["geometry_msgs/msg/Vector3"]
    return types["geometry_msgs/msg/WrenchStamped"](
        header=_Header(ns), wrench=types["geometry_msgs/msg/Wrench"](
            force=vector(x=0.0, y=0.0, z=fz), torque=vector(x=0.0, y=0.0, z=0.0)))


def _TwoRateBag(path, storage=StoragePlugin.MCAP):
    """/wrench at 100 Hz from 0 s with fz = 10 t; /js at 30 Hz from 0.05 s with
    position = 2 t (header times); each received 3 ms late plus 0–0.9 ms."""
    wrench = [(EPOCH_NS + 10**7 * k + 3_000_000 + 100_000 * (k % 10),
               _WrenchStamped(EPOCH_NS + 10**7 * k, 10 * 0.01 * k)) for k in range(100)]
    slow = [50_000_000 + round(1e9 * k / 30) for k in range(25)]
    joint = [(EPOCH_NS + ns + 3_000_000, _JointState(EPOCH_NS + ns, ["j"],
                                                     position=[2 * ns * 1e-9]))
             for ns in slow]
    _Write(path, storage, {"/wrench": ("geometry_msgs/msg/WrenchStamped", wrench),
                           "/js": ("sensor_msgs/msg/JointState", joint)})
    return path, np.array(slow)


def _Sidecar(bag, columns, **settings):
    path = bag.with_suffix(".yaml")
    path.write_text(yaml.safe_dump(dict(bag=settings, columns=columns)))
    return path


FZ = dict(topic="/wrench", field="wrench.force.z", signal="tool/force_z", unit="N",
          role="measurement")
Q = dict(topic="/js", field="position[j]", signal="j/position", unit="rad",
         role="measurement")


@pytest.mark.parametrize("align", ["hold", "linear"])
def test_topics_at_different_rates_come_onto_the_base_topics_stamps(tmp_path, align):
    bag, slow = _TwoRateBag(tmp_path / "two")
    _Sidecar(bag, dict(fz=FZ, q=Q), base="/wrench", align=align)
    log = ReadLog(bag)
    # rows: the 100 Hz stamps from the first /js message (0.05 s) on; with linear
    # only up to its last (0.05 + 24/30 = 0.85 s)
    rows = np.arange(5, 86 if align == "linear" else 100) * 0.01
    np.testing.assert_allclose(log.t, rows - 0.05, atol=1e-12)
    np.testing.assert_allclose(log.Signal("tool/force_z"), 10 * rows, atol=1e-12)
    if align == "linear":
        np.testing.assert_allclose(log.Signal("j/position"), 2 * rows, atol=1e-12)
    else:  # the latest 30 Hz message at or before each row
        latest = slow[np.searchsorted(slow, np.round(rows * 1e9), side="right") - 1]
        np.testing.assert_allclose(log.Signal("j/position"), 2 * latest * 1e-9,
                                   atol=1e-12)


def test_receive_time_places_each_message_when_it_arrived(tmp_path):
    bag, _ = _TwoRateBag(tmp_path / "two", StoragePlugin.SQLITE3)
    _Sidecar(bag, dict(fz=FZ), stamp="receive")
    log = ReadLog(bag)
    k = np.arange(100)
    arrived = 0.01 * k + 0.003 + 0.0001 * (k % 10)
    np.testing.assert_allclose(log.t, arrived - arrived[0], atol=1e-12)
    np.testing.assert_allclose(log.Signal("tool/force_z"), 0.1 * k, atol=1e-12)


def test_odometry_yaw_is_unwrapped_and_poses_may_be_taken_at_the_ends(tmp_path):
    types = STORE.types
    odometry = []
    for k in range(200):  # one and a half turns on a circle of 0.5 m in 2 s
        ns, heading = EPOCH_NS + 10**7 * k, 3 * math.pi * k / 199
        pose = types["geometry_msgs/msg/Pose"](
            position=types["geometry_msgs/msg/Point"](
                x=0.5 * math.sin(heading), y=0.5 * (1 - math.cos(heading)), z=0.0),
            orientation=types["geometry_msgs/msg/Quaternion"](
                x=0.0, y=0.0, z=math.sin(heading / 2), w=math.cos(heading / 2)))
        odometry.append((ns, types["nav_msgs/msg/Odometry"](
            header=_Header(ns), child_frame_id="base",
            pose=types["geometry_msgs/msg/PoseWithCovariance"](
                pose=pose, covariance=np.zeros(36)),
            twist=types["geometry_msgs/msg/TwistWithCovariance"](
                twist=types["geometry_msgs/msg/Twist"](
                    linear=types["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                    angular=types["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)),
                covariance=np.zeros(36)))))
    bag = tmp_path / "odom"
    _Write(bag, StoragePlugin.MCAP, {"/odom": ("nav_msgs/msg/Odometry", odometry)})
    pose = dict(topic="/odom", unit="m", role="measurement")
    _Sidecar(bag, dict(
        yaw=dict(pose, field="pose.pose.orientation.yaw", signal="base/yaw", unit="rad"),
        x_end=dict(pose, field="pose.pose.position.x", signal="base/x", at="last"),
        y_start=dict(pose, field="pose.pose.position.y", signal="base/y", at="first")))
    log = ReadLog(bag)
    np.testing.assert_allclose(log.Signal("base/yaw"),
                               3 * math.pi * np.arange(200) / 199, atol=1e-9)
    assert list(log.Instants("base/x")) == [199]
    assert list(log.Instants("base/y")) == [0]
    assert log.Signal("base/x")[199] == pytest.approx(0.0, abs=1e-12)  # sin(3π)
    assert log.Signal("base/y")[0] == 0.0


@pytest.mark.parametrize("columns, settings, message", [
    (dict(q=dict(Q, topic="/jss")), {}, "columns.q.topic '/jss' is not in"),
    (dict(q=dict(Q, field="positon[j]")), {},
     "JointState has no field 'positon' (did you mean 'position'?)"),
    (dict(q=dict(Q, field="position[k]")), {}, "no joint 'k' in the message's names"),
    (dict(q=dict(Q, field="velocity[j]")), {}, "'velocity' has 0 element(s), no [0]"),
    (dict(q=dict(Q, field="header.frame_id")), {}, "is a str, not a number"),
    (dict(q=dict(Q, field="position[j")), {}, "is not a field path"),
    (dict(q=Q, fz=FZ), {}, "bag.base must say whose stamps are the rows"),
    (dict(q=Q, fz=FZ), dict(base="/odom"), "bag.base '/odom' is not a topic"),
    (dict(q=Q), dict(stamp="sent"), "bag.stamp must be one of"),
    (dict(q=Q, n={k: v for k, v in Q.items() if k != "field"}), {},
     "columns.n.field must name"),
])
def test_a_wrong_bag_sidecar_names_the_key_at_fault(tmp_path, columns, settings,
                                                    message):
    bag, _ = _TwoRateBag(tmp_path / "two")
    sidecar = _Sidecar(bag, columns, **settings)
    with pytest.raises(LogError, match="^" + str(sidecar if "bag." in message or
                                                  "must name" in message else bag)
                       .replace(".", r"\.")) as error:
        ReadLog(bag)
    assert message in str(error.value)


def test_a_bag_without_headers_needs_receive_time(tmp_path):
    bag = tmp_path / "plain"
    _Write(bag, StoragePlugin.SQLITE3, {"/u": ("std_msgs/msg/Float64", [
        (EPOCH_NS + 10**7 * k, _Float64(0.5 * k)) for k in range(10)])})
    column = dict(u=dict(topic="/u", field="data", signal="j/effort", unit="N·m",
                         role="input"))
    _Sidecar(bag, column)
    with pytest.raises(LogError, match="messages have no header; use stamp: receive"):
        ReadLog(bag)
    _Sidecar(bag, column, stamp="receive")
    np.testing.assert_allclose(ReadLog(bag).Signal("j/effort"), 0.5 * np.arange(10))


def test_a_bag_and_a_table_refuse_each_others_sidecars(friction_log, tmp_path, capsys):
    bag, _ = _TwoRateBag(tmp_path / "two")
    bag.with_suffix(".yaml").write_text(friction_log.with_suffix(".yaml").read_text())
    with pytest.raises(LogError, match="is a ROS 2 bag: each column of two.yaml needs"):
        ReadLog(bag)
    with pytest.raises(LogError, match="but .* is not a ROS 2 bag folder"):
        ReadLog(friction_log, _Sidecar(bag, dict(q=Q)))
    (storage,) = [p for p in bag.iterdir() if p.suffix == ".mcap"]
    with pytest.raises(LogError, match="a ROS 2 bag's storage file; give the bag's"):
        ReadLog(storage, bag.with_suffix(".yaml"))
    (tmp_path / "empty").mkdir()
    assert main(["gap", "--scenario", "test_stand", "--log", str(tmp_path / "empty"),
                 "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err.strip()
    assert error.endswith("a folder, but not a ROS 2 bag (no metadata.yaml)")
    assert "\n" not in error and not (tmp_path / "out").exists()
