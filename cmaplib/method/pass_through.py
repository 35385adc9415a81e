"""The forced split's rule (4.1.1, 4.2.4): when the robot's path passes through a primitive.

A path passes through a primitive when it meets the primitive while both of
the path's ends lie farther than ``eps`` from it (a path that ends on the
primitive only touched the constraint it models). Only a 2-D primitive of two
points or more can be passed through: it is what a forced split divides.

This module is the rule's one statement, in shapely's exact predicates:
:func:`passed` for one path against some primitives (the identifier's forced
splits), :class:`PathIndex` for some primitives against every recorded path
(the refinement, which must not undo a forced split). The neighbour grid
decides the certain cases for line segments with the same rule, compiled
(:meth:`cmaplib.method.grid_index.GridIndex.crossings`, tested equal to
:func:`passed`), and leaves the rest to :func:`passed`.
"""

from __future__ import annotations

import numpy as np
import shapely

__all__ = ["can_be_passed", "path_ends", "passed", "PathIndex"]


def can_be_passed(primitive) -> bool:
    """Whether a path can pass through ``primitive``: a 2-D primitive of two points or more."""
    return primitive.n_points >= 2 and primitive.dimension == 2


def path_ends(path: np.ndarray) -> np.ndarray:
    """The first and the last vertex of a polyline (2, 2)."""
    return path[::len(path) - 1]


def passed(primitives, candidates, travelled, ends, eps: float) -> list[int]:
    """The ``candidates`` (indices into ``primitives``) that the path ``travelled`` passes through, in their order.

    Parameters
    ----------
    primitives : sequence of Primitive
    candidates : sequence of int
    travelled : shapely.LineString
        The path.
    ends : ndarray, shape (2, 2)
        Its first and last vertex (:func:`path_ends`).
    eps : float
        The positioning uncertainty [m] (Eq. 2).
    """
    candidates = [i for i in candidates if can_be_passed(primitives[i])]
    if not candidates:
        return []
    meets = shapely.intersects([primitives[i].geometry for i in candidates], travelled).tolist()
    return [i for i, meet in zip(candidates, meets) if meet and not np.any(primitives[i].distance(ends) <= eps)]


class PathIndex:
    """The robot's recorded paths, for "does any of them pass through one of these primitives".

    It grows as paths are added and is never rebuilt whole: the paths sit in
    a few shapely STRtrees of sizes that are powers of two (Bentley and
    Saxe's logarithmic method: adding a batch merges the trees no larger
    than it), so a path is put into a tree O(log n) times over a run and a
    query asks O(log n) trees.

    Parameters
    ----------
    paths : sequence of array_like, optional
        Paths to start with (polylines (k, 2); those of fewer than two
        vertices are left out).
    """

    def __init__(self, paths=()):
        self._levels = []  # (paths, their linestrings, their ends, the tree of the linestrings), largest first
        self._pending = []
        self.extend(paths)

    def __len__(self) -> int:
        return sum(len(level[0]) for level in self._levels) + len(self._pending)

    def add(self, path) -> None:
        """Record one path (kept for the next query; one of fewer than two vertices is left out)."""
        if path is None:
            return
        path = np.asarray(path, dtype=float).reshape(-1, 2)
        if len(path) >= 2:
            self._pending.append(path)

    def extend(self, paths) -> None:
        """Record several paths (:meth:`add`)."""
        for path in paths or ():
            self.add(path)

    def _settle(self) -> None:
        """Put the pending paths into the trees, merging each level no larger than what it is merged with."""
        if not self._pending:
            return
        batch, self._pending = self._pending, []
        while self._levels and len(self._levels[-1][0]) <= len(batch):
            batch = self._levels.pop()[0] + batch
        which = np.repeat(np.arange(len(batch)), [len(p) for p in batch])
        lines = shapely.linestrings(np.vstack(batch), indices=which)
        ends = [path_ends(p) for p in batch]
        self._levels.append((batch, lines, ends, shapely.STRtree(lines)))

    def passes_any(self, primitives, eps: float) -> bool:
        """Whether a recorded path passes through any of ``primitives`` (the rule of this module)."""
        self._settle()
        for primitive in primitives:
            if not can_be_passed(primitive):
                continue
            for _, _, ends, tree in self._levels:
                for i in tree.query(primitive.geometry, predicate="intersects").tolist():
                    if not np.any(primitive.distance(ends[i]) <= eps):
                        return True
        return False
