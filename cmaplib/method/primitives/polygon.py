"""Planar polygon primitive for three degrees of freedom (Section 5.1)."""

from __future__ import annotations

import numpy as np
import shapely

from ...geometry.segments import segment_distance
from .base import FittedPrimitive, query_points
from .polygon_kernels import (
    POLYGON,
    POLYGON_BOUNDED,
    fit_polygon,
    plane_distances,
    polygon_distances,
    polygon_parameter,
)

__all__ = ["PlanarPolygon", "BoundedPlanarPolygon"]


class PlanarPolygon(FittedPrimitive):
    """A plane through the points, clipped to the convex polygon around their projections (5.1).

    Points are (x, y, theta / 2), the paper's scaling of the angle. The plane
    is the total-least-squares plane (its normal the direction of least
    scatter); its normal points to the constrained side (the robot's motion
    at contact). Distance is the perpendicular distance to the plane, as
    Eq. (18) says; ``BoundedPlanarPolygon`` measures the distance to the
    polygon instead. ``length`` is length_p of Eq. (18): the greatest distance
    between two of the constrained points.

    Fewer than three non-collinear points span no plane: the primitive is
    then the segment between the farthest pair (a point for one point), and
    its distance the distance to that segment.

    Attributes
    ----------
    centroid, normal, axes : ndarray
        A point of the plane, its unit normal, and two in-plane unit axes (2, 3).
    vertices : ndarray, shape (k, 3)
        The convex polygon, counter-clockwise in the plane's axes.
    is_planar : bool
    """

    kind = "polygon"
    paper_nbytes = 0  # the paper gives no size for polygons
    dimension = 3
    code = POLYGON

    __slots__ = ("centroid", "normal", "axes", "vertices", "is_planar", "_corners", "_ends", "_length")

    #: Whether the distance (and so the residual) is to the polygon rather than its plane.
    _bounded = False

    def _fit(self) -> float:
        centroid, normal, axes, planar, corners, i, j, length, _, residual = fit_polygon(
            self.points, self.directions, self._bounded)
        ends = self.points[[i, j]]
        vertices = centroid + corners @ axes if planar else ends.copy()
        self._set(centroid=centroid, normal=normal, axes=axes, vertices=vertices, is_planar=bool(planar),
                  _corners=corners, _ends=ends, _length=float(length))
        return residual  # (the distances summed in row order, as the compiled scoring sums them)

    @property
    def hull2d(self) -> shapely.Polygon | None:
        """The polygon in the plane's axes (counter-clockwise), None when not planar."""
        return shapely.Polygon(self._corners) if self.is_planar else None

    def distance(self, points) -> np.ndarray:
        """Eq. (18): perpendicular distance from each point to the plane [scaled units]."""
        return self.plane_distance(points)

    def plane_distance(self, points) -> np.ndarray:
        """Eq. (18)'s distance to the plane (to the segment when not planar), at most the polygon distance."""
        if not self.is_planar:
            return segment_distance(query_points(points, 3), *self._ends)
        return plane_distances(query_points(points, 3), self.centroid, self.normal)

    def polygon_distance(self, points) -> np.ndarray:
        """Distance from each point to the polygon itself (the plane distance inside it)."""
        if not self.is_planar:
            return segment_distance(query_points(points, 3), *self._ends)
        return polygon_distances(query_points(points, 3), self.centroid, self.normal, self.axes, self._corners)

    def parameter(self, points) -> np.ndarray:
        """Position along the polygon's principal in-plane axis (orders points for a split)."""
        return polygon_parameter(query_points(points, 3), self.centroid, self.axes, self.is_planar, *self._ends)

    @property
    def length(self) -> float:
        """length_p of Eq. (18): the greatest distance between two assigned points."""
        return self._length

    @property
    def bounds(self):
        """Bounding box (min x, y, z, max x, y, z); unbounded for Eq. (18)'s unbounded plane."""
        if self.is_planar and type(self).distance is PlanarPolygon.distance:
            return (-np.inf,) * 3 + (np.inf,) * 3
        return tuple(self.vertices.min(axis=0)) + tuple(self.vertices.max(axis=0))

    @property
    def lower_plane(self) -> np.ndarray | None:
        """(normal, offset) of the plane: every distance of this polygon is at least the plane's (None: no plane)."""
        return np.concatenate([self.normal, [self.normal @ self.centroid]]) if self.is_planar else None

    @property
    def params(self) -> np.ndarray:
        """Map representation: normal, offset and the polygon's vertices (float64)."""
        return np.concatenate([self.normal, [self.normal @ self.centroid], self.vertices.ravel()])

    def _make_geometry(self) -> shapely.Geometry:
        """The polygon projected on the x-y plane (Fig. 11)."""
        xy = self.vertices[:, :2]
        if self.is_planar:
            shape = shapely.Polygon(xy)
            return shape if shape.is_valid and shape.area > 0 else shapely.convex_hull(shapely.multipoints(xy))
        return shapely.Point(xy[0]) if self._length == 0 else shapely.LineString(xy)


class BoundedPlanarPolygon(PlanarPolygon):
    """A planar polygon whose distance is to the polygon, not to its plane (an option beyond Eq. 18)."""

    kind = "polygon_bounded"
    code = POLYGON_BOUNDED
    __slots__ = ()
    _bounded = True

    def distance(self, points) -> np.ndarray:
        """Distance from each point to the polygon [scaled units]."""
        return self.polygon_distance(points)

