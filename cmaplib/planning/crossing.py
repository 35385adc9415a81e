"""Which segments keep out of a region: its boundary's edges filed in a uniform grid, compiled walks.

The planner's tests, many at a time: an edge of its visibility graph is kept
when the segment between two nodes, both outside the region where a path may
not go (the barriers grown by the clearance), meets none of the region's
boundary edges (a segment between two points outside a region that entered
it would cross its boundary); a start or a goal is refused when it lies
inside (the parity of the edges a ray from it crosses). Each edge is filed
under the cells it passes through, so that a segment looks only at the edges
of the cells along it. Whether two segments meet is the rule of the forced
split's crossing test (:func:`cmaplib.geometry.segments.segments_meet`):
a contact the floating point does not decide counts as a meeting, so that a
segment kept is clear.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from ..compiled import kernel
from ..geometry.cells import column_rows, column_span
from ..geometry.segments import segments_meet

__all__ = ["EdgeGrid", "ring_vertices", "segment_blocked", "scratch_size", "CELLS_PER_EDGE"]

#: About how many cells per boundary edge (the cells' side follows from it and the region's extent).
CELLS_PER_EDGE = 2.0
#: At most this many cells (a region of few long edges over a large extent).
MAX_CELLS = 1 << 22


def ring_vertices(region) -> list[np.ndarray]:
    """The boundary rings of a (multi)polygon, each as its closed array of vertices (k, 2)."""
    return [np.asarray(ring.coords) for ring in shapely.get_rings(shapely.get_parts(region))]


@kernel
def _columns(ax, bx, x0, cell, nx):
    """The first and the last column the segment a-b passes through, widened by rounding, clipped to the grid."""
    first, last = column_span(ax, bx, x0, cell)
    return max(first, 0), min(last, nx - 1)


@kernel
def _column_rows(ax, ay, bx, by, ix, x0, y0, cell, ny):
    """The first and the last row of the segment a-b's part inside column ``ix``, widened by rounding, clipped."""
    bottom, top = column_rows(ax, ay, bx, by, ix, x0, y0, cell)
    return max(bottom, 0), min(top, ny - 1)


@kernel
def _cells_of(ax, ay, bx, by, x0, y0, cell, nx, ny, out):
    """The cells (row-major ids) the segment a-b passes through, into ``out`` (room for :func:`scratch_size`)."""
    n = 0
    first, last = _columns(ax, bx, x0, cell, nx)
    for ix in range(first, last + 1):
        bottom, top = _column_rows(ax, ay, bx, by, ix, x0, y0, cell, ny)
        for iy in range(bottom, top + 1):
            out[n] = iy * nx + ix
            n += 1
    return n


@kernel
def scratch_size(nx, ny):
    """Room for the cells one segment passes through: the rows it spans, and at most four more per column
    (a row shared with the next column, the rounding's widening at both ends, a column more of it)."""
    return 4 * (nx + ny) + 8


@kernel
def _file_edges(edges, x0, y0, cell, nx, ny):
    """The grid's lists: for each cell, the edges passing through it (compressed rows: starts, edge ids)."""
    scratch = np.empty(scratch_size(nx, ny), dtype=np.int64)
    counts = np.zeros(nx * ny + 1, dtype=np.int64)
    for e in range(edges.shape[0]):
        n = _cells_of(edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3], x0, y0, cell, nx, ny, scratch)
        for i in range(n):
            counts[scratch[i] + 1] += 1
    starts = np.cumsum(counts)
    items = np.empty(starts[-1], dtype=np.int32)
    filled = starts[:-1].copy()
    for e in range(edges.shape[0]):
        n = _cells_of(edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3], x0, y0, cell, nx, ny, scratch)
        for i in range(n):
            items[filled[scratch[i]]] = e
            filled[scratch[i]] += 1
    return starts.astype(np.int32), items


@kernel
def segment_blocked(ax, ay, bx, by, edges, starts, items, x0, y0, cell, nx, ny):
    """Whether the segment a-b meets an edge filed in the cells along it.

    The cells are walked from a toward b (column by column, each column's
    rows in the segment's direction, as :func:`_cells_of` widens them), and
    the walk stops at the first edge met: a blocked segment costs the cells
    up to its first obstacle.
    """
    first, last = _columns(ax, bx, x0, cell, nx)
    for c in range(max(last - first + 1, 0)):
        ix = first + c if ax <= bx else last - c
        bottom, top = _column_rows(ax, ay, bx, by, ix, x0, y0, cell, ny)
        for r in range(max(top - bottom + 1, 0)):
            iy = bottom + r if ay <= by else top - r
            cell_id = iy * nx + ix
            for k in range(starts[cell_id], starts[cell_id + 1]):
                e = items[k]
                if segments_meet(ax, ay, bx, by, edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]):
                    return True
    return False


