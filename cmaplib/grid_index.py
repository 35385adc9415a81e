"""A uniform grid over the primitives' bounding boxes, for the closest and crossing queries (4.2).

The identifier asks, for every constrained point, which primitives are the
closest three (the operations of Tables 1-2 use them) and which primitives
the robot's path since the previous point may cross (forced splits, 4.2.4).
A scan over all m primitives makes each step O(m); :class:`GridIndex` files
each primitive under the square cells its bounding box overlaps, so both
queries look only at the cells near the point or along the path.

Primitives are filed by an *order key*, an integer that orders them as the
model's list does (see ``ConstraintIdentifier._apply``), so answers are
returned in the list's order and ties are broken exactly as a scan would.
2-D only: the 3-DOF and periodic identifiers keep the scan.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

__all__ = ["GridIndex", "CELL_SIZE"]

#: Side of a grid cell [m]: about the distance to the third-closest primitive in the paper's worlds.
CELL_SIZE = 1.0
#: Relative margin by which the lower bounds are lowered, so that rounding (a box distance or the
#: border computed an ulp above a primitive's computed distance) cannot skip a primitive.
_ROUNDING = 1e-12


class GridIndex:
    """Order keys of 2-D bounding boxes, filed by the grid cells the boxes overlap.

    Parameters
    ----------
    cell : float
        Side of a cell [m].
    """

    def __init__(self, cell: float = CELL_SIZE):
        self.cell = float(cell)
        self._cells: dict[tuple[int, int], set[int]] = defaultdict(set)
        self._boxes: dict[int, tuple[float, float, float, float]] = {}
        self._spans: dict[int, tuple[int, int, int, int]] = {}  # the block of cells of each box
        self._extent = [math.inf, math.inf, -math.inf, -math.inf]  # cells ever used (only grows)

    def __len__(self) -> int:
        return len(self._boxes)

    def _range(self, lo: float, hi: float) -> range:
        return range(math.floor(lo / self.cell), math.floor(hi / self.cell) + 1)

    def insert(self, key: int, bounds) -> None:
        """File ``key`` under every cell its box (min x, min y, max x, max y) overlaps."""
        x0, y0, x1, y1 = (float(b) for b in bounds)
        self._boxes[key] = (x0, y0, x1, y1)
        columns, rows = self._range(x0, x1), self._range(y0, y1)
        self._spans[key] = (columns[0], rows[0], columns[-1], rows[-1])
        for ix in columns:
            for iy in rows:
                self._cells[ix, iy].add(key)
        extent = self._extent
        extent[:] = (min(extent[0], columns[0]), min(extent[1], rows[0]),
                     max(extent[2], columns[-1]), max(extent[3], rows[-1]))

    def remove(self, key: int) -> None:
        """Take ``key`` out of every cell it was filed under."""
        del self._boxes[key]
        ix0, iy0, ix1, iy1 = self._spans.pop(key)
        for ix in range(ix0, ix1 + 1):
            for iy in range(iy0, iy1 + 1):
                cell = self._cells[ix, iy]
                cell.discard(key)
                if not cell:
                    del self._cells[ix, iy]

    def closest(self, point: np.ndarray, count: int, distance) -> list[tuple[float, int]]:
        """The ``count`` least (distance, key) pairs, exactly.

        Rings of cells around the point's cell are searched outwards. A box
        not filed in the square searched so far lies outside it, so its
        primitive is at least as far as the square's border; the search ends
        when ``count`` primitives are nearer than that. Within the square,
        primitives are visited by increasing box distance (a lower bound of
        their distance) and only while that bound does not exceed the
        ``count``-th best distance found.

        Parameters
        ----------
        point : ndarray, shape (2,)
        count : int
        distance : callable
            ``distance(key) -> float``, the exact distance of a primitive.
        """
        if not self._boxes:
            return []
        px, py = float(point[0]), float(point[1])
        cx, cy = math.floor(px / self.cell), math.floor(py / self.cell)
        x_lo, y_lo, x_hi, y_hi = self._extent
        reach = max(cx - x_lo, x_hi - cx, cy - y_lo, y_hi - cy, 0)  # rings until every cell is searched
        best: list[tuple[float, int]] = []  # sorted, at most count
        pending: list[tuple[float, int]] = []  # (box distance, key) not visited yet
        seen: set[int] = set()
        for r in range(reach + 1):
            new = self._ring(cx, cy, r) - seen
            if new:
                seen |= new
                for key in new:
                    x0, y0, x1, y1 = self._boxes[key]
                    gap_x = x0 - px if px < x0 else (px - x1 if px > x1 else 0.0)
                    gap_y = y0 - py if py < y0 else (py - y1 if py > y1 else 0.0)
                    pending.append((math.hypot(gap_x, gap_y) * (1.0 - _ROUNDING), key))
                pending.sort()
            while pending and (len(best) < count or pending[0][0] <= best[-1][0]):
                _, key = pending.pop(0)
                best.append((distance(key), key))
                best.sort()
                del best[count:]
            border = min(px - (cx - r) * self.cell, (cx + r + 1) * self.cell - px,
                         py - (cy - r) * self.cell, (cy + r + 1) * self.cell - py)
            if len(best) == count and best[-1][0] < border * (1.0 - _ROUNDING):
                break
        return best

    def _ring(self, cx: int, cy: int, r: int) -> set[int]:
        """Keys filed in the cells at Chebyshev distance ``r`` from (cx, cy)."""
        cells = self._cells
        if r == 0:
            return set(cells.get((cx, cy), ()))
        found: set[int] = set()
        for ix in range(cx - r, cx + r + 1):
            for iy in (cy - r, cy + r):
                found.update(cells.get((ix, iy), ()))
        for iy in range(cy - r + 1, cy + r):
            for ix in (cx - r, cx + r):
                found.update(cells.get((ix, iy), ()))
        return found

    def along(self, path: np.ndarray) -> set[int]:
        """Keys whose box a polyline meets (all of them, and perhaps a few within rounding of it).

        The cells each segment passes through give the keys filed there;
        of those, the boxes the segment itself meets are kept (a clip of the
        segment to the box widened by rounding).

        Parameters
        ----------
        path : ndarray, shape (k, 2)
        """
        cells, boxes = self._cells, self._boxes
        found: set[int] = set()
        for (ax, ay), (bx, by) in zip(path[:-1].tolist(), path[1:].tolist()):
            slack = 1e-9 * (1.0 + abs(ax) + abs(bx))
            near: set[int] = set()
            for ix in self._range(min(ax, bx) - slack, max(ax, bx) + slack):
                # the part of the segment inside this column, widened by rounding
                lo, hi = ix * self.cell, (ix + 1) * self.cell
                if ax == bx:
                    ys = (ay, by)
                else:
                    t0 = min(max((lo - ax) / (bx - ax), 0.0), 1.0)
                    t1 = min(max((hi - ax) / (bx - ax), 0.0), 1.0)
                    ys = (ay + t0 * (by - ay), ay + t1 * (by - ay))
                slack = 1e-9 * (1.0 + abs(ys[0]) + abs(ys[1]))
                for iy in self._range(min(ys) - slack, max(ys) + slack):
                    near.update(cells.get((ix, iy), ()))
            slack = 1e-9 * (1.0 + abs(ax) + abs(ay) + abs(bx) + abs(by))
            found.update(key for key in near - found if _meets(ax, ay, bx, by, boxes[key], slack))
        return found


def _meets(ax: float, ay: float, bx: float, by: float, box, slack: float) -> bool:
    """Whether the segment a-b meets ``box`` widened by ``slack`` on every side (Liang-Barsky clip)."""
    x0, y0, x1, y1 = box
    dx, dy = bx - ax, by - ay
    enter, leave = 0.0, 1.0
    for step, room in ((-dx, ax - x0 + slack), (dx, x1 + slack - ax), (-dy, ay - y0 + slack), (dy, y1 + slack - ay)):
        if step == 0.0:
            if room < 0.0:
                return False
        elif step < 0.0:
            enter = max(enter, room / step)
        else:
            leave = min(leave, room / step)
        if enter > leave:
            return False
    return True
