"""Streams of constrained points: what a controller observed, recorded and replayed (4.2.5).

CSV format: a header whose first two columns are ``x`` and ``y`` [m], then
``dx, dy`` (the robot's unit motion direction at contact), ``travelled``
(distance travelled since the start [m]) and ``path`` (the path since the
previous constrained point, ``"x y;x y;..."``). Only ``x`` and ``y`` are
required to replay a stream. A stream of the rectangular robot (Section 5)
has ``x, y, theta, dx, dy, dtheta``: theta in [0, 2 pi) [rad] and the motion
direction in identification coordinates (x, y, theta / 2); its paths are
empty.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..atomic import atomic_file
from ..errors import InputError

__all__ = ["Stream", "StreamWriter", "write_stream", "read_stream"]


@dataclass(frozen=True)
class Stream:
    """Constrained points in the order observed, with what a replay needs.

    Attributes
    ----------
    points : ndarray, shape (n, 2) or (n, 3)
        Constrained points (x, y) [m], or configurations (x, y, theta).
    directions : ndarray, shape (n, 2) or (n, 3)
        Unit motion direction at each contact (zeros when unknown).
    paths : tuple of ndarray or None
        For each point, the polyline travelled since the previous one [m]
        (None when not recorded).
    travelled : ndarray, shape (n,)
        Distance travelled from the start to each point [m].
    info : dict
        Where it came from (environment, controller, seed, ...).
    """

    points: np.ndarray
    directions: np.ndarray
    paths: tuple
    travelled: np.ndarray
    info: dict = field(default_factory=dict, compare=False)

    def __len__(self) -> int:
        return len(self.points)

    def head(self, n: int) -> Stream:
        """The first ``n`` points."""
        return Stream(self.points[:n], self.directions[:n], self.paths[:n], self.travelled[:n], self.info)


class StreamWriter:
    """Rows of a stream CSV written as they come, atomically (``with StreamWriter(path, d) as write: ...``).

    ``write(point, direction, travelled, path)`` adds a row; the file appears
    when the block ends without an exception. Floats are written with
    ``repr`` so that a replay is exact.
    """

    def __init__(self, path, dimension: int = 2):
        self.file = atomic_file(path)
        self.axes = ["x", "y", "theta"] if dimension == 3 else ["x", "y"]

    def __enter__(self):
        self.writer = csv.writer(self.file.__enter__(), lineterminator="\n")
        self.writer.writerow(self.axes + ["d" + a for a in self.axes] + ["travelled", "path"])
        return self.write

    def write(self, point, direction, travelled, route) -> None:
        encoded = "" if route is None else ";".join(f"{float(a)!r} {float(b)!r}" for a, b in np.reshape(route, (-1, 2)))
        self.writer.writerow([repr(float(v)) for v in (*point, *direction, travelled)] + [encoded])

    def __exit__(self, *exc):
        return self.file.__exit__(*exc)


def write_stream(path, stream: Stream) -> None:
    """Record a stream as CSV (atomically; :class:`StreamWriter`'s rows)."""
    with StreamWriter(path, stream.points.shape[1]) as write:
        for p, d, t, route in zip(stream.points, stream.directions, stream.travelled, stream.paths):
            write(p, d, t, route)


def read_stream(path) -> Stream:
    """Replay a recorded stream.

    Raises
    ------
    InputError
        For a missing header or column, or a value that is not a finite number.
    """
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(source, "file", source, f"cannot read ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise InputError(source, "file", f"byte {exc.start}", "not UTF-8 text: not a stream CSV") from None
    if "\0" in text:
        raise InputError(source, "file", f"character {text.index(chr(0))}", "binary content: not a stream CSV")
    # a path between two contacts may hold thousands of moves (an explorer travelling from target to target):
    # a field may be as long as the file, beyond the csv module's default limit of 131,072 characters
    csv.field_size_limit(max(csv.field_size_limit(), len(text)))
    try:
        rows = list(csv.reader(io.StringIO(text)))
    except csv.Error as exc:
        raise InputError(source, "file", source, f"not CSV ({exc})") from None
    if not rows or rows[0][:2] != ["x", "y"]:
        raise InputError(source, "header", rows[0] if rows else None,
                         "the first two columns must be named x and y")
    header = rows[0]
    column = {name: i for i, name in enumerate(header)}
    n = len(rows) - 1
    if n == 0:
        raise InputError(source, "rows", 0, "no constrained points")

    def numbers(name):
        values = np.empty(n)
        for r, row in enumerate(rows[1:]):
            try:
                values[r] = float(row[column[name]])
            except (ValueError, IndexError):
                raise InputError(source, f"line {r + 2}, column {name}",
                                 row[column[name]] if column[name] < len(row) else None,
                                 "not a number") from None
            if not np.isfinite(values[r]):
                raise InputError(source, f"line {r + 2}, column {name}", row[column[name]],
                                 "must be finite")
        return values

    axes = ["x", "y", "theta"] if "theta" in column else ["x", "y"]
    points = np.column_stack([numbers(a) for a in axes])
    if {"d" + a for a in axes} <= set(column):
        directions = np.column_stack([numbers("d" + a) for a in axes])
    else:
        directions = np.zeros((n, len(axes)))
    travelled = numbers("travelled") if "travelled" in column else np.full(n, np.nan)
    if len(axes) == 3:
        paths = tuple(None for _ in range(n))
    elif "path" in column:
        paths = []
        for r, row in enumerate(rows[1:]):
            text = row[column["path"]] if column["path"] < len(row) else None
            try:
                path = np.array([[float(v) for v in pair.split()] for pair in text.split(";")
                                 if pair.strip()]).reshape(-1, 2)
            except (ValueError, AttributeError):
                raise InputError(source, f"line {r + 2}, column path", text, "expected 'x y;x y;...'") from None
            if not np.all(np.isfinite(path)):
                raise InputError(source, f"line {r + 2}, column path", text, "every vertex must be finite")
            paths.append(path)
        paths = tuple(paths)
    else:
        paths = tuple(points[i:i + 1] for i in range(n))
    return Stream(points, directions, paths, travelled, {"source": source})
