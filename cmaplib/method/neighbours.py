"""Finding the primitives an operation uses: the closest ones, and those a path passes through.

The identifier (:mod:`cmaplib.method.identify`) takes one of three neighbour
indexes; each follows the model through :meth:`changed` (called by
:meth:`cmaplib.method.model.ModelState.apply`) and answers by position in the
model's list:

- :class:`GridNeighbours` (2-D without a periodic axis): a grid of the
  primitives' bounding boxes (:mod:`cmaplib.method.grid_index`), which also decides
  the crossings of line primitives;
- :class:`ScanNeighbours` (3-D, periodic axes): a scan of the boxes, exact
  by their lower bounds, on the nearest image of the point;
- :class:`BruteNeighbours` (the reference): the distance to every primitive,
  and every primitive left for shapely to test for crossings.

All three return the same primitives, ordered by (distance, index).
"""

from __future__ import annotations

import numpy as np

from ..compiled import kernel
from .grid_index import GridIndex
from .periodic import image_distance, image_offsets

__all__ = ["N_NEIGHBOURS", "FIRST_VISITS", "GridNeighbours", "ScanNeighbours", "BruteNeighbours"]

#: Neighbours any operation of Tables 1-2 needs (up to the third closest).
N_NEIGHBOURS = 3
#: Least lower bounds the scan partitions out first; the rest is sorted only when they do not settle the query.
FIRST_VISITS = 8


class GridNeighbours:
    """The closest primitives and the path crossings from grids of the primitives' boxes (2-D, no period).

    Two grids: of every primitive, and of those of two points or more (the
    ones a forced split can divide, 4.2.4). Primitives are filed by their
    order keys (:class:`cmaplib.method.model.ModelState`).
    """

    name = "grid"

    def __init__(self, dimension: int = 2, period=None):
        if dimension != 2 or period is not None:
            raise ValueError("GridNeighbours: 2-D primitives without a periodic axis only")
        self._index = GridIndex()
        self._divisible = GridIndex()

    def changed(self, removed, old, added) -> None:
        """Follow a change: ``old`` and ``added`` are the (key, primitive) pairs it removed and added."""
        for key, primitive in old:
            self._index.remove(key)
            if primitive.n_points > 1:
                self._divisible.remove(key)
        for key, primitive in added:
            bounds, segment = primitive.bounds, _segment(primitive)
            self._index.insert(key, bounds, segment)
            if primitive.n_points > 1:
                self._divisible.insert(key, bounds, segment)

    def closest(self, state, point, count: int = N_NEIGHBOURS) -> list[int]:
        """Positions of the ``count`` closest primitives, by (distance, index) (:meth:`GridIndex.closest`)."""
        found = self._index.closest(point, count, lambda key: float(
            state.primitives[state.position(key)].distance(point)[0]))
        return [state.position(key) for _, key in found]

    def crossings(self, state, path, eps) -> tuple[list[int], list[int]]:
        """Positions of the primitives the path passes through, and of those still to test (both sorted).

        The grid decides for the line primitives (:meth:`GridIndex.crossings`)
        and leaves the others, and any too near to call, to the caller.
        """
        passed, undecided = self._divisible.crossings(path, eps)
        return [state.position(key) for key in passed], [state.position(key) for key in undecided]


