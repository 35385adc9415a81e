"""Laser scans from robot logs: CARMEN text logs and ROS bags, one :class:`Scan` record for both.

Section 2 of the paper lets a range sensor stand in for the bumper; this
module reads what such a sensor recorded. :func:`read_scans` tells the
format from the content and yields :class:`Scan` records lazily;
:func:`read_carmen` reads CARMEN logs (``FLASER``, ``RLASER``,
``ROBOTLASER1``, plain or gzip), :func:`read_bag` ROS 1 and ROS 2 bags
(``sensor_msgs/msg/LaserScan`` with a pose topic or ``/tf``, through
rosbags' ``AnyReader``). Bad input is an :class:`~cmaplib.errors.InputError`
naming the file, the line or topic and the field. docs/log-formats.md
describes the formats and the rules below.
"""

from __future__ import annotations

import gzip
import math
import zlib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["log_kind", "Scan", "read_scans", "read_carmen", "read_bag", "fallback_max_range"]

_GZIP = b"\x1f\x8b"
_ROSBAG1 = b"#ROSBAG V2.0"
_MCAP = b"\x89MCAP0\r\n"
_SQLITE = b"SQLite format 3\x00"


def _frozen(values) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.flags.writeable:  # (a read-only array, such as the readers' shared beam angles, is kept as it is)
        array = array.copy()
        array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Scan:
    """One laser scan with the laser's pose: what the rest of cmaplib turns into constrained points.

    Attributes
    ----------
    pose : tuple of float
        ``(x, y, theta)`` of the laser in the map frame [m, m, rad].
    angles : ndarray, shape (n,)
        The beams' directions in the laser's frame [rad], counter-clockwise from its heading.
    ranges : ndarray, shape (n,)
        The raw ranges [m], always finite; :attr:`valid` says which are returns.
    max_range : float
        The laser's maximum [m]: a range at or beyond it is no return.
    time : float
        When the scan was taken [s] (the log's clock).
    min_range : float
        The laser's minimum [m]: a range below it (or a range of 0) is no return.

    Examples
    --------
    >>> import numpy as np
    >>> scan = Scan((1.0, 2.0, 0.0), angles=[0.0, np.pi / 2], ranges=[3.0, 5.0], max_range=5.0)
    >>> scan.valid  # 5.0 m is the maximum: no return
    array([ True, False])
    >>> scan.endpoints()
    array([[4., 2.]])
    """

    pose: tuple
    angles: np.ndarray
    ranges: np.ndarray
    max_range: float
    time: float = 0.0
    min_range: float = 0.0

    def __post_init__(self):
        pose = tuple(float(v) for v in self.pose)
        angles, ranges = _frozen(self.angles), _frozen(self.ranges)
        if len(pose) != 3 or not all(map(math.isfinite, pose)):
            raise ValueError(f"pose must be three finite numbers (x, y, theta), not {self.pose!r}")
        if angles.ndim != 1 or angles.shape != ranges.shape:
            raise ValueError(f"angles {angles.shape} and ranges {ranges.shape} must be one beam each")
        if not (np.all(np.isfinite(ranges)) and np.all(np.isfinite(angles))):
            raise ValueError("angles and ranges must be finite (a no-return keeps a finite range)")
        object.__setattr__(self, "pose", pose)
        object.__setattr__(self, "angles", angles)
        object.__setattr__(self, "ranges", ranges)
        for name in ("max_range", "time", "min_range"):
            object.__setattr__(self, name, float(getattr(self, name)))

    def __len__(self) -> int:
        """The number of beams."""
        return len(self.ranges)

    @property
    def valid(self) -> np.ndarray:
        """The beams that are returns: ``min_range <= range < max_range`` and ``range > 0`` (bool, shape (n,))."""
        r = self.ranges
        return (r > 0) & (r >= self.min_range) & (r < self.max_range)

    def endpoints(self) -> np.ndarray:
        """The valid returns in the map frame [m], shape (k, 2): ``(x, y) + range * (cos, sin)(theta + angle)``."""
        keep = self.valid
        x, y, theta = self.pose
        bearing, r = theta + self.angles[keep], self.ranges[keep]
        return np.column_stack([x + r * np.cos(bearing), y + r * np.sin(bearing)])


