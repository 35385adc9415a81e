"""The constraint identifier: Eq. (6)-(7) applied point by point (Section 3.2).

:class:`ConstraintIdentifier` is the fast path: it evaluates each candidate by
the change in f_err of the primitives the operation touches, and finds the
closest primitives and the ones a path may cross with a grid of their
bounding boxes (:mod:`cmaplib.grid_index`; a bounding-box scan in 3-D and
on periodic axes). :class:`ReferenceIdentifier` is the literal reference used
as the test oracle: it scans every primitive for the closest ones and
recomputes Eq. (4) over the whole candidate model for every operation. Both
make the same choice at every step.
"""

from __future__ import annotations

import bisect
import itertools
import math
from dataclasses import dataclass, field
from math import fsum

import numpy as np
import shapely

from .errors import InputError
from .grid_index import GridIndex
from .model import ConstraintModel, f_err
from .operations import Change, apply_change, expand, propose, replace_in_place, split_at_parameter
from .periodic import as_period, image_distance, image_offsets
from .primitives import PRIMITIVE_TYPES, kernels, primitive_set

__all__ = ["ConstraintIdentifier", "ReferenceIdentifier", "StepRecord"]

#: Neighbours any operation of Tables 1-2 needs (up to the third closest).
N_NEIGHBOURS = 3
#: Primitives whose exact distance the closest-primitive search computes before it checks the bound.
FIRST_VISITS = 8


@dataclass(frozen=True)
class StepRecord:
    """What one ``partial_fit`` did (the per-step log notebooks plot from).

    Attributes
    ----------
    step : int
        Number of points integrated so far, n.
    point : tuple of float
        The constrained point x_n.
    operation : str
        Name of the chosen operation.
    f_err : float
        Eq. (4) of the chosen model G(n).
    m : int
        Number of primitives after the step.
    forced_splits : int
        Forced splits applied before integrating this point.
    candidates : dict or None
        f_err of every applicable operation (when ``record="candidates"``).
    """

    step: int
    point: tuple[float, ...]
    operation: str
    f_err: float
    m: int
    forced_splits: int = 0
    candidates: dict | None = field(default=None, compare=False)


