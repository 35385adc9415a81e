"""Planning on a map identified from a laser log, each path checked against the log's own occupancy grid.

A real building has no ground truth to plan in, but its log has an
occupancy grid (:func:`cmaplib.evaluation.log_measures.occupancy_grid`) and
poses the robot really occupied. For a robot of radius ``r`` [m]:

- **the grid** (:class:`LogGrid`): a cell is passable when it is free in the
  grid's image and its centre is farther than ``r`` from the centre of every
  occupied cell (the occupied cells grown by the robot's radius, a costmap's
  inflation); unknown cells are not passable but do not grow. A path is
  valid when every point sampled along it every quarter of a cell lies in a
  passable cell.
- **the pairs** (:func:`pose_pairs`): positions of the log's scans drawn at
  random, both in passable cells, at least :data:`LEAST_SEPARATION` apart and
  connected on the grid.
- **the check** (:func:`check_plans`, :func:`planning_check`): each pair is
  planned on the map (:func:`cmaplib.planning.planner_for`; a map of the
  obstacles' boundary, identified with ``min_distance`` 0, plans with the
  robot's radius as its clearance and no implied discs); the percentage of
  pairs it finds a path for, of those paths valid on the grid, and the
  length of each valid path against the grid's 8-connected A*
  (:func:`cmaplib.sim.explore.grid_search.grid_path`) between the same
  positions.

A scan's pose is the laser's, which on most robots sits near the centre; the
pairs take it as the robot's position.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from ..errors import InputError
from ..formats.map_server import FREE, OCCUPIED
from ..geometry.cells import path_samples
from ..planning import planner_for
from ..sim.explore.grid_search import grid_path
from .log_measures import occupancy_grid

__all__ = ["LogGrid", "pose_pairs", "check_plans", "planning_check", "DISCRETISATION", "LEAST_SEPARATION",
           "DRAWS_PER_PAIR", "SAMPLES_PER_CELL"]

#: The least distance between the two positions of a pair [m].
LEAST_SEPARATION = 1.0
#: How many draws :func:`pose_pairs` makes per pair asked for before it gives up.
DRAWS_PER_PAIR = 100
#: How many points per cell side :meth:`LogGrid.is_valid` samples along a path.
SAMPLES_PER_CELL = 4
#: The planner's margin beyond the robot's radius, in cells: a cell's diagonal (half for the occupied cell's
#: centre beyond the wall it holds, half for a path's point from its own cell's centre).
DISCRETISATION = math.sqrt(2.0)


class LogGrid:
    """A log's occupancy grid as the passable cells of a robot of radius ``robot_radius``.

    Parameters
    ----------
    image : array_like of uint8, shape (rows, columns)
        ROS map_server's trinary image (``OCCUPIED``, ``FREE``, ``UNKNOWN``),
        row 0 the top (largest y), as :func:`occupancy_grid` returns it.
    origin : (float, float)
        (x, y) of the image's lower-left corner [m].
    resolution : float
        The side of a cell [m].
    robot_radius : float
        The robot's radius ``r`` [m].

    Attributes
    ----------
    passable : ndarray of bool, shape (rows, columns)
        Row 0 at the least y (the image flipped): free cells whose centre is
        farther than ``r`` from every occupied cell's centre.
    clearance : ndarray of float, shape (rows, columns)
        The distance from each cell's centre to the nearest occupied cell's
        centre [m] (inf when no cell is occupied).
    """

    def __init__(self, image, origin, resolution: float, robot_radius: float):
        image = np.asarray(image)
        if image.ndim != 2 or image.size == 0:
            raise ValueError(f"image must be a non-empty 2-D array, not of shape {image.shape}")
        if not resolution > 0:
            raise ValueError(f"resolution must be > 0 [m], not {resolution!r}")
        if not robot_radius >= 0:
            raise ValueError(f"robot_radius must be >= 0 [m], not {robot_radius!r}")
        self.resolution, self.robot_radius = float(resolution), float(robot_radius)
        self.origin = np.asarray(origin, dtype=float).reshape(2)
        cells = image[::-1]  # (row 0 at the least y, as grid_path's callers use)
        occupied = cells == OCCUPIED
        if occupied.any():
            # centre to centre: the Euclidean distance transform of the not-occupied mask, in cells
            self.clearance = ndimage.distance_transform_edt(~occupied) * self.resolution
        else:
            self.clearance = np.full(cells.shape, np.inf)
        self.passable = (cells == FREE) & (self.clearance > self.robot_radius)
        # grid_path's diagonal step needs both cells beside it passable: its paths join exactly the
        # 4-connected components
        self._components, _ = ndimage.label(self.passable)
        self._cost = np.ones(self.passable.shape)

    def cells(self, points) -> np.ndarray:
        """The (row, column) of the cell holding each point, shape (k, 2) of int; -1 for a point off the grid."""
        points = np.reshape(np.asarray(points, dtype=float), (-1, 2))
        cells = np.floor((points - self.origin) / self.resolution)[:, ::-1]
        inside = np.all((cells >= 0) & (cells < self.passable.shape), axis=1)  # (False for NaN too)
        return np.where(inside[:, None], cells, -1.0).astype(np.int64)

    def component(self, points) -> np.ndarray:
        """The passable component (> 0) holding each point, shape (k,) of int; 0 off the passable cells."""
        cells = self.cells(points)
        inside = cells[:, 0] >= 0
        found = np.zeros(len(cells), dtype=np.int64)
        found[inside] = self._components[cells[inside, 0], cells[inside, 1]]
        return found

    def samples(self, path_points) -> np.ndarray:
        """The points at which :meth:`is_valid` checks a polyline ``(k, 2)`` [m]: each edge at
        ``ceil(L / (resolution / 4))`` evenly spaced points from its first vertex (at least one), then the last
        vertex."""
        return path_samples(path_points, self.resolution / SAMPLES_PER_CELL)

    def is_valid(self, path_points) -> bool:
        """Whether a polyline ``(k, 2)`` [m] keeps to passable cells: every one of its :meth:`samples`."""
        if len(np.reshape(path_points, (-1, 2))) == 0:
            return False
        return bool(np.all(self.component(self.samples(path_points)) > 0))

    def near_occupied(self, path_points) -> bool:
        """Whether one of the polyline's :meth:`samples` lies in a cell whose centre is within the robot's radius
        of an occupied cell's (not merely in a cell the grid holds unknown)."""
        cells = self.cells(self.samples(path_points))
        cells = cells[cells[:, 0] >= 0]
        return bool(np.any(self.clearance[cells[:, 0], cells[:, 1]] <= self.robot_radius))

    def grid_length(self, start, goal) -> float | None:
        """The length [m] of the grid's 8-connected A* path from ``start`` to ``goal``; None when there is none.

        The path (:func:`grid_path`, a unit cost per cell) runs between the
        start's and the goal's cells; its length is the polyline's from
        ``start`` through the centres of the cells between them to ``goal``
        (as :class:`cmaplib.evaluation.planning_baselines.GridPlanner`'s).
        None when either cell is off the grid or not passable, or A* finds
        no path.
        """
        ends = np.reshape(np.asarray([start, goal], dtype=float), (2, 2))
        if not np.all(self.component(ends) > 0):
            return None
        source, target = self.cells(ends)
        cells = grid_path(self.passable, self._cost, source, target)
        if cells is None:
            return None
        centres = self.origin + (np.asarray(cells, dtype=float)[1:-1, ::-1] + 0.5) * self.resolution
        points = np.vstack([ends[:1], centres, ends[1:]])
        return float(np.sum(np.hypot(*np.diff(points, axis=0).T)))


