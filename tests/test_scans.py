"""cmaplib.formats.scans: CARMEN lines worked by hand, every error's message, bags written by rosbags' own writers."""

import gzip
import math
import re
from pathlib import Path

import numpy as np
import pytest

from cmaplib.errors import InputError
from cmaplib.formats.scans import Scan, fallback_max_range, read_bag, read_carmen, read_scans

LOGS = Path(__file__).resolve().parents[2] / "shared" / "logs"  # (the project sits beside shared/)
OREBRO = LOGS / "orebro-corrected.log.gz"
R2 = math.sqrt(2.0)
TAIL = "0 0 0 12.5 host 12.75"  # odom x y theta, timestamp, host, logger timestamp


def at(path):
    """The start of an error's message about ``path``, as a pattern."""
    return "^" + re.escape(str(path))


def write(tmp_path, text, name="test.log", compress=False):
    path = tmp_path / name
    path.write_bytes(gzip.compress(text.encode()) if compress else text.encode())
    return path


def one(path, **options):
    scans = list(read_carmen(path, **options))
    assert len(scans) == 1
    return scans[0]


# ------------------------------------------------------------------------------------- CARMEN, by hand
def test_a_four_beam_flaser_line(tmp_path):
    # 4 beams (even): 180 / 4 = 45 degrees apart from -90; the laser at (1, 2) facing +y (theta = 90 degrees),
    # so the beams point along 0, 45, 90 and 135 degrees in the map
    path = write(tmp_path, f"FLASER 4 1.0 2.0 3.0 4.0 1.0 2.0 {math.pi / 2!r} {TAIL}\n")
    scan = one(path)
    assert scan.pose == (1.0, 2.0, math.pi / 2) and scan.time == 12.5 and len(scan) == 4
    np.testing.assert_allclose(scan.angles, [-math.pi / 2, -math.pi / 4, 0.0, math.pi / 4], atol=1e-15)
    np.testing.assert_array_equal(scan.ranges, [1.0, 2.0, 3.0, 4.0])
    assert scan.max_range == 81.83 and scan.valid.all()  # no PARAM: the SICK's 80 m mode
    np.testing.assert_allclose(scan.endpoints(), [[2.0, 2.0], [1.0 + R2, 2.0 + R2], [1.0, 5.0],
                                                  [1.0 - 2 * R2, 2.0 + 2 * R2]], atol=1e-12)


def test_a_five_beam_flaser_line_with_the_params_maximum(tmp_path):
    # 5 beams (odd): 180 / (5 - 1) = 45 degrees apart, both ends included; PARAM robot_front_laser_max 3:
    # the range of 3.0 is no return, 2.9 is one
    text = ("# a comment\nPARAM robot_front_laser_max 3.0 0 host 0\nODOM 0 0 0 0 0 0 0 host 0\n"
            f"FLASER 5 1.0 2.0 3.0 2.9 0.5 0.0 0.0 0.0 {TAIL}\nNEFF 1 2 3\nSYNC tag\n")
    scan = one(write(tmp_path, text))
    np.testing.assert_allclose(np.degrees(scan.angles), [-90, -45, 0, 45, 90], atol=1e-12)
    assert scan.max_range == 3.0
    np.testing.assert_array_equal(scan.valid, [True, True, False, True, True])
    h = 1 / R2
    np.testing.assert_allclose(scan.endpoints(), [[0.0, -1.0], [2 * h, -2 * h], [2.9 * h, 2.9 * h], [0.0, 0.5]],
                               atol=1e-12)


def test_the_params_resolution_gives_the_step_and_rlaser_reads_the_rear_params(tmp_path):
    text = ("PARAM laser_front_laser_resolution 30 nohost 0\nPARAM robot_front_laser_max 2.0 nohost 0\n"
            "PARAM robot_rear_laser_max 9.0 nohost 0\n"
            f"FLASER 4 1 1 1 5 0 0 0 {TAIL}\nRLASER 5 1 1 1 1 5 0 0 0 {TAIL}\n")
    front, rear = read_carmen(write(tmp_path, text))
    np.testing.assert_allclose(np.degrees(front.angles), [-90, -60, -30, 0], atol=1e-12)
    np.testing.assert_allclose(np.degrees(rear.angles), [-90, -45, 0, 45, 90], atol=1e-12)  # (no rear step)
    assert (front.max_range, rear.max_range) == (2.0, 9.0)
    np.testing.assert_array_equal(front.valid, [True, True, True, False])
    assert rear.valid.all()


