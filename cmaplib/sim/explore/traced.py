"""The memory of traced constraints: a segment between consecutive contacts of each trace, and the traces."""

from __future__ import annotations

import numpy as np

from ...compiled import kernel
from ...geometry.segments import point_segment_distance, segment_parameter

__all__ = ["TracedConstraints", "least_segment_distance", "KNOWN_DISTANCE", "RECENT_LENGTH"]

#: A contact this close to a traced constraint [m] lies on it.
KNOWN_DISTANCE = 0.1
#: Trace length [m] behind the current contact that cannot close the trace (it is the constraint just traced).
RECENT_LENGTH = 2.0


class TracedConstraints:
    """The constraints the traces followed: a segment between consecutive contacts, and each finished trace.

    Each segment keeps its trace's number and the trace's length at its
    start, so that a trace is not closed by the constraint it has just traced.
    """

    def __init__(self):
        self.a = np.empty((0, 2))
        self.b = np.empty((0, 2))
        self.trace = np.empty(0, dtype=int)
        self.along = np.empty(0)
        self.traces: list[np.ndarray] = []
        self.lo, self.hi = np.full(2, np.inf), np.full(2, -np.inf)  # the box of the segments
        self.total = 0.0  # the length of every segment [m]

    def add(self, a, b, along: float) -> float:
        """Add the segment a-b of the current trace, at its length ``along``; return the length after it."""
        self.a = np.vstack([self.a, a])
        self.b = np.vstack([self.b, b])
        self.lo, self.hi = np.minimum(self.lo, np.minimum(a, b)), np.maximum(self.hi, np.maximum(a, b))
        self.trace = np.append(self.trace, len(self.traces))
        self.along = np.append(self.along, along)
        length = float(np.hypot(*(b - a)))
        self.total += length
        return along + length

    def end(self, contacts) -> None:
        """The current trace is finished with these contacts."""
        self.traces.append(np.array(contacts))

    def on(self, point) -> bool:
        """Whether ``point`` lies on a traced constraint (within ``KNOWN_DISTANCE``)."""
        if not len(self.a):
            return False
        return least_segment_distance(float(point[0]), float(point[1]), self.a, self.b) <= KNOWN_DISTANCE

    def closing(self, point, tangent, along: float):
        """The nearest point of an earlier traced constraint that ``point`` lies on, going the same way, or None."""
        if not len(self.a):
            return None
        distance, x, y = _closing_foot(float(point[0]), float(point[1]), float(tangent[0]), float(tangent[1]),
                                       self.a, self.b, self.trace, self.along, len(self.traces), along - RECENT_LENGTH)
        return None if distance > KNOWN_DISTANCE else np.array([x, y])


@kernel
def _closing_foot(px, py, tx, ty, a, b, trace, along, current, before):
    """The least distance from (px, py) to a segment going along (tx, ty), not of trace ``current`` after ``before``.

    Returns the distance and the segment's nearest point (the first such
    segment on ties); infinite when there is none.
    """
    least, fx, fy = np.inf, 0.0, 0.0
    for i in range(a.shape[0]):
        if trace[i] == current and along[i] >= before:
            continue  # (the constraint just traced)
        dx, dy = b[i, 0] - a[i, 0], b[i, 1] - a[i, 1]
        if dx * tx + dy * ty <= 0.0:
            continue  # (traced the other way: the opposite wall of a corridor)
        t = segment_parameter((px, py), (a[i, 0], a[i, 1]), (dx, dy))
        qx, qy = a[i, 0] + t * dx, a[i, 1] + t * dy
        distance = np.hypot(qx - px, qy - py)
        if distance < least:
            least, fx, fy = distance, qx, qy
    return least, fx, fy


@kernel
def least_segment_distance(px, py, a, b):
    """The least distance from (px, py) to the segments a_i-b_i (the one distance:
    :func:`~cmaplib.geometry.segments.point_segment_distance`)."""
    least = np.inf
    for i in range(a.shape[0]):
        least = min(least, point_segment_distance((px, py), (a[i, 0], a[i, 1]), (b[i, 0] - a[i, 0], b[i, 1] - a[i, 1])))
    return least
