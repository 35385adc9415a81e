"""The planar polygon's arithmetic (Section 5.1), compiled: the plane, the hull, the farthest pair, the distances.

One kernel fits what :class:`~cmaplib.method.primitives.polygon.PlanarPolygon`
needs: the total-least-squares plane of the points (the eigenvectors of their
scatter matrix, the normal the direction of least scatter), the convex hull of
their projections on it (Andrew's monotone chain, counter-clockwise, no
collinear vertices) and the farthest pair of the points themselves (length_p
of Eq. 18: a search over pairs that stops where the radii about the centroid
prove no farther pair remains). tests/test_polygon_kernels.py checks each
against an independent oracle (numpy's SVD, shapely's hull, scipy's pdist).
"""

from __future__ import annotations

import numpy as np

from ...compiled import kernel
from ...geometry.hull import convex_hull_2d
from ...geometry.segments import segment_distance
from .kernels import primitive_error

__all__ = ["fit_polygon", "polygon_error", "polygon_parameter", "fit_plane",
           "plane_distances", "farthest_pair_3d", "polygon_distances",
           "POLYGON", "POLYGON_BOUNDED", "COLLINEAR_TOLERANCE"]

#: The polygon kinds' codes in the compiled kernels (after the 2-D kinds' ``kernels.LINE``, ``ARC``, ``CUBIC``).
POLYGON, POLYGON_BOUNDED = 3, 4

#: Relative singular value below which points are taken as collinear (no plane through them). The
#: scatter matrix squares the singular values, so rounding leaves about 1e-8 of the greatest on collinear
#: points: the tolerance sits above that (the SVD of the points, 2-D's kernels, resolves 1e-9).
COLLINEAR_TOLERANCE = 1e-7


@kernel
def _centroid(points):
    """The mean of the (n, 3) points: the rows summed in order, then divided by n."""
    n = points.shape[0]
    centroid = np.zeros(3)
    for k in range(n):
        for c in range(3):
            centroid[c] += points[k, c]
    for c in range(3):
        centroid[c] /= n
    return centroid


@kernel
def farthest_pair_3d(points):
    """(i, j, distance) of the two points farthest apart, i < j; the first such pair in (i, j) order on ties.

    Every pair (i, j) has distance at most r_i + r_j (radii about the
    centroid); pairs are taken with i by decreasing radius and j likewise,
    each inner loop ending where r_i + r_j cannot beat the best.
    """
    n = points.shape[0]
    if n < 2:
        return 0, 0, 0.0
    centroid = _centroid(points)
    radius = np.empty(n)
    for k in range(n):
        dx, dy, dz = points[k, 0] - centroid[0], points[k, 1] - centroid[1], points[k, 2] - centroid[2]
        radius[k] = np.sqrt(dx * dx + dy * dy + dz * dz)
    order = np.argsort(-radius, kind="mergesort")
    best, bi, bj = -1.0, 0, 1
    slack = 1.0 + 1e-12  # (the bound is computed with rounding: never skip a pair it rounds below)
    for a in range(n):
        i = order[a]
        if (radius[i] + radius[order[0]]) * slack < best:
            break
        for b in range(n):
            j = order[b]
            if (radius[i] + radius[j]) * slack < best:
                break
            if j == i:
                continue
            p, q = (i, j) if i < j else (j, i)
            dx, dy, dz = points[p, 0] - points[q, 0], points[p, 1] - points[q, 1], points[p, 2] - points[q, 2]
            d = np.sqrt(dx * dx + dy * dy + dz * dz)
            if d > best or (d == best and (p < bi or (p == bi and q < bj))):
                best, bi, bj = d, p, q
    return bi, bj, best


@kernel
def fit_plane(points):
    """The plane of ``points`` (n, 3): centroid, unit normal, two in-plane axes (rows) and whether it is a plane.

    The axes are the scatter matrix's eigenvectors of greatest and middle
    eigenvalue (the SVD's first two right singular vectors), the normal the
    least, signed so that (axis 0, axis 1, normal) is right-handed.
    ``planar`` is False for fewer than three points or when the middle
    singular value is below ``COLLINEAR_TOLERANCE`` of the greatest.
    """
    n = points.shape[0]
    centroid = _centroid(points)
    scatter = np.zeros((3, 3))
    for k in range(n):
        for a in range(3):
            for b in range(3):
                scatter[a, b] += (points[k, a] - centroid[a]) * (points[k, b] - centroid[b])
    values, vectors = np.linalg.eigh(scatter)  # ascending
    axes = np.empty((2, 3))
    for c in range(3):
        axes[0, c], axes[1, c] = vectors[c, 2], vectors[c, 1]
    normal = np.array([axes[0, 1] * axes[1, 2] - axes[0, 2] * axes[1, 1],
                       axes[0, 2] * axes[1, 0] - axes[0, 0] * axes[1, 2],
                       axes[0, 0] * axes[1, 1] - axes[0, 1] * axes[1, 0]])
    normal /= np.sqrt(normal[0] ** 2 + normal[1] ** 2 + normal[2] ** 2)
    high, middle = np.sqrt(max(values[2], 0.0)), np.sqrt(max(values[1], 0.0))
    planar = n >= 3 and middle > COLLINEAR_TOLERANCE * max(high, 1e-300)
    return centroid, normal, axes, planar