def test_a_max_range_argument_overrides_the_params(tmp_path):
    path = write(tmp_path, f"PARAM robot_front_laser_max 3.0 0 h 0\nFLASER 4 1 2 3 4 0 0 0 {TAIL}\n")
    scan = one(path, max_range=2.5)
    assert scan.max_range == 2.5
    np.testing.assert_array_equal(scan.valid, [True, True, False, False])


def test_without_a_maximum_the_sick_codes_are_no_returns():
    assert fallback_max_range([1.0, 32.767, 5.0]) == 32.759  # the 32 m (mm) mode's codes
    assert fallback_max_range([1.0, 32.5]) == 81.83
    assert fallback_max_range([81.91, 20.0]) == 81.83  # the 80 m (cm) mode's
    assert fallback_max_range([]) == 81.83


def test_a_robotlaser1_line(tmp_path):
    # start -90 deg, 90 deg apart, max 10: the laser at (2, 3) facing +x; the range 10 is no return
    a = math.pi / 2
    line = (f"ROBOTLASER1 0 {-a!r} {math.pi!r} {a!r} 10.0 0.01 0 3 1.0 2.0 10.0 0 "
            "2.0 3.0 0.0 1.9 3.0 0.0 0.1 0.0 1.0 1.0 0.5 5.5 host 5.75\n")
    scan = one(write(tmp_path, line))
    assert scan.pose == (2.0, 3.0, 0.0) and scan.time == 5.5 and scan.max_range == 10.0
    np.testing.assert_allclose(scan.angles, [-a, 0.0, a], atol=1e-15)
    np.testing.assert_array_equal(scan.valid, [True, True, False])
    np.testing.assert_allclose(scan.endpoints(), [[2.0, 2.0], [4.0, 3.0]], atol=1e-12)
    # with 2 remissions and without the turn axis (older loggers), and a max_range argument
    older = line.replace(" 0 2.0 3.0 0.0 1.9", " 2 0.5 0.6 2.0 3.0 0.0 1.9").replace(" 0.5 5.5", " 5.5")
    scan = one(write(tmp_path, older, "older.log"), max_range=1.5)
    assert scan.max_range == 1.5 and scan.time == 5.5
    np.testing.assert_array_equal(scan.valid, [True, False, False])


def test_gzip_and_plain_are_told_by_their_bytes_not_their_names(tmp_path):
    text = f"FLASER 4 1.0 2.0 3.0 4.0 1.0 2.0 0.5 {TAIL}\n" * 3
    plain = list(read_scans(write(tmp_path, text, "plain.log.gz")))
    packed = list(read_scans(write(tmp_path, text, "packed.log", compress=True)))
    assert len(plain) == len(packed) == 3
    for a, b in zip(plain, packed):
        assert a.pose == b.pose == (1.0, 2.0, 0.5)
        np.testing.assert_array_equal(a.ranges, b.ranges)


def test_the_scan_record_is_frozen_and_finite():
    scan = Scan((0, 0, 0), [0.0, 0.5], [1.0, 0.0], 5.0)
    assert scan.pose == (0.0, 0.0, 0.0) and scan.valid.tolist() == [True, False]  # (a range of 0 is no return)
    with pytest.raises(ValueError, match="read-only"):
        scan.ranges[0] = 2.0
    with pytest.raises(AttributeError):
        scan.max_range = 3.0
    with pytest.raises(ValueError, match="finite"):
        Scan((0, 0, 0), [0.0], [np.inf], 5.0)
    with pytest.raises(ValueError, match="one beam each"):
        Scan((0, 0, 0), [0.0, 1.0], [1.0], 5.0)


