"""Scoring the candidate operations of one step: the change of Eq. (4) each makes (Eq. 6-7).

The identifier (:mod:`cmaplib.method.identify`) takes one of three scorers:

- :class:`CompiledScorer` (the fast path, any primitive, periodic axes too): the
  kernel :func:`candidate_scores` fits what :func:`cmaplib.method.operations.propose`
  would build, with the same floating-point operations, and returns every
  candidate's change of f_err without building one; only the chosen change
  is built.
- :class:`BuildingScorer`: builds each candidate with ``propose`` and scores
  the change of f_err of the primitives it touches, from the model's cached
  err_j (the oracle the compiled scores are tested against, to the bit).
- :class:`LiteralScorer` (the reference): builds each candidate model
  G_k(n) whole and evaluates Eq. (4) on it from scratch.

All three make the same choice at every step (the tests check the compiled
scores equal the built ones to the bit, and the choices equal the literal
ones). A score is the candidate's f_err minus ``offset(state)``.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..compiled import kernel
from . import periodic
from .model import f_err
from .operations import ACTIONS, Change, apply_change, propose
from .primitives import PRIMITIVE_TYPES
from .primitives.cubic_kernels import _cubic_fit_within
from .primitives.kernels import (
    ARC,
    CUBIC,
    LINE,
    _arc_fit_within,
    line_fit,
    primitive_error,
)
from .primitives.polygon_kernels import POLYGON, POLYGON_BOUNDED, polygon_error
from .primitives.split_kernels import fitted_split, split_order

__all__ = [
    "KIND_CODES",
    "ACTION_CODES",
    "CompiledScorer",
    "BuildingScorer",
    "LiteralScorer",
    "fit_error",
    "error_lower_bound",
    "candidate_scores",
    "gather_points",
]

#: The 2-D primitive kinds' codes in the kernels (each class's ``code``).
KIND_CODES = {kind: cls.code for kind, cls in PRIMITIVE_TYPES.items() if cls.code is not None}
#: The actions' codes in :func:`candidate_scores` (``operations.ACTIONS``).
ACTION_CODES = {name: action.code for name, action in ACTIONS.items() if action.code is not None}
# (numba freezes these globals into the compiled scoring and its disk cache: a change to the codes
# in operations.py must come with a change to this file, which invalidates the cache)
ADD, JOIN, MERGE, JOIN_SPLIT = (ACTION_CODES["add"], ACTION_CODES["join"], ACTION_CODES["merge"],
                                ACTION_CODES["join_split"])


class BuildingScorer:
    """Scores each candidate by building it (``propose``): the change of Eq. (4) of what it touches.

    Parameters
    ----------
    operations : sequence of Operation
        The expanded operations of the step (:func:`cmaplib.method.operations.expand`).
    alpha, beta : float
        Eq. (4) and Eq. (3).
    period : ndarray, optional
        Periods of the periodic axes (:mod:`cmaplib.method.periodic`).

    Notes
    -----
    "add" is scored in closed form: a one-point primitive of any kind has
    err = 0 (no distance, zero length in Eq. 3), so adding one changes
    Eq. (4) by exactly alpha; it is built only when chosen.
    """

    name = "building"

    def __init__(self, operations, alpha, beta, period=None):
        self.operations = tuple(operations)
        self.alpha, self.beta, self.period = alpha, beta, period

    def candidates(self, state, neighbours, point, direction, every=False):
        """(operation, change or None) of every applicable operation, and the scores.

        A change is None where the scorer did not build it (the chosen one is
        built then, :meth:`built`). ``every`` asks for the score of every
        applicable candidate (the per-step record); without it, a scorer may
        leave out candidates that provably cannot be chosen.
        """
        memo: dict = {}
        candidates = []
        for operation in self.operations:
            if operation.action == "add":
                candidates.append((operation, None))  # scored without building it
                continue
            change = propose(operation, state.primitives, neighbours, point, direction, memo, self.period)
            if change is not None:
                candidates.append((operation, change))
        return candidates, self.scores(state, [c for _, c in candidates])

    def built(self, state, operation, change, neighbours, point, direction) -> Change:
        """The chosen candidate's change, built if the scoring left it out."""
        if change is None:
            change = propose(operation, state.primitives, neighbours, point, direction, period=self.period)
        return change

    def scores(self, state, changes) -> list[float]:
        """Change of f_err each change makes (Eq. 4 restricted to what it touches); None is an add."""
        scores = []
        for change in changes:
            if change is None:
                scores.append(self.alpha)
                continue
            # plain sums in the change's order: the compiled scoring adds the same way
            added = sum(p.error(self.beta) for p in change.added)
            removed = sum(state.errors[i] for i in change.removed)
            scores.append(added - removed + self.alpha * (len(change.added) - len(change.removed)))
        return scores

    def offset(self, state) -> float:
        """What to add to a score to get the candidate's f_err (Eq. 4), for the record."""
        return state.f_err(self.alpha)