@kernel
def _blocked(segments, edges, starts, items, x0, y0, cell, nx, ny, blocked):
    """For each segment (rows ax, ay, bx, by): :func:`segment_blocked`."""
    for q in range(segments.shape[0]):
        blocked[q] = segment_blocked(segments[q, 0], segments[q, 1], segments[q, 2], segments[q, 3], edges, starts,
                                     items, x0, y0, cell, nx, ny)


@kernel
def _inside(points, edges, starts, items, x0, y0, cell, nx, ny, seen, inside):
    """For each point: whether a ray from it toward +x crosses the boundary an odd number of times.

    Each edge is counted once (``seen`` stamps it per point) when its ends lie
    on both sides of the point's y (one end at or above, the other below) and
    it crosses the ray right of the point; a point on an edge counts as inside.
    """
    for q in range(points.shape[0]):
        px, py = points[q, 0], points[q, 1]
        iy = math.floor((py - y0) / cell)
        ix = max(math.floor((px - x0) / cell), 0)
        odd = False
        if 0 <= iy < ny:
            for column in range(ix, nx):
                c = iy * nx + column
                for k in range(starts[c], starts[c + 1]):
                    e = items[k]
                    if seen[e] == q + 1:
                        continue
                    seen[e] = q + 1
                    ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
                    if (ay > py) != (by > py):
                        x = ax + (py - ay) * (bx - ax) / (by - ay)
                        if x > px:
                            odd = not odd
                        elif x == px:
                            odd = True
                            break
        inside[q] = odd
        for column in range(ix, nx):  # (the stamps back to 0, for the next call)
            if 0 <= iy < ny:
                c = iy * nx + column
                for k in range(starts[c], starts[c + 1]):
                    seen[items[k]] = 0


class EdgeGrid:
    """The boundary edges of a region (a shapely polygon or multipolygon), filed by the cells they pass through.

    Attributes
    ----------
    nbytes : int
        The edges (four float64 each) and the cells' lists (int32).
    """

    def __init__(self, region):
        rings = ring_vertices(region) if not region.is_empty else []
        self.edges = np.ascontiguousarray(np.concatenate([np.c_[r[:-1], r[1:]] for r in rings] or
                                                         [np.empty((0, 4))]), dtype=np.float64)
        if len(self.edges):
            x0, y0 = self.edges[:, [0, 2]].min(), self.edges[:, [1, 3]].min()
            x1, y1 = self.edges[:, [0, 2]].max(), self.edges[:, [1, 3]].max()
        else:
            x0 = y0 = x1 = y1 = 0.0
        width, height = max(x1 - x0, 1e-9), max(y1 - y0, 1e-9)
        cell = math.sqrt(width * height / min(CELLS_PER_EDGE * max(len(self.edges), 1), MAX_CELLS))
        self.cell = max(cell, width / MAX_CELLS, height / MAX_CELLS)
        self.origin = (float(x0), float(y0))
        self.shape = (max(1, math.ceil(height / self.cell)), max(1, math.ceil(width / self.cell)))
        self._starts, self._items = _file_edges(self.edges, x0, y0, self.cell, self.shape[1], self.shape[0])
        self._seen = np.zeros(len(self.edges), dtype=np.int64)

    @property
    def nbytes(self) -> int:
        return int(self.edges.nbytes + self._starts.nbytes + self._items.nbytes)

    def grid(self) -> tuple:
        """What the compiled tests take: the edges, the cells' lists, the origin, the cell's side, the columns, rows."""
        return (self.edges, self._starts, self._items, *self.origin, self.cell, self.shape[1], self.shape[0])

    def blocked(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Whether each segment from ``starts[i]`` to ``ends[i]`` meets a boundary edge (or may, within rounding)."""
        segments = np.ascontiguousarray(np.c_[np.broadcast_to(starts, np.shape(ends)), ends], dtype=np.float64)
        out = np.zeros(len(segments), dtype=np.bool_)
        if len(segments) and len(self.edges):
            _blocked(segments, *self.grid(), out)
        return out

    def inside(self, points: np.ndarray) -> np.ndarray:
        """Whether each point lies inside the region (or on its boundary)."""
        points = np.ascontiguousarray(np.reshape(points, (-1, 2)), dtype=np.float64)
        out = np.zeros(len(points), dtype=np.bool_)
        if len(points) and len(self.edges):
            _inside(points, *self.grid(), self._seen, out)
        return out
