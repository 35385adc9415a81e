"""The arithmetic of the 2-D primitives: the farthest pair, the line's and the arc's fits (4.1.1-4.1.2), Eq. (3).

Each function is a kernel (:mod:`cmaplib.compiled`: numba-compiled when
numba is installed, numpy otherwise). The primitive classes call these and
nothing else does the arithmetic, so the fast identifier, its compiled
scoring of candidates and the reference share every floating-point
operation. The compiled and the numpy runs may differ in the last bits
(numba sums in order, numpy pairwise; docs/decisions.md).

Arrays are float64, points of shape (n, 2). The distance to a segment and the
convex hull are the shared geometry's (:mod:`cmaplib.geometry.segments`,
:mod:`cmaplib.geometry.hull`). A fit returns a named tuple (``LineFit``, ``ArcFit``), read by
field. The cubic's arithmetic is :mod:`.cubic_kernels`, the split at the
largest deviation (4.2.4) :mod:`.split_kernels`. The identifier's scoring of candidates, which calls these
fits, is :mod:`cmaplib.method.scoring`.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from ...compiled import COMPILED, kernel
from ...geometry.hull import hull_vertices
from ...geometry.segments import segment_distance

__all__ = [
    "COMPILED",
    "LINE",
    "ARC",
    "CUBIC",
    "LineFit",
    "ArcFit",
    "extreme_candidates",
    "farthest_pair",
    "line_fit",
    "line_parameter",
    "arc_fit",
    "arc_distance",
    "arc_parameter",
    "circumcenter",
    "primitive_error",
]

TWO_PI = 2.0 * np.pi
#: Relative sagitta below which three points are taken as collinear (arcs, 4.1.2).
COLLINEAR_TOLERANCE = 1e-9

#: Codes of the 2-D primitive kinds in the kernels (each class's ``code``).
LINE, ARC, CUBIC = 0, 1, 2
#: Rows of a ``LineFit``'s frame.
CENTROID, DIRECTION, NORMAL, START, END = range(5)

LineFit = namedtuple("LineFit", "frame length residual")
LineFit.__doc__ = """A line's fit (4.1.1): ``frame`` (5, 2) rows centroid, direction, normal, start, end (one
array: each array a kernel returns costs a conversion); length and residual (first term of Eq. 3) [m]."""
ArcFit = namedtuple("ArcFit", "center radius start_angle sweep inside straight ends length residual")
ArcFit.__doc__ = """An arc's fit (4.1.2); see :func:`arc_fit` for the fields."""


@kernel
def extreme_candidates(points):
    """Sorted indices of the points that can be in a farthest pair: all of them up to 64.

    Past 64, a point stays only if its farthest possible partner, the far
    corner of the points' bounding box, is at least as far as the farthest
    of the four extreme points (first of least and greatest x and y) are
    from each other: every point of a farthest pair does (rounding is
    monotone, so the bound holds in floating point too). Past 64 survivors,
    the convex hull's corners of those: every farthest pair is two corners
    or points coincident with them.
    """
    n = points.shape[0]
    if n <= 64:
        return np.arange(n)
    x, y = points[:, 0], points[:, 1]
    extremes = np.array([np.argmin(x), np.argmax(x), np.argmin(y), np.argmax(y)])
    reach = 0.0
    for a in extremes:
        for b in extremes:
            reach = max(reach, (x[a] - x[b]) * (x[a] - x[b]) + (y[a] - y[b]) * (y[a] - y[b]))
    lo_x, hi_x, lo_y, hi_y = x[extremes[0]], x[extremes[1]], y[extremes[2]], y[extremes[3]]
    keep = np.empty(n, dtype=np.int64)
    count = 0
    for i in range(n):
        far_x = max((x[i] - lo_x) * (x[i] - lo_x), (x[i] - hi_x) * (x[i] - hi_x))
        far_y = max((y[i] - lo_y) * (y[i] - lo_y), (y[i] - hi_y) * (y[i] - hi_y))
        if far_x + far_y >= reach:
            keep[count] = i
            count += 1
    kept = keep[:count]
    return kept if count <= 64 else kept[hull_vertices(points[kept])]


@kernel
def farthest_pair(points):
    """Indices (i, j), i <= j, of the two points farthest apart.

    Brute force over the candidate pairs (``extreme_candidates``, sorted;
    of coincident points a tie picks the first, as it would among all
    points); ties go to the pair that comes first in row-major order.
    """
    candidates = extreme_candidates(points)
    x = points[candidates, 0]
    y = points[candidates, 1]
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    flat = np.argmax(dx * dx + dy * dy)
    a, b = flat // len(candidates), flat % len(candidates)
    i, j = candidates[a], candidates[b]
    return (i, j) if i <= j else (j, i)


