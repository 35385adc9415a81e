"""The planning map: what the robot knows for planning, the free region it encloses, and one plan's view of it."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from ...compiled import kernel
from .grid_search import grid_path
from .planning_grid import ClearanceCost, KnownDistance, PlanningGrid, SegmentMarks
from .traced import TracedConstraints

__all__ = ["PlanningMap", "PlanState", "majority_region", "nearest_cell", "GRID", "TARGET_FRACTION"]

#: Largest cell size of the Explorer's planning grid [m]; CELL_RADII robot radii when that is smaller, so that
#: the narrow doors of real buildings stay open on the grid (on Willow, r = 0.25 m, a quarter of the constraint
#: length lies beyond passages 0.08-0.1 m wide in the configuration space; docs/decisions.md).
GRID = 0.2
#: The next target: the nearest cell (by path) at least this fraction of the farthest cell's distance from
#: everything known (and a robot radius) away from it.
TARGET_FRACTION = 0.5
#: Slack around what is known when the planning grid has to grow [m, and a fraction of the known extent]:
#: it grows rarely, and the marks of what is known are kept between plans while it does not.
GROW_SLACK = 2.0
GROW_FRACTION = 0.25


class PlanningMap:
    """What the robot knows for planning: where it has moved, what it bumped into, targets it gave up.

    The planning grid (cells of ``cell`` metres) covers all of it with a
    margin, and grows, with slack, only when something known falls outside
    it; while it does not, each layer marks only its segments added since
    the last plan (:class:`SegmentMarks`).
    """

    def __init__(self, start, cell: float = GRID):
        self.cell = float(cell)
        self.moves: list[np.ndarray] = [np.array(start, dtype=float)]
        self._moves_array = np.empty((0, 2))  # the first rows of moves, as one array (see moved)
        self.bumps: list = []
        self.given_up: list[np.ndarray] = []
        self._marks = {layer: SegmentMarks() for layer in ("bumps", "path", "given_up")}
        self._marks["traced"] = SegmentMarks(sided=True)
        self._clearance, self._distance = ClearanceCost(), KnownDistance()
        self._read = {}  # for each of them, the grid and the batches of each layer's cells it has read
        self.grid = None
        self._last = None  # the last full plan's state (its costs serve the detours until the next)
        self.lo = self.hi = self.moves[0]  # the box of the moves

    def record(self, position) -> None:
        self.moves.append(position.copy())
        self.lo, self.hi = np.minimum(self.lo, position), np.maximum(self.hi, position)

    def moved(self) -> np.ndarray:
        """Every position the robot has moved to, as one array (extended by the moves since the last call)."""
        if len(self._moves_array) < len(self.moves):
            self._moves_array = np.vstack([self._moves_array, np.array(self.moves[len(self._moves_array):])])
        return self._moves_array

    def _window(self, traced: TracedConstraints, moves: np.ndarray) -> PlanningGrid:
        """The part of the planning grid a plan sees: what is known (traced, moved) with a margin of 1 m.

        The grid itself (``self.grid``, which the marks are kept on) grows, with
        slack, only when that window would not fit in it.
        """
        lo, hi = self.lo, self.hi
        if len(traced.a):
            lo, hi = np.minimum(lo, traced.lo), np.maximum(hi, traced.hi)
        lo, hi = lo - PlanningGrid.MARGIN, hi + PlanningGrid.MARGIN
        if self.grid is None or not self.grid.covers(lo, hi):
            slack = GROW_SLACK + GROW_FRACTION * (hi - lo) if self.grid is not None else 0.0
            self.grid = PlanningGrid(np.vstack([lo - slack, hi + slack]), self.cell)
        return self.grid.window(lo, hi)

    def _walls(self, window: PlanningGrid, traced: TracedConstraints, moves: np.ndarray):
        """The window's cells of the traced constraints and bumps, and of the path; every layer marked up to now.

        (The targets given up are read only as cells, by :class:`KnownDistance`.)
        """
        grid, marks = self.grid, self._marks
        wall = marks["traced"].marked(grid, len(traced.a), lambda k: (traced.a[k:], traced.b[k:]))
        wall = wall | marks["bumps"].marked(grid, len(self.bumps), lambda k: segment_ends(self.bumps[k:]))
        path = marks["path"].marked(grid, len(moves) - 1, lambda k: (moves[k:-1], moves[k + 1:]))
        marks["given_up"].marked(grid, len(self.given_up), lambda k: (np.array(self.given_up[k:]),) * 2)
        return wall[window.slices], path[window.slices]

    def _cells_added_since(self, reader: str, layers) -> np.ndarray:
        """The cells (k, 2) the ``layers`` marked since ``reader`` last asked (all of them when the grid is new)."""
        key = self.grid.key
        grid, read = self._read.get(reader, (None, {}))
        if grid != key:
            read = {}
        batches = []
        for layer in layers:
            marks = self._marks[layer].batches
            batches += marks[read.get(layer, 0):]
            read[layer] = len(marks)
        self._read[reader] = (key, read)
        return np.concatenate(batches) if batches else np.empty((0, 2), dtype=np.int64)

    def plan_state(self, position, traced: TracedConstraints, targets: bool = False):
        """The planning state (:class:`PlanState`) from the robot's position; None before it has moved.

        The free region is the part of the window enclosed by the traced
        constraints that holds most of the path; when they do not enclose it
        yet, it reaches the window's edge (1 m beyond everything known), so
        its farthest cell is a frontier. ``targets`` also computes each
        cell's distance to everywhere the robot has been (what a new target
        needs).
        """
        moves = self.moved()
        window = self._window(traced, moves)
        wall, path = self._walls(window, traced, moves)
        # the walls as the last plan saw them (travelling on, the robot often meets no new ones): its region
        # and costs stand
        walls = (window.key, self._marks["traced"].count, self._marks["bumps"].count)
        last = self._last if self._last is not None and self._last.walls == walls else None
        # the free region is the enclosed part holding most of the path (the robot touches the traced
        # constraints, and chords across a concave corner can put its own cell on their far side)
        robot = window.cell(position)
        region = majority_region(wall, path, robot, None if last is None else last.region)
        if region is None:
            return None
        here = robot if region[robot] else nearest_cell(region, robot)  # (in the region, the robot's own cell)
        enclosed = not (region[0, :].any() or region[-1, :].any() or region[:, 0].any() or region[:, -1].any())
        cost = self._clearance.update(self.grid, self._cells_added_since("clearance", ("traced", "bumps")))
        # (copied once: every path of this plan reads it)
        cost = np.ascontiguousarray(cost[window.slices]) if last is None else last.cost
        known = None
        if targets:
            added = self._cells_added_since("distance", ("traced", "bumps", "path", "given_up"))
            known = self._distance.update(self.grid, added)
            known = known[window.slices]
        self._last = PlanState(window, robot, here, wall, region, cost, known, enclosed, walls)
        return self._last

    def detour(self, position, target, traced: TracedConstraints):
        """Waypoints to ``target`` around what is known now, on the last full plan's costs; None if there is none.

        The cells of the constraints traced and bumped into since are closed;
        the costs near them are the last plan's (no full replanning per
        contact). None also when the window has changed since that plan.
        """
        last = self._last
        if last is None:
            return None
        moves = self.moved()
        window = self._window(traced, moves)
        if window.key != last.grid.key:
            return None
        wall, _ = self._walls(window, traced, moves)
        start, goal = window.cell(position), window.cell(target)
        if not window.holds(goal) or wall[goal]:
            return None
        cells = path_off_walls(wall, last.cost, start, goal)
        return None if cells is None else window.waypoints(cells)


def majority_region(wall, path, seed, before=None):
    """The component of the cells that are not walls (4-connected) holding most of the ``path`` cells; None if none.

    Filled from ``seed`` first (:func:`flood_fill`, the robot's cell: its
    component is almost always that one, and a component holding more than
    half the path cells holds the most); all components labelled otherwise.
    ``before``: a component of the same walls (the last plan's region), which
    is the seed's component when it holds the seed (no fill needed then).
    """
    open_cells = ~wall
    if open_cells[seed]:
        region = before if before is not None and before[seed] else flood_fill(open_cells, seed[0], seed[1])
        if 2 * np.count_nonzero(region & path) > np.count_nonzero(path & open_cells):
            return region
    labels, _ = ndimage.label(open_cells)
    counts = np.bincount(labels[path], minlength=2)  # (a wall cell's label is 0)
    counts[0] = 0
    if counts.max() == 0:
        return None
    return labels == int(np.argmax(counts))


@kernel
def flood_fill(open_cells, si, sj):
    """The 4-connected component of ``open_cells`` that holds the cell (si, sj)."""
    height, width = open_cells.shape
    region = np.zeros((height, width), dtype=np.bool_)
    stack = np.empty(height * width, dtype=np.int32)
    region[si, sj] = True
    stack[0], top = si * width + sj, 1
    while top:
        top -= 1
        i, j = stack[top] // width, stack[top] % width
        for ni, nj in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= ni < height and 0 <= nj < width and open_cells[ni, nj] and not region[ni, nj]:
                region[ni, nj] = True
                stack[top] = ni * width + nj
                top += 1
    return region


def nearest_cell(mask, cell) -> tuple:
    """The ``mask`` cell nearest to ``cell`` (Euclidean, between centres), searched in boxes that grow around it.

    A cell found at distance ``d`` within a box reaching ``r`` cells each way
    is the nearest of all when ``d <= r``; the box doubles until it is, or
    holds the whole mask. Ties go to the first in row-major order. None when
    ``mask`` is empty.
    """
    height, width = mask.shape
    reach = 4
    while True:
        i0, j0 = max(0, cell[0] - reach), max(0, cell[1] - reach)
        box = mask[i0:cell[0] + reach + 1, j0:cell[1] + reach + 1]
        rows, cols = np.nonzero(box)
        whole = i0 == 0 and j0 == 0 and cell[0] + reach + 1 >= height and cell[1] + reach + 1 >= width
        if len(rows):
            squared = (rows + i0 - cell[0]) ** 2 + (cols + j0 - cell[1]) ** 2
            k = int(np.argmin(squared))
            if squared[k] <= reach * reach or whole:
                return int(rows[k] + i0), int(cols[k] + j0)
        elif whole:
            return None
        reach *= 2


def path_off_walls(wall, cost, start, goal, targets=None, far=None):
    """:func:`grid_path` through every cell that is not a wall, from ``start`` (which may touch what it traced)."""
    passable = ~wall
    passable[start] = True
    return grid_path(passable, cost, start, goal, targets, far)


class PlanState:
    """One full plan's view of the grid: the robot's cell, the free region, costs, distances, enclosed or not.

    ``known``: each cell's squared distance to everything known [cells^2]
    (:class:`KnownDistance`), when the plan looks for a target. ``walls``: what
    the walls were (the window, the segments of each wall layer marked).
    """

    def __init__(self, grid, robot, here, wall, region, cost, known, enclosed, walls=None):
        self.grid, self.robot, self.here, self.wall, self.region = grid, robot, here, wall, region
        self.cost, self.known, self.enclosed, self.walls = cost, known, enclosed, walls

    def targets(self, radius: float):
        """The region's farthest distance from everything known [m], and the least squared distance [cells^2] of a
        target: ``TARGET_FRACTION`` of the farthest, and ``radius``."""
        farthest_sq = farthest_value(self.region, self.known)
        farthest = float(np.sqrt(farthest_sq)) * self.grid.size if farthest_sq >= 0 else -1.0
        threshold = max(radius, TARGET_FRACTION * farthest) / self.grid.size
        return farthest, threshold * threshold

    def nearest(self, least: float):
        """Waypoints of the least-cost path from the robot's cell to the nearest region cell at least ``least``
        [cells^2] from everything known, or None."""
        cells = path_off_walls(self.wall, self.cost, self.robot, None, self.region, (self.known, least))
        return None if cells is None else self.grid.waypoints(cells)

    def path(self, goal, from_region: bool = False):
        """Waypoints of the least-cost path from the robot's cell to ``goal`` (:func:`grid_path`), or None.

        Through any cell not a wall, from the robot's own cell (which may lie
        outside the region: chords across a concave corner). When there is
        no such path the robot is in a pocket the walls on the grid close: a
        straight move to the region's nearest cell would cross one. Then,
        with ``from_region``, the path from that cell (a probe's approach
        bumps its way there), else None.
        """
        cells = path_off_walls(self.wall, self.cost, self.robot, goal)
        if cells is None and from_region:
            cells = grid_path(self.region, self.cost, self.here, goal)
        return None if cells is None else self.grid.waypoints(cells)


@kernel
def farthest_value(region, squared):
    """The largest of ``squared`` over the ``region`` cells; -1 when there are none."""
    farthest = -1
    for i in range(region.shape[0]):
        for j in range(region.shape[1]):
            if region[i, j] and squared[i, j] > farthest:
                farthest = squared[i, j]
    return farthest


def segment_ends(pairs) -> tuple:
    """The segments ``[(a, b), ...]`` as the arrays of their a and of their b."""
    pairs = np.array(pairs)
    return pairs[:, 0], pairs[:, 1]
