"""Cubic segment primitive (Section 4.1.3)."""

from __future__ import annotations

import numpy as np
import shapely

from . import cubic_kernels, kernels
from .base import FittedPrimitive, query_points
from .cubic_kernels import DISTANCE_SAMPLES, LENGTH_CHORDS, cubic_normal_equations

__all__ = ["CubicSegment", "cubic_normal_equations", "DISTANCE_SAMPLES", "LENGTH_CHORDS"]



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
    code = kernels.CUBIC
    paper_nbytes = 72

    __slots__ = ("coefficients_u", "x0", "scale", "x_min", "x_max", "_samples", "_length")

    def _fit(self) -> float:
        # every argument given: numba's dispatcher takes a call with an omitted default by its slow path (~90 us)
        cubic = cubic_kernels.cubic_fit(self.points)
        self._set(coefficients_u=cubic.coefficients_u, x0=float(cubic.x0), scale=float(cubic.scale),
                  x_min=float(cubic.x_min), x_max=float(cubic.x_max), _samples=cubic.samples,
                  _length=float(cubic.length))
        return cubic.residual

    @property
    def coefficients(self) -> np.ndarray:
        """(a, b, c, d) of Eq. (15) in world x (may be ill-conditioned far from 0)."""
        a, b, c, d = self.coefficients_u
        poly_u = np.polynomial.Polynomial([d, c, b, a])
        poly_x = poly_u(np.polynomial.Polynomial([-self.x0 / self.scale, 1.0 / self.scale]))
        return np.pad(poly_x.coef, (0, 4 - len(poly_x.coef)))[::-1]

    def evaluate(self, x) -> np.ndarray:
        """f(x) of Eq. (15) [m]."""
        return cubic_kernels.cubic_evaluate(self.coefficients_u, self.x0, self.scale, np.asarray(x, dtype=float))

    def evaluate_xy(self, x) -> np.ndarray:
        """Points (x, f(x)) on the cubic, shape (len(x), 2) [m]."""
        x = np.asarray(x, dtype=float)
        return np.column_stack([x, self.evaluate(x)])

    def distance(self, points) -> np.ndarray:
        """Minimum distance from each point to the ``DISTANCE_SAMPLES`` samples [m]."""
        return cubic_kernels.cubic_distance(query_points(points), self._samples)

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

    def polyline(self, tolerance: float = 1e-4) -> np.ndarray:
        """Vertices (k, 2) of a polyline within ``tolerance`` of the cubic, from ``x_min`` to ``x_max`` [m].

        A chord of width h strays from the curve by at most ``h^2 / 8 max |f''|``
        (vertically, hence also in distance); ``f''`` is linear in x, largest at
        an extent. At most 4096 chords.
        """
        if self.x_max == self.x_min:
            return self.evaluate_xy([self.x_min, self.x_max])
        a, b, _, _ = self.coefficients_u
        curvature = max(abs(6.0 * a * (x - self.x0) / self.scale + 2.0 * b)
                        for x in (self.x_min, self.x_max)) / self.scale ** 2
        width = self.x_max - self.x_min
        count = 1 if curvature == 0.0 else int(min(np.ceil(width / np.sqrt(8.0 * tolerance / curvature)), 4096))
        return self.evaluate_xy(np.linspace(self.x_min, self.x_max, max(count, 1) + 1))

    def _make_geometry(self) -> shapely.Geometry:
        """The distance samples as a LineString (a Point when zero-width)."""
        if self.x_max == self.x_min:
            return shapely.Point(self._samples[0])
        return shapely.linestrings(self._samples)
