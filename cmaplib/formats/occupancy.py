"""A laser log's occupancy grid by ray casting, and the cells it saw free (evidence against a constraint there).

- **the grid** (:func:`occupancy_logodds`, :func:`occupancy_image`): log-odds
  ray casting. Scan after scan, beam after beam, each beam with a return
  lowers the log-odds of every cell it passes (a Bresenham walk from the
  laser's cell) and raises that of its return's cell; a beam without a
  return marks nothing. :func:`occupancy_image` is ROS map_server's trinary
  image of it (occupied above 0.65, free below 0.196, unknown otherwise),
  the baseline a compact map's bytes are compared with.
- **seen free** (:class:`SeenFree`, beyond the paper): a cell the grid holds
  free none of whose eight neighbours is occupied. The paper's forced split
  (4.2.4) cuts a primitive the robot's path passes through, one path at a
  time, when it arrives; a laser log holds every beam as such a path, and
  the greedy joins of Eq. (7) never look at the earlier ones: on a real log
  a join bridges a doorway the laser has seen through a hundred times (on a
  wall of n_j points the length term of Eq. (3), beta length / n_j, costs
  next to nothing) and the later beams cut it again, into fragments
  (docs/decisions.md, "Maps of real buildings"). With :class:`SeenFree` the
  identifier (``seen_free=``) refuses a candidate whose primitive runs
  through a seen-free cell, and the stream
  (:func:`cmaplib.formats.range_streams.scan_stream`'s ``seen_free``) leaves
  out the returns that lie in one: what later beams passed through (a person
  walking by, a door that opened) was not a constraint when the log ended.
  The eight neighbours are left out so that the free cells just in front of
  a wall, where a line fitted to the wall's noisy returns runs, are no
  evidence against it.
"""

from __future__ import annotations

import math

import numpy as np

from ..compiled import kernel
from ..geometry.cells import bresenham_start, bresenham_step, traversal_count, traversal_start, traversal_step
from .map_server import FREE, OCCUPIED, UNKNOWN

__all__ = ["scan_beams", "occupancy_logodds", "occupancy_image", "SeenFree", "logit",
           "P_HIT", "P_MISS", "P_MIN", "P_MAX", "OCCUPIED_THRESH", "FREE_THRESH"]

#: The occupancy probability a return gives its cell, and a beam passing gives each cell (OctoMap's defaults).
P_HIT, P_MISS = 0.7, 0.4
#: The clamping of a cell's probability (OctoMap's defaults): a cell stays able to change.
P_MIN, P_MAX = 0.1192, 0.971
#: ROS map_server's thresholds: a cell is occupied above the first, free below the second.
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196


def logit(p: float) -> float:
    """The log-odds of the probability ``p``."""
    return math.log(p / (1.0 - p))


def scan_beams(scans):
    """Every beam with a return: ``(origins (n, 2), unit directions (n, 2), ranges (n,))`` in the map frame."""
    origins, directions, ranges = [], [], []
    for scan in scans:
        keep = scan.valid
        x, y, theta = scan.pose
        bearing = theta + scan.angles[keep]
        origins.append(np.tile((x, y), (int(keep.sum()), 1)))
        directions.append(np.column_stack([np.cos(bearing), np.sin(bearing)]))
        ranges.append(scan.ranges[keep])
    if not origins:
        return np.empty((0, 2)), np.empty((0, 2)), np.empty(0)
    return np.vstack(origins), np.vstack(directions), np.concatenate(ranges)


@kernel
def _cast(cells, hit, miss, low, high, logodds):
    """Bresenham from each beam's first cell to its last (:func:`cmaplib.geometry.cells.bresenham_step`): ``miss``
    on the cells before, ``hit`` on the last.

    ``cells`` (n, 4) int64: column and row of the laser's cell, then of the
    return's; ``logodds`` (rows, cols) is updated in place, clamped to
    [low, high] after each update.
    """
    for k in range(cells.shape[0]):
        x, y, x1, y1 = cells[k, 0], cells[k, 1], cells[k, 2], cells[k, 3]
        walk = bresenham_start(x, y, x1, y1)
        while walk[0] != x1 or walk[1] != y1:
            x, y = walk[0], walk[1]
            logodds[y, x] = min(high, max(low, logodds[y, x] + miss))
            walk = bresenham_step(walk)
        logodds[y1, x1] = min(high, max(low, logodds[y1, x1] + hit))


def occupancy_logodds(scans, resolution: float = 0.05):
    """The log-odds of the log's occupancy grid by ray casting: ``(logodds, origin)``.

    The grid is aligned on multiples of ``resolution`` and spans the lasers'
    positions and the returns. Scan after scan, beam after beam, each beam
    with a return adds ``logit(P_MISS)`` to the log-odds of each cell of the
    Bresenham walk from the laser's cell to the return's (that cell
    excluded) and ``logit(P_HIT)`` to the return's cell, clamped to
    ``[logit(P_MIN), logit(P_MAX)]`` after each update; untouched cells keep
    0 (probability 1/2).

    Parameters
    ----------
    scans : iterable of Scan
        The log's scans.
    resolution : float
        The side of a cell [m].

    Returns
    -------
    logodds : ndarray of float, shape (rows, cols)
        Row 0 at the least y, column 0 at the least x.
    origin : tuple of float
        (x, y) of the corner of cell (0, 0) [m].
    """
    if not resolution > 0:
        raise ValueError(f"resolution must be > 0 [m], not {resolution!r}")
    origins, directions, ranges = scan_beams(scans)
    if len(ranges) == 0:
        return np.zeros((1, 1)), (0.0, 0.0)
    ends = origins + ranges[:, None] * directions
    both = np.vstack([origins, ends])
    low = np.floor(both.min(axis=0) / resolution).astype(np.int64)
    cols, rows = (np.floor(both.max(axis=0) / resolution).astype(np.int64) - low + 1).tolist()
    cells = np.hstack([np.floor(origins / resolution).astype(np.int64) - low,
                       np.floor(ends / resolution).astype(np.int64) - low])
    cells = np.clip(cells, 0, [cols - 1, rows - 1, cols - 1, rows - 1])  # (a rounding at the far edge)
    logodds = np.zeros((rows, cols))
    _cast(np.ascontiguousarray(cells), logit(P_HIT), logit(P_MISS), logit(P_MIN), logit(P_MAX), logodds)
    return logodds, (float(low[0] * resolution), float(low[1] * resolution))


