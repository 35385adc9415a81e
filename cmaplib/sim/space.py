"""The configuration space of a circular robot: constraints, not obstacles (Fig. 1)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from ..errors import InputError
from .world import World

__all__ = ["ConfigurationSpace", "configuration_space", "quad_segments"]

#: Largest deviation of a buffered arc from the true circle, as a fraction of eps (0.01 m).
ARC_TOLERANCE = 0.001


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
    """

    world: World
    robot_radius: float
    free: shapely.Polygon
    start: np.ndarray
    constraints: shapely.Geometry
    _segments: tuple = field(repr=False, default=())

    def is_free(self, points) -> np.ndarray:
        """True for each point in the closed free region."""
        points = np.reshape(points, (-1, 2))
        return shapely.intersects_xy(self.free, points[:, 0], points[:, 1])

    def is_free_xy(self, x: float, y: float) -> bool:
        """``is_free`` for one point given by its coordinates (the simulator's hot path)."""
        return bool(shapely.intersects_xy(self.free, x, y))

    def ray_exit(self, origin: np.ndarray, direction: np.ndarray) -> float:
        """Distance along the ray from ``origin`` to the first constraint it meets [m].

        Vectorised ray-segment intersection against every constraint segment
        (a + s e, 0 <= s <= 1, meets origin + t d at t >= 0); ``inf`` if none
        (cannot happen for a bounded free region).
        """
        ax, ay, ex, ey, cross_ae = self._segments
        px, py = float(origin[0]), float(origin[1])
        dx, dy = float(direction[0]), float(direction[1])
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse = 1.0 / (dx * ey - dy * ex)
            # t = cross(a - p, e) / cross(d, e),  s = cross(a - p, d) / cross(d, e)
            t = (cross_ae - px * ey + py * ex) * inverse
            s = (ax * dy - ay * dx - (px * dy - py * dx)) * inverse
        hit = (t >= 0.0) & (s >= 0.0) & (s <= 1.0)
        return float(np.min(t, where=hit, initial=np.inf))

    @property
    def constraint_length(self) -> float:
        """Total length of the actual constraints [m]."""
        return float(self.constraints.length)


def configuration_space(world: World, robot_radius: float = 0.5) -> ConfigurationSpace:
    """The free configuration space of a disc of ``robot_radius`` in ``world``.

    The boundary's inside eroded by r, minus the obstacles dilated by r, with
    arcs within ``ARC_TOLERANCE`` of true circles; the connected component
    holding the start is kept (the robot cannot reach the others).

    Raises
    ------
    InputError
        If the robot fits nowhere or its start is not free.
    """
    if not (isinstance(robot_radius, (int, float)) and np.isfinite(robot_radius) and robot_radius > 0):
        raise InputError("parameters", "robot_radius", robot_radius, "must be a finite number > 0")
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
    rings = [np.asarray(r.coords) for r in (component.exterior, *component.interiors)]
    a = np.vstack([r[:-1] for r in rings])
    b = np.vstack([r[1:] for r in rings])
    shapely.prepare(component)
    edge = b - a
    segments = (a[:, 0].copy(), a[:, 1].copy(), edge[:, 0].copy(), edge[:, 1].copy(),
                a[:, 0] * edge[:, 1] - a[:, 1] * edge[:, 0])
    return ConfigurationSpace(world, float(robot_radius), component, np.array(start.coords[0]),
                              constraints, segments)
