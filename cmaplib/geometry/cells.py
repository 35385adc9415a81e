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
  meets them, none widened; through a corner of four cells it steps in y
  first, so it takes the one of the two cells it only touches that lies
  beside the corner in y. The seen-free test (:class:`cmaplib.formats.occupancy.SeenFree`).
- **samples along it**: points along each segment, each read as the cell
  that holds it. The one rasteriser of a map onto a grid
  (:func:`segment_samples`, :func:`polyline_samples`: at most half a cell
  apart, both ends included; map_server grids, the explorer's planning
  grid) and the denser samples a path's check on a log's grid reads
  (:func:`path_samples`: at most ``step`` apart; :mod:`cmaplib.evaluation.log_planning`).

The walks with a step are a start, returning the walk's state (a tuple whose
first two entries are the current cell), and a step that returns the state
at the next cell, so that a compiled caller does what it needs at each cell
and stops when it wants to (a kernel cannot take a function).

Examples
--------
>>> column_span(0.2, 2.5, 0.0, 1.0), column_rows(0.2, 0.2, 2.5, 1.4, 1, 0.0, 0.0, 1.0)
((0, 2), (0, 1))
>>> walk = bresenham_start(0, 0, 3, 1)
>>> cells = [walk[:2]]
>>> while walk[:2] != (3, 1):
...     walk = bresenham_step(walk)
...     cells.append(walk[:2])
>>> cells
[(0, 0), (1, 0), (2, 1), (3, 1)]
>>> walk = traversal_start(0.5, 0.5, 2.5, 1.5)          # in cells: (0.5, 0.5) to (2.5, 1.5)
>>> found = [walk[:2]]
>>> for _ in range(traversal_count(0.5, 0.5, 2.5, 1.5) - 1):
...     walk = traversal_step(walk)
...     found.append(walk[:2])
>>> found
[(0, 0), (1, 0), (1, 1), (2, 1)]
>>> walk, found = traversal_start(0.5, 0.5, 2.5, 2.5), []  # through the corners (1, 1) and (2, 2): y first
>>> for _ in range(traversal_count(0.5, 0.5, 2.5, 2.5)):
...     found.append(walk[:2])
...     walk = traversal_step(walk)
>>> found
[(0, 0), (0, 1), (1, 1), (1, 2), (2, 2)]
"""

from __future__ import annotations

import math

import numpy as np

from ..compiled import kernel

__all__ = ["column_span", "column_rows", "bresenham_start", "bresenham_step", "traversal_start", "traversal_step",
           "traversal_count", "segment_samples", "polyline_samples", "path_samples"]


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
    """The state of Bresenham's walk from the cell (x, y) to the cell (x1, y1), integers.

    ``(x, y, dx, dy, sx, sy, err)``: the current cell, the run and the
    negated rise, the steps' signs and the error term.
    """
    dx, dy = abs(x1 - x), -abs(y1 - y)
    return x, y, dx, dy, 1 if x < x1 else -1, 1 if y < y1 else -1, dx + dy


@kernel
def bresenham_step(state):
    """The state at the walk's next cell (the caller stops when the current cell is the last)."""
    x, y, dx, dy, sx, sy, err = state
    e2 = 2 * err
    if e2 >= dy:
        err += dy
        x += sx
    if e2 <= dx:
        err += dx
        y += sy
    return x, y, dx, dy, sx, sy, err


@kernel
def traversal_count(ax, ay, bx, by):
    """How many cells Amanatides and Woo's walk along a-b visits (in cells): one more than the columns and rows
    between the first cell and the last."""
    return abs(int(math.floor(bx)) - int(math.floor(ax))) + abs(int(math.floor(by)) - int(math.floor(ay))) + 1


@kernel
def traversal_start(ax, ay, bx, by):
    """The state of Amanatides and Woo's walk along a-b, its ends in cells (the grid's corner at 0, a side of 1).

    ``(cx, cy, sx, sy, next_x, next_y, step_x, step_y)``: the current
    cell; the signs of a step in x and in y; where along a-b (its parameter,
    0 at a, 1 at b) it next crosses a column's border and a row's; and how
    far along a-b one column and one row are. The walk visits
    :func:`traversal_count` cells.
    """
    cx, cy = int(math.floor(ax)), int(math.floor(ay))
    dx, dy = bx - ax, by - ay
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    next_x = ((cx + (1 if dx > 0 else 0)) - ax) / dx if dx != 0 else math.inf  # (t of the next column)
    next_y = ((cy + (1 if dy > 0 else 0)) - ay) / dy if dy != 0 else math.inf
    step_x = abs(1.0 / dx) if dx != 0 else math.inf
    step_y = abs(1.0 / dy) if dy != 0 else math.inf
    return cx, cy, sx, sy, next_x, next_y, step_x, step_y


@kernel
def traversal_step(state):
    """The state at the walk's next cell: one column on where a-b crosses a column's border first, else one row
    (a corner: the row)."""
    cx, cy, sx, sy, next_x, next_y, step_x, step_y = state
    if next_x < next_y:
        next_x += step_x
        cx += sx
    else:
        next_y += step_y
        cy += sy
    return cx, cy, sx, sy, next_x, next_y, step_x, step_y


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
