"""What a planner on the constraint map is measured against (beyond the paper): grid planners and the optimum.

- :class:`GridPlanner`: what a user of ROS would do instead (map_server, a
  costmap inflated by the robot's radius, a global planner): the world's free
  configuration space as an occupancy grid at a resolution (a cell is free
  when its centre is, which is the world grown by the robot's radius), and
  the 8-connected A* of :func:`cmaplib.sim.explore.grid_search.grid_path`
  between the start's and the goal's cells.
- :func:`optimum_planner`: the exact shortest path in the true configuration
  space, the visibility graph of the true free region's boundary
  (:class:`cmaplib.planning.VisibilityPlanner` on its rings) a millimetre
  off it.
- :func:`path_is_valid`: whether a path stays in the true free configuration
  space (shapely, against the world grown by the robot's radius).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from ..planning import PlannedPath, VisibilityPlanner
from ..planning.crossing import ring_vertices
from ..sim.explore.grid_search import grid_path

__all__ = ["GridPlanner", "FreeSpace", "optimum_planner", "path_is_valid", "OPTIMUM_CLEARANCE",
           "DEPTH_SAMPLES"]

#: Points along a path at which :meth:`FreeSpace.depth` measures how far it is outside the free space.
DEPTH_SAMPLES = 1000
#: How far the optimum keeps off the true constraints [m]: its length is the optimum's to about this per corner.
OPTIMUM_CLEARANCE = 1e-3


class GridPlanner:
    """A* on the occupancy grid of a world's free configuration space at ``resolution`` [m].

    Attributes
    ----------
    passable : ndarray of bool, shape (rows, columns)
        Row 0 at the least y; a cell is passable when its centre is free.
    nbytes : int
        The grid's size as a map_server image holds it: a byte per cell.
    """

    def __init__(self, space, resolution: float):
        self.resolution = float(resolution)
        x0, y0, x1, y1 = space.free.bounds
        self.origin = np.array([x0, y0])
        columns, rows = (max(1, math.ceil((x1 - x0) / resolution)), max(1, math.ceil((y1 - y0) / resolution)))
        cx = x0 + (np.arange(columns) + 0.5) * resolution
        cy = y0 + (np.arange(rows) + 0.5) * resolution
        gx, gy = np.meshgrid(cx, cy)
        self.passable = shapely.intersects_xy(space.free, gx.ravel(), gy.ravel()).reshape(rows, columns)
        self._cost = np.ones(self.passable.shape)
        self.nbytes = int(self.passable.size)

    def _cell(self, point) -> tuple[int, int] | None:
        column, row = np.floor((np.asarray(point, dtype=float) - self.origin) / self.resolution).astype(int)
        inside = 0 <= row < self.passable.shape[0] and 0 <= column < self.passable.shape[1]
        return (int(row), int(column)) if inside and self.passable[row, column] else None

    def plan(self, start, goal) -> PlannedPath | None:
        """The cell centres of the A* path, from ``start`` to ``goal`` (both kept as given); None if none."""
        source, target = self._cell(start), self._cell(goal)
        if source is None or target is None:
            return None
        cells = grid_path(self.passable, self._cost, source, target)
        if cells is None:
            return None
        centres = self.origin + (np.asarray(cells, dtype=float)[:, ::-1] + 0.5) * self.resolution
        points = np.vstack([np.asarray(start, dtype=float), centres[1:-1], np.asarray(goal, dtype=float)])
        return PlannedPath(points, float(np.sum(np.hypot(*np.diff(points, axis=0).T))))


def optimum_planner(space, clearance: float = OPTIMUM_CLEARANCE) -> VisibilityPlanner:
    """The visibility graph of the true free region's boundary rings (the exact optimum, ``clearance`` off)."""
    return VisibilityPlanner(ring_vertices(space.free), clearance=clearance)


class FreeSpace:
    """The tests of a path against the true free configuration space (``space.free``), prepared once.

    :meth:`is_valid`: the path lies in it, within ``tolerance``; :meth:`depth`:
    how far the path goes into the configuration-space obstacle [m] (0 inside
    the free space), the largest distance to ``space.free`` of ``DEPTH_SAMPLES``
    points evenly along it and of its vertices (only those outside it are
    measured).
    """

    def __init__(self, space, tolerance: float = 1e-9):
        self.free = space.free
        self.grown = space.free.buffer(tolerance)
        shapely.prepare(self.free)
        shapely.prepare(self.grown)

    def is_valid(self, path: PlannedPath) -> bool:
        return bool(self.grown.contains(path.geometry))

    def depth(self, path: PlannedPath) -> float:
        line = path.geometry
        samples = np.vstack([shapely.get_coordinates(shapely.line_interpolate_point(
            line, np.linspace(0.0, line.length, DEPTH_SAMPLES))), path.points])
        outside = samples[~shapely.intersects_xy(self.free, *samples.T)]
        return float(np.max(shapely.distance(self.free, shapely.points(outside)))) if len(outside) else 0.0


def path_is_valid(path: PlannedPath, space, tolerance: float = 1e-9) -> bool:
    """Whether the path lies in the true free configuration space (``space.free``, within ``tolerance``)."""
    return FreeSpace(space, tolerance).is_valid(path)
