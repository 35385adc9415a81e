"""Beyond the paper: the operations applied away from the newest point, keeping the objective (Eq. 4).

The greedy argmin of Eq. (7) tries its operations only around the newest
point. Points that arrive far apart stay single primitives, and when a
primitive later forms beside them nothing revisits them. :func:`refine`
keeps the paper's objective, primitives and kinds of operation, and applies
them anywhere in the model:

- *merge* a primitive with a neighbour into one primitive of each enabled
  kind (4.2.3; a single point merged into its neighbour is the absorb of a
  join, 4.2.2);
- *split* a primitive at its largest deviation into two of each enabled
  kind (4.2.4);

and applies a change only when it lowers f_err (Eq. 4) by more than
``GAIN_TOLERANCE``, the steepest first, until no move of a primitive in the
work set lowers it. Every applied change lowers f_err, so refinement
terminates and never raises it. A change whose primitives a recorded path of
the robot passes through (the forced split's rule, 4.2.4: the path meets the
primitive and both its ends lie farther than eps from it) is not applied, so
refinement never undoes a forced split. A primitive's neighbours are the closest
primitives (the identifier's neighbour index) to its two ends.

The identifier runs it every ``refine`` points (``ConstraintIdentifier(refine=k)``)
on the primitives added since the last refinement (each applied change adds
its new primitives and their neighbours to the work), the whole model the
first time and at the end of the stream; a primitive whose neighbourhood has
not changed since it last had no improving move is not tried again (exact:
``settled``). docs/decisions.md, "Refinement".
"""

from __future__ import annotations

import heapq

import numpy as np
import shapely

from .operations import Change
from .primitives import PRIMITIVE_TYPES
from .scoring import error_lower_bound, fit_error

__all__ = ["GAIN_TOLERANCE", "NEIGHBOURS", "refine", "moves"]

#: A change is applied when it lowers f_err by more than this: the sums of err_j (plain, in the
#: change's order) are exact to far less, so every applied change lowers the literal f_err too.
GAIN_TOLERANCE = 1e-12
#: Closest primitives looked up around each end of a primitive.
NEIGHBOURS = 4
#: Most neighbours merged with a primitive at once (the nearest first).
MERGE_MOST = 4


def refine(state, kinds, alpha: float, beta: float, keys=None, paths=None, eps: float = 0.0,
           settled=None) -> int:
    """Apply the best improving merge or split of each primitive of the work set until none improves.

    Parameters
    ----------
    state : ModelState
        The identifier's model state (its neighbour index answers the
        closest-primitive queries); changed in place, by ``state.apply``.
    kinds : sequence of str
        The enabled primitive kinds.
    alpha, beta : float
        Eq. (4) and Eq. (3).
    keys : iterable of int, optional
        Order keys of the primitives to start from (the work set; each
        applied change adds its new primitives and their neighbours);
        every primitive by default.
    paths : sequence of ndarray, optional
        The robot's paths so far (polylines); a change whose primitives one
        passes through is not applied.
    eps : float
        Of the forced split's rule.
    settled : dict, optional
        Kept by the caller across refinements: key -> (``state.changes``,
        neighbour keys) when the primitive had no improving move. Its moves
        depend only on it and those neighbours, so while none of them has
        changed since (``state.stamp``) and its neighbours are the same, it
        is not tried again (exact).

    Returns
    -------
    int
        The number of changes applied.
    """
    alive = set(state.keys)
    start = alive if keys is None else {k for k in keys if k in alive}
    heap = sorted(start)
    queued = set(heap)
    crossed = _PathTest(paths, eps)
    applied = 0
    while heap:
        key = heapq.heappop(heap)
        queued.discard(key)
        index = state.position(key)
        if index >= len(state.keys) or state.keys[index] != key:
            continue  # (removed by an earlier change)
        others = _neighbours(state, index)
        near = tuple(state.keys[i] for i in others)
        if settled is not None and key in settled:
            since, was = settled[key]
            if was == near and all(state.stamp[k] <= since for k in (key, *near)):
                continue  # (nothing it depends on has changed since it had no improving move)
        candidates = [(gain, k, removed, parts) for k, (gain, removed, parts)
                      in enumerate(moves(state, index, kinds, alpha, beta, others)) if gain < -GAIN_TOLERANCE]
        change = None
        for _, _, removed, parts in sorted(candidates, key=lambda c: c[:2]):  # the steepest first
            added = tuple(PRIMITIVE_TYPES[kind].from_arrays(points, directions) for kind, points, directions in parts)
            if not crossed(added):
                change = Change(removed, added)
                break
        if change is None:
            if settled is not None:
                settled[key] = (state.changes, near)
            continue
        state.apply(change)
        applied += 1
        # the new primitives, and what is near them, may improve again
        first = min(removed)
        fresh = [state.keys[first]] + state.keys[len(state.keys) - len(parts) + 1:]
        near = {state.keys[i] for k in fresh for i in _neighbours(state, state.position(k))}
        for k in sorted(set(fresh) | near):
            if k not in queued:
                heapq.heappush(heap, k)
                queued.add(k)
    return applied