# ------------------------------------------------------------------------------------- CARMEN, errors
@pytest.mark.parametrize("line, message", [
    ("FLASER 4 1.0 2.0", r"line 2, FLASER field count = 4: expected 15 for num_readings = 4.*\(truncated line\?\)"),
    (f"FLASER 4 1 2 3 4 0 0 0 {TAIL} extra", r"line 2, FLASER field count = 16: expected 15 for num_readings = 4"),
    ("FLASER", r"line 2, FLASER num_readings = None: missing: the line ends after 1 fields \(truncated\?\)"),
    (f"FLASER four 1 2 3 4 0 0 0 {TAIL}", r"line 2, FLASER num_readings = 'four': not a whole number"),
    (f"FLASER 4 1 abc 3 4 0 0 0 {TAIL}", r"line 2, FLASER range 2 = 'abc': not a number"),
    (f"FLASER 4 1 2 3 nan 0 0 0 {TAIL}", r"line 2, FLASER range 4 = 'nan': must be finite"),
    (f"FLASER 4 1 2 -3 4 0 0 0 {TAIL}", r"line 2, FLASER range 3 = '-3': a range is at least 0"),
    (f"FLASER 4 1 2 3 4 0 zero 0 {TAIL}", r"line 2, FLASER y = 'zero': not a number"),
    ("FLASER 4 1 2 3 4 0 0 0 0 0 0 soon host 0", r"line 2, FLASER timestamp = 'soon': not a number"),
    ("PARAM robot_front_laser_max far 0 host 0", r"line 2, PARAM robot_front_laser_max = 'far': not a number"),
    ("PARAM robot_front_laser_max -1 0 host 0", r"line 2, PARAM robot_front_laser_max = '-1': must be > 0"),
    ("ROBOTLASER1 0 -1.57", r"line 2, ROBOTLASER1 fov = None: missing: the line ends after 3 fields"),
    ("ROBOTLASER1 0 -1.57 3.14 1.57 10 0.01 0 3 1 2", r"line 2, ROBOTLASER1 num_remissions = None: missing"),
    ("ROBOTLASER1 0 -1.57 3.14 1.57 10 0.01 0 3 1 2 3 0 2 3",
     r"line 2, ROBOTLASER1 field count = 15: expected 26 or 27 for num_readings = 3, num_remissions = 0"),
    ("ROBOTLASER1 0 -1.57 3.14 1.57 0 0.01 0 1 1 0 2 3 0 2 3 0 0 0 1 1 0 5 host 5",
     r"line 2, ROBOTLASER1 max_range = '0': must be > 0"),
])
def test_a_bad_line_is_one_error_naming_file_line_and_field(tmp_path, line, message):
    path = write(tmp_path, f"FLASER 4 1 2 3 4 0 0 0 {TAIL}\n{line}\n")
    scans = read_carmen(path)
    assert next(scans).pose == (0.0, 0.0, 0.0)  # (what came before the bad line has been read)
    with pytest.raises(InputError, match=f"{at(path)}: {message}"):
        next(scans)


