"""The planning grid: cells over what is known, segments marked on it, and its cost and distance fields.

:class:`PlanningGrid` (and windows of it) turns segments into cells;
:class:`SegmentMarks` marks a growing list of segments incrementally;
:class:`ClearanceCost` and :class:`KnownDistance` are fields over the grid
updated only where cells were added.
"""

from __future__ import annotations

import heapq

import numpy as np

from ...compiled import kernel
from ...geometry.cells import segment_samples
from .grid_search import STEPS

__all__ = ["PlanningGrid", "SegmentMarks", "ClearanceCost", "KnownDistance", "CLEARANCE", "CLEARANCE_COST"]

#: Extra cost per cell of passing within CLEARANCE of a traced constraint (planning).
CLEARANCE = 0.3
CLEARANCE_COST = 4.0


class PlanningGrid:
    """A planning grid over the bounding box of ``points`` with a margin of a robot's reach (1 m).

    A window of it (:meth:`window`) is a grid of its own cells in a box:
    its cells are the grid's, less an ``offset``.
    """

    MARGIN = 1.0

    def __init__(self, points, size: float):
        self.size = size
        self.origin = points.min(axis=0) - self.MARGIN
        self.shape = tuple((np.ceil((points.max(axis=0) + self.MARGIN - self.origin) / size)).astype(int) + 1)
        self.offset = np.zeros(2, dtype=int)
        self.slices = (slice(0, self.shape[0]), slice(0, self.shape[1]))

    @property
    def key(self) -> tuple:
        """What the grid's cells are: equal keys, the same cells."""
        return (tuple(self.origin), tuple(self.offset), self.shape)

    def _span(self, lo, hi):
        """The cells (of the whole grid, first and one past the last) of the box lo-hi."""
        first = np.floor((np.asarray(lo) - self.origin) / self.size).astype(int)
        return first, np.floor((np.asarray(hi) - self.origin) / self.size).astype(int) + 1

    def window(self, lo, hi) -> PlanningGrid:
        """The grid's cells in the box lo-hi (which :meth:`covers` it), as a grid."""
        window = object.__new__(PlanningGrid)
        first, last = self._span(lo, hi)
        window.size, window.origin = self.size, self.origin
        window.offset = self.offset + first
        window.shape = tuple(int(v) for v in last - first + 1)
        window.slices = tuple(slice(int(a), int(a) + n) for a, n in zip(first, window.shape))
        return window

    def cell(self, xy) -> tuple:
        i, j = np.floor((np.asarray(xy) - self.origin) / self.size).astype(int) - self.offset
        return int(i), int(j)

    def holds(self, cell) -> bool:
        return 0 <= cell[0] < self.shape[0] and 0 <= cell[1] < self.shape[1]

    def covers(self, lo, hi) -> bool:
        """Whether the box lo-hi lies inside the grid, a cell to spare."""
        first, last = self._span(lo, hi)
        return bool(np.all(first >= 1) and np.all(last < np.array(self.shape) - 1))

    def centre(self, cell) -> np.ndarray:
        return self.origin + (np.asarray(cell, dtype=float) + self.offset + 0.5) * self.size

    def mark(self, a, b, sided: bool = False) -> np.ndarray:
        """The mask of :meth:`cells`."""
        mask = np.zeros(self.shape, dtype=bool)
        cells = self.cells(a, b, sided)
        mask[cells[:, 0], cells[:, 1]] = True
        return mask

    def cells(self, a, b, sided: bool = False) -> np.ndarray:
        """Cells (k, 2) touched by the segments a-b, sampled every half cell; ``sided``: the cells on their right.

        With ``sided``, the segments are a trace's, the constraint on their
        right (the obstacle beyond it): the cells are those whose centre
        lies on that side, within a cell of the segment and of its ends
        (:func:`_cells_right`). That band of centres blocks a path of cells
        as the touched cells do, and leaves open every cell whose centre is
        on the free side: a passage between two traces stays open on the
        grid while it holds a 4-connected chain of cell centres (wider
        than a cell times ``|cos| + |sin|`` of its direction, at most 1.42
        cells), where the touched cells close passages up to two or three
        cells wide (``tests/test_explore.py``). Cells beyond the grid are
        left out (what lies there is not this grid's). Cells may repeat.
        """
        a, b = np.asarray(a, dtype=np.float64).reshape(-1, 2), np.asarray(b, dtype=np.float64).reshape(-1, 2)
        if not len(a):
            return np.empty((0, 2), dtype=np.int64)
        if sided:
            return _cells_right(np.ascontiguousarray(a), np.ascontiguousarray(b), self.origin.astype(np.float64),
                                self.offset.astype(np.int64), float(self.size), self.shape[0], self.shape[1])
        xy = segment_samples(a, b, self.size)  # (the one rasteriser: geometry.cells)
        cells = np.floor((xy - self.origin) / self.size).astype(np.int64) - self.offset
        return cells[np.all((cells >= 0) & (cells < np.array(self.shape)), axis=1)]

    def waypoints(self, cells) -> list:
        """Waypoints (cell centres) along a path of cells, keeping only where the direction changes."""
        if len(cells) <= 2:
            return [self.centre(c) for c in cells]
        turn = np.any(np.diff(np.diff(cells, axis=0), axis=0) != 0, axis=1)
        keep = np.concatenate([[True], turn, [True]])
        return [self.centre(c) for c in cells[keep]]