class CompiledScorer(BuildingScorer):
    """Scores the candidates with the kernel :func:`candidate_scores`, building none (any kind, periodic axes too).

    Unless every candidate's score is asked for, merges and splits that
    provably cannot be chosen are not fitted (exact: :func:`error_lower_bound`).
    Forced splits are scored as :class:`BuildingScorer` does.
    """

    name = "compiled"

    def __init__(self, operations, alpha, beta, period=None, tie_tolerance=1e-9):
        super().__init__(operations, alpha, beta, period)
        self.tie_tolerance = tie_tolerance
        # the operations as the kernel's codes: actions, ranks (-1 padded), kinds built (-1 for none), adds
        self._codes = (
            np.array([ACTION_CODES[o.action] for o in self.operations], dtype=np.int64),
            np.array([list(o.ranks) + [-1] * (3 - len(o.ranks)) for o in self.operations], dtype=np.int64),
            np.array([KIND_CODES.get(o.kind, -1) for o in self.operations], dtype=np.int64),
            np.array([ACTIONS[o.action].adds for o in self.operations], dtype=np.int64),
        )

    def candidates(self, state, neighbours, point, direction, every=False):
        used = [state.primitives[i] for i in neighbours]
        k = len(used)
        images, shifts, period = _periodic_inputs(used, point, self.period)
        # one integer array: the offsets of the neighbours' points, their kind codes, their indices
        codes = np.array([0, *itertools.accumulate(p.n_points for p in used),
                          *(KIND_CODES[p.kind] for p in used), *neighbours], dtype=np.int64)
        empty = np.empty((0, len(point)))
        points = np.concatenate([p.points for p in used]) if used else empty
        directions = np.concatenate([p.directions for p in used]) if used else empty
        scores = candidate_scores(
            *self._codes, points, directions, codes[:k + 1], codes[k + 1:2 * k + 1], codes[2 * k + 1:],
            np.array([state.errors[i] for i in neighbours]), point, direction, self.alpha, self.beta,
            np.inf if every else self.tie_tolerance, period, images, shifts).tolist()
        applicable = [k for k, score in enumerate(scores) if score != np.inf]  # (and those that cannot win)
        return [(self.operations[k], None) for k in applicable], [scores[k] for k in applicable]


def _periodic_inputs(used, point, period):
    """What a periodic axis adds to :func:`candidate_scores`: each neighbour's image of the point, the alignments.

    ``images[r]`` is ``periodic.nearest_image`` of the point to the neighbour
    of rank r; ``shifts[a, b]`` (a < b) the whole periods ``periodic.align``
    moves the neighbour of rank b by to bring it next to rank a. Without a period: the
    point itself, no shift, and a period of zeros (nothing is moved).
    """
    d, k = len(point), len(used)
    shifts = np.zeros((max(k, 1), max(k, 1), d))  # (one shape with and without a period: one compiled kernel)
    if period is None:
        return np.tile(point, (max(k, 1), 1)), shifts, np.zeros(d)
    images = np.array([periodic.nearest_image(p, point, period) for p in used] or [point])
    means = [p.points.mean(axis=0) for p in used]
    for a in range(k):
        for b in range(a + 1, k):  # (a merge aligns each later rank to its first, the least)
            shifts[a, b] = periodic.align_shift(means[b], means[a], period)
    return images, shifts, np.asarray(period, dtype=float)


class LiteralScorer(BuildingScorer):
    """Scores every candidate by building the whole model G_k(n) and evaluating Eq. (4) on it (the reference).

    Slow by design: :func:`cmaplib.method.model.f_err` of
    :func:`cmaplib.method.operations.apply_change` for every candidate, the add
    built like the rest; no cached err_j is used.
    """

    name = "literal"

    def candidates(self, state, neighbours, point, direction, every=False):
        memo: dict = {}
        candidates = [(operation, propose(operation, state.primitives, neighbours, point, direction, memo,
                                          self.period)) for operation in self.operations]
        candidates = [(operation, change) for operation, change in candidates if change is not None]
        return candidates, self.scores(state, [c for _, c in candidates])

    def scores(self, state, changes) -> list[float]:
        return [f_err(apply_change(state.primitives, c), self.alpha, self.beta) for c in changes]

    def offset(self, state) -> float:
        return 0.0


#: The scorers by name (``ConstraintIdentifier(scoring=...)``).
SCORERS = {scorer.name: scorer for scorer in (CompiledScorer, BuildingScorer, LiteralScorer)}


# -- the compiled scoring -----------------------------------------------------------------


@kernel
def fit_error(kind, points, directions, beta):
    """err_j of Eq. (3) of a primitive of ``kind`` (a ``KIND_CODES`` value) fitted to the points.

    ``primitive_error`` of the fit the class makes, as ``FittedPrimitive.error`` computes it.
    """
    return fit_error_within(kind, points, directions, beta, np.inf)


