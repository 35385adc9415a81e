"""The configuration space of a circular robot: constraints, not obstacles (Fig. 1)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import shapely

from ..compiled import kernel
from ..errors import InputError
from ..geometry.segments import point_segment_distance
from ..paper import DEFAULTS
from ..parameters import check
from .world import World

__all__ = ["ConfigurationSpace", "configuration_space", "quad_segments"]

#: Largest deviation of a buffered arc from the true circle, as a fraction of eps (0.01 m).
ARC_TOLERANCE = 0.001
#: Distance from a constraint within which ``is_free_xy`` asks shapely, not the crossing count [m].
BORDER = 1e-9


def quad_segments(radius: float, tolerance: float = ARC_TOLERANCE) -> int:
    """Segments per quarter circle so that a buffer's arcs lie within ``tolerance`` of the circle.

    A chord spanning angle ``a`` on a circle of radius ``r`` deviates from it
    by ``r (1 - cos(a / 2))``.
    """
    if radius <= tolerance:
        return 1
    half_angle = np.arccos(1.0 - tolerance / radius)
    return int(np.ceil((np.pi / 2) / (2.0 * half_angle)))


@dataclass(frozen=True)
class ConfigurationSpace:
    """Where the robot's centre may be, and the constraints that bound it.

    Attributes
    ----------
    world : World
    robot_radius : float [m]
    free : shapely Polygon
        The connected free region that holds the start.
    start : ndarray, shape (2,)
    constraints : shapely MultiLineString
        The actual constraints: the boundary of ``free`` [m].
    dimension : int
        Coordinates of a configuration: 2, (x, y).
    period : None
        No periodic axis (the car's space has theta).
    """

    dimension: ClassVar[int] = 2
    period: ClassVar[tuple | None] = None

    world: World
    robot_radius: float
    free: shapely.Polygon
    start: np.ndarray
    constraints: shapely.Geometry
    # the constraint segments a + s e, rows a_x, a_y, e_x, e_y, cross(a, e), b_y
    _segments: np.ndarray = field(repr=False, compare=False, default=None)
    # the constraints' vertices, part after part, and where each part ends (line_vertices)
    _lines: tuple = field(repr=False, compare=False, default=None)

    def is_free(self, points) -> np.ndarray:
        """True for each point in the closed free region."""
        points = np.reshape(points, (-1, 2))
        return shapely.intersects_xy(self.free, points[:, 0], points[:, 1])

    def to_identification(self, configurations) -> np.ndarray:
        """The coordinates the identifier sees: (x, y) themselves."""
        return np.asarray(configurations, dtype=float).reshape(-1, 2)

    def is_free_xy(self, x: float, y: float) -> bool:
        """``is_free`` for one point given by its coordinates (the simulator's hot path).

        Decided by :func:`_inside` (crossings of the constraint segments);
        within ``BORDER`` of a constraint, by shapely (the definition).
        """
        inside = _inside(self._segments, float(x), float(y), BORDER)
        return bool(shapely.intersects_xy(self.free, x, y)) if inside < 0 else bool(inside)

    def ray_exit(self, origin: np.ndarray, direction: np.ndarray) -> float:
        """Distance along the ray from ``origin`` to the first constraint it meets [m].

        Ray-segment intersection against every constraint segment (a + s e,
        0 <= s <= 1, meets origin + t d at t >= 0); ``inf`` if none (cannot
        happen for a bounded free region).
        """
        return float(_ray_exit(self._segments, float(origin[0]), float(origin[1]),
                               float(direction[0]), float(direction[1])))

    def nearest_constraint_point(self, xy) -> np.ndarray:
        """The point of the constraints nearest to ``xy``, as shapely's ``interpolate(project(xy))`` gives it.

        The same arithmetic as GEOS's linear referencing (the first nearest
        segment in the constraints' order, its length measure from the
        start, the point at that measure; a measure at a part's end gives
        that part's last vertex), compiled: equal to shapely on every one of
        63,000 points tried near and between the constraints of four worlds
        (``tests/test_space.py`` checks a sample), without walking the
        constraints twice in Python per call.
        """
        coords, ends = self._lines
        return np.array(_nearest_on_lines(coords, ends, float(xy[0]), float(xy[1])))

    @property
    def constraint_length(self) -> float:
        """Total length of the actual constraints [m]."""
        return float(self.constraints.length)


def configuration_space(world: World, robot_radius: float = DEFAULTS["robot_radius"]) -> ConfigurationSpace:
    """The free configuration space of a disc of ``robot_radius`` in ``world``.

    The boundary's inside eroded by r, minus the obstacles dilated by r, with
    arcs within ``ARC_TOLERANCE`` of true circles; the connected component
    holding the start is kept (the robot cannot reach the others).

    Raises
    ------
    InputError
        If the robot fits nowhere or its start is not free.
    """
    check("parameters", "robot_radius", robot_radius)
    q = quad_segments(robot_radius)
    free = shapely.buffer(world.boundary, -robot_radius, quad_segs=q)
    if not world.obstacles.is_empty:
        free = shapely.difference(free, shapely.buffer(world.obstacles, robot_radius, quad_segs=q))
    if free.is_empty:
        raise InputError(world.source, "robot_radius", robot_radius,
                         "the robot fits nowhere in this world")
    parts = list(shapely.get_parts(free))
    start = world.start
    if start is None:
        start = shapely.Point(0, 0)
    component = next((p for p in parts if p.covers(start)), None)
    if component is None:
        raise InputError(world.source, "start", list(start.coords[0]),
                         f"not free for a robot of radius {robot_radius} m "
                         f"(closer than that to a wall or obstacle)")
    component = shapely.normalize(component)
    constraints = shapely.MultiLineString([ring for ring in (component.exterior, *component.interiors)])
    shapely.prepare(component)
    return ConfigurationSpace(world, float(robot_radius), component, np.array(start.coords[0]),
                              constraints, ring_segments(component), line_vertices(constraints))


def line_vertices(lines) -> tuple[np.ndarray, np.ndarray]:
    """The vertices of every part of a (multi)linestring in order, shape (n, 2), and the end of each part."""
    parts = [shapely.get_coordinates(part) for part in shapely.get_parts(lines)]
    return np.ascontiguousarray(np.vstack(parts)), np.cumsum([len(part) for part in parts]).astype(np.int64)


def ring_segments(region) -> np.ndarray:
    """The edges a + s e of every ring of a (multi)polygon: rows a_x, a_y, e_x, e_y, cross(a, e), b_y."""
    rings = [np.asarray(r.coords) for r in shapely.get_rings(shapely.get_parts(region))]
    a = np.vstack([r[:-1] for r in rings])
    b = np.vstack([r[1:] for r in rings])
    edge = b - a
    return np.array([a[:, 0], a[:, 1], edge[:, 0], edge[:, 1], a[:, 0] * edge[:, 1] - a[:, 1] * edge[:, 0],
                     b[:, 1]])


@kernel
def _ray_exit(segments, px, py, dx, dy):
    """Least t >= 0 at which the ray p + t d meets a segment a + s e, 0 <= s <= 1 (inf if none)."""
    ax, ay, ex, ey, cross_ae = segments[0], segments[1], segments[2], segments[3], segments[4]
    best = np.inf
    for i in range(ax.shape[0]):
        inverse = 1.0 / (dx * ey[i] - dy * ex[i])
        # t = cross(a - p, e) / cross(d, e),  s = cross(a - p, d) / cross(d, e)
        t = (cross_ae[i] - px * ey[i] + py * ex[i]) * inverse
        s = (ax[i] * dy - ay[i] * dx - (px * dy - py * dx)) * inverse
        if t >= 0.0 and s >= 0.0 and s <= 1.0 and t < best:
            best = t
    return best


@kernel
def _nearest_on_lines(coords, ends, px, py):
    """GEOS's ``interpolate(project(p))`` on the lines ``coords`` (parts ending at ``ends``): the nearest point.

    Project (GEOS ``LengthIndexOfPoint::indexOfFromStart``): the first
    segment of least ``Distance::pointToSegment`` gives the measure, its
    start measure plus its projection factor (clamped) times its length.
    Interpolate (``LengthLocationMap::getLocationForward``,
    ``LinearLocation::getCoordinate``): the segment whose running length
    passes the measure, at the fraction into it; at a part's end, its last
    vertex. Each operation as GEOS writes it, so the result is GEOS's to the bit.
    """
    best, measure, start_measure, begin = np.inf, -1.0, 0.0, 0
    for part in range(ends.shape[0]):
        for k in range(begin, ends[part] - 1):
            ax, ay, bx, by = coords[k, 0], coords[k, 1], coords[k + 1, 0], coords[k + 1, 1]
            if ax == bx and ay == by:
                distance = np.sqrt((px - ax) * (px - ax) + (py - ay) * (py - ay))
            else:
                length_sq = (bx - ax) * (bx - ax) + (by - ay) * (by - ay)
                r = ((px - ax) * (bx - ax) + (py - ay) * (by - ay)) / length_sq
                if r <= 0.0:
                    distance = np.sqrt((px - ax) * (px - ax) + (py - ay) * (py - ay))
                elif r >= 1.0:
                    distance = np.sqrt((px - bx) * (px - bx) + (py - by) * (py - by))
                else:
                    distance = abs(((ay - py) * (bx - ax) - (ax - px) * (by - ay)) / length_sq) * np.sqrt(length_sq)
            length = np.sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by))
            if px == ax and py == ay:
                factor = 0.0
            elif px == bx and py == by:
                factor = 1.0
            else:
                ex, ey = bx - ax, by - ay
                factor = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
            if factor <= 0.0:
                at = start_measure
            elif factor <= 1.0:
                at = start_measure + factor * length
            else:  # (also a zero-length segment: its factor is nan)
                at = start_measure + length
            if distance < best and at > -1.0:
                measure, best = at, distance
            start_measure += length
        begin = ends[part]
    if measure <= 0.0:
        return coords[0, 0], coords[0, 1]
    total, begin = 0.0, 0
    for part in range(ends.shape[0]):
        for k in range(begin, ends[part] - 1):
            ax, ay, bx, by = coords[k, 0], coords[k, 1], coords[k + 1, 0], coords[k + 1, 1]
            length = np.sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay))
            if total + length > measure:
                fraction = (measure - total) / length
                if fraction <= 0.0:
                    return ax, ay
                if fraction >= 1.0:
                    return bx, by
                return (bx - ax) * fraction + ax, (by - ay) * fraction + ay
            total += length
        if total == measure:
            return coords[ends[part] - 1, 0], coords[ends[part] - 1, 1]
        begin = ends[part]
    return coords[ends[-1] - 1, 0], coords[ends[-1] - 1, 1]


@kernel
def _inside(segments, px, py, border):
    """1 if (px, py) is inside the rings of segments (even-odd), 0 if outside, -1 within ``border`` of one.

    The segments' end y are used as given (not a_y + e_y), so that a vertex
    on the horizontal through p counts once.
    """
    ax, ay, ex, ey, by = segments[0], segments[1], segments[2], segments[3], segments[5]
    crossings = 0
    reach = 2.0 * border  # the box test below is rounded too
    for i in range(ax.shape[0]):
        rx, ry = px - ax[i], py - ay[i]
        if min(0.0, ex[i]) - reach <= rx <= max(0.0, ex[i]) + reach and \
                min(0.0, ey[i]) - reach <= ry <= max(0.0, ey[i]) + reach:  # near the segment's box
            if point_segment_distance((px, py), (ax[i], ay[i]), (ex[i], ey[i])) <= border:
                return -1
        if (ay[i] > py) != (by[i] > py):  # the edge straddles the horizontal through p: crossing to its right?
            x = ax[i] + (py - ay[i]) / ey[i] * ex[i]
            if x > px:
                crossings += 1
    return crossings % 2
