"""ROS bags through rosbags' ``AnyReader``: the topics chosen, the poses and transforms read, the scans' fields.

The reading rules are :func:`cmaplib.formats.scans.read_bag`'s; this module
holds what needs rosbags, so that the rest of cmaplib imports without it.
"""

from __future__ import annotations

import bisect
import math
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from ..errors import InputError

__all__ = ["bag_scans", "SCAN_TYPE", "POSE_TYPES", "TF_TYPE", "STATIC_TOPIC"]

SCAN_TYPE = "sensor_msgs/msg/LaserScan"
POSE_TYPES = ("nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped")
TF_TYPE = "tf2_msgs/msg/TFMessage"
STATIC_TOPIC = "/tf_static"
_NS = 1_000_000_000


def _stamp(header) -> int:
    return int(header.stamp.sec) * _NS + int(header.stamp.nanosec)


def _frame(name: str) -> str:
    return name.lstrip("/")  # (ROS 1 frames may be written "/laser")


def _yaw(q) -> float:
    # the rotation about z of a unit quaternion; roll and pitch are dropped (the map is 2-D)
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _compose(a, b) -> tuple[float, float, float]:
    """Pose ``b`` (x, y, yaw, in frame B) in frame A, where ``a`` is B's pose in A."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]


@contextmanager
def _opened(path: Path, kind: str, source: str):
    with tempfile.TemporaryDirectory() as folder:
        if kind == "ros1" and path.suffix != ".bag":  # AnyReader tells ROS 1 from ROS 2 by the name's suffix
            (Path(folder) / "scans.bag").symlink_to(path.resolve())
            path = Path(folder) / "scans.bag"
        elif kind == "ros2":
            folder_of = path if path.is_dir() else path.parent
            if not (folder_of / "metadata.yaml").exists():
                raise InputError(source, "metadata.yaml", str(folder_of / "metadata.yaml"),
                                 "missing: a ROS 2 bag is a folder with metadata.yaml and its storage files")
            path = folder_of
        try:
            reader = AnyReader([path], default_typestore=get_typestore(Stores.LATEST))
            reader.open()
        except Exception as exc:  # (rosbags' errors differ by format and version: each becomes one line)
            raise InputError(source, "file", source, f"not a readable bag ({type(exc).__name__}: {exc})") from None
        try:
            yield reader
        finally:
            reader.close()


def _topic(reader, source: str, field: str, name: str | None, types: tuple, what: str) -> str:
    """The topic ``name``, checked, or the one topic of ``types`` when ``name`` is None."""
    topics = reader.topics
    listing = ", ".join(f"{t} ({info.msgtype})" for t, info in sorted(topics.items())) or "no topic"
    if name is not None:
        if name not in topics:
            raise InputError(source, field, name, f"no such topic; the bag has {listing}")
        if topics[name].msgtype not in types:
            raise InputError(source, field, name, f"is {topics[name].msgtype}, not {' or '.join(types)}")
        return name
    found = sorted(t for t, info in topics.items() if info.msgtype in types and t != STATIC_TOPIC)
    if len(found) == 1:
        return found[0]
    reason = f"no {what} topic" if not found else f"{len(found)} {what} topics: name one"
    raise InputError(source, field, None, f"{reason}; the bag has {listing}")


def _messages(reader, source: str, connections: list) -> Iterator[tuple[str, int, object]]:
    """(topic, index on that topic, message) of ``connections`` in the bag's order, deserialised one by one."""
    if not connections:
        return  # (AnyReader reads every topic when given none)
    counts: dict[str, int] = {}
    try:
        for connection, _, raw in reader.messages(connections=connections):
            k = counts[connection.topic] = counts.get(connection.topic, 0) + 1
            try:
                message = reader.deserialize(raw, connection.msgtype)
            except Exception as exc:
                raise InputError(source, f"{connection.topic} message {k}", None,
                                 f"cannot deserialise ({type(exc).__name__}: {exc})") from None
            yield connection.topic, k, message
    except InputError:
        raise
    except Exception as exc:  # (storage cut short or corrupt)
        raise InputError(source, "file", source, f"cannot read on ({type(exc).__name__}: {exc})") from None


class _Tree:
    """The transforms of ``/tf`` (each child's samples in time) and ``/tf_static``: child -> (parent, x, y, yaw)."""

    def __init__(self):
        self.static: dict[str, tuple] = {}
        self.samples: dict[str, list] = {}
        self.times: dict[str, list] = {}

    def add(self, message, static: bool) -> None:
        for t in message.transforms:
            v = t.transform.translation
            link = (_frame(t.header.frame_id), v.x, v.y, _yaw(t.transform.rotation))
            if static:
                self.static[_frame(t.child_frame_id)] = link
            else:
                self.samples.setdefault(_frame(t.child_frame_id), []).append((_stamp(t.header), link))

    def finish(self) -> None:
        for child, samples in self.samples.items():
            samples.sort(key=lambda sample: sample[0])
            self.times[child] = [sample[0] for sample in samples]

    def link(self, child: str, ns: int | None):
        """``child``'s transform at ``ns`` (the latest at or before it; static when ``ns`` is None), None for a
        root, False when its first sample is later."""
        if ns is not None and child in self.samples:
            k = bisect.bisect_right(self.times[child], ns) - 1
            return self.samples[child][k][1] if k >= 0 else False
        return self.static.get(child)

    def chain(self, frame: str, ns: int | None, stop: str | None = None):
        """(``frame``'s pose in the last frame reached, that frame, the frame whose sample was later or None)."""
        pose, at, seen = (0.0, 0.0, 0.0), frame, {frame}
        while at != stop:
            link = self.link(at, ns)
            if not link:
                return pose, at, (at if link is False else None)
            pose = _compose(link[1:], pose)
            at = link[0]
            if at in seen:
                break  # (a loop in the tree: the frames so far)
            seen.add(at)
        return pose, at, None


