"""The least-cost path on a grid of cells: A* to a goal, Dijkstra's search to the nearest target.

It knows nothing of worlds or robots: a mask of passable cells, a cost per
cell (each >= 1), cells as (row, column).
"""

from __future__ import annotations

import heapq

import numpy as np

from ...compiled import kernel

__all__ = ["grid_path", "STEPS", "STEP_LENGTH"]

#: The 8 steps from a cell to its neighbours, and each step's length in cells (``np.hypot`` of it).
STEPS = ((0, 1), (1, -1), (1, 0), (1, 1), (0, -1), (-1, 1), (-1, 0), (-1, -1))
STEP_LENGTH = np.array([np.hypot(di, dj) for di, dj in STEPS])


def grid_path(passable, cost, source, goal, targets=None, far=None):
    """The least-cost 8-connected path of cells from ``source`` to ``goal`` through ``passable`` cells (A*).

    A diagonal step needs both cells beside it passable (a wall marked as a
    diagonal chain of cells does not let a path through, nor does a path cut
    an obstacle's corner). An edge between neighbouring cells costs its length (1 or sqrt 2 cells)
    times the mean of its two cells' costs (each >= 1), so the octile
    distance is an admissible, consistent heuristic and the path's cost is
    the least, the cost Dijkstra's algorithm finds on the same graph
    (``tests/test_explore.py``). Returns the cells (k, 2), ``source`` first,
    or None when ``goal`` cannot be reached. The search stops at the goal:
    its cost grows with the area between the two, not with the grid.

    With ``targets`` (a mask) and ``goal`` None: the least-cost path to the
    nearest of the target cells (Dijkstra's search, stopped at the first
    target it settles). ``far``, ``(values, least)``: only the target cells
    whose value is at least ``least`` (the same as the mask
    ``targets & (values >= least)``, without a pass over the grid to make it).
    """
    values, least = (np.zeros((0, 0), dtype=np.int64), 0) if far is None else far
    if goal is None:
        goal, heuristic = (-1, -1), False
        targets = np.ascontiguousarray(targets, dtype=np.bool_)
    else:
        heuristic, targets = True, np.zeros((0, 0), dtype=np.bool_)
    passable = np.ascontiguousarray(passable, dtype=np.bool_)
    best, parent, seen, done, search = _SEARCH.take(passable.size)
    cells = _grid_path(passable, np.ascontiguousarray(cost, dtype=np.float64),
                       int(source[0]), int(source[1]), int(goal[0]), int(goal[1]), targets, values, float(least),
                       heuristic, np.array(STEPS, dtype=np.int64), STEP_LENGTH, best, parent, seen, done, search)
    return None if len(cells) == 0 else cells


class _SearchSpace:
    """The per-cell arrays of :func:`grid_path`'s search, kept from one search to the next.

    Filling arrays the size of the grid would cost each search as much as
    a search over the whole grid; instead each search has a number, and a
    cell's entries belong to the search whose number its stamps (``seen``:
    a cost found, ``done``: settled) hold.
    """

    def __init__(self):
        self.search = 0
        self.best, self.parent = np.empty(0), np.empty(0, dtype=np.int64)
        self.seen, self.done = np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)

    def take(self, size: int):
        """Arrays of at least ``size`` cells, and the new search's number."""
        if size > len(self.best):
            self.best, self.parent = np.empty(size), np.empty(size, dtype=np.int64)
            self.seen, self.done = np.zeros(size, dtype=np.int64), np.zeros(size, dtype=np.int64)
        self.search += 1
        return self.best, self.parent, self.seen, self.done, self.search


_SEARCH = _SearchSpace()


@kernel
def _grid_path(passable, cost, si, sj, gi, gj, targets, values, least, heuristic, steps, lengths, best, parent, seen,
               done, search):
    height, width = passable.shape
    if not (0 <= si < height and 0 <= sj < width):
        return np.empty((0, 2), dtype=np.int64)
    if heuristic and not (0 <= gi < height and 0 <= gj < width and passable[gi, gj]):
        return np.empty((0, 2), dtype=np.int64)
    source, goal = si * width + sj, gi * width + gj
    best[source], parent[source], seen[source] = 0.0, -1, search
    heap = [(_octile(si, sj, gi, gj) if heuristic else 0.0, 0.0, source)]
    reached = -1
    while len(heap):
        _, g, node = heapq.heappop(heap)
        if done[node] == search:
            continue
        done[node] = search
        i, j = node // width, node % width
        if node == goal or (not heuristic and targets[i, j] and (values.shape[0] == 0 or values[i, j] >= least)):
            reached = node
            break
        for k in range(steps.shape[0]):
            ni, nj = i + steps[k, 0], j + steps[k, 1]
            if not (0 <= ni < height and 0 <= nj < width) or not passable[ni, nj]:
                continue
            if ni != i and nj != j and not (passable[ni, j] and passable[i, nj]):
                continue  # (no corner cut: a diagonal step needs both cells beside it)
            other = ni * width + nj
            if done[other] == search:
                continue
            through = g + lengths[k] * 0.5 * (cost[i, j] + cost[ni, nj])
            if seen[other] != search or through < best[other]:
                best[other], seen[other] = through, search
                parent[other] = node
                heapq.heappush(heap, (through + (_octile(ni, nj, gi, gj) if heuristic else 0.0), through, other))
    if reached < 0:
        return np.empty((0, 2), dtype=np.int64)
    count, node = 1, reached
    while node != source:
        node = parent[node]
        count += 1
    cells = np.empty((count, 2), dtype=np.int64)
    node = reached
    for k in range(count - 1, -1, -1):
        cells[k, 0], cells[k, 1] = node // width, node % width
        node = parent[node]
    return cells


@kernel
def _octile(i, j, gi, gj):
    """The octile distance between two cells: a lower bound of the path cost, every cell costing >= 1."""
    di, dj = abs(gi - i), abs(gj - j)
    return float(max(di, dj) - min(di, dj)) + np.sqrt(2.0) * min(di, dj)