def moves(state, index: int, kinds, alpha: float, beta: float, others=None):
    """Every merge and split of the primitive at ``index``: (change of f_err, removed indices, parts).

    The merges: the primitive with its nearest neighbour, with the nearest
    two, and so on up to ``MERGE_MOST`` (nearest first, :func:`_neighbours`;
    several at once, since a run of single points along a constraint merges
    only all together: two points ``d`` apart merge only when
    ``beta d / 2 < alpha``), each into one primitive of each kind. The
    split: at its largest deviation into two of each kind. ``parts`` are
    (kind, points, directions) of the primitives the change adds; the
    change of f_err is Eq. (4)'s, from the model's cached err_j (added err_j
    summed, minus the removed, plus alpha times the change in the number of
    primitives).
    """
    primitive = state.primitives[index]
    held = state.errors[index]
    others = _neighbours(state, index) if others is None else others
    points, directions, removed, used = primitive.points, primitive.directions, held, [index]
    for other in others[:MERGE_MOST]:
        points = np.concatenate([points, state.primitives[other].points])
        directions = np.concatenate([directions, state.primitives[other].directions])
        removed += state.errors[other]
        used.append(other)
        saved = removed + alpha * (len(used) - 1)
        for kind in kinds:
            if _lower_bound(kind, points, beta) - saved >= -GAIN_TOLERANCE:
                continue  # (it cannot lower f_err: not fitted)
            yield _error(kind, points, directions, beta) - saved, tuple(sorted(used)), ((kind, points, directions),)
    if primitive.n_points >= 2:
        # an end point (in order along the primitive) handed to a neighbour, each keeping its kind
        order = np.argsort(primitive.parameter(primitive.points), kind="stable")
        for end in (int(order[0]), int(order[-1])):
            rest = np.arange(primitive.n_points) != end
            kept = (primitive.kind, primitive.points[rest], primitive.directions[rest])
            kept_error = _error(*kept, beta)
            for other in others:
                neighbour = state.primitives[other]
                joined = (neighbour.kind, np.concatenate([neighbour.points, primitive.points[end:end + 1]]),
                          np.concatenate([neighbour.directions, primitive.directions[end:end + 1]]))
                gain = kept_error + _error(*joined, beta) - held - state.errors[other]
                removed = tuple(sorted((index, other)))
                yield gain, removed, (kept, joined) if removed[0] == index else (joined, kept)
        order, cut = primitive.split_order()
        first, second = order[: int(cut) + 1], order[int(cut) + 1:]
        for kind in kinds:
            parts = tuple((kind, primitive.points[p], primitive.directions[p]) for p in (first, second))
            gain = sum(_error(*part, beta) for part in parts) - held + alpha
            yield gain, (index,), parts


class _PathTest:
    """Whether a recorded path passes through any of some primitives (the forced split's rule, 4.2.4)."""

    def __init__(self, paths, eps: float):
        paths = [np.asarray(p, dtype=float) for p in (paths or ()) if p is not None and len(p) >= 2]
        self.eps = eps
        self.ends = [p[::len(p) - 1] for p in paths]
        self.lines = self.tree = None
        if paths:  # (paths of any lengths: one array of vertices, and the path each belongs to)
            which = np.repeat(np.arange(len(paths)), [len(p) for p in paths])
            self.lines = shapely.linestrings(np.vstack(paths), indices=which)
            self.tree = shapely.STRtree(self.lines)

    def __call__(self, primitives) -> bool:
        if self.tree is None:
            return False
        for primitive in primitives:
            if primitive.n_points < 2 or primitive.dimension != 2:
                continue
            for i in self.tree.query(primitive.geometry, predicate="intersects").tolist():
                if not np.any(primitive.distance(self.ends[i]) <= self.eps):
                    return True
        return False


def _lower_bound(kind: str, points: np.ndarray, beta: float) -> float:
    """A lower bound of the err_j of any primitive of ``kind`` fitted to the points (0 where none is known)."""
    code = PRIMITIVE_TYPES[kind].code
    return 0.0 if code is None else float(error_lower_bound(code, points, beta))


def _error(kind: str, points: np.ndarray, directions: np.ndarray, beta: float) -> float:
    """err_j (Eq. 3) of a primitive of ``kind`` fitted to the points, without building it where compiled."""
    code = PRIMITIVE_TYPES[kind].code
    points, directions = np.ascontiguousarray(points), np.ascontiguousarray(directions)
    if code is not None:
        return float(fit_error(code, points, directions, beta))
    return PRIMITIVE_TYPES[kind].from_arrays(points, directions).error(beta)


def _neighbours(state, index: int) -> list[int]:
    """Indices of the primitives closest to the ends of the primitive at ``index`` (not it), nearest first.

    ``NEIGHBOURS`` around each end (the point itself for a single point),
    ordered by their rank in the closer of the two lists, then by index.
    """
    primitive = state.primitives[index]
    if primitive.n_points == 1:
        probes = (0,)
    else:
        order = np.argsort(primitive.parameter(primitive.points), kind="stable")
        probes = (int(order[0]), int(order[-1]))
    ranked: dict[int, int] = {}
    for probe in probes:
        for rank, other in enumerate(state.neighbours.closest(state, primitive.points[probe], NEIGHBOURS)):
            if other != index and rank < ranked.get(other, NEIGHBOURS):
                ranked[other] = rank
    return sorted(ranked, key=lambda other: (ranked[other], other))
