"""Points and segments: the one point-to-segment distance, the orientation sign, crossings, a segment and a box.

Compiled kernels (:mod:`cmaplib.compiled`). The distance is what every
part measures to a segment with (the primitives' ``segment_distance``, the
configuration spaces' membership tests, the explorer, the forced split's
index): one sequence of floating-point operations, so that they agree to the
bit. The crossing test is the forced split's (4.2.4) and the planner's: a
contact the floating point does not decide counts as not certain (-1), and
:func:`segments_meet` takes it as a meeting, so that a segment the planner
keeps as clear of every edge is clear.

A segment is given three ways, each where its callers hold it so:
``point_segment_distance(p, a, e)`` and ``segment_parameter`` take its start
and its *direction* ``e = b - a`` (tuples: the configuration spaces hold their
edges so); ``segment_distance(points, start, end)`` its two ends (arrays);
the crossing tests and the box clip its ends as scalars.
"""

from __future__ import annotations

import numpy as np

from ..compiled import kernel

__all__ = ["segment_parameter", "point_segment_distance", "segment_distance", "orientation_sign",
           "segment_crossing", "segments_meet", "polyline_crossing", "segment_meets_box", "ORIENTATION_BOUND"]

#: Relative error bound of an orientation determinant computed in floating point, generous against
#: Shewchuk's (3 + 16 eps) eps: within it the sign is not taken as known.
ORIENTATION_BOUND = 1e-14


@kernel
def segment_parameter(p, a, e):
    """The parameter ``s`` of the point of the segment ``a + s e``, 0 <= s <= 1, nearest to the point ``p``.

    What :func:`point_segment_distance` measures to (and the exploring
    controller's closing test takes the point itself); 0 for a zero-length
    segment. The sums run in coordinate order.

    Examples
    --------
    >>> segment_parameter((1.0, 5.0), (0.0, 0.0), (4.0, 0.0))
    0.25
    """
    length_sq = 0.0
    along = 0.0
    for d in range(len(p)):
        length_sq += e[d] * e[d]
        along += (p[d] - a[d]) * e[d]
    return 0.0 if length_sq == 0.0 else min(max(along / length_sq, 0.0), 1.0)


@kernel
def point_segment_distance(p, a, e):
    """Euclidean distance from the point ``p`` to the segment ``a + s e``, 0 <= s <= 1 [m].

    The one point-to-segment distance: the primitives (:func:`segment_distance`),
    the grid index, the configuration spaces' membership tests and the
    exploring controller all call it. ``p``, ``a``, ``e`` are tuples of 2 or 3
    coordinates; a zero-length segment is a point. The sums run in
    coordinate order, as ``np.sum`` over a row adds them.

    Examples
    --------
    >>> float(point_segment_distance((7.0, 4.0), (0.0, 0.0), (4.0, 0.0)))    # to the end (4, 0)
    5.0
    """
    t = segment_parameter(p, a, e)
    squared = 0.0
    for d in range(len(p)):
        foot = (p[d] - a[d]) - t * e[d]
        squared += foot * foot
    return np.sqrt(squared)


@kernel
def segment_distance(points, start, end):
    """Distance from each point to the segment ``start``-``end`` [m] (2 or 3 dimensions): ``point_segment_distance``."""
    n, dimension = points.shape
    out = np.empty(n)
    if dimension == 2:
        a, e = (start[0], start[1]), (end[0] - start[0], end[1] - start[1])
        for i in range(n):
            out[i] = point_segment_distance((points[i, 0], points[i, 1]), a, e)
    else:
        a3, e3 = (start[0], start[1], start[2]), (end[0] - start[0], end[1] - start[1], end[2] - start[2])
        for i in range(n):
            out[i] = point_segment_distance((points[i, 0], points[i, 1], points[i, 2]), a3, e3)
    return out


@kernel
def orientation_sign(ax, ay, bx, by, cx, cy):
    """Sign of the orientation of c against the line a-b (+1 left, -1 right), 0 when not certain.

    Examples
    --------
    >>> orientation_sign(0.0, 0.0, 1.0, 0.0, 0.5, 1.0), orientation_sign(0.0, 0.0, 1.0, 0.0, 3.0, 0.0)
    (1, 0)
    """
    left, right = (ax - cx) * (by - cy), (ay - cy) * (bx - cx)
    determinant = left - right
    if abs(determinant) <= ORIENTATION_BOUND * (abs(left) + abs(right)):
        return 0
    return 1 if determinant > 0.0 else -1


@kernel
def segment_crossing(ax, ay, bx, by, cx, cy, dx, dy):
    """Whether the segments a-b and c-d meet: 1 certainly (a proper crossing), 0 certainly not, -1 not certain.

    Examples
    --------
    >>> segment_crossing(0.0, 0.0, 2.0, 2.0, 0.0, 2.0, 2.0, 0.0)    # an X
    1
    >>> segment_crossing(0.0, 0.0, 2.0, 0.0, 1.0, 0.0, 1.0, 3.0)    # a T: c lies on a-b
    -1
    """
    a, b = orientation_sign(cx, cy, dx, dy, ax, ay), orientation_sign(cx, cy, dx, dy, bx, by)
    c, d = orientation_sign(ax, ay, bx, by, cx, cy), orientation_sign(ax, ay, bx, by, dx, dy)
    if (a != 0 and a == b) or (c != 0 and c == d):
        return 0  # both ends strictly on one side of the other segment
    if a != 0 and b != 0 and c != 0 and d != 0:
        return 1  # each segment's ends strictly on both sides of the other: a proper crossing
    return -1


@kernel
def segments_meet(ax, ay, bx, by, cx, cy, dx, dy):
    """Whether the segments a-b and c-d may meet: :func:`segment_crossing` not certainly 0 (a touch counts)."""
    return segment_crossing(ax, ay, bx, by, cx, cy, dx, dy) != 0


@kernel
def polyline_crossing(path, segment):
    """Whether the polyline ``path`` (k, 2) meets the segment (ax, ay, bx, by): 1 certainly, 0 certainly not,
    -1 not certain (:func:`segment_crossing` of each of its edges)."""
    certain = True
    for s in range(path.shape[0] - 1):
        status = segment_crossing(path[s, 0], path[s, 1], path[s + 1, 0], path[s + 1, 1],
                                  segment[0], segment[1], segment[2], segment[3])
        if status == 1:
            return 1
        if status == -1:
            certain = False
    return 0 if certain else -1


@kernel
def segment_meets_box(ax, ay, bx, by, box, slack):
    """Whether the segment a-b meets ``box`` (x_lo, y_lo, x_hi, y_hi) widened by ``slack`` on every side
    (Liang and Barsky's clip)."""
    dx, dy = bx - ax, by - ay
    enter, leave = 0.0, 1.0
    steps = (-dx, dx, -dy, dy)
    rooms = (ax - box[0] + slack, box[2] + slack - ax, ay - box[1] + slack, box[3] + slack - ay)
    for side in range(4):
        step, room = steps[side], rooms[side]
        if step == 0.0:
            if room < 0.0:
                return False
        elif step < 0.0:
            enter = max(enter, room / step)
        else:
            leave = min(leave, room / step)
        if enter > leave:
            return False
    return True