@kernel
def polygon_distances(points, centroid, normal, axes, corners):
    """Distance from each point to the convex polygon ``corners`` (k, 2, counter-clockwise) in the plane's axes.

    hypot(height above the plane, in-plane distance to the polygon; 0 inside).
    """
    n, k = points.shape[0], corners.shape[0]
    result = np.empty(n)
    for m in range(n):
        rx, ry, rz = points[m, 0] - centroid[0], points[m, 1] - centroid[1], points[m, 2] - centroid[2]
        height = rx * normal[0] + ry * normal[1] + rz * normal[2]
        u = rx * axes[0, 0] + ry * axes[0, 1] + rz * axes[0, 2]
        v = rx * axes[1, 0] + ry * axes[1, 1] + rz * axes[1, 2]
        inside, nearest = True, np.inf
        for a in range(k):
            b = (a + 1) % k
            ex, ey = corners[b, 0] - corners[a, 0], corners[b, 1] - corners[a, 1]
            px, py = u - corners[a, 0], v - corners[a, 1]
            if ex * py - ey * px < 0.0:
                inside = False
            t = (px * ex + py * ey) / (ex * ex + ey * ey)
            t = min(max(t, 0.0), 1.0)
            dx, dy = px - t * ex, py - t * ey
            nearest = min(nearest, np.sqrt(dx * dx + dy * dy))
        result[m] = abs(height) if inside else np.sqrt(height * height + nearest * nearest)
    return result


@kernel
def plane_distances(points, centroid, normal):
    """Distance from each point to the plane through ``centroid`` with unit ``normal`` (Eq. 18's distance)."""
    n = points.shape[0]
    result = np.empty(n)
    for m in range(n):
        result[m] = abs((points[m, 0] - centroid[0]) * normal[0] + (points[m, 1] - centroid[1]) * normal[1]
                        + (points[m, 2] - centroid[2]) * normal[2])
    return result


@kernel
def fit_polygon(points, directions, bounded):
    """The whole fit of a planar polygon (Section 5.1) and its residual, the first term of Eq. (18).

    Returns centroid, normal, axes, planar, corners (k, 2: the hull in the
    axes, counter-clockwise), the farthest pair's rows i and j, length_p,
    the points' distances and the residual (their sum, in row order: the one
    summation the class and the compiled scoring share), by the kernel the
    primitive's ``distance`` uses: to the plane (to the polygon when
    ``bounded``; to the farthest pair's segment when not planar).
    The normal points to the constrained side (against the sum of the
    directions, the robot's motions); turning it turns the second axis too,
    so that the frame stays right-handed, and mirrors the hull.
    """
    centroid, normal, axes, planar = fit_plane(points)
    i, j, length = farthest_pair_3d(points)
    corners = np.empty((0, 2))
    n = points.shape[0]
    if planar:
        flat = np.empty((n, 2))
        for m in range(n):
            for c in range(2):
                flat[m, c] = ((points[m, 0] - centroid[0]) * axes[c, 0] + (points[m, 1] - centroid[1]) * axes[c, 1]
                              + (points[m, 2] - centroid[2]) * axes[c, 2])
        hull = convex_hull_2d(flat)
        if hull.shape[0] >= 3:
            corners = flat[hull]
        else:
            planar = False  # (numerically flat: the segment)
    if not planar:
        normal, axes = np.array([0.0, 0.0, 1.0]), np.eye(3)[:2].copy()
    motion = 0.0
    for m in range(n):
        motion += normal[0] * directions[m, 0] + normal[1] * directions[m, 1] + normal[2] * directions[m, 2]
    if motion < 0.0:
        normal = -normal
        for c in range(3):
            axes[1, c] = -axes[1, c]
        mirrored = np.empty_like(corners)
        k = corners.shape[0]
        for m in range(k):
            mirrored[m, 0], mirrored[m, 1] = corners[k - 1 - m, 0], -corners[k - 1 - m, 1]
        corners = mirrored
    if not planar:
        distances = segment_distance(points, points[i], points[j])
    elif bounded:
        distances = polygon_distances(points, centroid, normal, axes, corners)
    else:
        distances = plane_distances(points, centroid, normal)
    residual = 0.0
    for m in range(n):
        residual += distances[m]
    return centroid, normal, axes, planar, corners, i, j, length, distances, residual


@kernel
def polygon_error(points, directions, bounded, beta):
    """err_j of Eq. (18) of the polygon fitted to the points (``PlanarPolygon.error`` of that fit)."""
    fit = fit_polygon(points, directions, bounded)
    return primitive_error(fit[9], fit[7], points.shape[0], beta)


@kernel
def polygon_parameter(points, centroid, axes, planar, a, b):
    """Each point's position along the polygon's first in-plane axis (along a-b when not planar).

    ``PlanarPolygon.parameter``: it orders the points for the split (4.2.4).
    """
    if planar:
        axis = axes[0].copy()
    else:
        axis = np.array([b[0] - a[0], b[1] - a[1], b[2] - a[2]])
        norm = np.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
        if norm > 0.0:
            axis /= norm
        else:
            axis = np.array([1.0, 0.0, 0.0])
    n = points.shape[0]
    along = np.empty(n)
    for m in range(n):
        along[m] = ((points[m, 0] - centroid[0]) * axis[0] + (points[m, 1] - centroid[1]) * axis[1]
                    + (points[m, 2] - centroid[2]) * axis[2])
    return along