class ConstraintIdentifier:
    """Identify geometric constraint models from constrained points (Sections 3-4).

    Parameters
    ----------
    alpha : float
        Model complexity penalty of Eq. (4).
    beta : float
        Length penalty of Eq. (3).
    eps : float
        Positioning uncertainty [m]; a path that passes through a primitive
        with both ends farther than ``eps`` from it forces a split (4.2.4).
    primitives : str or sequence of str
        Primitive set (``"lines"``, ``"lines+arcs"``, ``"lines+arcs+cubics"``)
        or primitive kinds.
    operations : str or sequence of str
        Operation set of Table 1 (``"A"``-``"E"``), ``"table2"``, or names.
    record : bool or "candidates"
        Keep a :class:`StepRecord` per point in ``history_``; ``"candidates"``
        also keeps every candidate's f_err.
    tie_tolerance : float
        Candidates whose f_err is within this of the least are tied; a tie
        goes to the operation listed first (docs/decisions.md).
    forced_split : bool
        Split primitives the robot's path passes through (4.2.4); False
        ignores the paths (to show what the forced split corrects, Fig. 2).
        Paths are used in 2-D only (docs/decisions.md).
    period : array_like, optional
        One entry per coordinate: the period of a periodic axis, 0 for the
        others (:mod:`cmaplib.periodic`). ``(0, 0, pi)`` treats theta / 2 as
        periodic, so that primitives are not split at the seam (Fig. 12);
        None (the paper) keeps every axis ordinary.

    Attributes
    ----------
    primitives_ : list of Primitive
        The model G(n).
    n_points_ : int
    n_forced_splits_ : int
    history_ : list of StepRecord
    """

    def __init__(self, alpha=0.002, beta=0.1, eps=0.01, primitives="lines+arcs+cubics",
                 operations="E", record=False, tie_tolerance=1e-9, forced_split=True, period=None):
        self.alpha = alpha
        self.beta = beta
        self.eps = eps
        self.primitives = primitives
        self.operations = operations
        self.record = record
        self.tie_tolerance = tie_tolerance
        self.forced_split = forced_split
        self.period = period

    # -- the estimator API --------------------------------------------------

    def fit(self, points, directions=None, paths=None):
        """Integrate a whole stream of constrained points from an empty model.

        Parameters
        ----------
        points : array_like, shape (n, d)
            Constrained points in the order observed: (x, y) [m] for the 2-D
            primitives, (x, y, theta / 2) for the polygons.
        directions : array_like, shape (n, d), optional
            Robot motion direction at each point.
        paths : sequence of array_like, optional
            For each point, the path travelled since the previous one (a
            polyline ending at the point), used for forced splits.
        """
        self._reset()
        points = np.asarray(points, dtype=float).reshape(-1, self._dimension)
        for i, point in enumerate(points):
            self.partial_fit(
                point,
                None if directions is None else directions[i],
                None if paths is None else paths[i],
            )
        return self

    def partial_fit(self, point, direction=None, path=None):
        """Integrate one constrained point with the operation that minimises Eq. (7).

        Parameters
        ----------
        point : array_like, shape (d,)
            The constrained point x_n.
        direction : array_like, shape (d,), optional
            Unit motion direction of the robot when it became constrained.
        path : array_like, shape (k, 2), optional
            Path travelled since the previous constrained point; every
            primitive it passes through is split first (forced split, 4.2.4).
        """
        if not hasattr(self, "primitives_"):
            self._reset()
        d = self._dimension
        point = np.array(point, dtype=float)  # a copy: the model keeps it
        if point.size != d or not all(map(math.isfinite, point.ravel().tolist())):
            raise InputError("stream", "point", point.tolist(), f"need {d} finite coordinates")
        point = point.reshape(d)
        direction = np.zeros(d) if direction is None else np.array(direction, dtype=float).reshape(d)
        if not all(map(math.isfinite, direction.tolist())):
            direction[~np.isfinite(direction)] = 0.0
        use_path = path is not None and self.forced_split and d == 2
        forced = self._forced_splits(path) if use_path else 0
        neighbours = self._closest(point)
        if self._compiled:
            candidates, scores = self._compiled_candidates(neighbours, point, direction)
        else:
            candidates, scores = self._proposed_candidates(neighbours, point, direction)
        best = _first_least(scores, self.tie_tolerance)
        offset = self._score_offset() if self.record == "candidates" else 0.0
        operation, change = candidates[best]
        if change is None:
            change = propose(operation, self.primitives_, neighbours, point, direction, period=self._period)
        self._apply(change)
        self.n_points_ += 1
        if self.record:
            self.history_.append(StepRecord(
                step=self.n_points_,
                point=tuple(float(c) for c in point),
                operation=candidates[best][0].name,
                f_err=self.f_err_,
                m=len(self.primitives_),
                forced_splits=forced,
                candidates=(
                    {op.name: float(s) + offset for (op, _), s in zip(candidates, scores)}
                    if self.record == "candidates" else None
                ),
            ))
        return self

    # -- what the model is ----------------------------------------------------

    @property
    def f_err_(self) -> float:
        """Eq. (4) of the current model, from the cached err_j."""
        return fsum(self._errors) + self.alpha * len(self._errors)

    @property
    def model_(self) -> ConstraintModel:
        """The current G(n) as an immutable :class:`ConstraintModel`."""
        return ConstraintModel(tuple(self.primitives_), self.alpha, self.beta)

    def primitive_of(self, point) -> int | None:
        """Index in ``primitives_`` of the primitive holding ``point`` (one of its points), or None.

        Searches the closest primitives first, then all of them.
        """
        point = np.asarray(point, dtype=float).reshape(self._dimension)
        closest = self._closest(point)
        rest = (i for i in range(len(self.primitives_)) if i not in closest)
        for index in itertools.chain(closest, rest):
            if np.any(np.all(self.primitives_[index].points == point, axis=1)):
                return index
        return None

    # -- internals --------------------------------------------------------------

    def _reset(self) -> None:
        _check_parameters(self.alpha, self.beta, self.eps)
        self._kinds = primitive_set(self.primitives)
        dimensions = sorted({PRIMITIVE_TYPES[kind].dimension for kind in self._kinds})
        if len(dimensions) > 1:
            raise InputError("parameters", "primitives", list(self._kinds),
                             "mixes primitives of different dimensions")
        self._dimension = dimensions[0]
        self._period = as_period(self.period, self._dimension)
        self._operations = expand(self.operations, self._kinds)
        self._compiled = self._compiled_scoring and self._dimension == 2 and self._period is None
        # the operations as the kernel's codes: actions, ranks (-1 padded), kinds built (-1 for none)
        self._codes = (
            np.array([kernels.ACTION_CODES[o.action] for o in self._operations], dtype=np.int64),
            np.array([list(o.ranks) + [-1] * (3 - len(o.ranks)) for o in self._operations], dtype=np.int64),
            np.array([kernels.KIND_CODES.get(o.kind, -1) for o in self._operations], dtype=np.int64),
        ) if self._compiled else None
        self.primitives_ = []
        self._errors = []
        # order keys: increasing along primitives_, kept by a primitive while it keeps its place
        self._keys: list[int] = []
        self._next_key = 0
        self._index = GridIndex() if self._dimension == 2 and self._period is None else None
        self._divisible = GridIndex() if self._index is not None else None  # of 2 points or more (4.2.4)
        self._bounds = np.empty((0, 2 * self._dimension))  # the scan's boxes, when there is no grid
        self.n_points_ = 0
        self.n_forced_splits_ = 0
        self.history_ = []

    def _proposed_candidates(self, neighbours, point, direction):
        """(operation, change) of every applicable operation and its score, building each change."""
        memo: dict = {}
        candidates = []
        for operation in self._operations:
            if operation.action == "add" and self._closed_form_add:
                candidates.append((operation, None))  # scored without building it, see _scores
                continue
            change = propose(operation, self.primitives_, neighbours, point, direction, memo, self._period)
            if change is not None:
                candidates.append((operation, change))
        return candidates, self._scores([c for _, c in candidates])

    def _compiled_candidates(self, neighbours, point, direction):
        """The same as ``_proposed_candidates``, scored by :func:`kernels.candidate_scores` (no change built).

        The kernel fits what ``propose`` would build, with the same
        floating-point operations, and sums as ``_scores`` does, so both
        give the same numbers; only the chosen change is built (its change
        is None here). Unless every candidate's score is recorded, merges
        and splits that provably cannot be chosen are not fitted (exact:
        :func:`kernels.error_lower_bound`).
        """
        used = [self.primitives_[i] for i in neighbours]
        k = len(used)
        # one integer array: the offsets of the neighbours' points, their kind codes, their indices
        codes = np.array([0, *itertools.accumulate(p.n_points for p in used),
                          *(kernels.KIND_CODES[p.kind] for p in used), *neighbours], dtype=np.int64)
        points = np.concatenate([p.points for p in used]) if used else np.empty((0, 2))
        directions = np.concatenate([p.directions for p in used]) if used else np.empty((0, 2))
        scores = kernels.candidate_scores(
            *self._codes, points, directions, codes[:k + 1], codes[k + 1:2 * k + 1], codes[2 * k + 1:],
            np.array([self._errors[i] for i in neighbours]), point, direction, self.alpha, self.beta,
            np.inf if self.record == "candidates" else self.tie_tolerance).tolist()
        applicable = [k for k, score in enumerate(scores) if score != np.inf]  # (and those that cannot win)
        return [(self._operations[k], None) for k in applicable], [scores[k] for k in applicable]

    def _error(self, primitive) -> float:
        return primitive.error(self.beta)

    #: "add" is scored in closed form: a one-point primitive of any kind has
    #: err = 0 (no distance, zero length in Eq. 3), so adding one changes
    #: Eq. (4) by exactly alpha; it is built only when chosen.
    _closed_form_add = True
    #: In 2-D the candidates are scored by a compiled kernel without building them.
    _compiled_scoring = True

    def _scores(self, changes) -> list[float]:
        """Change of f_err each candidate makes (Eq. 4 restricted to what it touches)."""
        scores = []
        for change in changes:
            if change is None:
                scores.append(self.alpha)
                continue
            # plain sums in the change's order: the compiled scoring adds the same way
            added = sum(self._error(p) for p in change.added)
            removed = sum(self._errors[i] for i in change.removed)
            scores.append(added - removed + self.alpha * (len(change.added) - len(change.removed)))
        return scores

    def _score_offset(self) -> float:
        """What to add to a score to get the candidate's f_err (Eq. 4) for the record."""
        return self.f_err_

    def _apply(self, change: Change) -> None:
        """Make ``change`` to the model, its cached err_j, order keys and boxes (or grids)."""
        removed, added = change.removed, change.added
        # the first added primitive takes the place, and so the key, of the lowest removed one
        keys = [self._keys[min(removed)]] if removed and added else []
        fresh = len(added) - len(keys)
        keys.extend(range(self._next_key, self._next_key + fresh))
        self._next_key += fresh
        filed = [(self._keys[i], self.primitives_[i].n_points > 1) for i in removed]
        replace_in_place(self._errors, removed, [self._error(p) for p in added])
        replace_in_place(self._keys, removed, keys)
        replace_in_place(self.primitives_, removed, added)
        if self._index is None:
            self._bounds = _apply_rows(self._bounds, removed, [p.bounds for p in added])
            return
        for key, divisible in filed:
            self._index.remove(key)
            if divisible:
                self._divisible.remove(key)
        for key, primitive in zip(keys, added):
            bounds, segment = primitive.bounds, _segment(primitive)
            self._index.insert(key, bounds, segment)
            if primitive.n_points > 1:
                self._divisible.insert(key, bounds, segment)

    def _position(self, key: int) -> int:
        """Index in ``primitives_`` of the primitive with order key ``key``."""
        return bisect.bisect_left(self._keys, key)

    def _closest(self, point: np.ndarray) -> list[int]:
        """Indices of the N_NEIGHBOURS closest primitives, by (distance, index).

        In 2-D the grid answers (:meth:`GridIndex.closest`). Otherwise, a scan of
        the boxes, exact: a primitive's distance is at least its bounding box's, so after
        the ``FIRST_VISITS`` smallest lower bounds only the boxes whose lower
        bound does not exceed the third-best exact distance can be closer, and
        those are visited too. On a periodic axis both use the nearest image
        of the point.
        """
        if not self.primitives_:
            return []
        if self._index is not None:
            found = self._index.closest(point, N_NEIGHBOURS, lambda key: float(
                self.primitives_[self._position(key)].distance(point)[0]))
            return [self._position(key) for _, key in found]
        d = self._dimension
        lo, hi = self._bounds[:, :d], self._bounds[:, d:]
        images = point[None, :] if self._period is None else point + image_offsets(self._period)
        gap = np.maximum(np.maximum(lo[None] - images[:, None], images[:, None] - hi[None]), 0.0)
        lower = np.sqrt(np.sum(gap * gap, axis=-1)).min(axis=0)
        found: dict[int, float] = {}

        def visit(indices):
            for index in indices:
                found[int(index)] = float(image_distance(self.primitives_[index].distance, point, self._period)[0])

        # the few smallest lower bounds first; then every box that could still beat the third best
        first = min(len(lower), FIRST_VISITS)
        visit(np.argpartition(lower, first - 1)[:first] if first < len(lower) else range(len(lower)))
        best = sorted((dist, i) for i, dist in found.items())[:N_NEIGHBOURS]
        if len(best) == N_NEIGHBOURS:  # (with fewer primitives every one was visited)
            visit(i for i in np.flatnonzero(lower <= best[-1][0]) if int(i) not in found)
        return [i for _, i in sorted((dist, i) for i, dist in found.items())[:N_NEIGHBOURS]]

    def _crossings(self, path: np.ndarray) -> tuple[list[int], list[int]]:
        """Indices of the primitives the path passes through, and of those still to test (both sorted).

        The grid decides for the line primitives (:meth:`GridIndex.crossings`)
        and leaves the others, and any too near to call, to the caller; the
        scan leaves every primitive of two points or more whose box meets the
        path's (one-point primitives are left out: a forced split cannot
        divide them).
        """
        if self._index is not None:
            passed, undecided = self._divisible.crossings(path, self.eps)
            return [self._position(key) for key in passed], [self._position(key) for key in undecided]
        lo, hi = path.min(axis=0), path.max(axis=0)
        overlap = np.all(self._bounds[:, :2] <= hi, axis=1) & np.all(self._bounds[:, 2:] >= lo, axis=1)
        return [], [i for i in np.flatnonzero(overlap).tolist() if self.primitives_[i].n_points > 1]

    def _forced_splits(self, path) -> int:
        """Split every primitive the robot has passed through (4.1.1, 4.2.4).

        The robot passed through a primitive when its path since the previous
        constrained point intersects the primitive while both of the path's
        ends lie farther than ``eps`` from it (shapely decides what
        :meth:`_crossings` leaves). The primitive's points are divided at the
        crossing and each split variant (one per enabled kind) is scored by
        Eq. (4); the best is kept.
        """
        path = np.asarray(path, dtype=float).reshape(-1, 2)
        if len(path) < 2 or not self.primitives_:
            return 0
        vertices = path.tolist()  # (Python's checks are quicker than numpy's on a few vertices)
        if not all(math.isfinite(c) for vertex in vertices for c in vertex) or all(
                vertex == vertices[0] for vertex in vertices):
            return 0  # (the last: a path of length 0)
        passed, undecided = self._crossings(path)
        if not passed and not undecided:
            return 0
        ends = path[::len(path) - 1]  # the first and the last point
        travelled = shapely.linestrings(path)
        if undecided:
            meets = shapely.intersects([self.primitives_[i].geometry for i in undecided], travelled)
            passed = sorted(passed + [i for i, meet in zip(undecided, meets.tolist())
                                      if meet and not np.any(self.primitives_[i].distance(ends) <= self.eps)])
        count = 0
        for index in passed:
            primitive = self.primitives_[index]
            crossing = travelled.intersection(primitive.geometry)
            coords = shapely.get_coordinates(crossing)
            first = coords[np.argmin(shapely.line_locate_point(travelled, shapely.points(coords)))]
            parts = split_at_parameter(primitive, float(primitive.parameter(first)[0]))
            if parts is None:
                continue
            changes = [
                Change((int(index),), tuple(
                    PRIMITIVE_TYPES[kind].from_arrays(primitive.points[p], primitive.directions[p])
                    for p in parts))
                for kind in self._kinds
            ]
            self._apply(changes[_first_least(self._scores(changes), self.tie_tolerance)])
            count += 1
        self.n_forced_splits_ += count
        return count


