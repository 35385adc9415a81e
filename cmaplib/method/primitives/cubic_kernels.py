"""The arithmetic of the cubic segment (4.1.3, Eq. 15-16): its fit, samples, distance and length.

Kernels as in :mod:`.kernels` (numba-compiled when installed). The distance
is to ``DISTANCE_SAMPLES`` samples on the cubic, the length that of
``LENGTH_CHORDS`` chords, as the paper approximates them.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from ...compiled import kernel
from .kernels import farthest_pair

__all__ = ["CubicFit", "DISTANCE_SAMPLES", "LENGTH_CHORDS", "cubic_normal_equations", "cubic_fit", "cubic_samples",
           "cubic_distance", "cubic_evaluate"]

#: Samples on a cubic used by its distance function (4.1.3).
DISTANCE_SAMPLES = 100
#: Chords used by a cubic's length function (4.1.3).
LENGTH_CHORDS = 20

CubicFit = namedtuple("CubicFit", "coefficients_u x0 scale x_min x_max samples length residual")
CubicFit.__doc__ = """A cubic's fit (4.1.3); see :func:`cubic_fit` for the fields."""


@kernel
def cubic_normal_equations(x, y, degree=3):
    """The normal equations of Eq. (16) for ``y = a x^3 + b x^2 + c x + d``.

    Row ``r`` of the system is ``sum_i x_i^r (a x_i^3 + b x_i^2 + c x_i + d) =
    sum_i x_i^r y_i`` for ``r = 0 .. 3``, exactly as Eq. (16) prints it.
    A lower ``degree`` drops the highest powers (used when fewer than four
    distinct x values make Eq. (16) singular).

    Returns
    -------
    matrix : ndarray, shape (degree + 1, degree + 1)
    rhs : ndarray, shape (degree + 1,)
        Unknowns ordered from the highest power down, as in Eq. (16).
    """
    size = degree + 1
    moments = np.empty(2 * degree + 1)
    power = np.ones_like(x)
    rhs = np.empty(size)
    for k in range(2 * degree + 1):  # sum_i x_i^k, and sum_i x_i^k y_i for the rows
        moments[k] = np.sum(power)
        if k < size:
            rhs[k] = np.sum(y * power)
        power = power * x
    matrix = np.empty((size, size))
    for row in range(size):
        for column in range(size):
            matrix[row, column] = moments[row + degree - column]
    return matrix, rhs


@kernel
def cubic_distance(points, samples):
    """Minimum distance from each point to the sample points of a cubic [m] (4.1.3).

    When the samples' x never decreases (``cubic_fit`` spaces them evenly
    along x; checked here), the samples are visited outwards from the point's
    x, each way only while the squared gap in x alone is below the least
    squared distance found: a sample beyond is at least that far (rounding is
    monotone), so the minimum is the one over all samples, to the bit.
    Otherwise every sample is visited.
    """
    sx, sy = samples[:, 0], samples[:, 1]
    m = sx.shape[0]
    ordered = True
    for j in range(1, m):
        if sx[j] < sx[j - 1]:
            ordered = False
            break
    nearest = np.empty(points.shape[0])
    for i in range(points.shape[0]):
        px, py = points[i, 0], points[i, 1]
        first = np.searchsorted(sx, px) if ordered else 0  # (the first sample with x >= px)
        least = np.inf
        for j in range(first, m):
            dx = px - sx[j]
            gap = dx * dx
            if ordered and gap >= least:
                break
            dy = py - sy[j]
            least = min(least, gap + dy * dy)
        for j in range(first - 1, -1, -1):  # (none unless ordered)
            dx = px - sx[j]
            gap = dx * dx
            if gap >= least:
                break
            dy = py - sy[j]
            least = min(least, gap + dy * dy)
        nearest[i] = np.sqrt(least)
    return nearest


@kernel
def cubic_evaluate(coefficients_u, x0, scale, x):
    """f(x) of Eq. (15) from the coefficients in ``u = (x - x0) / scale`` [m]."""
    u = (x - x0) / scale
    a, b, c, d = coefficients_u[0], coefficients_u[1], coefficients_u[2], coefficients_u[3]
    return ((a * u + b) * u + c) * u + d


