"""The classic per-scan line extractor, split-and-merge, and the pile of its lines: a baseline map.

Split-and-merge (T. Pavlidis and S. L. Horowitz, "Segmentation of plane
curves", IEEE Trans. Computers C-23(8), 1974), in the form compared by
V. Nguyen et al., "A comparison of line extraction algorithms using 2D laser
rangefinder for indoor mobile robotics", IROS 2005 (its fastest and one of
its most accurate). Per scan, on the valid returns in beam order:

1. **Runs.** Consecutive returns farther apart than a breakpoint distance
   start a new run. The distance is ``gap`` when given [m], otherwise the
   adaptive rule of G. A. Borges and M.-J. Aldon (J. Intelligent and Robotic
   Systems 40(3), 2004), ``r_prev sin(dphi) / sin(lambda - dphi) + 3 sigma_r``
   with lambda = :data:`~cmaplib.formats.range_streams.BREAKPOINT_ANGLE`
   (10 degrees: a wall seen at more than 10 degrees from its beams stays one
   run), ``dphi`` the angle between the two beams (skipped no-returns
   widen it) and ``3 sigma_r = eps`` (the noise that eps budgets for); two
   returns ``lambda`` or more apart in angle always break.
2. **Split.** A run is split at its point farthest from the chord between
   its first and last points while that distance exceeds ``split_distance``
   (the iterative end-point fit, the variant Nguyen et al. use); the split
   point ends one piece and starts the next, so that a corner is the end of
   both walls.
3. **Merge.** Adjacent pieces of a run are merged, left to right, while the
   total-least-squares line of their union stays within ``split_distance``
   of every point of it (a chord tilted by noise splits a straight wall; the
   fit of the whole does not).
4. **Filter and fit.** A piece with fewer than ``min_points`` points, or
   shorter than ``min_length`` once fitted, is dropped. Each piece left is
   refitted by total least squares to its points; its ends are the extreme
   projections of its points on that line (what
   :class:`~cmaplib.method.primitives.LineSegment` does).

:func:`line_pile` puts every scan's segments, as line primitives, in one
:class:`~cmaplib.method.model.ConstraintModel` with no merging across scans:
the line map most systems build first, on which the identifier's measures
(inliers, support, false walls, bytes by
:func:`~cmaplib.formats.compact.compact_bytes`) apply unchanged.
"""

from __future__ import annotations

import numpy as np

from ..formats.range_streams import BREAKPOINT_ANGLE
from ..method.model import ConstraintModel
from ..method.primitives import LineSegment
from ..paper import DEFAULTS

__all__ = ["split_and_merge", "line_pile", "DEFAULT_MIN_POINTS"]

#: The fewest points a segment keeps (Nguyen et al.'s setting) [points].
DEFAULT_MIN_POINTS = 5


def split_and_merge(scan, *, eps: float, min_points: int = DEFAULT_MIN_POINTS, gap: float | None = None,
                    split_distance: float | None = None, min_length: float = 0.0,
                    merge: bool = True) -> list[tuple[np.ndarray, np.ndarray, int]]:
    """The line segments of one scan by split-and-merge (the module's steps 1-4).

    Parameters
    ----------
    scan : Scan
        One laser scan (:class:`~cmaplib.formats.scans.Scan`).
    eps : float
        The map's tolerance [m]: the default ``split_distance`` and the
        adaptive breakpoint's noise term.
    min_points : int
        The fewest points a segment keeps.
    gap : float, optional
        A fixed breakpoint distance between consecutive returns [m]; by
        default Borges and Aldon's adaptive one.
    split_distance : float, optional
        The farthest a point may lie from its piece's chord (split) and from
        the merged fit (merge) [m]; ``eps`` by default.
    min_length : float
        The shortest segment kept [m].
    merge : bool
        Whether adjacent pieces are merged (step 3); False gives the bare
        iterative end-point fit.

    Returns
    -------
    list of (ndarray, ndarray, int)
        One ``(p0, p1, n_points)`` per segment in beam order: its ends in the
        map frame [m] (``p0`` the one nearer the run's first beam, shape (2,))
        and the number of returns it was fitted to (a split point counts in
        both pieces it ends).
    """
    return [(p0, p1, len(points)) for p0, p1, points, _ in
            _segments(scan, eps, min_points, gap, split_distance, min_length, merge)]