@kernel
def fit_error_within(kind, points, directions, beta, budget):
    """:func:`fit_error`, or ``inf`` once it is sure to exceed ``budget`` (exact: a bound, never a guess).

    An arc's or a cubic's fit is abandoned when a lower bound of its residual
    (the distances to the circle; the distances of the points taken so far)
    exceeds the budget (``kernels._arc_fit_within``, ``cubic_kernels._cubic_fit_within``);
    err_j >= the residual. Lines and polygons are fitted whole (their fit is cheap
    beside the distances). Below the budget the value is :func:`fit_error`'s, to the bit.
    """
    n = points.shape[0]
    if kind == LINE:
        line = line_fit(points, directions)
        return primitive_error(line.residual, line.length, n, beta)
    if kind == ARC:
        arc = _arc_fit_within(points, directions, budget)[0]
        return primitive_error(arc.residual, arc.length, n, beta)
    if kind == POLYGON or kind == POLYGON_BOUNDED:
        return polygon_error(points, directions, kind == POLYGON_BOUNDED, beta)
    cubic = _cubic_fit_within(points, budget)[0]
    return primitive_error(cubic.residual, cubic.length, n, beta)


@kernel
def error_lower_bound(kind, points, beta):
    """A lower bound of the err_j (Eq. 3) of any primitive of ``kind`` fitted to the points.

    For two of the points a, b: ``|a - b| <= d(a) + d(b) + L(a, b)`` (L the
    length between their nearest points on the primitive), so
    ``residual + length >= |a - b|`` for a line or an arc (their distance is the Euclidean distance to the
    curve, their length the curve's), hence >= the larger coordinate range;
    for a cubic (distance to samples on the curve, a chord polyline spanning
    its x extent) it is >= the range in x. And err = residual +
    beta * length / n >= min(1, beta / n) (residual + length).
    """
    n = points.shape[0]
    spread = points[:, 0].max() - points[:, 0].min()
    if kind != CUBIC:
        spread = max(spread, points[:, 1].max() - points[:, 1].min())
    return min(1.0, beta / n) * spread


@kernel
def gather_points(points, offsets, ranks, point):
    """The points of the neighbours of ``ranks`` (in that order), then ``point``."""
    total = 1
    for rank in ranks:
        total += offsets[rank + 1] - offsets[rank]
    out = np.empty((total, points.shape[1]))
    at = 0
    for rank in ranks:
        size = offsets[rank + 1] - offsets[rank]
        out[at:at + size] = points[offsets[rank]:offsets[rank + 1]]
        at += size
    out[at] = point
    return out


@kernel
def canonical_points(points, period):
    """``periodic.canonical`` compiled: the points moved by whole periods so that their mean lies in [0, period).

    The same arithmetic: the mean as numpy takes it along the first axis (the
    rows summed in order, then divided by their number), floor of mean /
    period on the periodic axes, the shifts times the period subtracted.
    """
    n, d = points.shape
    shift = np.zeros(d)
    moved = False
    for c in range(d):
        if period[c] > 0.0:
            total = points[0, c]
            for m in range(1, n):
                total += points[m, c]
            shift[c] = np.floor((total / n) / period[c])
            moved = moved or shift[c] != 0.0
    if not moved:
        return points
    step = shift * period
    out = np.empty_like(points)
    for m in range(n):
        for c in range(d):
            out[m, c] = points[m, c] - step[c]
    return out


@kernel
def gather_aligned(points, offsets, ranks, image, shifts, period):
    """:func:`gather_points` as ``operations.propose`` combines them on a periodic axis.

    Every neighbour after the first moved by its whole periods ``shifts[r0, r]``
    (``periodic.align`` to the first, rank r0), then ``image`` (the point's
    image nearest the first). With no shift it is :func:`gather_points`.
    """
    out = gather_points(points, offsets, ranks, image)
    at = offsets[ranks[0] + 1] - offsets[ranks[0]]
    for j in range(1, len(ranks)):
        rank = ranks[j]
        size = offsets[rank + 1] - offsets[rank]
        step = shifts[ranks[0], rank] * period
        if np.any(step != 0.0):
            out[at:at + size] = points[offsets[rank]:offsets[rank + 1]] + step
        at += size
    return out