def test_a_gzip_log_cut_short_is_an_error_naming_the_line(tmp_path):
    packed = gzip.compress((f"FLASER 4 1 2 3 4 0 0 0 {TAIL}\n" * 400).encode())
    path = tmp_path / "cut.log.gz"
    path.write_bytes(packed[: len(packed) // 2])
    with pytest.raises(InputError, match=rf"{at(path)}: line \d+ = None: the file is cut short or corrupt after "
                                         r"line \d+ \(Compressed file ended before the end-of-stream marker"):
        list(read_carmen(path))


def test_what_is_not_a_carmen_log(tmp_path):
    binary = tmp_path / "image.png"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR")
    with pytest.raises(InputError, match=rf"{at(binary)}: line \d+ = .*: binary content: not a CARMEN log"):
        list(read_scans(binary))
    empty = write(tmp_path, "# only\nODOM 0 0 0 0 0 0 0 h 0\n")
    with pytest.raises(InputError, match=rf"{at(empty)}: file = .*: no laser scan in it \(FLASER, RLASER or ROBOT"):
        list(read_scans(empty))
    missing = tmp_path / "missing.log"
    with pytest.raises(InputError, match=rf"{at(missing)}: file = .*: cannot read \(No such file or directory\)"):
        list(read_scans(missing))
    with pytest.raises(InputError, match=r"^arguments: max_range = -1.0: must be a finite number > 0"):
        read_carmen(empty, max_range=-1.0)
    with pytest.raises(InputError, match=rf"{at(empty)}: file = .*: not a ROS bag"):
        read_bag(empty)


# ------------------------------------------------------------------------------------- bags
rosbags = pytest.importorskip("rosbags", reason="the bag tests write bags with rosbags")
from rosbags.rosbag1 import Writer as Writer1  # noqa: E402
from rosbags.rosbag2 import StoragePlugin  # noqa: E402
from rosbags.rosbag2 import Writer as Writer2  # noqa: E402
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402

STATIC = (0.12, -0.03, 0.1)  # base_link -> laser (x, y, yaw) on /tf_static in the chained runs


def _matrix(x, y, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def _pose(m):
    return m[0, 2], m[1, 2], math.atan2(m[1, 0], m[0, 0])


class _Messages:
    """LaserScan, Odometry, PoseStamped and TFMessage of one typestore (ROS 1 headers have a seq)."""

    def __init__(self, ros1):
        self.ros1 = ros1
        self.store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
        if ros1:  # (rosbags' Noetic store has no tf2_msgs: its one-line definition)
            self.store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms",
                                                   "tf2_msgs/msg/TFMessage"))
        self.types = self.store.types

    def header(self, ns, frame):
        stamp = self.types["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)
        extra = {"seq": 0} if self.ros1 else {}
        return self.types["std_msgs/msg/Header"](stamp=stamp, frame_id=frame, **extra)

    def geometry(self, x, y, yaw):
        t = self.types
        return (t["geometry_msgs/msg/Vector3"](x=x, y=y, z=0.0),
                t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))

    def scan(self, ns, scan: Scan):
        step = float(scan.angles[1] - scan.angles[0])
        return self.types["sensor_msgs/msg/LaserScan"](
            header=self.header(ns, "laser"), angle_min=-math.pi / 2, angle_max=-math.pi / 2 + step * (len(scan) - 1),
            angle_increment=step, time_increment=0.0, scan_time=0.0, range_min=0.0, range_max=scan.max_range,
            ranges=scan.ranges.astype(np.float32), intensities=np.zeros(0, np.float32))

    def odometry(self, ns, pose, frame="laser"):
        t = self.types
        v, q = self.geometry(*pose)
        point = t["geometry_msgs/msg/Point"](x=v.x, y=v.y, z=0.0)
        return t["nav_msgs/msg/Odometry"](
            header=self.header(ns, "map"), child_frame_id=frame,
            pose=t["geometry_msgs/msg/PoseWithCovariance"](pose=t["geometry_msgs/msg/Pose"](
                position=point, orientation=q), covariance=np.zeros(36)),
            twist=t["geometry_msgs/msg/TwistWithCovariance"](twist=t["geometry_msgs/msg/Twist"](
                linear=v, angular=v), covariance=np.zeros(36)))

    def pose_stamped(self, ns, pose):
        t = self.types
        v, q = self.geometry(*pose)
        return t["geometry_msgs/msg/PoseStamped"](header=self.header(ns, "map"), pose=t["geometry_msgs/msg/Pose"](
            position=t["geometry_msgs/msg/Point"](x=v.x, y=v.y, z=0.0), orientation=q))

    def tf(self, ns, parent, child, pose):
        t = self.types
        v, q = self.geometry(*pose)
        link = t["geometry_msgs/msg/TransformStamped"](header=self.header(ns, parent), child_frame_id=child,
                                                       transform=t["geometry_msgs/msg/Transform"](translation=v,
                                                                                                  rotation=q))
        return t["tf2_msgs/msg/TFMessage"](transforms=[link])


def _write_bag(path, kind, records):
    """records: (topic, ns, message); the bag's kind 'ros1', 'sqlite3' or 'mcap'."""
    ros1 = kind == "ros1"
    messages = _Messages(ros1)
    serialise = messages.store.serialize_ros1 if ros1 else messages.store.serialize_cdr
    writer = Writer1(path) if ros1 else Writer2(path, version=9, storage_plugin=(
        StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3))
    with writer:
        connections = {}
        for topic, ns, message in sorted(records, key=lambda r: r[1]):
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, message.__msgtype__, typestore=messages.store)
            writer.write(connections[topic], ns, serialise(message, message.__msgtype__))
    return path


