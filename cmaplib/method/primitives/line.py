"""Line segment primitive (Section 4.1.1)."""

from __future__ import annotations

import numpy as np
import shapely

from . import kernels
from .base import FittedPrimitive, query_points, segment_distance

__all__ = ["LineSegment"]


class LineSegment(FittedPrimitive):
    """A line fitted through the points, clipped to their extreme projections.

    The line is the total-least-squares fit (it minimises the sum of squared
    perpendicular distances, the natural reading of "fitting a line through
    the points"); its end-points are the two projections farthest apart
    (4.1.1). The normal points to the constrained side: the side the robot was
    moving towards when it became constrained (4.2.1).

    One point, or coincident points, give a zero-length segment whose
    direction is perpendicular to the robot's motion (or +x when unknown).

    Attributes
    ----------
    start, end : ndarray, shape (2,)
        End-points [m].
    direction : ndarray, shape (2,)
        Unit vector from ``start`` to ``end``.
    normal : ndarray, shape (2,)
        Unit normal pointing to the constrained side.
    """

    kind = "line"
    code = kernels.LINE
    paper_nbytes = 48

    __slots__ = ("start", "end", "direction", "normal", "_centroid", "_length")

    def _fit(self) -> float:
        line = kernels.line_fit(self.points, self.directions)
        centroid, direction, normal, start, end = line.frame
        self._set(_centroid=centroid, direction=direction, normal=normal, start=start, end=end,
                  _length=float(line.length))
        return line.residual

    def distance(self, points) -> np.ndarray:
        """Euclidean distance from each point to the segment [m]."""
        return segment_distance(query_points(points), self.start, self.end)

    def parameter(self, points) -> np.ndarray:
        """Position of each point's projection along the segment from ``start`` [m]."""
        return kernels.line_parameter(query_points(points), self.start, self.direction)

    @property
    def length(self) -> float:
        """Segment length [m]."""
        return self._length

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(min x, min y, max x, max y) [m]."""
        (x0, y0), (x1, y1) = self.start.tolist(), self.end.tolist()
        return min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)

    @property
    def params(self) -> np.ndarray:
        """Map representation: end-points and normal, 6 float64 (48 bytes)."""
        return np.concatenate([self.start, self.end, self.normal])

    def polyline(self, tolerance: float = 0.0) -> np.ndarray:
        """Vertices (2, 2) of the segment, ``start`` then ``end``, exact whatever the tolerance [m]."""
        return np.array([self.start, self.end])

    def _make_geometry(self) -> shapely.Geometry:
        """The segment as a shapely LineString (a Point when zero-length)."""
        if self.length == 0.0:
            return shapely.Point(self.start)
        return shapely.linestrings(np.array([self.start, self.end]))