@kernel
def _cells_right(a, b, origin, offset, size, height, width):
    """The cells whose centre lies right of a segment a_k-b_k, within a cell of it, beside it or a cell past an end."""
    found = np.empty((0, 2), dtype=np.int64)
    count = 0
    for k in range(a.shape[0]):
        dx, dy = b[k, 0] - a[k, 0], b[k, 1] - a[k, 1]
        length = np.sqrt(dx * dx + dy * dy)
        if length > 0.0:
            tx, ty = dx / length, dy / length
        else:
            tx, ty = 1.0, 0.0
        nx, ny = ty, -tx  # (the right-hand normal: toward the constraint)
        lo_x, hi_x = min(a[k, 0], b[k, 0]) - 2.0 * size, max(a[k, 0], b[k, 0]) + 2.0 * size
        lo_y, hi_y = min(a[k, 1], b[k, 1]) - 2.0 * size, max(a[k, 1], b[k, 1]) + 2.0 * size
        i0 = max(0, int(np.floor((lo_x - origin[0]) / size)) - offset[0])
        i1 = min(height - 1, int(np.floor((hi_x - origin[0]) / size)) - offset[0])
        j0 = max(0, int(np.floor((lo_y - origin[1]) / size)) - offset[1])
        j1 = min(width - 1, int(np.floor((hi_y - origin[1]) / size)) - offset[1])
        if i1 < i0 or j1 < j0:
            continue
        if count + (i1 - i0 + 1) * (j1 - j0 + 1) > found.shape[0]:
            grown = np.empty((2 * (count + (i1 - i0 + 1) * (j1 - j0 + 1)), 2), dtype=np.int64)
            grown[:count] = found[:count]
            found = grown
        for i in range(i0, i1 + 1):
            cx = origin[0] + (i + offset[0] + 0.5) * size - a[k, 0]
            for j in range(j0, j1 + 1):
                cy = origin[1] + (j + offset[1] + 0.5) * size - a[k, 1]
                across = cx * nx + cy * ny
                along = cx * tx + cy * ty
                if 0.0 <= across <= size and -size <= along <= length + size:
                    found[count, 0], found[count, 1] = i, j
                    count += 1
    return found[:count].copy()


class SegmentMarks:
    """The cells of a growing list of segments on the planning grid, marking only the segments added since.

    ``of(grid, count, ends)`` equals ``grid.mark(*ends(0))`` for the first
    ``count`` segments (``ends(k)``: the a and b arrays of segments k
    onward): a cell is marked by its own segment alone, so the segments
    marked on an earlier call on a grid of the same origin and shape are
    not marked again. ``batches`` holds the cells each call added, on the
    current grid (what :class:`ClearanceCost` and :class:`KnownDistance` update from).
    """

    def __init__(self, sided: bool = False):
        self._grid, self._count, self._mask, self._sided = None, 0, None, sided
        self.batches: list[np.ndarray] = []

    @property
    def count(self) -> int:
        """The number of segments marked on the current grid."""
        return self._count

    def marked(self, grid, count: int, ends) -> np.ndarray:
        key = grid.key
        if key != self._grid:
            self._grid, self._count, self._mask, self.batches = key, 0, np.zeros(grid.shape, dtype=bool), []
        if count > self._count:
            cells = grid.cells(*ends(self._count), sided=self._sided)
            self._mask[cells[:, 0], cells[:, 1]] = True
            self.batches.append(cells)
            self._count = count
        return self._mask