# ---------------------------------------------------------------------------------------------- the format
def read_scans(path, scan_topic: str | None = None, pose_topic: str | None = None, *,
               max_range: float | None = None) -> Iterator[Scan]:
    """The scans of a log, the format told from its content, yielded lazily.

    A folder with ``metadata.yaml`` or a file that starts as MCAP or SQLite is
    a ROS 2 bag, a file that starts with ``#ROSBAG V2.0`` a ROS 1 bag (both
    :func:`read_bag`); anything else is a CARMEN log, gzip or plain
    (:func:`read_carmen`).

    Parameters
    ----------
    path : str or Path
        The log.
    scan_topic, pose_topic : str, optional
        For a bag: the ``LaserScan`` topic and the pose topic (see :func:`read_bag`).
    max_range : float, optional
        The laser's maximum [m], in place of the one the log gives.

    Raises
    ------
    InputError
        For a file that cannot be read, or any bad line or message.
    """
    if _bag_kind(path) is not None:
        return read_bag(path, scan_topic, pose_topic, max_range=max_range)
    return read_carmen(path, max_range=max_range)


#: The messages of a CARMEN log that are laser scans (what tells a log from any other text).
_LASER_MESSAGES = (b"FLASER ", b"RLASER ", b"ROBOTLASER1 ", b"ROBOTLASER2 ")


def log_kind(path) -> str | None:
    """``"ros1"`` or ``"ros2"`` for a bag, ``"carmen"`` for a CARMEN log (plain or gzip) with a laser line in
    its first 64 kB, None for anything else (a world's file, a missing path, other text).

    >>> log_kind("README.md") is None
    True
    """
    import gzip

    path = Path(path)
    if not path.exists():
        return None
    try:
        kind = _bag_kind(path)
    except InputError:
        return None
    if kind is not None:
        return kind
    try:
        with open(path, "rb") as file:
            compressed = file.read(2) == b"\x1f\x8b"
        with (gzip.open if compressed else open)(path, "rb") as file:
            head = file.read(65536)
    except (OSError, EOFError):
        return None
    return "carmen" if any(line.lstrip().startswith(_LASER_MESSAGES) for line in head.splitlines()) else None


def _bag_kind(path) -> str | None:
    """``"ros1"``, ``"ros2"`` or None (not a bag: CARMEN text), from the content."""
    path = Path(path)
    if path.is_dir():
        return "ros2"
    try:
        with open(path, "rb") as file:
            head = file.read(16)
    except OSError as exc:
        raise InputError(str(path), "file", str(path), f"cannot read ({exc.strerror})") from None
    if head.startswith(_ROSBAG1):
        return "ros1"
    if head.startswith((_MCAP, _SQLITE)):
        return "ros2"
    return None


# ---------------------------------------------------------------------------------------------- CARMEN
#: Without a maximum in the log: the codes a SICK LMS sends in place of a range. Its 80 m (cm) mode uses
#: 8183-8191 cm ("beyond the maximum", dazzled, no echo, ...); its 32 m (mm) mode 32759-32767 mm.
SICK_CM_CODES, SICK_MM_CODES = 81.83, (32.759, 32.767)


def fallback_max_range(ranges) -> float:
    """The maximum [m] of a scan whose log gives none: the lowest SICK LMS code of the scan's range mode.

    A scan whose largest range is a code of the 32 m mode (32.759-32.767 m) is
    taken in that mode (32.759 m); any other in the 80 m mode (81.83 m).
    """
    top = float(np.max(ranges)) if len(ranges) else 0.0
    return SICK_MM_CODES[0] if SICK_MM_CODES[0] <= top <= SICK_MM_CODES[1] else SICK_CM_CODES


def _open_text(path, source):
    try:
        with open(path, "rb") as file:
            compressed = file.read(2) == _GZIP
        # latin-1 decodes any byte: a binary file is told by its NULs, a hostname in any encoding is kept
        return gzip.open(path, "rt", encoding="latin-1") if compressed else open(path, encoding="latin-1")
    except OSError as exc:
        raise InputError(source, "file", source, f"cannot read ({exc.strerror})") from None


