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

The grid lives in arrays and its queries are kernels (:mod:`cmaplib.compiled`):
a hash table of the cells in use (open addressing), each cell the head of a
linked list of entries, one per key filed there. A key filed with its segment
(a line primitive) has its exact distance computed inside the closest query;
for any other key the query asks the caller's ``distance`` once and is run
again (it is deterministic, so it retraces its steps to the same point).
"""

from __future__ import annotations

import math

import numpy as np

from ..compiled import COMPILED, kernel
from ..geometry.cells import column_rows, column_span
from ..geometry.segments import polyline_crossing, segment_distance, segment_meets_box

__all__ = ["GridIndex", "CELL_SIZE"]

#: Side of a grid cell [m]: about the distance to the third-closest primitive in the paper's worlds.
CELL_SIZE = 1.0
#: Relative margin by which the lower bounds are lowered, so that rounding (a box distance or the
#: border computed an ulp above a primitive's computed distance) cannot skip a primitive.
_ROUNDING = 1e-12
#: A table slot no cell uses; the end of a cell's list of entries.
_UNUSED, _END = -2, -1
#: What the key arrays hold for a key: not filed, filed by its box, filed with its segment.
_ABSENT, _BOX, _SEGMENT = -1, 0, 1
#: The grid's counters, one record (``state[0]``, its fields by name in the kernels too): the first free entry, the
#: free entries, the cells in use, the filed keys, the extent of the cells ever used (it only grows: x_lo, y_lo,
#: x_hi, y_hi) and the last stamp handed out.
STATE = np.dtype([("free", np.int64), ("n_free", np.int64), ("n_cells", np.int64), ("n_keys", np.int64),
                  ("x_lo", np.int64), ("y_lo", np.int64), ("x_hi", np.int64), ("y_hi", np.int64), ("stamp", np.int64)])
_FAR = 2 ** 62


@kernel
def _table_slot(cell_x, cell_y, heads, ix, iy):
    """Slot of cell (ix, iy) in the hash table, or the unused slot where it would go (linear probing)."""
    mask = heads.shape[0] - 1
    slot = ((ix * 73856093) ^ (iy * 19349663)) & mask
    while heads[slot] != _UNUSED and (cell_x[slot] != ix or cell_y[slot] != iy):
        slot = (slot + 1) & mask
    return slot


@kernel
def _insert_key(key, x0, y0, x1, y1, segment, kind, cell, boxes, spans, segments, kinds, cell_x, cell_y, heads,
          entry_key, entry_next, state):
    """File ``key``: push an entry onto the list of every cell its box (x0, y0)-(x1, y1) overlaps.

    Returns 0, or, when the pool of entries or the table lacks room (the
    table is kept at most half full), the number of cells the box needs and
    files nothing.
    """
    span = spans[key]
    span[0], span[1] = math.floor(x0 / cell), math.floor(y0 / cell)
    span[2], span[3] = math.floor(x1 / cell), math.floor(y1 / cell)
    needed = (span[2] - span[0] + 1) * (span[3] - span[1] + 1)
    if state[0].n_free < needed or 2 * (state[0].n_cells + needed) > heads.shape[0]:
        return needed
    boxes[key, 0], boxes[key, 1], boxes[key, 2], boxes[key, 3] = x0, y0, x1, y1
    segments[key, 0], segments[key, 1], segments[key, 2], segments[key, 3] = segment
    kinds[key] = kind
    for ix in range(span[0], span[2] + 1):
        for iy in range(span[1], span[3] + 1):
            slot = _table_slot(cell_x, cell_y, heads, ix, iy)
            if heads[slot] == _UNUSED:
                cell_x[slot], cell_y[slot], heads[slot] = ix, iy, _END
                state[0].n_cells += 1
            entry = state[0].free
            state[0].free = entry_next[entry]
            state[0].n_free -= 1
            entry_key[entry], entry_next[entry] = key, heads[slot]
            heads[slot] = entry
    state[0].x_lo, state[0].y_lo = min(state[0].x_lo, span[0]), min(state[0].y_lo, span[1])
    state[0].x_hi, state[0].y_hi = max(state[0].x_hi, span[2]), max(state[0].y_hi, span[3])
    state[0].n_keys += 1
    return 0


@kernel
def _remove_key(key, span, cell_x, cell_y, heads, entry_key, entry_next, state):
    """Unlink ``key``'s entry from the list of every cell of ``span`` and free it."""
    for ix in range(span[0], span[2] + 1):
        for iy in range(span[1], span[3] + 1):
            slot = _table_slot(cell_x, cell_y, heads, ix, iy)
            previous, entry = _END, heads[slot]
            while entry_key[entry] != key:
                previous, entry = entry, entry_next[entry]
            if previous == _END:
                heads[slot] = entry_next[entry]
            else:
                entry_next[previous] = entry_next[entry]
            entry_next[entry] = state[0].free
            state[0].free = entry
            state[0].n_free += 1
    state[0].n_keys -= 1


