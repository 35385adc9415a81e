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
import itertools
from collections import namedtuple

import numpy as np

from ..compiled import kernel
from .operations import Change
from .pass_through import PathIndex
from .primitives import PRIMITIVE_TYPES
from .scoring import error_lower_bound, fit_error, fit_error_within

__all__ = ["GAIN_TOLERANCE", "NEIGHBOURS", "refine", "moves", "move_gains", "Mover", "Neighbourhood", "MoveTerms"]

#: A change is applied when it lowers f_err by more than this: the sums of err_j (plain, in the
#: change's order) are exact to far less, so every applied change lowers the literal f_err too.
GAIN_TOLERANCE = 1e-12
#: Closest primitives looked up around each end of a primitive.
NEIGHBOURS = 4
#: Most neighbours merged with a primitive at once (the nearest first).
MERGE_MOST = 4
#: Slack of a fit's budget for rounding [m]: a fit is abandoned (the move scored inf) only when its err_j
#: is sure to exceed, by this much, what would still let the move lower f_err.
BUDGET_SLACK = 1e-9

Mover = namedtuple("Mover", "code points directions error ends order cut")
Mover.__doc__ = """What :func:`move_gains` scores the moves of: the primitive's kind ``code``, its ``points`` and
``directions``, its err_j ``error`` (Eq. 3), the rows of its two ``ends`` (the handovers) and its split
(``split_order``'s ``order`` and ``cut``)."""
Neighbourhood = namedtuple("Neighbourhood", "points directions offsets codes errors")
Neighbourhood.__doc__ = """The mover's neighbours, nearest first: their ``points`` and ``directions`` one after
another (neighbour r's rows ``offsets[r]:offsets[r + 1]``), their kind ``codes`` and their err_j ``errors``."""
MoveTerms = namedtuple("MoveTerms", "kinds merge_most alpha beta tolerance")
MoveTerms.__doc__ = """What the moves may build and what they are judged by: the ``kinds``' codes, the most
neighbours merged at once (``merge_most``), ``alpha`` and ``beta`` (Eq. 3-4), and the least gain applied
(``tolerance``, ``GAIN_TOLERANCE``)."""