class _Line:
    """One CARMEN line's fields, read with errors that name the file, the line and the field."""

    def __init__(self, source, number, fields):
        self.source, self.number, self.fields, self.name = source, number, fields, fields[0]

    def error(self, field, value, reason):
        return InputError(self.source, f"line {self.number}, {self.name} {field}", value, reason)

    def count(self, i, field) -> int:
        if i >= len(self.fields):
            raise self.error(field, None, f"missing: the line ends after {len(self.fields)} fields (truncated?)")
        text = self.fields[i]
        if not text.isdigit():
            raise self.error(field, text, "not a whole number >= 0")
        return int(text)

    def numbers(self, start, stop, field) -> list[float]:
        if stop > len(self.fields):
            raise self.error(field(len(self.fields) - start), None,
                             f"missing: the line ends after {len(self.fields)} fields (truncated?)")
        try:
            values = [float(v) for v in self.fields[start:stop]]
        except ValueError:
            values = None
        if values is None or not all(map(math.isfinite, values)):
            for k, text in enumerate(self.fields[start:stop]):
                try:
                    value = float(text)
                except ValueError:
                    raise self.error(field(k), text, "not a number") from None
                if not math.isfinite(value):
                    raise self.error(field(k), text, "must be finite")
        return values

    def expect(self, counts, described):
        if len(self.fields) not in counts:
            short = len(self.fields) < min(counts)
            raise self.error("field count", len(self.fields), f"expected {' or '.join(map(str, counts))} for "
                             f"{described}" + (" (truncated line?)" if short else ""))


_ANGLES: dict = {}


def _beam_angles(n: int, start: float, step: float) -> np.ndarray:
    """``start + i * step`` for i < n [rad], one shared read-only array per (n, start, step)."""
    key = (n, start, step)
    if key not in _ANGLES:
        angles = start + np.arange(n) * step
        angles.setflags(write=False)
        _ANGLES[key] = angles
    return _ANGLES[key]


def _flaser_step(n: int, resolution: float | None) -> float:
    """The step between FLASER beams [deg]: the PARAM's resolution, else 180/n (n even) or 180/(n-1) (n odd)."""
    if resolution is not None:
        return resolution
    if n % 2 == 0:
        return 180.0 / n if n else 0.0
    return 180.0 / (n - 1) if n > 1 else 0.0


#: FLASER / RLASER: the PARAMs of their laser, read as the log sets them.
_LASER_PARAMS = {"FLASER": ("robot_front_laser_max", "laser_front_laser_resolution"),
                 "RLASER": ("robot_rear_laser_max", "laser_rear_laser_resolution")}
_PARAMS = {name for pair in _LASER_PARAMS.values() for name in pair}


def _flaser(line: _Line, params: dict, max_range: float | None) -> Scan:
    # FLASER n r_1 ... r_n x y theta odom_x odom_y odom_theta timestamp host logger_timestamp
    n = line.count(1, "num_readings")
    line.expect((n + 11,), f"num_readings = {n}: the name, n, {n} ranges, x y theta, odom x y theta, "
                f"timestamp, host, logger timestamp")
    ranges = np.array(line.numbers(2, 2 + n, lambda k: f"range {k + 1}"))
    if np.any(ranges < 0):
        k = int(np.argmax(ranges < 0))
        raise line.error(f"range {k + 1}", line.fields[2 + k], "a range is at least 0")
    x, y, theta = line.numbers(2 + n, 5 + n, lambda k: ("x", "y", "theta")[k])
    time, = line.numbers(n + 8, n + 9, lambda k: "timestamp")
    maximum_name, resolution_name = _LASER_PARAMS[line.name]
    step = _flaser_step(n, params.get(resolution_name))
    angles = _beam_angles(n, -math.pi / 2, math.radians(step))  # beam i at theta - 90 deg + i * step
    limit = max_range if max_range is not None else params.get(maximum_name)
    return Scan((x, y, theta), angles, ranges, fallback_max_range(ranges) if limit is None else limit, time)


