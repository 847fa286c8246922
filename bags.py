"""ROS 2 bags as logs: a rosbag2 folder (sqlite3 or MCAP storage) read with
`rosbags` (pure Python, no ROS installation) into the columns of the one log
format (logs.py). The sidecar beside the folder (`run/` → `run.yaml`) maps a
topic and a field of its messages to each signal:

    format: drakeloop-log/1
    bag:
      stamp: header         # header | receive (default header)
      base: /joint_states   # the topic whose stamps are the log's rows
      align: hold           # hold | linear (default hold)
    columns:
      q:   {topic: /joint_states, field: position[stand_joint],
            signal: stand_joint/position, unit: rad, role: measurement}
      fz:  {topic: /wrench, field: wrench.force.z, signal: ..., unit: N, ...}
      yaw: {topic: /odom, field: pose.pose.orientation.yaw, signal: base/yaw, ...}

- `stamp`: a message's time is its `header.stamp` (when it was measured) or the
  time the recorder received it (`receive`, for messages without a header).
- `field`: a dotted path into the message; `name[joint]` picks an array's element
  by the message's `name` list (sensor_msgs/JointState) or `joint_names`,
  `name[2]` by index; `yaw` of a quaternion is its heading about z (rad,
  unwrapped over the topic's messages).
- One time base: the rows are the `base` topic's stamps (needed when the columns
  come from several topics), t = 0 s at the first row. `hold`: each row takes a
  topic's latest message at or before it; `linear`: interpolates between the
  messages on either side. Rows before every topic has a message (and, with
  `linear`, after any topic's last) are left out.
- `at: first | last` and `over: preceding` mean what they mean for a table.

Messages are read in stamp order; the sidecar's other keys are checked by logs.py.
"""

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from drakeloop.errors import DidYouMean, LogError

STAMPS = ("header", "receive")
ALIGNS = ("hold", "linear")
_SEGMENT = re.compile(r"^([A-Za-z_]\w*)(?:\[([^\]]+)\])?$")


@dataclass(frozen=True)
class BagSettings:
    stamp: str = "header"
    base: str | None = None
    align: str = "hold"


def IsBag(path: Path) -> bool:
    """A rosbag2 folder: one with the `metadata.yaml` every rosbag2 bag has."""
    return path.is_dir() and (path / "metadata.yaml").is_file()


def ParseBagSettings(section, entries: dict[str, dict], sidecar: Path) -> BagSettings:
    """The sidecar's `bag:` section (may be absent) and the columns' `topic` and
    `field`, checked; a `LogError` names the key at fault."""
    section = {} if section is None else section
    if not isinstance(section, dict):
        raise LogError(f"{sidecar}: bag must be a mapping of stamp, base, align")
    unknown = set(section) - {"stamp", "base", "align"}
    if unknown:
        raise LogError(f"{sidecar}: bag: unknown key(s) {sorted(unknown)}")
    settings = BagSettings(**section)
    if settings.stamp not in STAMPS:
        raise LogError(f"{sidecar}: bag.stamp must be one of {STAMPS}, got "
                       f"{settings.stamp!r}")
    if settings.align not in ALIGNS:
        raise LogError(f"{sidecar}: bag.align must be one of {ALIGNS}, got "
                       f"{settings.align!r}")
    for name, entry in entries.items():
        for key in ("topic", "field"):
            if not isinstance(entry.get(key), str) or not entry[key]:
                raise LogError(f"{sidecar}: columns.{name}.{key} must name the "
                               f"message's {key} (a bag's columns are topic fields)")
        _Segments(entry["field"], f"{sidecar}: columns.{name}.field")
    topics = sorted({e["topic"] for e in entries.values()})
    if settings.base is None:
        if len(topics) > 1:
            raise LogError(f"{sidecar}: the columns come from {len(topics)} topics "
                           f"{topics}; bag.base must say whose stamps are the rows")
        settings = BagSettings(settings.stamp, topics[0], settings.align)
    elif settings.base not in topics:
        raise LogError(f"{sidecar}: bag.base '{settings.base}' is not a topic of the "
                       f"columns{DidYouMean(settings.base, topics)}; topics: {topics}")
    return settings


def _Segments(field: str, where: str) -> list[tuple[str, str | int | None]]:
    segments = []
    for part in field.split("."):
        match = _SEGMENT.match(part)
        if match is None:
            raise LogError(f"{where}: '{field}' is not a field path like "
                           "'position[joint]' or 'wrench.force.z'")
        attribute, key = match.groups()
        segments.append((attribute, int(key) if key and key.isdigit() else key))
    return segments


