"""The split at the largest deviation (4.2.4): where a primitive's points divide, for each compiled kind."""

from __future__ import annotations

import numpy as np

from ...compiled import kernel
from .cubic_kernels import _cubic_fit
from .kernels import ARC, CUBIC, DIRECTION, LINE, START, TWO_PI, _arc_fit, _line_fit, arc_parameter, line_parameter
from .polygon_kernels import POLYGON_BOUNDED, fit_polygon, polygon_parameter

__all__ = ["central_half", "split_order", "fitted_split", "deviation_cut"]


@kernel
def central_half(n):
    """First and last position, in order along a primitive of n points, of its central half (4.2.4)."""
    lo = n // 4
    return lo, max(min(-(-3 * n // 4) - 1, n - 2), lo)


@kernel
def split_order(kind, points, directions):
    """Where the primitive of ``kind`` fitted to the points divides at its largest deviation (4.2.4).

    :func:`fitted_split`'s order and cut.
    """
    _, _, order, cut = fitted_split(kind, points, directions)
    return order, cut


@kernel
def fitted_split(kind, points, directions):
    """The fit of ``kind`` to the points (its residual and length) and where it divides (4.2.4), from one fit.

    One fit gives the order along the primitive (a line's or an arc's
    parameter, a cubic's x, a polygon's first in-plane axis) and each point's
    distance to it; the cut is at the farthest point of the central half. The
    one definition of the split for the compiled kinds: their ``split_order`` method (which
    ``operations.split_at_deviation`` calls) and the compiled scoring use it.

    Returns
    -------
    residual, length : float
        The fit's, as the kind's fit gives them (Eq. 3's terms).
    order : ndarray of int
        The points in order along the primitive (stable).
    cut : int
        Position in ``order`` of the last point of the first part.
    """
    if kind == LINE:
        line, distances = _line_fit(points, directions)
        along = line_parameter(points, line.frame[START], line.frame[DIRECTION])
        residual, length = line.residual, line.length
    elif kind == ARC:
        arc, distances, angles = _arc_fit(points, directions)
        if arc.straight:
            along = arc_parameter(points, arc.center, arc.radius, arc.start_angle, arc.straight, arc.ends)
        else:  # arc_parameter's arithmetic on the angles the fit measured
            along = arc.radius * np.mod(angles - arc.start_angle, TWO_PI)
        residual, length = arc.residual, arc.length
    elif kind == CUBIC:
        cubic, distances = _cubic_fit(points)
        along = points[:, 0].copy()
        residual, length = cubic.residual, cubic.length
    else:  # a polygon (3-D): along its first in-plane axis, distances as its kind measures them
        fit = fit_polygon(points, directions, kind == POLYGON_BOUNDED)
        along = polygon_parameter(points, fit[0], fit[2], fit[3], points[fit[5]], points[fit[6]])
        distances, residual, length = fit[8], fit[9], fit[7]
    order, cut = deviation_cut(along, distances)
    return residual, length, order, cut


@kernel
def deviation_cut(along, distances):
    """The points' order by ``along`` (stable) and the position in it of the farthest point of the central half.

    The split of 4.2.4 from each point's position along a primitive and its
    distance to it: the farthest point toward the middle ends the first part.
    """
    order = np.argsort(along, kind="mergesort")
    lo, hi = central_half(along.shape[0])
    return order, lo + np.argmax(distances[order[lo:hi + 1]])