class _Poses:
    """The poses of an Odometry or PoseStamped topic in time: (x, y, yaw) and the frame they are the pose of."""

    def __init__(self):
        self.samples: list = []
        self.times: list = []

    def add(self, message) -> None:
        pose, child = (message.pose.pose, message.child_frame_id) if hasattr(message, "child_frame_id") else (
            message.pose, "")
        p = pose.position
        self.samples.append((_stamp(message.header), (p.x, p.y, _yaw(pose.orientation)), _frame(child)))

    def finish(self) -> None:
        self.samples.sort(key=lambda sample: sample[0])
        self.times = [sample[0] for sample in self.samples]

    def at(self, ns: int):
        k = bisect.bisect_right(self.times, ns) - 1
        return self.samples[k][1:] if k >= 0 else None


def _laser_pose(where, source, ns, frame, tf, tree, poses, pose_topic):
    """The laser's pose at ``ns`` in the map frame, or the error that names why there is none."""
    stamp = f"{ns / _NS:.9f} s"
    if tf:
        pose, root, later = tree.chain(frame, ns)
        if later is not None:
            raise InputError(source, f"{where}, header.stamp", stamp,
                             f"no transform of {later!r} on {pose_topic} at or before it (the scan has no pose)")
        if root == frame:
            raise InputError(source, f"{where}, header.frame_id", frame,
                             f"no transform from this frame on {pose_topic} or {STATIC_TOPIC}")
        return pose
    found = poses.at(ns)
    if found is None:
        first = f"{poses.times[0] / _NS:.9f} s" if poses.times else "none"
        raise InputError(source, f"{where}, header.stamp", stamp,
                         f"no pose on {pose_topic} at or before it (the first: {first})")
    pose, body = found
    if body and body != frame:  # the pose of the robot's body: add the static chain from the laser up to it
        offset, reached, _ = tree.chain(frame, None, stop=body)
        if reached == body:
            return _compose(pose, offset)
    return pose


def _scan_fields(where, source, message, pose, ns, max_range):
    """Scan's fields (pose, angles, ranges, max_range, time, min_range) of one LaserScan."""
    start, step = float(message.angle_min), float(message.angle_increment)
    top = float(message.range_max) if max_range is None else max_range
    bottom = float(message.range_min)
    for name, value in (("angle_min", start), ("angle_increment", step), ("range_max", top),
                        ("range_min", bottom)):
        if not math.isfinite(value):
            raise InputError(source, f"{where}, {name}", value, "must be finite")
    if top <= 0:
        raise InputError(source, f"{where}, range_max", top, "must be > 0")
    ranges = np.asarray(message.ranges, dtype=float)
    # REP 117: +inf no echo within range_max, -inf too close, NaN no measurement; none is a return
    ranges = np.where(np.isposinf(ranges), top, ranges)
    ranges = np.where(np.isfinite(ranges), ranges, 0.0)
    x, y, yaw = pose
    angles = start + np.arange(len(ranges)) * step
    return (x, y, math.remainder(yaw, 2 * math.pi)), angles, ranges, top, ns / _NS, bottom


def bag_scans(path: Path, kind: str, scan_topic, pose_topic, max_range) -> Iterator[tuple]:
    """Scan's fields for each LaserScan of the bag (``kind`` "ros1" or "ros2"); rules in ``read_bag``."""
    source = str(path)
    with _opened(path, kind, source) as reader:
        scan_topic = _topic(reader, source, "scan_topic", scan_topic, (SCAN_TYPE,), SCAN_TYPE)
        pose_topic = _topic(reader, source, "pose_topic", pose_topic, (*POSE_TYPES, TF_TYPE),
                            f"pose ({', '.join(POSE_TYPES)} or {TF_TYPE})")
        tf = reader.topics[pose_topic].msgtype == TF_TYPE
        tree, poses = _Tree(), _Poses()
        pose_connections = [c for c in reader.connections if c.topic == pose_topic or (
            c.topic == STATIC_TOPIC and c.msgtype == TF_TYPE)]
        for topic, _, message in _messages(reader, source, pose_connections):  # (all poses first: the latest
            if topic == STATIC_TOPIC and topic != pose_topic:                  # at or before each stamp)
                tree.add(message, static=True)
            elif tf:
                tree.add(message, static=False)
            else:
                poses.add(message)
        tree.finish()
        poses.finish()
        scans = [c for c in reader.connections if c.topic == scan_topic]
        for _, k, message in _messages(reader, source, scans):
            where = f"{scan_topic} message {k}"
            ns = _stamp(message.header)
            pose = _laser_pose(where, source, ns, _frame(message.header.frame_id), tf, tree, poses, pose_topic)
            yield _scan_fields(where, source, message, pose, ns, max_range)