def _stamp(i):
    return (i + 1) * 200_000_000  # (the Orebro log's timestamps are all 0: the bag gets one every 0.2 s)


def _records(kind, poses, scans):
    """The scans on /scan with their poses on /odom, /pose or /tf ('odometry', 'pose', 'tf', 'tf_chain',
    'odometry_chain')."""
    m = _Messages(kind == "ros1")
    records = [("/scan", _stamp(i), m.scan(_stamp(i), s)) for i, s in enumerate(scans)]
    static = _matrix(*STATIC)
    for i, s in enumerate(scans):
        ns = _stamp(i)
        base = _pose(_matrix(*s.pose) @ np.linalg.inv(static))  # (an oracle of its own: 3x3 matrices)
        records.append({
            "odometry": ("/odom", ns, m.odometry(ns, s.pose)),
            "odometry_chain": ("/odom", ns, m.odometry(ns, base, frame="base_link")),
            "pose": ("/pose", ns, m.pose_stamped(ns, s.pose)),
            "tf": ("/tf", ns, m.tf(ns, "map", "laser", s.pose)),
            "tf_chain": ("/tf", ns, m.tf(ns, "map", "base_link", base)),
        }[poses])
    if poses.endswith("chain"):
        records.append(("/tf_static", 1, m.tf(1, "base_link", "laser", STATIC)))
    return records


@pytest.fixture(scope="module")
def orebro_head():
    if not OREBRO.exists():
        pytest.skip(f"the shared logs are not there (../shared/logs, looked for {OREBRO})")
    scans = []
    for scan in read_carmen(OREBRO):
        scans.append(scan)
        if len(scans) == 20:
            return scans


def _bag_name(tmp_path, kind):
    return tmp_path / ("scans.bag" if kind == "ros1" else "scans")


def _assert_same_scans(read, written):
    assert len(read) == len(written) == 20
    for i, (got, want) in enumerate(zip(read, written)):
        np.testing.assert_allclose(got.pose[:2], want.pose[:2], rtol=0, atol=1e-9)
        assert abs(math.remainder(got.pose[2] - want.pose[2], 2 * math.pi)) < 1e-9
        # LaserScan's fields are float32: the ranges are the log's rounded to float32, the angles
        # float32(angle_min) + i * float32(angle_increment), within 1e-6 of the log's
        np.testing.assert_allclose(got.ranges, want.ranges.astype(np.float32), rtol=0, atol=1e-9)
        step = np.float32(want.angles[1] - want.angles[0])
        np.testing.assert_allclose(got.angles, float(np.float32(-math.pi / 2)) + np.arange(len(want)) * float(step),
                                   rtol=0, atol=1e-9)
        np.testing.assert_allclose(got.angles, want.angles, rtol=0, atol=1e-6)
        assert got.max_range == float(np.float32(want.max_range)) and got.time == pytest.approx(_stamp(i) / 1e9)
        np.testing.assert_array_equal(got.valid, want.valid)


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
@pytest.mark.parametrize("poses", ["odometry", "tf_chain"])
def test_a_bag_written_from_a_shared_log_reads_back_to_the_same_scans(tmp_path, orebro_head, kind, poses):
    path = _write_bag(_bag_name(tmp_path, kind), kind, _records(kind, poses, orebro_head))
    _assert_same_scans(list(read_scans(path)), orebro_head)  # (one scan topic, one pose topic: no argument)