class ScanNeighbours:
    """The closest primitives by a scan of lower bounds of their distances (any dimension, periodic axes).

    Exact: a primitive's distance is at least its bounding box's and, for a
    primitive with a plane (``lower_plane``: a polygon), at least its plane's.
    Primitives are visited by increasing lower bound until the next one's
    exceeds the ``count``-th best exact distance: none after it can be closer.
    For Eq. (18)'s polygon the plane's bound is its distance (its box is
    unbounded) and for a single point its box is, so few beyond ``count`` are
    visited. On a periodic axis the nearest image of the point is used.
    """

    name = "scan"
    #: Taken off the lower bounds: they are computed in another order than the distances (rounding) [m].
    SLACK = 1e-12

    def __init__(self, dimension: int = 2, period=None):
        self._dimension, self._period = dimension, period
        self._bounds = np.empty((0, 2 * dimension))
        self._planes = np.empty((0, dimension + 1))  # unit normal and offset; zeros: no plane bound

    def changed(self, removed, old, added) -> None:
        self._bounds = _apply_rows(self._bounds, removed, [primitive.bounds for _, primitive in added])
        self._planes = _apply_rows(self._planes, removed, [_plane(primitive, self._dimension)
                                                           for _, primitive in added])

    def closest(self, state, point, count: int = N_NEIGHBOURS) -> list[int]:
        if not state.primitives:
            return []
        images = point[None, :] if self._period is None else point + image_offsets(self._period)
        lower = lower_bounds(self._bounds, self._planes, np.ascontiguousarray(images, dtype=float), self.SLACK)
        # by increasing lower bound, until the next cannot beat the count-th best: the FIRST_VISITS least
        # bounds first (a partition, linear in the model), the rest sorted only if those did not settle it
        best: list[tuple[float, int]] = []
        first = min(len(lower), max(FIRST_VISITS, count))
        head = np.argpartition(lower, first - 1)[:first] if first < len(lower) else np.arange(len(lower))
        for group in (head[np.argsort(lower[head], kind="stable")], None):
            if group is None:  # (every bound left is at least the head's greatest)
                if first == len(lower) or (len(best) == count and lower[head].max() > best[-1][0]):
                    break
                rest = np.setdiff1d(np.arange(len(lower)), head, assume_unique=True)
                group = rest[np.argsort(lower[rest], kind="stable")]
            for index in group.tolist():
                if len(best) == count and lower[index] > best[-1][0]:
                    return [i for _, i in best]
                distance = float(image_distance(state.primitives[index].distance, point, self._period)[0])
                if len(best) < count or (distance, index) < best[-1]:
                    best = sorted([*best, (distance, index)])[:count]
        return [i for _, i in best]

    def crossings(self, state, path, eps) -> tuple[list[int], list[int]]:
        """Every primitive of two points or more whose box meets the path's, left for the caller to test."""
        lo, hi = path.min(axis=0), path.max(axis=0)
        overlap = np.all(self._bounds[:, :2] <= hi, axis=1) & np.all(self._bounds[:, 2:] >= lo, axis=1)
        return [], [i for i in np.flatnonzero(overlap).tolist() if state.primitives[i].n_points > 1]


class BruteNeighbours:
    """The reference: the distance to every primitive, and every primitive left to test for crossings."""

    name = "brute"

    def __init__(self, dimension: int = 2, period=None):
        self._period = period

    def changed(self, removed, old, added) -> None:
        """(Nothing to follow.)"""

    def closest(self, state, point, count: int = N_NEIGHBOURS) -> list[int]:
        distances = np.array([float(image_distance(p.distance, point, self._period)[0]) for p in state.primitives])
        return [int(i) for i in np.argsort(distances, kind="stable")[:count]]

    def crossings(self, state, path, eps) -> tuple[list[int], list[int]]:
        return [], list(range(len(state.primitives)))


#: The neighbour indexes by name (``ConstraintIdentifier(neighbours=...)``).
NEIGHBOURS = {index.name: index for index in (GridNeighbours, ScanNeighbours, BruteNeighbours)}


@kernel
def lower_bounds(bounds, planes, images, slack):
    """A lower bound of each primitive's distance to the nearest of the point's images, less ``slack``.

    The larger of the distance to the primitive's box (``bounds``: its lows,
    then its highs) and to its plane (``planes``: unit normal and offset;
    zeros give 0), the least over the images.
    """
    m, d = bounds.shape[0], images.shape[1]
    lower = np.empty(m)
    for i in range(m):
        least = np.inf
        for r in range(images.shape[0]):
            gap2, dot = 0.0, 0.0
            for c in range(d):
                gap = max(bounds[i, c] - images[r, c], images[r, c] - bounds[i, d + c], 0.0)
                gap2 += gap * gap
                dot += images[r, c] * planes[i, c]
            least = min(least, max(np.sqrt(gap2), abs(dot - planes[i, d])))
        lower[i] = least - slack
    return lower


def _plane(primitive, dimension: int) -> np.ndarray:
    """(normal, offset) of the plane a primitive's distance is at least (``lower_plane``), or zeros."""
    plane = getattr(primitive, "lower_plane", None)
    return np.zeros(dimension + 1) if plane is None else np.asarray(plane, dtype=float)


def _segment(primitive):
    """A line primitive's end-points, which the grid index measures itself; None for the other kinds."""
    return (*primitive.start.tolist(), *primitive.end.tolist()) if primitive.kind == "line" else None


def _apply_rows(array: np.ndarray, removed, rows) -> np.ndarray:
    """:func:`cmaplib.method.operations.apply_change` on the rows of an array (one row per primitive)."""
    rows = np.reshape(np.asarray(rows, dtype=float), (-1, array.shape[1]))
    if not removed:
        return np.vstack([array, rows])
    first = min(removed)
    kept = np.delete(array, sorted(set(removed) - {first}), axis=0)
    if not len(rows):
        return np.delete(kept, first, axis=0)
    kept[first] = rows[0]
    return np.vstack([kept, rows[1:]])
