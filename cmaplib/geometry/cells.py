"""A segment onto the cells of a grid: the walks the parts use, each once.

A grid here has square cells of side ``cell`` with the corner of cell
(0, 0) at (x0, y0); cell (ix, iy) covers [x0 + ix cell, x0 + (ix + 1) cell)
and the same in y. Four walks, for four questions:

- **every cell the segment passes, widened by rounding**
  (:func:`column_span`, :func:`column_rows`): column by column, the rows
  of the segment's part inside each column, each end widened by a relative
  1e-9, so that a segment on a cell's border is filed in both cells. What an
  index needs: nothing it holds may be missed (the forced split's grid,
  :mod:`cmaplib.method.grid_index`; the planner's edges,
  :mod:`cmaplib.planning.crossing`). Unclipped; a grid of finite extent
  clips the answers.
- **Bresenham's line** (:func:`bresenham_start`, :func:`bresenham_step`):
  integer cells from one cell to another, one cell a step, 8-connected.
  Ray casting of an occupancy grid (:mod:`cmaplib.formats.occupancy`), as
  the mapping tools that make the grids it is compared with do.
- **Amanatides and Woo's traversal** (:func:`traversal_start`,
  :func:`traversal_step`): every cell the segment passes, in the order it
  meets them, none widened (through a corner of four cells it takes one of
  the two it only touches). The seen-free test (:class:`cmaplib.formats.occupancy.SeenFree`).
- **samples along it** (:func:`segment_samples`, :func:`polyline_samples`,
  :func:`path_samples`): points at most a given spacing apart, each read
  as the cell that holds it. The one rasteriser of a map onto a grid (half a
  cell apart: map_server grids, the explorer's planning grid) and the denser
  samples a path's check on a log's grid reads (:mod:`cmaplib.evaluation.log_planning`).

The walks with a step are a start, returning the walk's state, and a step
that takes the state to the next cell, so that a compiled caller does what
it needs at each cell and stops when it wants to (a kernel cannot take a
function).

Examples
--------
>>> column_span(0.2, 2.5, 0.0, 1.0), column_rows(0.2, 0.2, 2.5, 1.4, 1, 0.0, 0.0, 1.0)
((0, 2), (0, 1))
>>> state, cells = bresenham_start(0, 0, 3, 1), [(0, 0)]
>>> x, y = 0, 0
>>> while (x, y) != (3, 1):
...     x, y, state = bresenham_step(x, y, state)
...     cells.append((x, y))
>>> cells
[(0, 0), (1, 0), (2, 1), (3, 1)]
>>> walk = traversal_start(0.5, 0.5, 2.5, 1.5)          # in cells: (0.5, 0.5) to (2.5, 1.5)
>>> found = [walk[:2]]
>>> for _ in range(walk[-1] - 1):
...     walk = traversal_step(walk)
...     found.append(walk[:2])
>>> found                                               # (through the corner (1.5, 1): cell (1, 0) of the two)
[(0, 0), (1, 0), (1, 1), (2, 1)]
"""

from __future__ import annotations

import math

import numpy as np

from ..compiled import kernel

__all__ = ["column_span", "column_rows", "bresenham_start", "bresenham_step", "traversal_start", "traversal_step",
           "segment_samples", "polyline_samples", "path_samples"]


@kernel
def column_span(ax, bx, x0, cell):
    """The first and the last column the segment a-b passes through, widened by rounding (unclipped)."""
    slack = 1e-9 * (1.0 + abs(ax) + abs(bx))
    return math.floor((min(ax, bx) - slack - x0) / cell), math.floor((max(ax, bx) + slack - x0) / cell)


@kernel
def column_rows(ax, ay, bx, by, ix, x0, y0, cell):
    """The first and the last row of the segment a-b's part inside column ``ix``, widened by rounding (unclipped)."""
    if ax == bx:
        low, high = min(ay, by), max(ay, by)
    else:
        t0 = min(max((x0 + ix * cell - ax) / (bx - ax), 0.0), 1.0)
        t1 = min(max((x0 + (ix + 1) * cell - ax) / (bx - ax), 0.0), 1.0)
        low, high = min(ay + t0 * (by - ay), ay + t1 * (by - ay)), max(ay + t0 * (by - ay), ay + t1 * (by - ay))
    slack = 1e-9 * (1.0 + abs(low) + abs(high))
    return math.floor((low - slack - y0) / cell), math.floor((high + slack - y0) / cell)