class ReferenceIdentifier(ConstraintIdentifier):
    """The literal reference implementation of Eq. (6)-(7), the test oracle.

    It finds the closest primitives by computing the distance to every one,
    checks every primitive for forced splits, and scores every candidate by
    building the whole model G_k(n) and evaluating Eq. (4) on it from
    scratch (:func:`cmaplib.model.f_err`). It is slow by design.
    """

    _closed_form_add = False
    _compiled_scoring = False

    def _scores(self, changes) -> list[float]:
        return [f_err(apply_change(self.primitives_, c), self.alpha, self.beta) for c in changes]

    def _score_offset(self) -> float:
        return 0.0

    def _closest(self, point: np.ndarray) -> list[int]:
        distances = np.array([float(image_distance(p.distance, point, self._period)[0]) for p in self.primitives_])
        return [int(i) for i in np.argsort(distances, kind="stable")[:N_NEIGHBOURS]]

    def _crossings(self, path) -> tuple[list[int], list[int]]:
        return [], list(range(len(self.primitives_)))


def _segment(primitive):
    """A line primitive's end-points, which the grid index measures itself; None for the other kinds."""
    return (*primitive.start.tolist(), *primitive.end.tolist()) if primitive.kind == "line" else None


def _apply_rows(array: np.ndarray, removed, rows) -> np.ndarray:
    """:func:`cmaplib.operations.apply_change` on the rows of an array (one row per primitive)."""
    rows = np.reshape(np.asarray(rows, dtype=float), (-1, array.shape[1]))
    if not removed:
        return np.vstack([array, rows])
    first = min(removed)
    kept = np.delete(array, sorted(set(removed) - {first}), axis=0)
    if not len(rows):
        return np.delete(kept, first, axis=0)
    kept[first] = rows[0]
    return np.vstack([kept, rows[1:]])


def _first_least(scores, tolerance: float) -> int:
    """Index of the first score within ``tolerance`` of the least (Eq. 7 with ties)."""
    bound = min(scores) + tolerance
    return next(i for i, score in enumerate(scores) if score <= bound)


def _check_parameters(alpha, beta, eps) -> None:
    for name, value, strict in (("alpha", alpha, True), ("beta", beta, False), ("eps", eps, True)):
        ok = isinstance(value, (int, float, np.floating)) and np.isfinite(value) and (
            value > 0 if strict else value >= 0)
        if not ok:
            raise InputError("parameters", name, value, f"must be a finite number {'> 0' if strict else '>= 0'}")
