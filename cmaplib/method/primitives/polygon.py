"""Planar polygon primitive for three degrees of freedom (Section 5.1)."""

from __future__ import annotations

import numpy as np
import shapely
from scipy.spatial.distance import pdist

from .base import FittedPrimitive, query_points, segment_distance

__all__ = ["PlanarPolygon", "BoundedPlanarPolygon"]

#: Relative singular value below which points are taken as collinear (no plane through them).
COLLINEAR_TOLERANCE = 1e-9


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

    __slots__ = ("centroid", "normal", "axes", "vertices", "is_planar", "_hull2d", "_ends", "_length")

    def _fit(self) -> float:
        points = self.points
        centroid = points.mean(axis=0)
        rel = points - centroid
        if len(points) > 1:
            _, singular, vt = np.linalg.svd(rel, full_matrices=False)
            distances = pdist(points)
            flat = int(np.argmax(distances))
            length = float(distances[flat])
        else:
            singular, vt, length, flat = np.zeros(1), np.eye(3), 0.0, 0
        planar = len(points) >= 3 and singular[1] > COLLINEAR_TOLERANCE * max(singular[0], 1e-300)
        normal = vt[2] if planar else np.array([0.0, 0.0, 1.0])
        if normal @ self.directions.sum(axis=0) < 0.0:
            normal = -normal
        axes = vt[:2] if planar else np.eye(3)[:2]
        i, j = _pair_from_flat(flat, len(points))
        ends = points[[i, j]]
        if planar:
            hull = shapely.convex_hull(shapely.multipoints(rel @ axes.T))
            if hull.geom_type != "Polygon":  # numerically flat: fall back to the segment
                planar = False
        if planar:
            hull = shapely.orient_polygons(hull)
            corners = np.asarray(hull.exterior.coords)[:-1]
            vertices = centroid + corners @ axes
        else:
            hull, vertices = None, ends.copy()
        self._set(centroid=centroid, normal=normal, axes=axes, vertices=vertices, is_planar=planar,
                  _hull2d=hull, _ends=ends, _length=length)
        return float(np.sum(self.distance(points)))

    def _to_plane(self, points):
        rel = np.reshape(points, (-1, 3)).astype(float) - self.centroid
        return rel @ self.normal, rel @ self.axes.T

    def distance(self, points) -> np.ndarray:
        """Eq. (18): perpendicular distance from each point to the plane [scaled units]."""
        return self.plane_distance(points)

    def plane_distance(self, points) -> np.ndarray:
        """Eq. (18)'s distance to the plane (to the segment when not planar), at most the polygon distance."""
        if not self.is_planar:
            return segment_distance(query_points(points, 3), *self._ends)
        height, _ = self._to_plane(points)
        return np.abs(height)

    def polygon_distance(self, points) -> np.ndarray:
        """Distance from each point to the polygon itself (the plane distance inside it)."""
        if not self.is_planar:
            return segment_distance(query_points(points, 3), *self._ends)
        height, flat = self._to_plane(points)
        in_plane = shapely.distance(self._hull2d, shapely.points(flat))
        return np.hypot(height, in_plane)

    def parameter(self, points) -> np.ndarray:
        """Position along the polygon's principal in-plane axis (orders points for a split)."""
        rel = np.reshape(points, (-1, 3)).astype(float) - self.centroid
        axis = self.axes[0] if self.is_planar else _unit(self._ends[1] - self._ends[0])
        return rel @ axis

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
    __slots__ = ()

    def distance(self, points) -> np.ndarray:
        """Distance from each point to the polygon [scaled units]."""
        return self.polygon_distance(points)


def _pair_from_flat(flat: int, n: int) -> tuple[int, int]:
    """(i, j) of the condensed-distance index ``flat`` of ``pdist`` over n points."""
    if n < 2:
        return 0, 0
    i = int(n - 2 - np.floor(np.sqrt(-8 * flat + 4 * n * (n - 1) - 7) / 2.0 - 0.5))
    j = int(flat + i + 1 - n * (n - 1) // 2 + (n - i) * ((n - i) - 1) // 2)
    return i, j


def _unit(vector):
    norm = np.linalg.norm(vector)
    return vector / norm if norm else np.array([1.0, 0.0, 0.0])