@pytest.mark.parametrize("poses", ["tf", "pose", "odometry_chain"])
def test_the_other_pose_sources(tmp_path, orebro_head, poses):
    # map -> laser on /tf; a PoseStamped of the laser; an odometry of base_link with base_link -> laser static
    path = _write_bag(_bag_name(tmp_path, "sqlite3"), "sqlite3", _records("sqlite3", poses, orebro_head))
    _assert_same_scans(list(read_bag(path)), orebro_head)


def test_a_ros2_storage_file_and_a_ros1_bag_of_another_name(tmp_path, orebro_head):
    folder = _write_bag(tmp_path / "two", "mcap", _records("mcap", "odometry", orebro_head))
    storage, = folder.glob("*.mcap")
    _assert_same_scans(list(read_scans(storage)), orebro_head)
    one = _write_bag(tmp_path / "one.bag", "ros1", _records("ros1", "odometry", orebro_head))
    renamed = one.rename(tmp_path / "recording.data")
    _assert_same_scans(list(read_scans(renamed)), orebro_head)


def test_the_topics_are_named_when_there_are_several(tmp_path, orebro_head):
    records = _records("sqlite3", "odometry", orebro_head[:3])
    records += [r for r in _records("sqlite3", "tf", orebro_head[:3]) if r[0] == "/tf"]
    records += [("/scan_rear", ns, message) for topic, ns, message in records if topic == "/scan"]
    path = _write_bag(tmp_path / "many", "sqlite3", records)
    listing = (r"the bag has /odom \(nav_msgs/msg/Odometry\), /scan \(sensor_msgs/msg/LaserScan\), "
               r"/scan_rear \(sensor_msgs/msg/LaserScan\), /tf \(tf2_msgs/msg/TFMessage\)")
    with pytest.raises(InputError, match=rf"{at(path)}: scan_topic = None: 2 sensor_msgs/msg/LaserScan topics: "
                                         rf"name one; {listing}$"):
        list(read_scans(path))
    with pytest.raises(InputError, match=rf"{at(path)}: pose_topic = None: 2 pose \(.*\) topics: name one; {listing}"):
        list(read_scans(path, scan_topic="/scan"))
    with pytest.raises(InputError, match=rf"{at(path)}: scan_topic = '/laser': no such topic; {listing}"):
        list(read_scans(path, scan_topic="/laser", pose_topic="/odom"))
    with pytest.raises(InputError, match=rf"{at(path)}: pose_topic = '/scan_rear': is sensor_msgs/msg/LaserScan, "
                                         r"not nav_msgs/msg/Odometry or geometry_msgs/msg/PoseStamped or tf2"):
        list(read_scans(path, scan_topic="/scan", pose_topic="/scan_rear"))
    for pose_topic in ("/odom", "/tf"):
        scans = list(read_scans(path, scan_topic="/scan_rear", pose_topic=pose_topic))
        np.testing.assert_allclose([s.pose for s in scans], [s.pose for s in orebro_head[:3]], rtol=0, atol=1e-9)


def test_a_bag_without_a_pose_and_a_scan_without_one(tmp_path, orebro_head):
    records = _records("ros1", "odometry", orebro_head[:4])
    lonely = _write_bag(tmp_path / "lonely.bag", "ros1", [r for r in records if r[0] == "/scan"])
    with pytest.raises(InputError, match=rf"{at(lonely)}: pose_topic = None: no pose \(.*\) topic; the bag has "
                                         r"/scan \(sensor_msgs/msg/LaserScan\)$"):
        list(read_scans(lonely))
    late = _write_bag(tmp_path / "late.bag", "ros1", [r for r in records if r[0] == "/scan" or r[1] > _stamp(1)])
    scans = read_scans(late)
    with pytest.raises(InputError, match=rf"{at(late)}: /scan message 1, header.stamp = '0.200000000 s': no pose on "
                                         r"/odom at or before it \(the first: 0.600000000 s\)$"):
        next(scans)
    m = _Messages(False)
    unlinked = _write_bag(tmp_path / "unlinked", "sqlite3", [
        ("/scan", _stamp(0), m.scan(_stamp(0), orebro_head[0])), ("/tf", _stamp(0), m.tf(_stamp(0), "map", "odom",
                                                                                         (0, 0, 0)))])
    with pytest.raises(InputError, match=rf"{at(unlinked)}: /scan message 1, header.frame_id = 'laser': no transform "
                                         r"from this frame on /tf or /tf_static$"):
        list(read_scans(unlinked))
    chained = _write_bag(tmp_path / "chained", "sqlite3", _records("sqlite3", "tf_chain", orebro_head[:3])
                         [:3] + [("/tf", _stamp(2), m.tf(_stamp(2), "map", "base_link", (0, 0, 0))),
                                 ("/tf_static", 1, m.tf(1, "base_link", "laser", STATIC))])
    with pytest.raises(InputError, match=rf"{at(chained)}: /scan message 1, header.stamp = '0.200000000 s': no "
                                         r"transform of 'base_link' on /tf at or before it"):
        list(read_scans(chained))