@kernel
def _rehash(cell_x, cell_y, heads, new_x, new_y, new_heads):
    """Move every cell in use into the larger table (its list of entries stays as it is)."""
    for old in range(heads.shape[0]):
        if heads[old] != _UNUSED:
            slot = _table_slot(new_x, new_y, new_heads, cell_x[old], cell_y[old])
            new_x[slot], new_y[slot], new_heads[slot] = cell_x[old], cell_y[old], heads[old]


@kernel
def _ring_cell(cx, cy, r, t):
    """The ``t``-th of the 8 r cells at Chebyshev distance r > 0 from (cx, cy), each once."""
    side = 2 * r
    if t < side:
        return cx - r + t, cy - r
    if t < 2 * side:
        return cx + r, cy - r + (t - side)
    if t < 3 * side:
        return cx + r - (t - 2 * side), cy + r
    return cx - r, cy + r - (t - 3 * side)


@kernel
def _closest(px, py, cell, boxes, segments, kinds, known, known_at, query, cell_x, cell_y, heads,
             entry_key, entry_next, state, seen, pending_bound, pending_key, best_d, best_k):
    """The ``len(best_d)`` least (distance, key) pairs into ``best_d``, ``best_k``, sorted.

    Returns (found, need): ``need`` is -1 when the answer is complete, else a
    key filed without a segment whose distance has not been supplied for this
    ``query`` (``known[key]`` with ``known_at[key] == query``).
    """
    stamp = state[0].stamp + 1
    state[0].stamp = stamp
    point = np.empty((1, 2))
    point[0, 0], point[0, 1] = px, py
    cx, cy = int(math.floor(px / cell)), int(math.floor(py / cell))
    reach = max(cx - state[0].x_lo, state[0].x_hi - cx, cy - state[0].y_lo, state[0].y_hi - cy, 0)
    count = best_d.shape[0]
    found = 0
    n_pending = 0
    for r in range(reach + 1):
        for t in range(max(8 * r, 1)):
            ix, iy = (cx, cy) if r == 0 else _ring_cell(cx, cy, r, t)
            slot = _table_slot(cell_x, cell_y, heads, ix, iy)
            entry = heads[slot] if heads[slot] != _UNUSED else _END
            while entry != _END:
                key = entry_key[entry]
                entry = entry_next[entry]
                if seen[key] == stamp:
                    continue
                seen[key] = stamp
                x0, y0, x1, y1 = boxes[key, 0], boxes[key, 1], boxes[key, 2], boxes[key, 3]
                gap_x = x0 - px if px < x0 else (px - x1 if px > x1 else 0.0)
                gap_y = y0 - py if py < y0 else (py - y1 if py > y1 else 0.0)
                pending_bound[n_pending] = math.hypot(gap_x, gap_y) * (1.0 - _ROUNDING)
                pending_key[n_pending] = key
                n_pending += 1
        # visit by increasing (box distance, key) while a box could hold a nearer primitive
        while n_pending > 0:
            least = 0
            for i in range(1, n_pending):
                if pending_bound[i] < pending_bound[least] or (
                        pending_bound[i] == pending_bound[least] and pending_key[i] < pending_key[least]):
                    least = i
            if found == count and pending_bound[least] > best_d[count - 1]:
                break
            key = pending_key[least]
            n_pending -= 1
            pending_bound[least], pending_key[least] = pending_bound[n_pending], pending_key[n_pending]
            if kinds[key] == _SEGMENT:
                distance = segment_distance(point, segments[key, 0:2], segments[key, 2:4])[0]
            elif known_at[key] == query:
                distance = known[key]
            else:
                return 0, key
            # insert (distance, key) into the sorted best, keeping count
            position = min(found, count - 1)
            if found == count and (distance > best_d[position] or (
                    distance == best_d[position] and key > best_k[position])):
                continue
            while position > 0 and (distance < best_d[position - 1] or (
                    distance == best_d[position - 1] and key < best_k[position - 1])):
                best_d[position], best_k[position] = best_d[position - 1], best_k[position - 1]
                position -= 1
            best_d[position], best_k[position] = distance, key
            found = min(found + 1, count)
        border = min(px - (cx - r) * cell, (cx + r + 1) * cell - px, py - (cy - r) * cell, (cy + r + 1) * cell - py)
        if found == count and best_d[count - 1] < border * (1.0 - _ROUNDING):
            break
    return found, -1