def _robotlaser(line: _Line, max_range: float | None) -> Scan:
    # ROBOTLASER1 laser_type start_angle fov angular_resolution max_range accuracy remission_mode
    #   n r_1 ... r_n m e_1 ... e_m laser_x laser_y laser_theta robot_x robot_y robot_theta
    #   tv rv forward_safety_dist side_safety_dist [turn_axis] timestamp host logger_timestamp
    start, _fov, resolution, maximum = line.numbers(2, 6, lambda k: ("start_angle", "fov", "angular_resolution",
                                                                        "max_range")[k])
    if maximum <= 0:
        raise line.error("max_range", line.fields[5], "must be > 0")
    n = line.count(8, "num_readings")
    m = line.count(9 + n, "num_remissions")
    line.expect((23 + n + m, 24 + n + m), f"num_readings = {n}, num_remissions = {m} (with or without turn_axis)")
    ranges = np.array(line.numbers(9, 9 + n, lambda k: f"range {k + 1}"))
    if np.any(ranges < 0):
        k = int(np.argmax(ranges < 0))
        raise line.error(f"range {k + 1}", line.fields[9 + k], "a range is at least 0")
    laser = 10 + n + m
    x, y, theta = line.numbers(laser, laser + 3, lambda k: ("laser_pose_x", "laser_pose_y", "laser_pose_theta")[k])
    time, = line.numbers(len(line.fields) - 3, len(line.fields) - 2, lambda k: "timestamp")
    angles = _beam_angles(n, start, resolution)
    return Scan((x, y, theta), angles, ranges, maximum if max_range is None else max_range, time)


def read_carmen(path, *, max_range: float | None = None) -> Iterator[Scan]:
    """The laser scans of a CARMEN log, plain or gzip (told by its first bytes), yielded lazily.

    ``FLASER`` and ``RLASER`` lines give the laser's corrected pose ``x y
    theta``; beam i points at ``theta - 90 deg + i * step``, the step being
    ``PARAM laser_front_laser_resolution`` (``laser_rear_`` for RLASER) where
    the log sets it, else 180/n degrees for an even n and 180/(n - 1) for an
    odd n. ``ROBOTLASER1`` (and ``ROBOTLASER2``) lines carry their start
    angle, resolution, maximum and laser pose. The maximum range of a
    FLASER/RLASER is ``PARAM robot_front_laser_max`` (``robot_rear_``), else
    :func:`fallback_max_range`. Other messages (``ODOM``, ``PARAM``, ``NEFF``,
    ``SYNC``, ...) and ``#`` comments are skipped.

    Parameters
    ----------
    path : str or Path
        The log.
    max_range : float, optional
        The laser's maximum [m], in place of the one the log gives.

    Yields
    ------
    Scan

    Raises
    ------
    InputError
        Naming the file, the line and the field: a truncated line, a wrong
        field count, a value that is not a (finite) number, a binary file, a
        gzip stream that ends early, a log without a scan. The scans before
        the bad line have been yielded.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from cmaplib.formats.scans import read_carmen
    >>> lines = ("PARAM robot_front_laser_max 5.0 0 host 0\\n"
    ...          "FLASER 4 1.0 2.0 5.0 1.5 0.0 0.0 0.0 0 0 0 12.5 host 12.5\\n")
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     _ = (Path(folder) / "tiny.log").write_text(lines)
    ...     scan, = read_carmen(Path(folder) / "tiny.log")
    >>> scan.pose, scan.time, scan.max_range
    ((0.0, 0.0, 0.0), 12.5, 5.0)
    >>> np.degrees(scan.angles)  # 4 beams: 180 / 4 = 45 degrees apart from -90
    array([-90., -45.,   0.,  45.])
    >>> scan.valid  # 5.0 m is the maximum: no return
    array([ True,  True, False,  True])
    >>> scan.endpoints().round(3)
    array([[ 0.   , -1.   ],
           [ 1.414, -1.414],
           [ 1.061,  1.061]])
    """
    if max_range is not None and not (math.isfinite(max_range) and max_range > 0):
        raise InputError("arguments", "max_range", max_range, "must be a finite number > 0")
    source = str(path)
    return _carmen_scans(path, source, max_range)