def ReadBag(path: Path, sidecar: Path, entries: dict[str, dict],
            settings: BagSettings, time_name: str) -> tuple[pd.DataFrame, dict]:
    """The bag's columns on the base topic's stamps (`time_name`, s from the first
    row), and the `at:` columns' single values, as logs.py's table readers give
    them."""
    if time_name in entries:
        raise LogError(f"{sidecar}: column name '{time_name}' is the time; rename it")
    series = _TopicSeries(path, sidecar, entries, settings.stamp)
    rows = series[settings.base][0]
    keep = np.ones(len(rows), bool)
    for stamps, _ in series.values():
        keep &= rows >= stamps[0]
        if settings.align == "linear":
            keep &= rows <= stamps[-1]
    if not keep.any():
        raise LogError(f"{path}: no stamp of {settings.base} at which every topic "
                       f"of {sidecar.name} has a message")
    rows = rows[keep]
    table, instants = {time_name: (rows - rows[0]) * 1e-9}, {}
    for name, entry in entries.items():
        stamps, values = series[entry["topic"]]
        values = values[name]
        if "at" in entry:
            instants[name] = float(values[0 if entry["at"] == "first" else -1])
        elif settings.align == "linear":
            table[name] = np.interp((rows - rows[0]).astype(float),
                                    (stamps - rows[0]).astype(float), values)
        else:
            table[name] = values[np.searchsorted(stamps, rows, side="right") - 1]
    return pd.DataFrame(table), instants


def _TopicSeries(path, sidecar, entries, stamp):
    """topic → (stamps in ns, sorted; column name → values at those stamps)."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    try:
        reader = AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except Exception as e:  # rosbags' own exceptions, and unreadable storage
        raise LogError(f"{path}: cannot be read as a ROS 2 bag: "
                       f"{type(e).__name__}: {e}") from None
    try:
        present = sorted({c.topic for c in reader.connections})
        by_topic = {}
        for name, entry in entries.items():
            if entry["topic"] not in present:
                raise LogError(f"{sidecar}: columns.{name}.topic '{entry['topic']}' "
                               f"is not in {path}{DidYouMean(entry['topic'], present)}"
                               f"; topics: {present}")
            by_topic.setdefault(entry["topic"], {})[name] = _Segments(
                entry["field"], name)
        stamps = {topic: [] for topic in by_topic}
        values = {topic: {name: [] for name in c} for topic, c in by_topic.items()}
        connections = [c for c in reader.connections if c.topic in by_topic]
        wheres = {(c.id, name): f"{path}: {c.topic} ({c.msgtype}), columns.{name}"
                  f".field '{entries[name]['field']}'"
                  for c in connections for name in by_topic[c.topic]}
        for connection, received, raw in reader.messages(connections=connections):
            message = reader.deserialize(raw, connection.msgtype)
            topic = connection.topic
            stamps[topic].append(received if stamp == "receive"
                                 else _HeaderStamp(message, topic, sidecar))
            for name, segments in by_topic[topic].items():
                values[topic][name].append(
                    _Value(message, segments, wheres[connection.id, name]))
    finally:
        reader.close()
    series = {}
    for topic, topic_stamps in stamps.items():
        if not topic_stamps:
            raise LogError(f"{path}: topic {topic} has no messages")
        order = np.argsort(np.asarray(topic_stamps, np.int64), kind="stable")
        columns = {}
        for name, column in values[topic].items():
            column = np.asarray(column, float)[order]
            if by_topic[topic][name][-1][0] == "yaw":
                column = np.unwrap(column)
            columns[name] = column
        series[topic] = (np.asarray(topic_stamps, np.int64)[order], columns)
    return series


def _HeaderStamp(message, topic, sidecar) -> int:
    header = getattr(message, "header", None)
    if header is None:
        raise LogError(f"{sidecar}: bag.stamp is header, but {topic}'s messages have "
                       "no header; use stamp: receive")
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def _Value(message, segments, where) -> float:
    value = message
    for attribute, key in segments:
        if (attribute == "yaw" and not hasattr(value, "yaw")
                and all(hasattr(value, c) for c in "xyzw")):
            x, y, z, w = value.x, value.y, value.z, value.w
            value = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
            continue
        if not hasattr(value, attribute):
            fields = list(getattr(value, "__dataclass_fields__", ()))
            raise LogError(f"{where}: {type(value).__name__} has no field "
                           f"'{attribute}'{DidYouMean(attribute, fields)}; fields: "
                           f"{fields}")
        parent, value = value, getattr(value, attribute)
        if key is None:
            continue
        if isinstance(key, str):
            names = list(getattr(parent, "name", None) or
                         getattr(parent, "joint_names", None) or [])
            if key not in names:
                raise LogError(f"{where}: no joint '{key}' in the message's names "
                               f"{names}{DidYouMean(key, names)}")
            key = names.index(key)
        if key >= len(value):
            raise LogError(f"{where}: '{attribute}' has {len(value)} element(s), "
                           f"no [{key}]")
        value = value[key]
    try:
        return float(value)
    except (TypeError, ValueError):
        raise LogError(f"{where}: is a {type(value).__name__}, not a number") from None