def pose_pairs(scans, grid: LogGrid, n: int, *, seed: int = 0,
               least_separation: float = LEAST_SEPARATION) -> np.ndarray:
    """``n`` pairs of the scans' positions, both passable, ``least_separation`` apart and connected on ``grid``.

    Draw after draw, ``numpy.random.default_rng(seed)`` picks two of the
    positions (x, y of the scans' poses) that lie in passable cells, in scan
    order; the pair is kept when they are at least ``least_separation``
    apart and in the same component of the passable cells (so that the
    grid's A* finds a path between them). After ``DRAWS_PER_PAIR * n``
    draws it stops with the pairs it has: fewer than ``n`` when few exist.

    Parameters
    ----------
    scans : iterable of Scan
        The log's scans (only their poses are read).
    grid : LogGrid
        The grid the positions are checked on.
    n : int
        How many pairs.
    seed : int
        The seed: the same seed, the same pairs.
    least_separation : float
        The least distance between a pair's positions [m].

    Returns
    -------
    ndarray, shape (k, 2, 2)
        ``pairs[i] = (start, goal)`` [m], ``k <= n``.
    """
    positions = np.reshape(np.array([scan.pose[:2] for scan in scans], dtype=float), (-1, 2))
    components = grid.component(positions)
    positions, components = positions[components > 0], components[components > 0]
    rng = np.random.default_rng(seed)
    pairs = []
    if len(positions) >= 2:
        for _ in range(DRAWS_PER_PAIR * int(n)):
            if len(pairs) == n:
                break
            i, j = rng.integers(len(positions), size=2)
            if components[i] == components[j] and math.dist(positions[i], positions[j]) >= least_separation:
                pairs.append((positions[i], positions[j]))
    return np.array(pairs, dtype=float).reshape(-1, 2, 2)


def _percent(part: int, whole: int) -> float:
    return 100.0 * part / whole if whole else float("nan")