def _carmen_scans(path, source, max_range) -> Iterator[Scan]:
    params: dict[str, float] = {}
    found, number = 0, 0
    with _open_text(path, source) as text:
        try:
            for number, raw in enumerate(text, 1):
                if "\0" in raw:
                    raise InputError(source, f"line {number}", raw[:20], "binary content: not a CARMEN log")
                fields = raw.split()
                if not fields or fields[0].startswith("#"):
                    continue
                line = _Line(source, number, fields)
                if fields[0] in _LASER_PARAMS:
                    found += 1
                    yield _flaser(line, params, max_range)
                elif fields[0] in ("ROBOTLASER1", "ROBOTLASER2"):
                    found += 1
                    yield _robotlaser(line, max_range)
                elif fields[0] == "PARAM" and len(fields) >= 2 and fields[1] in _PARAMS:
                    value, = line.numbers(2, 3, lambda k, name=fields[1]: name)
                    if value <= 0:
                        raise line.error(fields[1], fields[2], "must be > 0")
                    params[fields[1]] = value
        except (OSError, EOFError, zlib.error) as exc:  # a gzip stream cut short or corrupt
            raise InputError(source, f"line {number + 1}", None,
                             f"the file is cut short or corrupt after line {number} ({exc})") from None
    if not found:
        raise InputError(source, "file", source, "no laser scan in it (FLASER, RLASER or ROBOTLASER1 lines)")


# ---------------------------------------------------------------------------------------------- ROS bags
def read_bag(path, scan_topic: str | None = None, pose_topic: str | None = None, *,
             max_range: float | None = None) -> Iterator[Scan]:
    """The laser scans of a ROS 1 or ROS 2 bag (sqlite3 or MCAP), through rosbags' ``AnyReader``.

    Each ``sensor_msgs/msg/LaserScan`` of ``scan_topic`` becomes a :class:`Scan`
    at its header stamp, with the laser's pose from ``pose_topic``: a
    ``nav_msgs/msg/Odometry`` or ``geometry_msgs/msg/PoseStamped`` topic (the
    latest pose at or before the stamp; composed with ``/tf_static``'s chain
    from the scan's frame up to an odometry's ``child_frame_id`` when there is
    one, else taken as the laser's pose), or ``/tf`` (the chain of transforms
    from the scan's frame to the root of its tree, each the latest at or before
    the stamp, static ones from ``/tf_static``). Only yaw counts (2-D). A bag
    with one ``LaserScan`` topic and one pose topic needs neither argument.
    The pose topic is read first, then the scans lazily.

    A range of +inf (no echo) is kept as ``range_max``, -inf and NaN (too close,
    no measurement) as 0: neither is a return.

    Parameters
    ----------
    path : str or Path
        A ROS 1 ``.bag`` file, a ROS 2 bag folder (``metadata.yaml``), or a
        ROS 2 ``.mcap`` / ``.db3`` file in its folder.
    scan_topic, pose_topic : str, optional
        The topics, needed when the bag has several of a kind.
    max_range : float, optional
        The laser's maximum [m], in place of each message's ``range_max``.

    Raises
    ------
    InputError
        Naming the file, the topic and the field: a bag that cannot be read, a
        topic that is not there or has another type (listing the topics there
        are), a scan without a pose at or before it.
    """
    try:
        from ._bags import bag_scans  # (rosbags is imported only when a bag is read)
    except ModuleNotFoundError as exc:
        raise ModuleNotFoundError(f"reading a ROS bag needs the rosbags package ({exc})") from None
    if max_range is not None and not (math.isfinite(max_range) and max_range > 0):
        raise InputError("arguments", "max_range", max_range, "must be a finite number > 0")
    kind = _bag_kind(path)
    if kind is None:
        raise InputError(str(path), "file", str(path), "not a ROS bag: neither a ROS 1 bag (#ROSBAG V2.0) nor a "
                         "ROS 2 bag (a folder with metadata.yaml, or an MCAP or SQLite file in one)")
    return (Scan(*fields) for fields in bag_scans(Path(path), kind, scan_topic, pose_topic, max_range))
