"""Convex hulls of points in the plane: Andrew's monotone chain over the points' lexicographic order, once.

The 2-D primitives' farthest pair narrows its candidates to the hull of the
extremes (:func:`hull_vertices`), the planar polygon (5.1) is the hull of
its points' projections on their plane (:func:`convex_hull_2d`): both are
:func:`monotone_chain` over :func:`lexicographic_order`. Compiled kernels
(:mod:`cmaplib.compiled`).

Examples
--------
>>> import numpy as np
>>> square = np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.5, 0.5], [0.0, 1.0], [0.5, 0.0]])
>>> hull_vertices(square).tolist()          # the corners, by index; the centre and an edge's midpoint left out
[0, 1, 2, 4]
>>> convex_hull_2d(square).tolist()         # counter-clockwise from the lowest-leftmost
[0, 2, 1, 4]
"""

from __future__ import annotations

import numpy as np

from ..compiled import kernel

__all__ = ["lexicographic_order", "monotone_chain", "hull_vertices", "convex_hull_2d"]


@kernel
def lexicographic_order(points):
    """Indices of the points ordered by x, then y, then index: a bottom-up merge sort, stable on (x, y).

    (The order of two stable ``np.argsort`` passes, by y then by x, in loops
    numba compiles in a fraction of the time its sorts take; for finite
    points: a NaN compares false, so it is not sent to the end as argsort
    sends it. The points a hull is asked of are finite.)
    """
    n = points.shape[0]
    order = np.arange(n)
    spare = np.empty(n, dtype=np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            mid, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j, k = lo, mid, lo
            while i < mid and j < hi:
                a, b = order[i], order[j]
                if points[b, 0] < points[a, 0] or (points[b, 0] == points[a, 0] and points[b, 1] < points[a, 1]):
                    spare[k] = b  # strictly first; equal keys keep the earlier, a
                    j += 1
                else:
                    spare[k] = a
                    i += 1
                k += 1
            spare[k:k + mid - i] = order[i:mid]
            k += mid - i
            spare[k:k + hi - j] = order[j:hi]
        order, spare = spare, order
        width *= 2
    return order


@kernel
def monotone_chain(points, order):
    """The convex hull of ``points[order]`` (Andrew's monotone chain): indices into ``points``, counter-clockwise
    from the first of ``order``, collinear points left out.

    ``order`` sorts the points by x, then y (ties in any order); the one hull of the 2-D primitives'
    extremes (:func:`hull_vertices`) and of the polygon's projections
    (:func:`convex_hull_2d`).
    """
    count = order.shape[0]
    chain = np.empty(2 * count + 1, dtype=np.int64)
    size = 0
    for sweep in range(2):  # lower hull left to right, then upper hull right to left
        floor = size
        for position in range(count):
            index = order[position] if sweep == 0 else order[count - 1 - position]
            while size >= floor + 2:
                o, a = chain[size - 2], chain[size - 1]
                cross = ((points[a, 0] - points[o, 0]) * (points[index, 1] - points[o, 1])
                         - (points[a, 1] - points[o, 1]) * (points[index, 0] - points[o, 0]))
                if cross > 0.0:
                    break
                size -= 1
            chain[size] = index
            size += 1
        size -= 1  # the last point of each chain starts the other
    return chain[:size]


@kernel
def _corners(indices, n):
    """The distinct ``indices`` (each below ``n``) in ascending order."""
    seen = np.zeros(n, dtype=np.bool_)
    for index in indices:
        seen[index] = True
    return np.flatnonzero(seen)


@kernel
def hull_vertices(points):
    """Sorted indices of the convex hull's corners (Andrew's monotone chain; collinear points left out).

    Of coincident points the first is taken. For collinear points the hull
    is the two extremes.
    """
    n = points.shape[0]
    order = lexicographic_order(points)  # by x, then y, then index
    unique = np.empty(n, dtype=np.int64)
    count = 0
    for index in order:
        if count and points[index, 0] == points[unique[count - 1], 0] and \
                points[index, 1] == points[unique[count - 1], 1]:
            continue
        unique[count] = index
        count += 1
    if count <= 2:
        return _corners(unique[:count], n)
    return _corners(monotone_chain(points, unique[:count]), n)


@kernel
def convex_hull_2d(flat):
    """Indices of the convex hull of 2-D points, counter-clockwise from the lowest-leftmost, no collinear vertex
    (:func:`monotone_chain` of the points in :func:`lexicographic_order`)."""
    return monotone_chain(flat, lexicographic_order(flat))