@kernel
def _distinct_up_to(values, most):
    """How many distinct values ``values`` holds, counting no further than ``most``."""
    seen = np.empty(most)
    count = 0
    for value in values:
        new = True
        for c in range(count):
            new = new and seen[c] != value
        if new:
            seen[count] = value
            count += 1
            if count == most:
                break
    return count


@kernel
def cubic_samples(coefficients, x0, scale, x_min, x_max):
    """The cubic's ``DISTANCE_SAMPLES`` samples (its distance function) and its length by ``LENGTH_CHORDS`` chords.

    Of ``y = cubic_evaluate(coefficients, x0, scale, x)`` between the extents
    (4.1.3): the samples evenly spaced in x, shape (``DISTANCE_SAMPLES``, 2),
    and the sum of the chords [m].
    """
    samples = np.empty((DISTANCE_SAMPLES, 2))
    samples[:, 0] = np.linspace(x_min, x_max, DISTANCE_SAMPLES)
    samples[:, 1] = cubic_evaluate(coefficients, x0, scale, samples[:, 0])
    cx = np.linspace(x_min, x_max, LENGTH_CHORDS + 1)
    cy = cubic_evaluate(coefficients, x0, scale, cx)
    return samples, np.sum(np.hypot(cx[1:] - cx[:-1], cy[1:] - cy[:-1]))


@kernel
def _cubic_fit(points):
    """``cubic_fit``, and each point's distance to the samples."""
    return _cubic_fit_within(points, np.inf)


#: Points whose distances :func:`_cubic_fit_within` takes at a time before it checks its budget.
BUDGET_BLOCK = 32


@kernel
def _cubic_fit_within(points, budget):
    """``_cubic_fit``, abandoned (residual ``inf``) once the distances taken so far exceed ``budget``.

    The distances are taken a block of points at a time (each point's the
    same as in one call); a fit that is not abandoned is ``_cubic_fit``'s, to the bit.
    """
    x, y = points[:, 0], points[:, 1]
    n = points.shape[0]
    x0 = np.sum(x) / n
    scale = np.max(np.abs(x - x0))
    scale = scale if scale > 0.0 else 1.0
    u = (x - x0) / scale
    degree = _distinct_up_to(u, 4) - 1
    coefficients = np.zeros(4)
    if degree == 0:
        coefficients[3] = np.sum(y) / n
    else:
        matrix, rhs = cubic_normal_equations(u, y, degree)
        try:
            solution = np.linalg.solve(matrix, rhs)
        except Exception:  # distinct x closer than rounding: least squares
            solution = np.linalg.lstsq(matrix, rhs, -1.0)[0]
        coefficients[3 - degree:] = solution
    i, j = farthest_pair(points)
    x_min, x_max = min(x[i], x[j]), max(x[i], x[j])
    samples, length = cubic_samples(coefficients, x0, scale, x_min, x_max)
    if budget == np.inf:
        distances = cubic_distance(points, samples)
    else:
        distances, below = np.empty(n), 0.0
        for start in range(0, n, BUDGET_BLOCK):
            block = cubic_distance(points[start:start + BUDGET_BLOCK], samples)
            distances[start:start + BUDGET_BLOCK] = block
            below += np.sum(block)
            if below > budget:
                return CubicFit(coefficients, x0, scale, x_min, x_max, samples, length, np.inf), distances
    return CubicFit(coefficients, x0, scale, x_min, x_max, samples, length, np.sum(distances)), distances


@kernel
def cubic_fit(points):
    """Least-squares cubic of Eq. (16) in the centred, scaled x, with its extents (4.1.3).

    Returns
    -------
    CubicFit
        ``coefficients_u`` (4,), (a, b, c, d) in ``u = (x - x0) / scale``;
        ``x0``, ``scale``, ``x_min``, ``x_max``: the mean x, the largest
        ``|x - x0|`` (1 when 0), and the x of the farthest pair [m];
        ``samples`` (``DISTANCE_SAMPLES``, 2), evenly spaced points of the segment (the
        distance function); ``length``, the sum of ``LENGTH_CHORDS`` chords [m];
        ``residual``, the sum of the point distances to the samples, first
        term of Eq. (3) [m].
    """
    return _cubic_fit(points)[0]