@kernel
def candidate_scores(actions, ranks, kinds, adds, points, directions, offsets, neighbour_kinds, neighbours,
                     neighbour_errors, point, direction, alpha, beta, prune_above, period, images, shifts):
    """The change of Eq. (4) each candidate operation makes (inf where it cannot apply), without building it.

    The primitives are fitted as ``cmaplib.method.operations.propose`` builds them:
    a join refits the neighbour (its own kind) with the new point; a merge
    fits ``kinds[k]`` to the neighbours' points in rank order and the new
    point; a join and split divides the joined closest (``split_order``)
    and fits ``kinds[k]`` to each part. The score is what
    ``BuildingScorer.scores`` computes for that change, in the same
    order of operations: the added err_j summed, minus the removed err_j
    summed in the order the change lists them (a merge's by index), plus
    alpha times the change in the number of primitives; alpha for an add.

    Parameters
    ----------
    actions, kinds, adds : ndarray of int, shape (k,)
        ``ACTION_CODES``, ``KIND_CODES`` (-1 where the action takes none) and
        the primitives each action adds (``operations.ACTIONS``).
    ranks : ndarray of int, shape (k, 3)
        Ranks of the neighbours each operation uses, -1 padded.
    points, directions : ndarray, shape (total, 2)
        The neighbours' points and directions, closest first;
        ``offsets[r]:offsets[r + 1]`` are those of rank r.
    neighbour_kinds, neighbours : ndarray of int
        Their ``KIND_CODES`` and their indices in the model.
    neighbour_errors : ndarray
        Their err_j.
    point, direction : ndarray, shape (2,)
    alpha, beta : float
        Eq. (4) and Eq. (3).
    prune_above : float
        A merge or a split whose score cannot come within this of the least
        so far (by ``error_lower_bound``, with 1e-9 to spare for rounding)
        is not fitted, and scores inf: it cannot be chosen; nor is a fit
        finished once its residual is sure to put it there
        (:func:`fit_error_within`: joins but the closest's, merges, the
        split's parts). ``inf`` fits every candidate whole.
    period : ndarray, shape (d,)
        The periods of the periodic axes, zeros for none (nothing is then moved).
    images : ndarray, shape (k, d)
        The point's image nearest each neighbour (the point without a period).
    shifts : ndarray, shape (k, k, d)
        The whole periods that bring neighbour b next to neighbour a
        (``periodic.align``); every fitted point set is then made canonical,
        as ``operations.propose`` fits them (:func:`canonical_points`).
    """
    count = actions.shape[0]
    scores = np.full(count, np.inf)
    available = len(neighbour_kinds)
    best = np.inf
    order, cut = np.empty(0, dtype=np.int64), -1  # the split of the joined closest, once per step
    splits = np.any(actions == JOIN_SPLIT)  # (then the join of the closest fits once for both)
    for k in range(count):
        used = ranks[k][ranks[k] >= 0]
        action = actions[k]
        if len(used) and used.max() >= available:
            continue
        if action == ADD:
            scores[k] = alpha
            best = min(best, alpha)
            continue
        removed_ranks = used[np.argsort(neighbours[used])] if action == MERGE else used  # as the change lists them
        removed = 0.0
        for rank in removed_ranks:
            removed += neighbour_errors[rank]
        penalty = alpha * (adds[k] - len(used))
        gathered = canonical_points(gather_aligned(points, offsets, used, images[used[0]], shifts, period), period)
        gathered_directions = gather_points(directions, offsets, used, direction)
        if action == JOIN and used[0] == 0 and splits and cut < 0:  # (the joined closest, which the split divides)
            residual, length, order, cut = fitted_split(neighbour_kinds[0], gathered, gathered_directions)
            added = 0.0 + primitive_error(residual, length, gathered.shape[0], beta)
        elif action == JOIN:
            added = 0.0 + fit_error_within(neighbour_kinds[used[0]], gathered, gathered_directions, beta,
                                           best + prune_above + 1e-9 + removed - penalty)
        elif action == MERGE:
            if error_lower_bound(kinds[k], gathered, beta) - removed + penalty > best + prune_above + 1e-9:
                continue
            added = 0.0 + fit_error_within(kinds[k], gathered, gathered_directions, beta,
                                           best + prune_above + 1e-9 + removed - penalty)
        else:  # join and split
            if cut < 0:
                order, cut = split_order(neighbour_kinds[used[0]], gathered, gathered_directions)
            first_rows, second_rows = order[:cut + 1], order[cut + 1:]
            first = canonical_points(gathered[first_rows], period)
            second = canonical_points(gathered[second_rows], period)
            bound = error_lower_bound(kinds[k], first, beta) + error_lower_bound(kinds[k], second, beta)
            if bound - removed + penalty > best + prune_above + 1e-9:
                continue
            budget = best + prune_above + 1e-9 + removed - penalty
            added = 0.0 + fit_error_within(kinds[k], first, gathered_directions[first_rows], beta, budget)
            if added == np.inf:
                continue
            added += fit_error_within(kinds[k], second, gathered_directions[second_rows], beta, budget - added)
        if added == np.inf:
            continue  # (abandoned: it cannot be chosen)
        scores[k] = added - removed + penalty
        best = min(best, scores[k])
    return scores