@kernel
def _keys_along_path(path, cell, boxes, cell_x, cell_y, heads, entry_key, entry_next, state, seen, hit, out):
    """Keys whose box a polyline meets, into ``out``; returns how many.

    Column by column, the cells each segment passes through (widened by
    rounding) give the keys filed there; of those, the boxes the segment
    itself meets are kept.
    """
    found_stamp = state[0].stamp + 1
    state[0].stamp = found_stamp
    n = 0
    for s in range(path.shape[0] - 1):
        ax, ay, bx, by = path[s, 0], path[s, 1], path[s + 1, 0], path[s + 1, 1]
        stamp = state[0].stamp + 1  # keys tested against this segment
        state[0].stamp = stamp
        meet_slack = 1e-9 * (1.0 + abs(ax) + abs(ay) + abs(bx) + abs(by))
        first, last = column_span(ax, bx, 0.0, cell)
        for ix in range(first, last + 1):
            bottom, top = column_rows(ax, ay, bx, by, ix, 0.0, 0.0, cell)
            for iy in range(bottom, top + 1):
                slot = _table_slot(cell_x, cell_y, heads, ix, iy)
                entry = heads[slot] if heads[slot] != _UNUSED else _END
                while entry != _END:
                    key = entry_key[entry]
                    entry = entry_next[entry]
                    if hit[key] == found_stamp or seen[key] == stamp:
                        continue
                    seen[key] = stamp
                    if segment_meets_box(ax, ay, bx, by, boxes[key], meet_slack):
                        hit[key] = found_stamp
                        out[n] = key
                        n += 1
    return n


@kernel
def _passed_through(path, eps, cell, boxes, segments, kinds, cell_x, cell_y, heads, entry_key, entry_next, state,
                  seen, hit, out, status):
    """``_keys_along_path`` into ``out`` (sorted), and for each key found a status into ``status``; returns how many.

    Status 1: a forced split (the path meets the key's segment, both of its
    ends farther than ``eps``); 0: none; -1: for the caller to decide (no
    segment filed, or a sign not certain).
    """
    n = _keys_along_path(path, cell, boxes, cell_x, cell_y, heads, entry_key, entry_next, state, seen, hit, out)
    out[:n] = np.sort(out[:n])
    ends = np.empty((2, 2))
    ends[0], ends[1] = path[0], path[path.shape[0] - 1]
    for i in range(n):
        key = out[i]
        status[i] = -1
        if kinds[key] == _SEGMENT:
            near = segment_distance(ends, segments[key, 0:2], segments[key, 2:4])
            if near[0] <= eps or near[1] <= eps:
                status[i] = 0
            else:
                status[i] = polyline_crossing(path, segments[key])
    return n


