"""Arc segment primitive (Section 4.1.2)."""

from __future__ import annotations

import numpy as np
import shapely

from . import kernels
from .base import FittedPrimitive, query_points
from .kernels import COLLINEAR_TOLERANCE, TWO_PI  # noqa: F401 (the tolerance is named in the docstring)

__all__ = ["ArcSegment"]

#: Largest deviation of the polyline in ``geometry`` from the true arc [m].
GEOMETRY_TOLERANCE = 1e-4


class ArcSegment(FittedPrimitive):
    """A piece of the circle through three characteristic points (4.1.2).

    The paper's construction: the two points farthest apart, then the point
    farthest from the line through them, then the circle through these three.
    The extents come from sorting the points by angle about the centre and
    taking the largest angular gap between neighbours as the missing section.

    Distance is the radial distance ``| |x - c| - R |`` for points whose angle
    lies within the extents and the distance to the nearer end-point beyond
    them: the Euclidean distance to the arc, which the radial distance is
    within the extents.

    Degenerate inputs: one point (or coincident points) is a zero-length arc
    at that point; when no third point lies off the chord by more than
    ``COLLINEAR_TOLERANCE`` times the chord length there is no circle, and the
    arc is the straight chord between the farthest pair (``is_straight``).

    Attributes
    ----------
    center : ndarray, shape (2,)
        Centre [m] (the chord's mid-point when straight).
    radius : float
        Radius [m] (``inf`` when straight, 0 for a point).
    start_angle, sweep : float
        The arc runs counter-clockwise from ``start_angle`` through ``sweep`` [rad].
    inside : bool
        True when the robot is constrained on the inside of the circle.
    """

    kind = "arc"
    code = kernels.ARC
    paper_nbytes = 56

    __slots__ = ("center", "radius", "start_angle", "sweep", "inside", "is_straight",
                 "_ends", "_length")

    def _fit(self) -> float:
        arc = kernels.arc_fit(self.points, self.directions)
        self._set(center=arc.center, radius=float(arc.radius), start_angle=float(arc.start_angle),
                  sweep=float(arc.sweep), inside=bool(arc.inside), is_straight=bool(arc.straight), _ends=arc.ends,
                  _length=float(arc.length))
        return arc.residual

    def distance(self, points) -> np.ndarray:
        """Distance from each point to the arc [m] (radial within the extents)."""
        return kernels.arc_distance(query_points(points), self.center, self.radius, self.start_angle,
                                    self.sweep, self.is_straight, self._ends)

    def parameter(self, points) -> np.ndarray:
        """Arc length from the start of the arc to each point's angle [m]."""
        return kernels.arc_parameter(query_points(points), self.center, self.radius, self.start_angle,
                                     self.is_straight, self._ends)

    @property
    def length(self) -> float:
        """Arc length ``R * sweep`` (chord length when straight) [m]."""
        return self._length

    @property
    def end_points(self) -> np.ndarray:
        """The arc's two end-points, shape (2, 2) [m]."""
        return self._ends.copy()

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(min x, min y, max x, max y) of the arc itself [m]."""
        corners = [self._ends[0], self._ends[1]]
        if not self.is_straight:
            for quarter in range(4):  # the circle's extreme points that the arc passes
                angle = quarter * np.pi / 2
                if np.mod(angle - self.start_angle, TWO_PI) <= self.sweep:
                    corners.append(self.center + self.radius * np.array([np.cos(angle), np.sin(angle)]))
        corners = np.array(corners)
        lo, hi = corners.min(axis=0), corners.max(axis=0)
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])

    @property
    def params(self) -> np.ndarray:
        """Map representation: centre, radius, start angle, sweep, inside flag (6 float64)."""
        return np.array([*self.center, self.radius, self.start_angle, self.sweep, float(self.inside)])

    def polyline(self, tolerance: float = GEOMETRY_TOLERANCE) -> np.ndarray:
        """Vertices (k, 2) of a polyline within ``tolerance`` of the arc, from its start to its end [m].

        Chords of the angle ``2 arccos(1 - tolerance / R)`` stray at most
        ``tolerance`` from the circle (at most 4096 of them); the straight
        arc is its chord, a zero-length arc its point twice.
        """
        if self.is_straight or self.length == 0.0:
            return self._ends.copy()
        step = 2.0 * np.arccos(max(1.0 - tolerance / self.radius, -1.0))
        count = int(min(max(np.ceil(self.sweep / max(step, 1e-12)), 2), 4096)) + 1
        angles = self.start_angle + np.linspace(0.0, self.sweep, count)
        return self.center + self.radius * np.c_[np.cos(angles), np.sin(angles)]

    def _make_geometry(self) -> shapely.Geometry:
        """A polyline within ``GEOMETRY_TOLERANCE`` of the arc (a Point when zero-length)."""
        if self.length == 0.0:
            return shapely.Point(self._ends[0])
        return shapely.linestrings(self.polyline())