def occupancy_image(logodds: np.ndarray) -> np.ndarray:
    """map_server's trinary image of a log-odds grid (row 0 the top, the largest y).

    ``OCCUPIED`` (0) where the probability is above :data:`OCCUPIED_THRESH`,
    ``FREE`` (254) below :data:`FREE_THRESH`, ``UNKNOWN`` (205) otherwise
    (a cell no beam reached, log-odds 0, is unknown).
    """
    image = np.full(logodds.shape, UNKNOWN, dtype=np.uint8)
    image[logodds > logit(OCCUPIED_THRESH)] = OCCUPIED
    image[logodds < logit(FREE_THRESH)] = FREE
    return image[::-1].copy()


@kernel
def _runs_through(vertices, free, x0, y0, cell):
    """Whether the polyline ``vertices`` (k, 2) runs through a ``free`` cell: every cell each edge passes
    (:func:`cmaplib.geometry.cells.traversal_step`, Amanatides and Woo's walk in the order the edge meets the
    cells; an edge through a corner of four cells takes one of the two it only touches)."""
    rows, cols = free.shape
    for k in range(vertices.shape[0] - 1):
        ax, ay = (vertices[k, 0] - x0) / cell, (vertices[k, 1] - y0) / cell  # (in cells)
        bx, by = (vertices[k + 1, 0] - x0) / cell, (vertices[k + 1, 1] - y0) / cell
        walk = traversal_start(ax, ay, bx, by)
        for _ in range(traversal_count(ax, ay, bx, by)):
            cx, cy = walk[0], walk[1]
            if 0 <= cy < rows and 0 <= cx < cols and free[cy, cx]:
                return True
            walk = traversal_step(walk)
    return False


class SeenFree:
    """The cells a log's lasers saw free, away from every obstacle they saw (the module's rule).

    Parameters
    ----------
    free : array_like of bool, shape (rows, cols)
        The seen-free cells, row 0 at the least y, column 0 at the least x.
    origin : tuple of float
        (x, y) of the corner of cell (0, 0) [m].
    cell : float
        The side of a cell [m].

    Examples
    --------
    >>> import numpy as np
    >>> from cmaplib.method.primitives import LineSegment
    >>> free = np.zeros((4, 4), dtype=bool); free[1, 2] = True    # the cell [1, 1.5) x [0.5, 1)
    >>> seen = SeenFree(free, origin=(0.0, 0.0), cell=0.5)
    >>> seen.contradicts(LineSegment.from_points([[0.2, 0.7], [1.8, 0.7]]))
    True
    >>> seen.contradicts(LineSegment.from_points([[0.2, 1.2], [1.8, 1.2]]))
    False
    >>> seen.holds([[1.2, 0.6], [0.2, 0.2], [9.0, 9.0]]).tolist()
    [True, False, False]
    """

    def __init__(self, free, origin, cell: float):
        self.free = np.ascontiguousarray(free, dtype=np.bool_)
        self.origin = (float(origin[0]), float(origin[1]))
        self.cell = float(cell)

    @classmethod
    def from_logodds(cls, logodds: np.ndarray, origin, resolution: float) -> SeenFree:
        """The seen-free cells of a log-odds grid (:func:`occupancy_logodds`): free, no occupied neighbour."""
        occupied = logodds > logit(OCCUPIED_THRESH)
        padded = np.pad(occupied, 1)
        rows, cols = occupied.shape
        near = np.zeros_like(occupied)
        for dr in range(3):
            for dc in range(3):
                near |= padded[dr:dr + rows, dc:dc + cols]
        return cls((logodds < logit(FREE_THRESH)) & ~near, origin, resolution)

    @classmethod
    def from_scans(cls, scans, resolution: float = 0.05) -> SeenFree:
        """The seen-free cells of ``scans``' occupancy grid at ``resolution`` [m]."""
        return cls.from_logodds(*occupancy_logodds(scans, resolution), resolution)

    def contradicts(self, primitive) -> bool:
        """Whether ``primitive`` (2-D) runs through a seen-free cell: any cell its geometry's polyline passes."""
        vertices = np.ascontiguousarray(np.asarray(primitive.geometry.coords, dtype=float)[:, :2])
        return bool(_runs_through(vertices, self.free, self.origin[0], self.origin[1], self.cell))

    def holds(self, points) -> np.ndarray:
        """Which of ``points`` (n, 2) [m] lie in a seen-free cell: bool (n,)."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        cells = np.floor((points - self.origin) / self.cell).astype(np.int64)
        rows, cols = self.free.shape
        inside = (cells[:, 0] >= 0) & (cells[:, 0] < cols) & (cells[:, 1] >= 0) & (cells[:, 1] < rows)
        found = np.zeros(len(points), dtype=bool)
        found[inside] = self.free[cells[inside, 1], cells[inside, 0]]
        return found
