"""Cubic segment primitive (Section 4.1.3)."""

from __future__ import annotations

import numpy as np
import shapely

from .base import FittedPrimitive, farthest_pair

__all__ = ["CubicSegment", "cubic_normal_equations"]

#: Samples on the cubic used by the distance function (4.1.3).
DISTANCE_SAMPLES = 100
#: Chords used by the length function (4.1.3).
LENGTH_CHORDS = 20


def cubic_normal_equations(x: np.ndarray, y: np.ndarray, degree: int = 3):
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
    powers = np.arange(degree, -1, -1)
    rows = np.arange(degree + 1)
    vander = x[:, None] ** np.arange(2 * degree + 1)  # x^0 .. x^(2 degree)
    moments = vander.sum(axis=0)
    matrix = moments[rows[:, None] + powers[None, :]]
    rhs = y @ vander[:, : degree + 1]
    return matrix, rhs


class CubicSegment(FittedPrimitive):
    """A piece of ``y = a x^3 + b x^2 + c x + d`` (Eq. 15) between two x extents.

    The coefficients solve Eq. (16). We solve it in the centred, scaled
    variable ``u = (x - x0) / s`` (``x0`` the mean x, ``s`` the largest
    ``|x - x0|``): the same least-squares cubic in exact arithmetic, but
    without the ill-conditioning of raw sums of ``x^6`` at x ~ 30 m.
    The extents are the x values of the two points farthest apart (4.1.3).
    Distance is the minimum distance to ``DISTANCE_SAMPLES`` points on the
    segment, length the sum of ``LENGTH_CHORDS`` chords, as the paper does.

    A cubic in world x cannot model a vertical wall: when all x are equal the
    fit is the constant ``y = mean(y)`` over a zero-width extent, i.e. a
    point, whose error is large; the identifier then prefers a line. With
    fewer than four distinct x values the degree drops to (distinct - 1).

    Attributes
    ----------
    coefficients_u : ndarray, shape (4,)
        (a, b, c, d) in the variable ``u`` [m].
    x0, scale : float
        Centring and scaling of x [m].
    x_min, x_max : float
        Extents of the segment in x [m].
    """

    kind = "cubic"
    paper_nbytes = 72

    __slots__ = ("coefficients_u", "x0", "scale", "x_min", "x_max", "_samples", "_length")

    def _fit(self) -> None:
        x, y = self.points[:, 0], self.points[:, 1]
        x0 = float(x.mean())
        scale = float(np.max(np.abs(x - x0)))
        scale = scale if scale > 0.0 else 1.0
        u = (x - x0) / scale
        degree = min(3, len(np.unique(u)) - 1)
        if degree == 0:
            coefficients = np.array([0.0, 0.0, 0.0, float(y.mean())])
        else:
            matrix, rhs = cubic_normal_equations(u, y, degree)
            try:
                solution = np.linalg.solve(matrix, rhs)
            except np.linalg.LinAlgError:  # distinct x closer than rounding: least squares
                solution = np.linalg.lstsq(matrix, rhs, rcond=None)[0]
            coefficients = np.concatenate([np.zeros(3 - degree), solution])
        i, j = farthest_pair(self.points)
        x_min, x_max = sorted((float(x[i]), float(x[j])))
        self._set(coefficients_u=coefficients, x0=x0, scale=scale, x_min=x_min, x_max=x_max)
        samples = self.evaluate_xy(np.linspace(x_min, x_max, DISTANCE_SAMPLES))
        chords = self.evaluate_xy(np.linspace(x_min, x_max, LENGTH_CHORDS + 1))
        length = float(np.sum(np.hypot(*np.diff(chords, axis=0).T)))
        self._set(_samples=samples, _length=length)

    @property
    def coefficients(self) -> np.ndarray:
        """(a, b, c, d) of Eq. (15) in world x (may be ill-conditioned far from 0)."""
        a, b, c, d = self.coefficients_u
        poly_u = np.polynomial.Polynomial([d, c, b, a])
        poly_x = poly_u(np.polynomial.Polynomial([-self.x0 / self.scale, 1.0 / self.scale]))
        return np.pad(poly_x.coef, (0, 4 - len(poly_x.coef)))[::-1]

    def evaluate(self, x) -> np.ndarray:
        """f(x) of Eq. (15) [m]."""
        u = (np.asarray(x, dtype=float) - self.x0) / self.scale
        a, b, c, d = self.coefficients_u
        return ((a * u + b) * u + c) * u + d

    def evaluate_xy(self, x) -> np.ndarray:
        """Points (x, f(x)) on the cubic, shape (len(x), 2) [m]."""
        x = np.asarray(x, dtype=float)
        return np.column_stack([x, self.evaluate(x)])

    def distance(self, points) -> np.ndarray:
        """Minimum distance from each point to the ``DISTANCE_SAMPLES`` samples [m]."""
        points = np.reshape(points, (-1, 2)).astype(float)
        dx = points[:, 0, None] - self._samples[None, :, 0]
        dy = points[:, 1, None] - self._samples[None, :, 1]
        return np.sqrt(np.min(dx * dx + dy * dy, axis=1))

    def parameter(self, points) -> np.ndarray:
        """The x coordinate of each point, the cubic's natural parameter [m]."""
        return np.reshape(points, (-1, 2))[:, 0].astype(float)

    @property
    def length(self) -> float:
        """Length by ``LENGTH_CHORDS`` straight chords [m]."""
        return self._length

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(min x, min y, max x, max y) of the distance samples [m]."""
        lo, hi = self._samples.min(axis=0), self._samples.max(axis=0)
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])

    @property
    def params(self) -> np.ndarray:
        """Map representation: a, b, c, d (in u), x0, scale, x_min, x_max (8 float64)."""
        return np.array([*self.coefficients_u, self.x0, self.scale, self.x_min, self.x_max])

    def _make_geometry(self) -> shapely.Geometry:
        """The distance samples as a LineString (a Point when zero-width)."""
        if self.x_max == self.x_min:
            return shapely.Point(self._samples[0])
        return shapely.LineString(self._samples)
