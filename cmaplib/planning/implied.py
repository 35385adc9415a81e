"""What a constraint implies beyond itself: the robot's disc at every contact lies in the obstacle.

A constrained point p is where the robot's outline touched an obstacle: the
contact is at ``p + r n``, on the robot's rim, with ``n`` the unit normal
toward the constrained side, so every configuration within r of the
contact puts the robot over it. The disc of radius r centred at
``p + r n`` is configuration-space obstacle, whatever the obstacle is. Along
a primitive these discs sweep a band of depth 2r behind it: the primitive
offset by r to its constrained side, grown by r. The band closes what a
gap in the map leaves open where the constraint is known on both sides of
it, as the ends of a thin wall's two sides (2 r + the wall's thickness
apart, its round caps unseen). Shrunk by eps, the primitive's tolerance,
so that it stays within the true obstacle (docs/decisions.md, "Planning on
the constraint map").

The constrained side is a line's ``normal``, an arc's ``inside`` flag (the
robot inside the circle: the obstacle outside), and the mean approach
direction of a single point saved with its points; a cubic's, a straight
arc's and a single point's saved without points are not known (no band).
"""

from __future__ import annotations

import numpy as np
import shapely

__all__ = ["implied_obstacle", "implied_obstacles", "BAND_QUAD_SEGMENTS"]

#: Segments per quarter circle of the bands' round ends.
BAND_QUAD_SEGMENTS = 4


def implied_obstacle(primitive, robot_radius: float, shrink: float, tolerance: float):
    """The band of discs behind one primitive (a shapely polygon), or None where its constrained side is unknown.

    ``robot_radius`` r [m]; the discs' radius is ``r - shrink``; curves are
    taken as polylines within ``tolerance``.
    """
    radius = robot_radius - shrink
    if radius <= 0:
        return None
    if primitive.kind == "line" and primitive.length > 0:
        offset = np.array([primitive.start, primitive.end]) + robot_radius * primitive.normal
        return shapely.buffer(shapely.linestrings(offset), radius, quad_segs=BAND_QUAD_SEGMENTS)
    if primitive.kind == "arc" and primitive.length > 0 and not primitive.is_straight:
        vertices = primitive.polyline(tolerance)
        outward = (vertices - primitive.center) / np.hypot(*(vertices - primitive.center).T)[:, None]
        offset = vertices + (1.0 if primitive.inside else -1.0) * robot_radius * outward
        return shapely.buffer(shapely.linestrings(offset), radius, quad_segs=BAND_QUAD_SEGMENTS)
    if primitive.length == 0 and len(primitive.directions):
        direction = np.sum(primitive.directions, axis=0)
        norm = np.hypot(*direction)
        if norm > 0:
            centre = primitive.points[0] + robot_radius * direction / norm
            return shapely.buffer(shapely.points(centre), radius, quad_segs=BAND_QUAD_SEGMENTS)
    return None


def implied_obstacles(primitives, robot_radius: float, shrink: float, tolerance: float):
    """The union of every primitive's band (:func:`implied_obstacle`); an empty polygon when none is known."""
    bands = [b for b in (implied_obstacle(p, robot_radius, shrink, tolerance) for p in primitives) if b is not None]
    return shapely.union_all(bands) if bands else shapely.Polygon()