class GridIndex:
    """Order keys of 2-D bounding boxes, filed by the grid cells the boxes overlap.

    Parameters
    ----------
    cell : float
        Side of a cell [m].

    Keys are non-negative integers (the arrays indexed by key grow to the
    largest one filed).
    """

    #: The arrays indexed by key: dtype, shape of a row, initial value.
    _KEYED = {"_boxes": (np.float64, (4,), 0.0), "_segments": (np.float64, (4,), 0.0),
              "_spans": (np.int64, (4,), 0), "_kinds": (np.int64, (), _ABSENT),
              "_known": (np.float64, (), 0.0), "_known_at": (np.int64, (), 0), "_seen": (np.int64, (), 0),
              "_hit": (np.int64, (), 0), "_pending_bound": (np.float64, (), 0.0),
              "_pending_key": (np.int64, (), 0), "_out": (np.int64, (), 0), "_status": (np.int64, (), 0)}

    def __init__(self, cell: float = CELL_SIZE):
        self.cell = float(cell)
        self._cell_x = np.zeros(64, dtype=np.int64)
        self._cell_y = np.zeros(64, dtype=np.int64)
        self._heads = np.full(64, _UNUSED, dtype=np.int64)
        self._entry_key = np.zeros(0, dtype=np.int64)
        self._entry_next = np.zeros(0, dtype=np.int64)
        # the kernels read and write ``state[0].free``: numba on a structured array, numpy on a record array (a view
        # of it, whose attribute access numba's dispatch and Python's calls would pay for at every call)
        self._state = np.zeros(1, dtype=STATE) if COMPILED else np.zeros(1, dtype=STATE).view(np.recarray)
        counters = self._state[0]  # (a structured scalar: a view, written through)
        counters["free"], counters["x_lo"], counters["y_lo"], counters["x_hi"], counters["y_hi"] = (
            _END, _FAR, _FAR, -_FAR, -_FAR)
        for name, (dtype, shape, fill) in self._KEYED.items():
            setattr(self, name, np.full((16, *shape), fill, dtype=dtype))
        self._best_d, self._best_k = np.zeros(0), np.zeros(0, dtype=np.int64)
        self._query = 0

    def __len__(self) -> int:
        return int(self._state[0]["n_keys"])

    def _grow_keys(self, size: int) -> None:
        for name, (dtype, shape, fill) in self._KEYED.items():
            old = getattr(self, name)
            grown = np.full((size, *shape), fill, dtype=dtype)
            grown[:len(old)] = old
            setattr(self, name, grown)

    def _reserve(self, cells: int) -> None:
        """Room for ``cells`` more entries and cells in use (the pool and the table double as needed)."""
        counters = self._state[0]  # (a record: a view, written through)
        if counters["n_free"] < cells:
            old = len(self._entry_key)
            size = max(2 * old, old + cells, 256)
            self._entry_key = np.concatenate([self._entry_key, np.zeros(size - old, dtype=np.int64)])
            # the new entries, linked in order, go before the free ones left
            links = np.arange(old + 1, size + 1, dtype=np.int64)
            links[-1] = counters["free"]
            self._entry_next = np.concatenate([self._entry_next, links])
            counters["free"] = old
            counters["n_free"] += size - old
        size = len(self._heads)
        while 2 * (counters["n_cells"] + cells) > size:
            size *= 2
        if size > len(self._heads):
            new = (np.zeros(size, dtype=np.int64), np.zeros(size, dtype=np.int64),
                   np.full(size, _UNUSED, dtype=np.int64))
            _rehash(self._cell_x, self._cell_y, self._heads, *new)
            self._cell_x, self._cell_y, self._heads = new

    def insert(self, key: int, bounds, segment=None) -> None:
        """File ``key`` under every cell its box (min x, min y, max x, max y) overlaps.

        ``segment`` (start x, start y, end x, end y), when given, is the
        primitive itself, a line segment: the closest query then computes its
        distance (the kernel :func:`~cmaplib.geometry.segments.segment_distance`)
        and :meth:`crossings` decides whether a path passes through it.
        """
        key = int(key)
        if key < 0:
            raise ValueError(f"grid index: keys are non-negative integers, got {key}")
        if key >= len(self._kinds):
            self._grow_keys(max(2 * len(self._kinds), key + 1))
        if self._kinds[key] != _ABSENT:
            raise ValueError(f"grid index: key {key} is filed already")
        x0, y0, x1, y1 = (float(b) for b in bounds)
        kind, segment = (_BOX, (x0, y0, x1, y1)) if segment is None else (
            _SEGMENT, tuple(float(c) for c in segment))
        for _ in range(2):  # (once more after growing the arrays)
            needed = _insert_key(key, x0, y0, x1, y1, segment, kind, self.cell, self._boxes, self._spans,
                           self._segments, self._kinds, self._cell_x, self._cell_y, self._heads,
                           self._entry_key, self._entry_next, self._state)
            if not needed:
                return
            self._reserve(int(needed))  # (new arrays, then the second attempt files it)

    def remove(self, key: int) -> None:
        """Take ``key`` out of every cell it was filed under."""
        key = int(key)
        if not 0 <= key < len(self._kinds) or self._kinds[key] == _ABSENT:
            raise KeyError(key)
        _remove_key(key, self._spans[key], self._cell_x, self._cell_y, self._heads, self._entry_key,
                self._entry_next, self._state)
        self._kinds[key] = _ABSENT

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
            ``distance(key) -> float``, the exact distance of a primitive;
            called at most once per key, and only for keys filed without
            a segment.
        """
        if not len(self) or count < 1:
            return []
        if len(self._best_d) != count:
            self._best_d, self._best_k = np.zeros(count), np.zeros(count, dtype=np.int64)
        self._query += 1
        px, py = float(point[0]), float(point[1])
        while True:
            found, need = _closest(px, py, self.cell, self._boxes, self._segments, self._kinds, self._known,
                                   self._known_at, self._query, self._cell_x, self._cell_y, self._heads,
                                   self._entry_key, self._entry_next, self._state, self._seen,
                                   self._pending_bound, self._pending_key, self._best_d, self._best_k)
            if need < 0:
                return list(zip(self._best_d[:found].tolist(), self._best_k[:found].tolist()))
            self._known[need] = float(distance(int(need)))
            self._known_at[need] = self._query

    def crossings(self, path: np.ndarray, eps: float) -> tuple[list[int], list[int]]:
        """Keys the path passes through (4.2.4), decided where the key was filed with its segment.

        A path passes through a primitive when it meets it while both of the
        path's ends are farther than ``eps`` from it. For a key filed with its
        segment this is decided here: the ends' distances by the kernel the
        line primitive uses, the meeting by the signs of orientation
        determinants, each certain beyond a relative error bound (as exact as
        a robust predicate); where a sign is not certain, or the key has no
        segment, the key is left to the caller.

        Returns
        -------
        passed, undecided : sorted lists of keys among :meth:`along`'s
        """
        if not len(self):
            return [], []
        n = _passed_through(self._path(path), float(eps), self.cell, self._boxes, self._segments, self._kinds,
                          self._cell_x, self._cell_y, self._heads, self._entry_key, self._entry_next,
                          self._state, self._seen, self._hit, self._out, self._status)
        if not n:
            return [], []
        keys, status = self._out[:n].tolist(), self._status[:n].tolist()
        return [k for k, s in zip(keys, status) if s == 1], [k for k, s in zip(keys, status) if s == -1]

    def along(self, path: np.ndarray) -> set[int]:
        """Keys whose box a polyline meets (all of them, and perhaps a few within rounding of it).

        The cells each segment passes through give the keys filed there;
        of those, the boxes the segment itself meets are kept (a clip of the
        segment to the box widened by rounding).

        Parameters
        ----------
        path : ndarray, shape (k, 2)
        """
        if not len(self):
            return set()
        n = _keys_along_path(self._path(path), self.cell, self._boxes, self._cell_x, self._cell_y, self._heads,
                   self._entry_key, self._entry_next, self._state, self._seen, self._hit, self._out)
        return set(self._out[:n].tolist())

    @staticmethod
    def _path(path) -> np.ndarray:
        return np.ascontiguousarray(path, dtype=np.float64).reshape(-1, 2)