def line_pile(scans, *, eps: float, min_points: int = DEFAULT_MIN_POINTS, gap: float | None = None,
              split_distance: float | None = None, min_length: float = 0.0, merge: bool = True,
              alpha: float = DEFAULTS["alpha"], beta: float = DEFAULTS["beta"]) -> ConstraintModel:
    """Every scan's split-and-merge segments in one model, no merging across scans.

    Parameters
    ----------
    scans : iterable of Scan
        The scans, in any order (the pile keeps it).
    eps, min_points, gap, split_distance, min_length, merge
        As in :func:`split_and_merge`.
    alpha, beta : float
        The model's Eq. (4) and Eq. (3) penalties (they do not shape the
        pile; they let Eq. (4) be evaluated on it).

    Returns
    -------
    ConstraintModel
        One :class:`~cmaplib.method.primitives.LineSegment` per segment, fitted
        to its returns with the beams' unit vectors as directions (the normal
        points away from the laser, to the side the beam was stopped on).
    """
    primitives = []
    for scan in scans:
        for _, _, points, units in _segments(scan, eps, min_points, gap, split_distance, min_length, merge):
            primitives.append(LineSegment.from_points(points, units))
    return ConstraintModel(tuple(primitives), alpha, beta)


# ------------------------------------------------------------------------------------------------- the steps
def _segments(scan, eps, min_points, gap, split_distance, min_length, merge):
    """``(p0, p1, points, beam units)`` of each kept segment of ``scan``, in beam order."""
    if not eps > 0:
        raise ValueError(f"eps must be > 0 [m], not {eps!r}")
    threshold = eps if split_distance is None else float(split_distance)
    keep = scan.valid
    x, y, theta = scan.pose
    angles, ranges = scan.angles[keep], scan.ranges[keep]
    bearing = theta + angles
    units = np.column_stack([np.cos(bearing), np.sin(bearing)])
    points = np.array([x, y]) + ranges[:, None] * units
    found = []
    for lo, hi in _runs(points, angles, ranges, eps, gap):
        pieces = _split(points, lo, hi, threshold)
        if merge:
            pieces = _merge(points, pieces, threshold)
        for a, b in pieces:
            if b - a + 1 < min_points:
                continue
            p0, p1 = _fit_ends(points[a:b + 1])
            if np.hypot(*(p1 - p0)) < min_length:
                continue
            found.append((p0, p1, points[a:b + 1], units[a:b + 1]))
    return found


def _runs(points, angles, ranges, eps, gap):
    """Inclusive index ranges ``(lo, hi)`` of the runs between breakpoints (step 1)."""
    n = len(points)
    if n == 0:
        return []
    step = np.abs(np.diff(angles))
    apart = np.hypot(*np.diff(points, axis=0).T)
    if gap is None:  # Borges and Aldon: a wall at lambda to the beams, plus the noise eps budgets for
        with np.errstate(divide="ignore", invalid="ignore"):
            limit = ranges[:-1] * np.sin(step) / np.sin(BREAKPOINT_ANGLE - step) + eps
        limit = np.where(step < BREAKPOINT_ANGLE, limit, -np.inf)
    else:
        limit = np.full(n - 1, float(gap))
    breaks = np.flatnonzero(apart > limit)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [n - 1]])
    return list(zip(starts.tolist(), ends.tolist()))


def _split(points, lo, hi, threshold):
    """The pieces ``(a, b)`` of the run ``lo..hi`` by the iterative end-point fit (step 2), in order."""
    pieces, todo = [], [(lo, hi)]
    while todo:  # depth first, the right half pushed first: pieces come out in beam order
        a, b = todo.pop()
        if b - a >= 2:
            chord = points[b] - points[a]
            length = np.hypot(*chord)
            inner = points[a + 1:b] - points[a]
            if length > 0:  # perpendicular distance to the chord's line: |cross(chord, p - a)| / |chord|
                distance = np.abs(chord[0] * inner[:, 1] - chord[1] * inner[:, 0]) / length
            else:  # a run that returns to its start: the distance to that point
                distance = np.hypot(inner[:, 0], inner[:, 1])
            k = int(np.argmax(distance))
            if distance[k] > threshold:
                todo.append((a + 1 + k, b))
                todo.append((a, a + 1 + k))
                continue
        pieces.append((a, b))
    return pieces


def _merge(points, pieces, threshold):
    """Adjacent pieces merged, left to right, while their union's fit stays within ``threshold`` (step 3)."""
    merged = []
    for a, b in pieces:
        if merged and merged[-1][1] == a and _fit_spread(points[merged[-1][0]:b + 1]) <= threshold:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return merged


def _line(points):
    """Centroid and unit direction of the total-least-squares line through ``points``."""
    centroid = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centroid, full_matrices=False)
    return centroid, vt[0]


def _fit_spread(points) -> float:
    """The largest distance of ``points`` from their total-least-squares line [m]."""
    centroid, direction = _line(points)
    offset = points - centroid
    return float(np.max(np.abs(offset[:, 0] * direction[1] - offset[:, 1] * direction[0])))


def _fit_ends(points):
    """The extreme projections of ``points`` on their total-least-squares line, the first point's first (step 4)."""
    centroid, direction = _line(points)
    if (points[-1] - points[0]) @ direction < 0:
        direction = -direction
    t = (points - centroid) @ direction
    return centroid + t.min() * direction, centroid + t.max() * direction
