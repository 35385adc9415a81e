"""The model G(n) of the constraints and its error function (Section 3)."""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from math import fsum

import numpy as np

from .periodic import image_distance
from .primitives import Primitive
from .primitives.kernels import primitive_error

__all__ = ["ConstraintModel", "ModelState", "f_err", "primitive_errors", "n_combinations", "map_bytes",
           "replace_in_place"]


def primitive_errors(primitives, beta: float) -> list[float]:
    """Eq. (3) of each primitive, recomputed from its points: ``sum_i dist(prim_j, x_i) + beta * length / n_j``.

    A primitive read from a map saved without its points (:mod:`cmaplib.formats.geojson`) has its saved residual.
    """
    return [primitive_error(float(np.sum(p.distance(p.points))) if len(p.points) == p.n_points else p.residual,
                            p.length, p.n_points, beta) for p in primitives]


def f_err(primitives, alpha: float, beta: float) -> float:
    """Eq. (4): ``sum_j err_j + alpha * m``, each err_j recomputed from its points.

    This is the literal evaluation (every distance of every primitive), used
    by the reference identifier and by tests; ``fsum`` keeps it exactly rounded.
    """
    errors = primitive_errors(primitives, beta)
    return fsum(errors) + alpha * len(errors)


def n_combinations(n: int) -> int:
    """Eq. (5): the number of assignments of n points to 1..n primitives, ``sum_i i^(n-i)``."""
    return sum(i ** (n - i) for i in range(1, n + 1))


def map_bytes(primitives) -> dict[str, int]:
    """Map size (Section 4.2): the paper's accounting and ours [bytes].

    Returns
    -------
    dict
        ``paper``: 48 per line, 56 per arc, 72 per cubic (Section 4.2);
        ``ours``: the float64 parameters we store per primitive (``params``).
    """
    return {
        "paper": int(sum(p.paper_nbytes for p in primitives)),
        "ours": int(sum(p.nbytes for p in primitives)),
    }


@dataclass(frozen=True)
class ConstraintModel:
    """G(n) of Eq. (1): the primitives, each holding its assigned points.

    Parameters
    ----------
    primitives : tuple of Primitive
    alpha, beta : float
        Penalties of Eq. (4) and Eq. (3).
    """

    primitives: tuple[Primitive, ...]
    alpha: float
    beta: float

    @property
    def m(self) -> int:
        """Number of primitives, qual_num of Eq. (11)."""
        return len(self.primitives)

    @property
    def n(self) -> int:
        """Number of constrained points assigned."""
        return int(sum(p.n_points for p in self.primitives))

    @property
    def f_err(self) -> float:
        """Eq. (4), evaluated literally."""
        return f_err(self.primitives, self.alpha, self.beta)

    @property
    def points(self) -> np.ndarray:
        """All assigned points, shape (n, d) (an empty model has d = 2)."""
        if not self.primitives:
            return np.empty((0, 2))
        return np.vstack([p.points for p in self.primitives])

    def counts_by_kind(self) -> dict[str, int]:
        """Number of primitives of each kind."""
        counts: dict[str, int] = {}
        for p in self.primitives:
            counts[p.kind] = counts.get(p.kind, 0) + 1
        return counts

    def distance(self, points, period=None, metric: str = "distance") -> np.ndarray:
        """``min_j dist(prim_j, x)`` for each point (inf for an empty model) [m].

        ``period`` (see :mod:`cmaplib.method.periodic`) measures through each
        point's nearest image on the periodic axes; ``metric`` names the
        primitives' distance method (``"polygon_distance"`` for the bounded
        distance of a planar polygon).
        """
        d = self.primitives[0].dimension if self.primitives else np.shape(points)[-1]
        points = np.reshape(points, (-1, d)).astype(float)
        best = np.full(len(points), np.inf)
        for p in self.primitives:
            np.minimum(best, image_distance(getattr(p, metric), points, period), out=best)
        return best

    def map_bytes(self) -> dict[str, int]:
        """See :func:`map_bytes`."""
        return map_bytes(self.primitives)


class ModelState:
    """G(n) as the identifier changes it: the primitives, their err_j, order keys, and a neighbour index.

    One :meth:`apply` makes a change (:class:`cmaplib.method.operations.Change`) to
    all of them, so they stay in step.

    Parameters
    ----------
    beta : float
        Eq. (3)'s length penalty, for the cached err_j.
    neighbours : object
        A neighbour index (:mod:`cmaplib.method.neighbours`), told of every change.

    Attributes
    ----------
    primitives : list of Primitive
    errors : list of float
        err_j of each primitive (Eq. 3).
    keys : list of int
        Order keys: increasing along ``primitives``, kept by a primitive
        while it keeps its place (the neighbour index files primitives by key).
    changes : int
        Changes applied so far.
    stamp : dict
        Key -> ``changes`` when the primitive of that key was last added.
    """

    def __init__(self, beta: float, neighbours):
        self.beta = beta
        self.neighbours = neighbours
        self.primitives: list = []
        self.errors: list[float] = []
        self.keys: list[int] = []
        self.changes = 0
        self.stamp: dict[int, int] = {}  # key -> the number of changes made when it was last added
        self._next_key = 0

    def apply(self, change) -> None:
        """Make ``change``: the first added primitive takes the place, and so the key, of the lowest removed one."""
        removed, added = change.removed, change.added
        keys = [self.keys[min(removed)]] if removed and added else []
        fresh = len(added) - len(keys)
        keys.extend(range(self._next_key, self._next_key + fresh))
        self._next_key += fresh
        old = [(self.keys[i], self.primitives[i]) for i in removed]
        replace_in_place(self.errors, removed, [p.error(self.beta) for p in added])
        replace_in_place(self.keys, removed, keys)
        replace_in_place(self.primitives, removed, added)
        self.changes += 1
        for key in keys:
            self.stamp[key] = self.changes
        self.neighbours.changed(removed, old, list(zip(keys, added)))

    def position(self, key: int) -> int:
        """Index in ``primitives`` of the primitive with order key ``key``."""
        return bisect.bisect_left(self.keys, key)

    def f_err(self, alpha: float) -> float:
        """Eq. (4) from the cached err_j."""
        return fsum(self.errors) + alpha * len(self.errors)


def replace_in_place(items: list, removed, added) -> None:
    """Remove the items at the indices ``removed`` and put ``added`` in their place (``operations.Change``'s order).

    The identifier's cached values per primitive (err_j, order keys) follow
    its model with this.
    """
    if not removed:
        items.extend(added)
        return
    first = min(removed)
    for index in sorted(removed, reverse=True):
        if index != first:
            del items[index]
    if added:
        items[first] = added[0]
        items.extend(added[1:])
    else:
        del items[first]