def refine(state, kinds, alpha: float, beta: float, keys=None, paths=None, eps: float = 0.0,
           settled=None, compiled: bool = False) -> int:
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
    paths : PathIndex or sequence of ndarray, optional
        The robot's paths so far (polylines); a change whose primitives one
        passes through (:mod:`cmaplib.method.pass_through`) is not applied.
    eps : float
        Of the forced split's rule.
    settled : dict, optional
        Kept by the caller across refinements: key -> (``state.changes``,
        neighbour keys) when the primitive had no improving move. Its moves
        depend only on it and those neighbours, so while none of them has
        changed since (``state.stamp``) and its neighbours are the same, it
        is not tried again (exact).
    compiled : bool
        Score a primitive's moves with the kernel :func:`move_gains` where
        the kinds involved are 2-D ones (the same gains, to the bit, as
        :func:`moves`, which scores them otherwise); only the applied change
        is built.

    Returns
    -------
    int
        The number of changes applied.
    """
    alive = set(state.keys)
    start = alive if keys is None else {k for k in keys if k in alive}
    heap = sorted(start)
    queued = set(heap)
    recorded = paths if isinstance(paths, PathIndex) else PathIndex(paths)
    applied = 0
    while heap:
        key = heapq.heappop(heap)
        queued.discard(key)
        index = state.position(key)
        if index >= len(state.keys) or state.keys[index] != key:
            continue  # (removed by an earlier change)
        ends = _ends(state.primitives[index])
        others = _neighbours(state, index, ends)
        near = tuple(state.keys[i] for i in others)
        if settled is not None and key in settled:
            since, was = settled[key]
            if was == near and all(state.stamp[k] <= since for k in (key, *near)):
                continue  # (nothing it depends on has changed since it had no improving move)
        gains = _gains(state, index, kinds, alpha, beta, others, ends, compiled)
        change = None
        for k in sorted(np.flatnonzero(gains < -GAIN_TOLERANCE).tolist(), key=lambda k: (gains[k], k)):
            # the steepest first: the k-th proposal built
            removed, parts = next(itertools.islice(_proposals(state, index, kinds, alpha, others, ends), k, None))[2:]
            added = tuple(PRIMITIVE_TYPES[kind].from_arrays(points, directions) for kind, points, directions in parts)
            if not recorded.passes_any(added, eps):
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
    """Every merge, handover and split of the primitive at ``index``: (change of f_err, removed indices, parts).

    The merges: the primitive with its nearest neighbour, with the nearest
    two, and so on up to ``MERGE_MOST`` (nearest first, :func:`_neighbours`;
    several at once, since a run of single points along a constraint merges
    only all together: two points ``d`` apart merge only when
    ``beta d / 2 < alpha``), each into one primitive of each kind. The
    handovers: an end point of the primitive (in order along it) given to a
    neighbour, each keeping its kind. The split: at its largest deviation
    into two of each kind. ``parts`` are (kind, points, directions) of the
    primitives the change adds; the change of f_err is Eq. (4)'s, from the
    model's cached err_j (added err_j summed, minus the removed, plus alpha
    times the change in the number of primitives), inf for a merge whose
    lower bound (:func:`cmaplib.method.scoring.error_lower_bound`) shows it cannot
    lower f_err (not fitted). The literal scoring of :func:`move_gains`'s
    gains, in the same order.
    """
    own_error = state.errors[index]
    others = _neighbours(state, index) if others is None else others
    last_kept = kept_error = None  # (an end's handovers share its kept part, fitted once)
    for action, removed_error, removed, parts in _proposals(state, index, kinds, alpha, others,
                                                            _ends(state.primitives[index])):
        if action == "merge_neighbours":
            (kind, points, directions), = parts
            if _lower_bound(kind, points, beta) - removed_error >= -GAIN_TOLERANCE:
                yield np.inf, removed, parts  # (it cannot lower f_err: not fitted)
            else:
                budget = removed_error - GAIN_TOLERANCE + BUDGET_SLACK
                yield _error(kind, points, directions, beta, budget) - removed_error, removed, parts
        elif action == "handover":
            kept, joined = parts if removed[0] == index else parts[::-1]
            if kept is not last_kept:
                last_kept, kept_error = kept, _error(*kept, beta)
            budget = own_error + removed_error - kept_error - GAIN_TOLERANCE + BUDGET_SLACK
            yield kept_error + _error(*joined, beta, budget) - own_error - removed_error, removed, parts
        else:  # "split"
            budget = own_error - alpha - GAIN_TOLERANCE + BUDGET_SLACK
            added = _error(*parts[0], beta, budget)
            added = added + _error(*parts[1], beta, budget - added) if added != np.inf else np.inf
            yield added - own_error + alpha, removed, parts


def _proposals(state, index: int, kinds, alpha: float, others, ends):
    """The moves of :func:`moves`, unscored and in its order: (action, removed error, removed indices, parts).

    ``action`` is the move's key in ``operations.ACTIONS`` (``merge_neighbours``,
    ``handover``, ``split``). The removed error is what the removed
    primitives' err_j and count save for a merge (their err_j summed, nearest
    first, plus alpha per primitive fewer), the neighbour's err_j for a
    handover, None for a split; ``ends`` are :func:`_ends`'s. The arrays are
    built as they are reached.
    """
    primitive = state.primitives[index]
    points, directions, summed, used = primitive.points, primitive.directions, state.errors[index], [index]
    for other in others[:MERGE_MOST]:
        points = np.concatenate([points, state.primitives[other].points])
        directions = np.concatenate([directions, state.primitives[other].directions])
        summed += state.errors[other]
        used.append(other)
        removed_error = summed + alpha * (len(used) - 1)
        for kind in kinds:
            yield "merge_neighbours", removed_error, tuple(sorted(used)), ((kind, points, directions),)
    if primitive.n_points < 2:
        return
    for end in ends:
        rest = np.arange(primitive.n_points) != end
        kept = (primitive.kind, primitive.points[rest], primitive.directions[rest])
        for other in others:
            neighbour = state.primitives[other]
            joined = (neighbour.kind, np.concatenate([neighbour.points, primitive.points[end:end + 1]]),
                      np.concatenate([neighbour.directions, primitive.directions[end:end + 1]]))
            removed = tuple(sorted((index, other)))
            yield "handover", state.errors[other], removed, (kept, joined) if removed[0] == index else (joined, kept)
    order, cut = primitive.split_order()
    first, second = order[: int(cut) + 1], order[int(cut) + 1:]
    for kind in kinds:
        parts = tuple((kind, primitive.points[p], primitive.directions[p]) for p in (first, second))
        yield "split", None, (index,), parts


def _gains(state, index: int, kinds, alpha: float, beta: float, others, ends, compiled: bool) -> np.ndarray:
    """The gains of :func:`moves`, in its order: from :func:`move_gains` where it applies, else from ``moves``."""
    primitive = state.primitives[index]
    used = [state.primitives[i] for i in others]
    codes = [PRIMITIVE_TYPES[kind].code for kind in kinds] + [p.code for p in (primitive, *used)]
    if not compiled or any(code is None for code in codes):
        return np.array([gain for gain, _, _ in moves(state, index, kinds, alpha, beta, others)])
    order, cut = primitive.split_order() if primitive.n_points >= 2 else (np.zeros(1, dtype=np.int64), 0)
    empty = np.empty((0, primitive.dimension))
    mover = Mover(primitive.code, np.array(primitive.points), np.array(primitive.directions), state.errors[index],
                  np.array(ends, dtype=np.int64), order, int(cut))
    near = Neighbourhood(np.concatenate([p.points for p in used] or [empty]),
                         np.concatenate([p.directions for p in used] or [empty]),
                         np.array([0, *itertools.accumulate(p.n_points for p in used)], dtype=np.int64),
                         np.array(codes[len(kinds) + 1:], dtype=np.int64),
                         np.array([state.errors[i] for i in others], dtype=float))
    return move_gains(mover, near, MoveTerms(np.array(codes[:len(kinds)], dtype=np.int64), MERGE_MOST, alpha, beta,
                                             GAIN_TOLERANCE))


@kernel
def move_gains(mover, near, terms):
    """The gains of :func:`moves` (the change of Eq. 4 of each move, inf where not fitted), in its order.

    The same floating-point operations as ``moves``, compiled: merges of the
    primitive (a :class:`Mover`: its code, points and directions, its err_j)
    with its nearest one, two, ... ``terms.merge_most`` neighbours (a
    :class:`Neighbourhood`, nearest first) into each of ``terms.kinds``;
    handovers of each of its two ends to each neighbour; its split (the
    mover's ``order`` and ``cut``, ``split_order``'s) into two of each kind.
    A fit is abandoned (the move inf) once it is sure not to lower f_err
    (``fit_error_within``, with ``BUDGET_SLACK``). The records are named
    tuples, which the compiled kernel reads as it reads arrays.
    """
    code, points, directions, own_error, ends, order, cut = mover
    near_points, near_directions, offsets, near_codes, near_errors = near
    kinds, merge_most, alpha, beta, tolerance = terms
    n_kinds, n_near, n = kinds.shape[0], near_codes.shape[0], points.shape[0]
    n_merge = min(merge_most, n_near)
    gains = np.full(n_merge * n_kinds + ((2 * n_near + n_kinds) if n >= 2 else 0), np.inf)
    d = points.shape[1]
    merged = np.empty((n + offsets[n_merge], d))
    merged_directions = np.empty((n + offsets[n_merge], d))
    merged[:n], merged_directions[:n] = points, directions
    merged[n:], merged_directions[n:] = near_points[:offsets[n_merge]], near_directions[:offsets[n_merge]]
    summed = own_error
    for j in range(n_merge):
        summed += near_errors[j]
        removed_error = summed + alpha * (j + 1)
        size = n + offsets[j + 1]
        for k in range(n_kinds):
            if error_lower_bound(kinds[k], merged[:size], beta) - removed_error >= -tolerance:
                continue
            budget = removed_error - tolerance + BUDGET_SLACK
            gains[j * n_kinds + k] = fit_error_within(kinds[k], merged[:size], merged_directions[:size], beta,
                                                      budget) - removed_error
    if n < 2:
        return gains
    at = n_merge * n_kinds
    for end in ends:
        rest = np.arange(n) != end
        kept_error = fit_error(code, points[rest], directions[rest], beta)
        for r in range(n_near):
            size = offsets[r + 1] - offsets[r]
            joined = np.empty((size + 1, d))
            joined_directions = np.empty((size + 1, d))
            joined[:size], joined_directions[:size] = near_points[offsets[r]:offsets[r + 1]], \
                near_directions[offsets[r]:offsets[r + 1]]
            joined[size], joined_directions[size] = points[end], directions[end]
            budget = own_error + near_errors[r] - kept_error - tolerance + BUDGET_SLACK
            joined_error = fit_error_within(near_codes[r], joined, joined_directions, beta, budget)
            gains[at] = kept_error + joined_error - own_error - near_errors[r]
            at += 1
    first, second = order[:cut + 1], order[cut + 1:]
    budget = own_error - alpha - tolerance + BUDGET_SLACK
    for k in range(n_kinds):
        added = fit_error_within(kinds[k], points[first], directions[first], beta, budget)
        if added != np.inf:
            added = added + fit_error_within(kinds[k], points[second], directions[second], beta, budget - added)
        gains[at + k] = added - own_error + alpha
    return gains


def _lower_bound(kind: str, points: np.ndarray, beta: float) -> float:
    """A lower bound of the err_j of any primitive of ``kind`` fitted to the points (0 where none is known)."""
    code = PRIMITIVE_TYPES[kind].code
    return 0.0 if code is None else float(error_lower_bound(code, points, beta))


def _error(kind: str, points: np.ndarray, directions: np.ndarray, beta: float, budget: float = np.inf) -> float:
    """err_j (Eq. 3) of a primitive of ``kind`` fitted to the points, without building it where compiled.

    ``inf`` where the compiled fit is sure to exceed ``budget`` (``scoring.fit_error_within``).
    """
    code = PRIMITIVE_TYPES[kind].code
    points, directions = np.ascontiguousarray(points), np.ascontiguousarray(directions)
    if code is not None:
        return float(fit_error_within(code, points, directions, beta, budget))
    return PRIMITIVE_TYPES[kind].from_arrays(points, directions).error(beta)


def _ends(primitive) -> tuple[int, ...]:
    """Positions in ``primitive.points`` of its first and last point along it (its point when it has one)."""
    if primitive.n_points == 1:
        return (0,)
    order = np.argsort(primitive.parameter(primitive.points), kind="stable")
    return int(order[0]), int(order[-1])


def _neighbours(state, index: int, ends=None) -> list[int]:
    """Indices of the primitives closest to the ends of the primitive at ``index`` (not it), nearest first.

    ``NEIGHBOURS`` around each end (:func:`_ends`, the point itself for a
    single point), ordered by their rank in the closer of the two lists,
    then by index.
    """
    primitive = state.primitives[index]
    ranked: dict[int, int] = {}
    for probe in (_ends(primitive) if ends is None else ends):
        for rank, other in enumerate(state.neighbours.closest(state, primitive.points[probe], NEIGHBOURS)):
            if other != index and rank < ranked.get(other, NEIGHBOURS):
                ranked[other] = rank
    return sorted(ranked, key=lambda other: (ranked[other], other))