def check_plans(model, grid: LogGrid, pairs, *, gap: float = 0.0, margin: float = 0.0) -> dict:
    """Each pair planned on the map and checked on ``grid``: how many found, how many valid, how long.

    The map's planner (:func:`planner_for` with ``clearance`` the grid's
    robot radius, ``gap``, no implied discs) is built once. A pair whose
    start or goal lies within the clearance of a primitive is refused by it
    and counts as not found.

    Parameters
    ----------
    model : ConstraintModel
        The map, of the obstacles' boundary.
    grid : LogGrid
        The log's grid for the robot (its ``robot_radius`` > 0 is the clearance).
    pairs : array_like, shape (k, 2, 2)
        ``(start, goal)`` pairs [m] (:func:`pose_pairs`).
    gap : float
        The planner's ``gap`` [m]: ends of primitives nearer than it count as joined.
    margin : float
        What the planner keeps from the primitives beyond the robot's radius [m].

    Returns
    -------
    dict
        ``pairs``: k. ``found_percent``: the pairs the map's planner found a
        path for [%]. ``refused_percent``: the pairs it refused, an end
        within the clearance of the map [%] (part of those not found).
        ``valid_percent``: of the paths found, those valid on the grid
        (:meth:`LogGrid.is_valid`) [%]. ``valid_of_all_percent``: the pairs
        with a valid path [%]. ``invalid_near_occupied_percent``: of the
        paths found not valid, those that come within the robot's radius of
        an occupied cell (the others only cross cells the grid holds
        unknown) [%]. ``valid_where_seen_percent``: of the paths found, those
        that never come within the robot's radius of an occupied cell (valid
        where the log saw anything; unknown cells allowed) [%].
        ``length_ratio_median``: the median over the
        valid paths of the path's length over the grid's A* length
        (:meth:`LogGrid.grid_length`) between the same positions (a pair
        the grid cannot join is left out). Percentages are NaN when there is
        nothing to count, the median when no ratio exists.
    """
    pairs = np.reshape(np.asarray(pairs, dtype=float), (-1, 2, 2))
    planner = planner_for(model, clearance=grid.robot_radius + margin, gap=gap, implied=False)
    found = refused = valid = near = 0
    ratios = []
    for start, goal in pairs:
        try:
            path = planner.plan(start, goal)
        except InputError:
            refused += 1
            continue
        if path is None:
            continue
        found += 1
        if not grid.is_valid(path.points):
            near += grid.near_occupied(path.points)
        else:
            valid += 1
            length = grid.grid_length(start, goal)
            if length is not None and length > 0.0:
                ratios.append(path.length / length)
    return {"pairs": len(pairs), "found_percent": _percent(found, len(pairs)),
            "refused_percent": _percent(refused, len(pairs)), "valid_percent": _percent(valid, found),
            "valid_of_all_percent": _percent(valid, len(pairs)),
            "invalid_near_occupied_percent": _percent(near, found - valid),
            "valid_where_seen_percent": _percent(found - near, found),
            "length_ratio_median": float(np.median(ratios)) if ratios else float("nan")}


def planning_check(model, scans, robot_radius: float, *, n: int = 50, seed: int = 0, resolution: float = 0.05,
                   gap: float = 0.0, margin: float | None = None) -> dict:
    """Planning on a map identified from ``scans`` between poses the robot occupied, checked on the log's grid.

    The log's occupancy grid (:func:`occupancy_grid` at ``resolution``) is
    built once as a :class:`LogGrid` for ``robot_radius``; ``n`` pairs are
    drawn from the scans' positions (:func:`pose_pairs` with ``seed``) and
    checked (:func:`check_plans` with ``gap``).

    Parameters
    ----------
    model : ConstraintModel
        The map, of the obstacles' boundary (identified with ``min_distance`` 0).
    scans : iterable of Scan
        The log's scans.
    robot_radius : float
        The robot's radius [m], > 0: the grid's growth and the planner's clearance.
    n : int
        How many pairs.
    seed : int
        The pairs' seed.
    resolution : float
        The grid's cell side [m].
    gap : float
        The planner's ``gap`` [m].
    margin : float, optional
        What the planner keeps beyond the robot's radius [m]; by default
        :data:`DISCRETISATION` cells' worth, the grid's own rounding: an
        occupied cell's centre lies up to half a diagonal beyond the wall it
        holds, and a path's point up to half a diagonal from its cell's
        centre, so that a path the robot's radius from a wall can be nearer
        than that to an occupied cell's centre.

    Returns
    -------
    dict
        :func:`check_plans`'s keys (``pairs``, ``found_percent``,
        ``refused_percent``, ``valid_percent``, ``valid_of_all_percent``,
        ``invalid_near_occupied_percent``, ``valid_where_seen_percent`` [%]
        and ``length_ratio_median``) and ``margin`` [m].
    """
    scans = list(scans)
    image, origin = occupancy_grid(scans, resolution)
    grid = LogGrid(image, origin, resolution, robot_radius)
    margin = DISCRETISATION * resolution if margin is None else margin
    return {**check_plans(model, grid, pose_pairs(scans, grid, n, seed=seed), gap=gap, margin=margin), "margin": margin}
