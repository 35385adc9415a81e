"""Arc segment primitive (Section 4.1.2)."""

from __future__ import annotations

import numpy as np
import shapely

from .base import FittedPrimitive, farthest_pair, segment_distance

__all__ = ["ArcSegment"]

TWO_PI = 2.0 * np.pi
#: Relative sagitta below which three points are taken as collinear.
COLLINEAR_TOLERANCE = 1e-9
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
    paper_nbytes = 56

    __slots__ = ("center", "radius", "start_angle", "sweep", "inside", "is_straight",
                 "_chord", "_ends")

    def _fit(self) -> None:
        points = self.points
        i, j = farthest_pair(points)
        p, q = points[i], points[j]
        chord = q - p
        chord_length = float(np.hypot(*chord))
        self._set(_chord=(p, q))
        if chord_length == 0.0:
            self._set_straight(p, q)
            return
        normal = np.array([-chord[1], chord[0]]) / chord_length
        offsets = (points - p) @ normal
        k = int(np.argmax(np.abs(offsets)))
        if abs(offsets[k]) <= COLLINEAR_TOLERANCE * chord_length:
            self._set_straight(p, q)
            return
        center = _circumcenter(p, q, points[k])
        rel = points - center
        radius = float(np.mean(np.hypot(*(np.array([p, q, points[k]]) - center).T)))
        angles = np.sort(np.mod(np.arctan2(rel[:, 1], rel[:, 0]), TWO_PI))
        gaps = np.diff(np.concatenate([angles, angles[:1] + TWO_PI]))
        widest = int(np.argmax(gaps))
        start_angle = angles[(widest + 1) % len(angles)]
        sweep = TWO_PI - gaps[widest]
        radial = rel / np.hypot(rel[:, 0], rel[:, 1])[:, None]
        # moving outwards into the constraint means the robot is inside the circle
        inside = bool(np.sum(self.directions * radial) >= 0.0)
        end_angle = start_angle + sweep
        ends = center + radius * np.array(
            [[np.cos(start_angle), np.sin(start_angle)], [np.cos(end_angle), np.sin(end_angle)]]
        )
        self._set(center=center, radius=radius, start_angle=float(start_angle),
                  sweep=float(sweep), inside=inside, is_straight=False, _ends=ends)

    def _set_straight(self, p: np.ndarray, q: np.ndarray) -> None:
        mid = 0.5 * (p + q)
        radius = np.inf if np.any(p != q) else 0.0
        self._set(center=mid, radius=radius, start_angle=0.0, sweep=0.0, inside=False,
                  is_straight=True, _ends=np.array([p, q]))

    def distance(self, points) -> np.ndarray:
        """Distance from each point to the arc [m] (radial within the extents)."""
        points = np.reshape(points, (-1, 2)).astype(float)
        if self.is_straight:
            return segment_distance(points, self._ends[0], self._ends[1])
        rel = points - self.center
        radial = np.abs(np.hypot(rel[:, 0], rel[:, 1]) - self.radius)
        within = self._angle_from_start(rel) <= self.sweep
        if within.all():
            return radial
        to_ends = np.minimum(
            np.hypot(*(points - self._ends[0]).T), np.hypot(*(points - self._ends[1]).T)
        )
        return np.where(within, radial, to_ends)

    def _angle_from_start(self, rel: np.ndarray) -> np.ndarray:
        return np.mod(np.arctan2(rel[:, 1], rel[:, 0]) - self.start_angle, TWO_PI)

    def parameter(self, points) -> np.ndarray:
        """Arc length from the start of the arc to each point's angle [m]."""
        points = np.reshape(points, (-1, 2)).astype(float)
        if self.is_straight:
            chord = self._ends[1] - self._ends[0]
            norm = np.hypot(*chord)
            return (points - self._ends[0]) @ (chord / norm) if norm else np.zeros(len(points))
        return self.radius * self._angle_from_start(points - self.center)

    @property
    def length(self) -> float:
        """Arc length ``R * sweep`` (chord length when straight) [m]."""
        if self.is_straight:
            return float(np.hypot(*(self._ends[1] - self._ends[0])))
        return float(self.radius * self.sweep)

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

    def _make_geometry(self) -> shapely.Geometry:
        """A polyline within ``GEOMETRY_TOLERANCE`` of the arc (a Point when zero-length)."""
        if self.length == 0.0:
            return shapely.Point(self._ends[0])
        if self.is_straight:
            return shapely.LineString(self._ends)
        step = 2.0 * np.arccos(max(1.0 - GEOMETRY_TOLERANCE / self.radius, -1.0))
        count = int(min(max(np.ceil(self.sweep / max(step, 1e-12)), 2), 4096)) + 1
        angles = self.start_angle + np.linspace(0.0, self.sweep, count)
        return shapely.LineString(self.center + self.radius * np.c_[np.cos(angles), np.sin(angles)])


def _circumcenter(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Centre of the circle through three non-collinear points."""
    b, c = b - a, c - a
    d = 2.0 * (b[0] * c[1] - b[1] * c[0])
    bb, cc = b @ b, c @ c
    return a + np.array([(c[1] * bb - b[1] * cc) / d, (b[0] * cc - c[0] * bb) / d])