class ClearanceCost:
    """The planning cost of each cell of the grid, for passing near a wall; updated only where walls were added.

    A cell at distance ``d`` from the nearest wall cell (between cell
    centres) costs ``1 + CLEARANCE_COST * clip(1 - d / CLEARANCE, 0, 1)``:
    the largest cost any one wall cell gives it, so each new wall cell
    raises the cost of the cells within CLEARANCE of it (:func:`_raise_cost_near`), and
    the cost equals the one computed from a Euclidean distance transform of
    all the walls (``tests/test_explore.py``).
    """

    def __init__(self):
        self._grid, self.cost = None, None

    def update(self, grid, cells) -> np.ndarray:
        """The cost on the whole ``grid`` once the wall cells ``cells`` (k, 2) are added (all of them on a new grid)."""
        key = grid.key
        if key != self._grid:
            self._grid, self.cost = key, np.ones(grid.shape)
        if len(cells):
            reach = int(np.ceil(CLEARANCE / grid.size))
            _raise_cost_near(self.cost, cells, reach, grid.size, CLEARANCE, CLEARANCE_COST)
        return self.cost


@kernel
def _raise_cost_near(cost, cells, reach, size, clearance, weight):
    """Raise the cost of each cell within ``clearance`` of one of ``cells`` to what that cell alone gives it."""
    height, width = cost.shape
    for k in range(cells.shape[0]):
        ci, cj = cells[k, 0], cells[k, 1]
        for i in range(max(0, ci - reach), min(height, ci + reach + 1)):
            for j in range(max(0, cj - reach), min(width, cj + reach + 1)):
                d = np.sqrt(float((i - ci) * (i - ci) + (j - cj) * (j - cj))) * size
                near = 1.0 - d / clearance
                if near > 0.0:
                    value = 1.0 + weight * min(near, 1.0)
                    if value > cost[i, j]:
                        cost[i, j] = value


class KnownDistance:
    """Each cell's squared distance [cells^2] to the nearest known cell, updated only where known cells were added.

    Known cells (walls, the path, targets given up) are only ever added
    while the grid stays, so distances only fall: each new known cell
    lowers them around it, as far as it is the nearest (:func:`_brushfire`:
    the nearest known cell is handed from cell to neighbouring cell; Lau,
    Sprunk and Burgard's dynamic brushfire, its lowering wave). Equal to a
    Euclidean distance transform but in rare cells, where it is larger by
    a fraction of a cell (``tests/test_explore.py`` measures it).
    """

    def __init__(self):
        self._grid, self.squared, self._site = None, None, None

    def update(self, grid, cells) -> np.ndarray:
        """The squared distances on the whole ``grid`` once the known cells ``cells`` (k, 2) are added."""
        key = grid.key
        if key != self._grid:
            self._grid = key
            self.squared = np.full(grid.shape, np.iinfo(np.int64).max, dtype=np.int64)
            self._site = np.zeros(grid.shape + (2,), dtype=np.int64)
        if len(cells):
            _brushfire(self.squared, self._site, cells, np.array(STEPS, dtype=np.int64))
        return self.squared


@kernel
def _brushfire(squared, site, cells, steps):
    """Lower ``squared`` (and the nearest known cell ``site``) from the new known ``cells`` outward."""
    height, width = squared.shape
    heap = [(0, 0, 0)]
    heap.pop()
    for k in range(cells.shape[0]):
        i, j = cells[k, 0], cells[k, 1]
        if squared[i, j] != 0:  # (known already, or listed twice)
            squared[i, j] = 0
            site[i, j, 0], site[i, j, 1] = i, j
            heap.append((0, i, j))
    while len(heap):
        d, i, j = heapq.heappop(heap)
        if d != squared[i, j]:
            continue  # (lowered again since it was queued)
        si, sj = site[i, j, 0], site[i, j, 1]
        for k in range(steps.shape[0]):
            ni, nj = i + steps[k, 0], j + steps[k, 1]
            if not (0 <= ni < height and 0 <= nj < width):
                continue
            nd = (ni - si) * (ni - si) + (nj - sj) * (nj - sj)
            if nd < squared[ni, nj]:
                squared[ni, nj] = nd
                site[ni, nj, 0], site[ni, nj, 1] = si, sj
                heapq.heappush(heap, (nd, ni, nj))