def test_what_is_not_a_bag(tmp_path):
    folder = tmp_path / "folder"
    folder.mkdir()
    with pytest.raises(InputError, match=rf"{at(folder)}: metadata.yaml = .*: missing: a ROS 2 bag is a folder"):
        list(read_scans(folder))
    broken = tmp_path / "broken.bag"
    broken.write_bytes(b"#ROSBAG V2.0\nnot a bag at all")
    with pytest.raises(InputError, match=rf"{at(broken)}: file = .*: not a readable bag \("):
        list(read_scans(broken))


# ------------------------------------------------------------------------------------- the shared logs
@pytest.mark.parametrize("name, scans, beams", [
    ("freiburg-079-corrected.log.gz", 4791, 360), ("csail-corrected.log.gz", 406, 361),
    ("freiburg-101-corrected.log.gz", 292, 360), ("orebro-corrected.log.gz", 237, 181),
    ("seattle-corrected.log.gz", 241, 361)])
def test_the_shared_logs_read_as_their_readme_counts(name, scans, beams):
    path = LOGS / name
    if not path.exists():
        pytest.skip(f"the shared logs are not there (../shared/logs, looked for {path})")
    counts = {}
    for scan in read_scans(path):
        counts[len(scan)] = counts.get(len(scan), 0) + 1
        assert scan.max_range in (50.0, 80.99, 81.83, 32.759)  # (the PARAMs, else the SICK's codes)
    assert counts == {beams: scans}


@pytest.mark.parametrize("kind", ["ros1", "mcap"])
def test_cmap_identifies_a_bag_and_saves_its_map_as_it_does_the_log(tmp_path, orebro_head, kind, capsys):
    import json

    from cmaplib.cli import main
    from cmaplib.formats.geojson import read_map

    bag = _write_bag(_bag_name(tmp_path, kind), kind, _records(kind, "odometry", orebro_head))
    log = tmp_path / "head.log"  # (the same 20 scans, their ranges as the bag holds them, as a CARMEN log)
    log.write_text("".join(f"FLASER {len(s)} " + " ".join(repr(float(r)) for r in s.ranges.astype(np.float32))
                           + f" {s.pose[0]!r} {s.pose[1]!r} {s.pose[2]!r} 0 0 0 0 host 0\n" for s in orebro_head))
    results = []
    for source in (bag, log):
        out = tmp_path / "map.geojson"
        assert main(["identify", str(source), "--eps", "0.05", "--alpha", "0.05", "--json", "--quiet",
                     "--map-out", str(out)]) == 0
        results.append(json.loads(capsys.readouterr().out))
        assert len(read_map(out).model.primitives) == results[-1]["primitives"] >= 1
    bag_result, log_result = results
    assert bag_result["scans"] == log_result["scans"] == 20
    # (one point apart at most: a range of float32(32.759) is below the log's maximum, 32.759, and is the
    # bag's maximum, float32(32.759), so it is a return in the one and not in the other)
    assert abs(bag_result["points"] - log_result["points"]) <= 1 and bag_result["points"] > 3000