@kernel
def _line_fit(points, directions):
    """``line_fit``, and each point's distance to the segment."""
    n = points.shape[0]
    approach_x, approach_y, sum_x, sum_y = 0.0, 0.0, 0.0, 0.0
    for i in range(n):
        approach_x += directions[i, 0]
        approach_y += directions[i, 1]
        sum_x += points[i, 0]
        sum_y += points[i, 1]
    centroid = np.array([sum_x / n, sum_y / n])
    sxx, syy, sxy = 0.0, 0.0, 0.0
    for i in range(n):
        rx, ry = points[i, 0] - centroid[0], points[i, 1] - centroid[1]
        sxx += rx * rx
        syy += ry * ry
        sxy += rx * ry
    if sxx + syy == 0.0:
        # coincident points: the wall runs across the motion direction
        moving = approach_x != 0.0 or approach_y != 0.0
        theta = np.arctan2(approach_y, approach_x) + np.pi / 2 if moving else 0.0
    else:
        # principal axis of the scatter matrix (total least squares)
        theta = 0.5 * np.arctan2(2.0 * sxy, sxx - syy)
    frame = np.empty((5, 2))
    frame[0] = centroid
    direction = frame[1]
    direction[0], direction[1] = np.cos(theta), np.sin(theta)
    normal = frame[2]
    normal[0], normal[1] = -direction[1], direction[0]
    if normal[0] * approach_x + normal[1] * approach_y < 0.0:
        normal[0], normal[1] = -normal[0], -normal[1]
    t_min, t_max = np.inf, -np.inf
    for i in range(n):
        t = (points[i, 0] - centroid[0]) * direction[0] + (points[i, 1] - centroid[1]) * direction[1]
        t_min, t_max = min(t_min, t), max(t_max, t)
    frame[START] = centroid + t_min * direction
    frame[END] = centroid + t_max * direction
    distances = segment_distance(points, frame[START], frame[END])
    return LineFit(frame, t_max - t_min, np.sum(distances)), distances


@kernel
def line_fit(points, directions):
    """Total-least-squares segment through the points (4.1.1).

    Parameters
    ----------
    points : ndarray, shape (n, 2)
    directions : ndarray, shape (n, 2)
        The robot's motion at each point; the normal points along their sum
        (4.2.1), and coincident points give a segment across it (+x when it
        is zero).

    Returns
    -------
    LineFit
        ``frame`` (5, 2): rows ``CENTROID``, ``DIRECTION``, ``NORMAL``,
        ``START``, ``END`` (one array: each array a kernel returns costs a
        conversion); ``length``, the segment's [m]; ``residual``, the sum of
        the point distances to the segment, first term of Eq. (3) [m].
    """
    return _line_fit(points, directions)[0]


@kernel
def circumcenter(a, b, c):
    """Centre of the circle through three non-collinear points."""
    b, c = b - a, c - a
    d = 2.0 * (b[0] * c[1] - b[1] * c[0])
    bb, cc = b[0] * b[0] + b[1] * b[1], c[0] * c[0] + c[1] * c[1]
    return a + np.array([(c[1] * bb - b[1] * cc) / d, (b[0] * cc - c[0] * bb) / d])


@kernel
def arc_distance(points, center, radius, start_angle, sweep, straight, ends):
    """Distance from each point to an arc [m]: radial within the extents, else to the nearer end.

    A straight arc is the segment between its ends.
    """
    if straight:
        return segment_distance(points, ends[0], ends[1])
    out = np.empty(points.shape[0])
    for i in range(points.shape[0]):
        rx, ry = points[i, 0] - center[0], points[i, 1] - center[1]
        out[i] = _arc_point_distance(points[i, 0], points[i, 1], np.hypot(rx, ry), np.arctan2(ry, rx),
                                     radius, start_angle, sweep, ends)
    return out


@kernel
def _arc_point_distance(px, py, norm, angle, radius, start_angle, sweep, ends):
    """One point's distance to a curved arc, from its distance ``norm`` to the centre and its ``angle`` there."""
    if np.mod(angle - start_angle, TWO_PI) <= sweep:
        return np.abs(norm - radius)
    return np.minimum(np.hypot(px - ends[0, 0], py - ends[0, 1]), np.hypot(px - ends[1, 0], py - ends[1, 1]))


@kernel
def arc_parameter(points, center, radius, start_angle, straight, ends):
    """Arc length from the start of an arc to each point's angle [m] (along the chord when straight)."""
    if straight:
        cx, cy = ends[1, 0] - ends[0, 0], ends[1, 1] - ends[0, 1]
        norm = np.hypot(cx, cy)
        if norm == 0.0:
            return np.zeros(points.shape[0])
        return (points[:, 0] - ends[0, 0]) * (cx / norm) + (points[:, 1] - ends[0, 1]) * (cy / norm)
    return radius * np.mod(np.arctan2(points[:, 1] - center[1], points[:, 0] - center[0]) - start_angle, TWO_PI)


@kernel
def line_parameter(points, start, direction):
    """Position of each point's projection along a segment from ``start`` [m]."""
    return (points[:, 0] - start[0]) * direction[0] + (points[:, 1] - start[1]) * direction[1]