@kernel
def bresenham_start(x, y, x1, y1):
    """The state of Bresenham's walk from the cell (x, y) to (x1, y1): ``(dx, dy, sx, sy, err)``."""
    dx, dy = abs(x1 - x), -abs(y1 - y)
    return dx, dy, 1 if x < x1 else -1, 1 if y < y1 else -1, dx + dy


@kernel
def bresenham_step(x, y, state):
    """The next cell of Bresenham's walk from (x, y): ``(x, y, state)`` (the caller stops at the last cell)."""
    dx, dy, sx, sy, err = state
    e2 = 2 * err
    if e2 >= dy:
        err += dy
        x += sx
    if e2 <= dx:
        err += dx
        y += sy
    return x, y, (dx, dy, sx, sy, err)


@kernel
def traversal_start(ax, ay, bx, by):
    """The state of Amanatides and Woo's walk along a-b, given in cells (the grid's corner at 0, a cell's side 1).

    ``(cx, cy, sx, sy, next_x, next_y, step_x, step_y, count)``: the first
    cell, the steps' signs, the segment's parameter at the next column's and
    the next row's border and per column and row, and how many cells the
    walk visits (``|ex - cx| + |ey - cy| + 1``, the last cell (ex, ey)).
    """
    cx, cy = int(math.floor(ax)), int(math.floor(ay))
    ex, ey = int(math.floor(bx)), int(math.floor(by))
    dx, dy = bx - ax, by - ay
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    next_x = ((cx + (1 if dx > 0 else 0)) - ax) / dx if dx != 0 else math.inf  # (t of the next column)
    next_y = ((cy + (1 if dy > 0 else 0)) - ay) / dy if dy != 0 else math.inf
    step_x = abs(1.0 / dx) if dx != 0 else math.inf
    step_y = abs(1.0 / dy) if dy != 0 else math.inf
    return cx, cy, sx, sy, next_x, next_y, step_x, step_y, abs(ex - cx) + abs(ey - cy) + 1


@kernel
def traversal_step(state):
    """The walk's next cell: the state with (cx, cy) one column or one row on (where the segment meets first)."""
    cx, cy, sx, sy, next_x, next_y, step_x, step_y, count = state
    if next_x < next_y:
        next_x += step_x
        cx += sx
    else:
        next_y += step_y
        cy += sy
    return cx, cy, sx, sy, next_x, next_y, step_x, step_y, count


def segment_samples(a: np.ndarray, b: np.ndarray, cell: float) -> np.ndarray:
    """Points along each segment a_k-b_k (arrays (k, 2)), both ends included, at most ``cell / 2`` apart.

    Segment k gives ``c = max(1, ceil(2 |b - a| / cell)) + 1`` points at
    ``a + t (b - a)``, ``t = 0, 1 / (c - 1), ..., 1`` (the last exactly 1),
    in order, segment after segment: ``np.linspace(0, 1, c)`` for each, in one go.
    The one rasteriser: each sample marks the cell that holds it, so every
    cell the segment passes through by more than a sliver is marked (a
    cell-walk's corners aside), as a grid a planner reads must have it.
    """
    length = np.hypot(*(b - a).T)
    counts = np.maximum(1, np.ceil(2.0 * length / cell).astype(int)) + 1
    which = np.repeat(np.arange(len(a)), counts)
    ends = np.cumsum(counts)
    t = (np.arange(ends[-1]) - np.repeat(ends - counts, counts)) * np.repeat(1.0 / (counts - 1), counts)
    t[ends - 1] = 1.0
    return a[which] + t[:, None] * (b - a)[which]


def polyline_samples(vertices: np.ndarray, cell: float) -> np.ndarray:
    """:func:`segment_samples` of a polyline's segments (a single vertex: itself)."""
    vertices = np.asarray(vertices, dtype=float).reshape(-1, 2)
    if len(vertices) < 2:
        return vertices
    return segment_samples(vertices[:-1], vertices[1:], cell)


def path_samples(path_points, step: float) -> np.ndarray:
    """Points along a polyline ``(k, 2)`` [m], at most ``step`` apart: each edge at ``max(1, ceil(L / step))``
    evenly spaced points from its first vertex, then the last vertex (a path's check reads the cell of each)."""
    points = np.reshape(np.asarray(path_points, dtype=float), (-1, 2))
    a, b = points[:-1], points[1:]
    counts = np.maximum(1, np.ceil(np.hypot(*(b - a).T) / step)).astype(np.int64)
    which = np.repeat(np.arange(len(a)), counts)
    along = (np.arange(len(which)) - np.repeat(np.cumsum(counts) - counts, counts)) / counts[which]
    return np.vstack([a[which] + along[:, None] * (b - a)[which], points[-1:]])
