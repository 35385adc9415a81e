"""The exact configuration space of the rectangular robot, slice by slice in theta (beyond Section 5).

For a fixed orientation theta the rectangle only translates, so its
configuration obstacle is the Minkowski sum of the non-free region with the
reflected rectangle. The non-free region is cut into convex pieces
(constrained Delaunay triangles) and each piece's sum is the convex hull of
the pairwise vertex sums; their union is the obstacle, and the free slice is
what remains of the boundary. The paper could not measure coverage in 3-D
(Section 5.3); with these slices it can.
"""

from __future__ import annotations

import numpy as np
import shapely

from .car import ROBOT_LENGTH, ROBOT_WIDTH, THETA_SCALE, footprint
from .world import World

__all__ = ["free_slice", "constraint_surface_samples"]


def _blocked(world: World) -> shapely.Geometry:
    minx, miny, maxx, maxy = world.bounds
    frame = shapely.box(minx - 1, miny - 1, maxx + 1, maxy + 1)
    blocked = shapely.difference(frame, world.boundary)
    if not world.obstacles.is_empty:
        blocked = shapely.union(blocked, world.obstacles)
    return blocked


def free_slice(world: World, theta: float, length: float = ROBOT_LENGTH, width: float = ROBOT_WIDTH):
    """Where the centre of the rectangle at orientation ``theta`` may be (a closed region)."""
    reflected = -np.asarray(footprint(0.0, 0.0, theta, length, width).exterior.coords)[:-1]
    pieces = []
    for triangle in shapely.get_parts(shapely.constrained_delaunay_triangles(_blocked(world))):
        corners = np.asarray(triangle.exterior.coords)[:-1]
        sums = (corners[:, None, :] + reflected[None, :, :]).reshape(-1, 2)
        pieces.append(shapely.convex_hull(shapely.multipoints(sums)))
    return shapely.difference(world.boundary, shapely.union_all(pieces))


def constraint_surface_samples(world: World, slices: int = 36, spacing: float = 0.05,
                               length: float = ROBOT_LENGTH, width: float = ROBOT_WIDTH) -> np.ndarray:
    """Samples on the actual constraint surface, in identification coordinates (x, y, theta / 2).

    ``slices`` orientations evenly spaced over [0, 2 pi); on each, points every
    ``spacing`` metres along the boundary of the free slice.
    """
    samples = []
    for k in range(slices):
        theta = 2 * np.pi * k / slices
        region = free_slice(world, theta, length, width)
        for ring in shapely.get_parts(shapely.boundary(region)):
            count = max(1, int(round(ring.length / spacing)))
            xy = shapely.get_coordinates(shapely.line_interpolate_point(ring, (np.arange(count) + 0.5) / count,
                                                                         normalized=True))
            samples.append(np.c_[xy, np.full(len(xy), theta * THETA_SCALE)])
    return np.vstack(samples)