@kernel
def _arc_fit(points, directions):
    """``arc_fit``, each point's distance to the arc and its angle about the centre (0 when straight)."""
    return _arc_fit_within(points, directions, np.inf)


@kernel
def _arc_fit_within(points, directions, budget):
    """``_arc_fit``, abandoned (residual ``inf``) once the residual is sure to exceed ``budget``.

    Each point's distance to the circle, ``|norm - radius|``, is at most its
    distance to the arc (radial within the extents; to an end on the circle
    outside them); their running sum is a lower bound of the residual, taken
    before the extents. A fit that is not abandoned is ``_arc_fit``'s, to the bit.
    """
    n = points.shape[0]
    i, j = farthest_pair(points)
    p, q = points[i].copy(), points[j].copy()
    chord = q - p
    chord_length = np.hypot(chord[0], chord[1])
    k = 0
    off = 0.0
    if chord_length > 0.0:
        for m in range(n):
            offset = np.abs(((points[m, 0] - p[0]) * -chord[1] + (points[m, 1] - p[1]) * chord[0]) / chord_length)
            if offset > off:
                k, off = m, offset
    if chord_length == 0.0 or off <= COLLINEAR_TOLERANCE * chord_length:
        ends = np.empty((2, 2))
        ends[0], ends[1] = p, q
        radius = np.inf if chord_length > 0.0 else 0.0
        distances = segment_distance(points, p, q)
        return (ArcFit(0.5 * (p + q), radius, 0.0, 0.0, False, True, ends, chord_length, np.sum(distances)),
                distances, np.zeros(n))
    r = points[k].copy()
    center = circumcenter(p, q, r)
    radius = (np.hypot(p[0] - center[0], p[1] - center[1]) + np.hypot(q[0] - center[0], q[1] - center[1])
              + np.hypot(r[0] - center[0], r[1] - center[1])) / 3.0
    raw, norm = np.empty(n), np.empty(n)
    facing, below = 0.0, 0.0
    for m in range(n):
        rx, ry = points[m, 0] - center[0], points[m, 1] - center[1]
        norm[m] = np.hypot(rx, ry)
        below += np.abs(norm[m] - radius)
        if below > budget:
            return (ArcFit(center, radius, 0.0, 0.0, False, False, np.zeros((2, 2)), 0.0, np.inf), norm, raw)
    for m in range(n):
        rx, ry = points[m, 0] - center[0], points[m, 1] - center[1]
        raw[m] = np.arctan2(ry, rx)
        facing += directions[m, 0] * rx / norm[m] + directions[m, 1] * ry / norm[m]
    angles = np.sort(np.mod(raw, TWO_PI))
    gaps = np.empty(len(angles))
    gaps[:-1] = angles[1:] - angles[:-1]
    gaps[-1] = angles[0] + TWO_PI - angles[-1]
    widest = np.argmax(gaps)
    start_angle = angles[(widest + 1) % len(angles)]
    sweep = TWO_PI - gaps[widest]
    # moving outwards into the constraint means the robot is inside the circle
    inside = facing >= 0.0
    end_angle = start_angle + sweep
    ends = np.empty((2, 2))
    ends[0, 0], ends[0, 1] = center[0] + radius * np.cos(start_angle), center[1] + radius * np.sin(start_angle)
    ends[1, 0], ends[1, 1] = center[0] + radius * np.cos(end_angle), center[1] + radius * np.sin(end_angle)
    distances = np.empty(n)
    for m in range(n):
        distances[m] = _arc_point_distance(points[m, 0], points[m, 1], norm[m], raw[m], radius, start_angle,
                                           sweep, ends)
    return (ArcFit(center, radius, start_angle, sweep, inside, False, ends, radius * sweep, np.sum(distances)),
            distances, raw)


@kernel
def arc_fit(points, directions):
    """The arc through three characteristic points, with its extents (4.1.2).

    The two points farthest apart, the point farthest
    from the line through them, the circle through these three; the largest
    angular gap between neighbouring points is the missing section. When no
    point lies off the chord by more than ``COLLINEAR_TOLERANCE`` times its
    length the arc is the straight chord (a point when the chord is empty).

    Returns
    -------
    ArcFit
        ``center`` (2,), the chord's mid-point when straight [m];
        ``radius``, ``start_angle``, ``sweep``: ``inf`` (0 for a point), 0, 0
        when straight; ``inside``, ``straight`` (bool); ``ends`` (2, 2), the
        end-points [m]; ``length``, ``radius * sweep`` (the chord's length when
        straight) [m]; ``residual``, the sum of the point distances to the
        arc, first term of Eq. (3) [m].
    """
    return _arc_fit(points, directions)[0]


@kernel
def primitive_error(residual, length, n, beta):
    """Eq. (3): err_j = residual + beta * length / n_j, with the residual the sum of the points' distances.

    The one evaluation of Eq. (3): ``FittedPrimitive.error``, the compiled
    scoring (``scoring.fit_error``) and the literal ``model.primitive_errors`` all call it.
    """
    return residual + beta * length / n
