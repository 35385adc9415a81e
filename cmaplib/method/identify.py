"""The constraint identifier: Eq. (6)-(7) applied point by point (Section 3.2).

:class:`ConstraintIdentifier` is built from three explicit parts:

- a model state (:class:`cmaplib.method.model.ModelState`): the primitives, their
  err_j and order keys, changed by one ``apply(change)``;
- a neighbour index (:mod:`cmaplib.method.neighbours`): the closest primitives and
  those a path may cross, by a grid of their bounding boxes (2-D), a scan of
  the boxes (3-D, periodic axes) or brute force;
- a scorer (:mod:`cmaplib.method.scoring`): every candidate's change of Eq. (4),
  compiled without building the candidates (2-D), by building them, or
  literally, the whole candidate model's Eq. (4) from scratch.

The default parts are the fast ones. :func:`reference_identifier` is the
literal parts (brute-force neighbours, literal scorer), the test oracle;
both make the same choice at every step.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from ..errors import InputError
from ..paper import DEFAULTS, DIMENSION_DEFAULTS
from ..parameters import check
from . import pass_through
from .model import ConstraintModel, ModelState
from .neighbours import NEIGHBOURS
from .operations import Change, expand, split_at_parameter
from .pass_through import path_ends
from .periodic import as_period
from .primitives import PRIMITIVE_TYPES, primitive_set
from .refusals import check_refusals, refused
from .schedule import RefinementSchedule, Run
from .scoring import SCORERS, CompiledScorer

__all__ = ["PROGRESS_EVERY", "ConstraintIdentifier", "reference_identifier", "StepRecord", "REFINE_EVERY"]

#: How many points a long fit integrates between two calls of its ``progress`` (a progress bar's step).
PROGRESS_EVERY = 250

#: The constructor's parameters, in its order (``ConstraintIdentifier.get_params``).
_PARAMETERS = ("alpha", "beta", "eps", "primitives", "operations", "record", "tie_tolerance", "forced_split",
               "period", "scoring", "neighbours", "refine", "seen_free", "max_gap")

#: Points between two refinements of the studies' periodic schedule (``refine=REFINE_EVERY``,
#: :mod:`cmaplib.method.refine`).
REFINE_EVERY = 500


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
    refused : tuple of str
        The operations ``seen_free`` or ``max_gap`` refused before the one chosen (their f_err was lower).
    """

    step: int
    point: tuple[float, ...]
    operation: str
    f_err: float
    m: int
    forced_splits: int = 0
    candidates: dict | None = field(default=None, compare=False)
    refused: tuple = ()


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
        others (:mod:`cmaplib.method.periodic`). ``(0, 0, pi)`` treats theta / 2 as
        periodic, so that primitives are not split at the seam (Fig. 12);
        None (the paper) keeps every axis ordinary.
    scoring : {"auto", "compiled", "building", "literal"}
        The scorer (:mod:`cmaplib.method.scoring`); ``"auto"`` is the compiled one
        (every kind, periodic axes too). Every scorer makes the same choices; they
        differ in speed.
    neighbours : {"auto", "grid", "scan", "brute"}
        The neighbour index (:mod:`cmaplib.method.neighbours`); ``"auto"`` is the
        grid in 2-D without a periodic axis and the scan otherwise.
    refine : bool, "end" or int
        Beyond the paper (:mod:`cmaplib.method.refine`): apply merges and
        splits anywhere in the model while they lower f_err, never across a
        path the robot took (with ``forced_split``). ``"end"`` (or ``True``)
        refines once, at the end of the stream (:meth:`finish`); an integer K
        refines every K points as well, the schedule of a run that uses the
        model as it goes. A batch run (:meth:`fit`, or :meth:`keep_greedy`
        then :meth:`finish`) with K keeps the lower f_err of the two
        schedules, so that its model is never worse than the greedy's (the
        greedy's model refined at the end is at most the greedy's).
        False (the paper) never refines. Not with a periodic axis.
    seen_free : SeenFree, optional
        Beyond the paper, for laser logs: the cells a log's beams saw free
        (:class:`cmaplib.formats.occupancy.SeenFree`). A candidate of Eq. (7)
        that makes a primitive run through one is refused and the next best
        taken (an add at worst): every beam of the log counts as a path of
        the forced split (4.2.4), not only the current point's. None (the
        paper) refuses nothing. 2-D, without refinement.
    max_gap : float, optional
        Beyond the paper, for laser logs [m]: a join or merge whose point
        and primitives are not linked by distances of at most ``max_gap``
        (the point to a primitive, a primitive to another) is refused, so
        that no primitive bridges an unobserved stretch longer than that
        (on a wall of n_j points the length term of Eq. (3),
        beta length / n_j, no longer holds it back). None (the paper) refuses
        nothing. Without refinement.

    Attributes
    ----------
    primitives_ : list of Primitive
        The model G(n).
    n_points_ : int
    n_forced_splits_ : int
    history_ : list of StepRecord
    scoring_, neighbours_ : str
        The scorer and the neighbour index in use.
    n_refined_ : int
        Changes the refinement applied.
    schedule_ : str or None
        After :meth:`finish`: the schedule whose model was kept, ``"every K"``
        or ``"end"`` (None without refinement).

    Examples
    --------
    Points along a wall 2 m long, 5 cm apart, make one line; Eq. (4) of it is
    its Eq. (3), beta length / n_j (no distance), plus alpha:

    >>> import numpy as np
    >>> wall = np.column_stack([np.linspace(0.0, 2.0, 41), np.zeros(41)])
    >>> identifier = ConstraintIdentifier(alpha=0.01, eps=0.01, primitives="lines").fit(wall)
    >>> [(p.kind, p.n_points) for p in identifier.primitives_]
    [('line', 41)]
    >>> bool(np.isclose(identifier.f_err_, 0.1 * 2.0 / 41 + 0.01))
    True

    The parameters are given by name, as scikit-learn's estimators take them:

    >>> ConstraintIdentifier(0.01)
    Traceback (most recent call last):
    TypeError: ConstraintIdentifier.__init__() takes 1 positional argument but 2 were given
    """

    #: What the identifier holds of the stream (:class:`~cmaplib.method.schedule.Run`), set by ``_reset`` only.
    _run = None

    def __init__(self, *, alpha=DEFAULTS["alpha"], beta=DEFAULTS["beta"], eps=DEFAULTS["eps"],
                 primitives=DIMENSION_DEFAULTS[2]["primitives"], operations=DIMENSION_DEFAULTS[2]["operations"],
                 record=False, tie_tolerance=1e-9,
                 forced_split=True, period=None,
                 scoring="auto", neighbours="auto", refine=False, seen_free=None, max_gap=None):
        self.alpha = alpha
        self.beta = beta
        self.eps = eps
        self.primitives = primitives
        self.operations = operations
        self.record = record
        self.tie_tolerance = tie_tolerance
        self.forced_split = forced_split
        self.period = period
        self.scoring = scoring
        self.neighbours = neighbours
        self.refine = refine
        self.seen_free = seen_free
        self.max_gap = max_gap

    # -- the estimator API --------------------------------------------------

    def fit(self, points, directions=None, paths=None, progress=None):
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
        progress : callable, optional
            ``progress(done, total)`` after every :data:`PROGRESS_EVERY` points and after the last.
        """
        self._reset()
        points = np.asarray(points, dtype=float).reshape(-1, self._dimension)
        if self._run.schedule.every < len(points):  # (a schedule that never fires before the end is the end's)
            self.keep_greedy()
        for i, point in enumerate(points):
            self.partial_fit(
                point,
                None if directions is None else directions[i],
                None if paths is None else paths[i],
            )
            if progress is not None and ((i + 1) % PROGRESS_EVERY == 0 or i + 1 == len(points)):
                progress(i + 1, len(points))
        return self.finish()

    def keep_greedy(self):
        """Run the greedy beside a periodic refinement, so that :meth:`finish` can keep the lower (a batch run).

        A second identifier with the end-of-stream schedule takes every point
        :meth:`partial_fit` takes from here; call it before the first point.
        Nothing to do without a periodic schedule.
        """
        run = self._started()
        if run.schedule.every and run.greedy is None:
            if run.n_points:
                raise InputError("parameters", "refine", self.refine,
                                 "keep_greedy must be called before the first point of a batch")
            run.greedy = ConstraintIdentifier(**{**self.get_params(), "refine": "end", "record": False})
            run.greedy._reset()
        return self

    def finish(self):
        """The end of a batch stream: refine the whole model, keep the lower f_err of the schedules (Eq. 4).

        With ``refine="end"`` the model is refined once; with K it is refined
        (the whole model) and, if :meth:`keep_greedy` ran the greedy beside
        it, the greedy's model refined once is kept instead when its f_err is
        lower (ties keep the periodic one). Each refinement only lowers
        f_err, so the model kept is never worse than the greedy's.
        ``schedule_`` names the one kept. Without refinement nothing changes.
        """
        run = self._started()
        if not run.schedule.active:
            return self
        self.refine_model(whole=True)
        greedy, run.greedy = run.greedy, None
        self.schedule_ = run.schedule.name
        if greedy is not None and greedy.finish().f_err_ < self.f_err_:
            adopted = greedy.run_  # (its model and what it knows of the stream; this identifier's schedule, record)
            adopted.schedule.every = run.schedule.every
            self._run = adopted
            self.schedule_ = greedy.schedule_
        return self

    def get_params(self) -> dict:
        """The constructor's parameters by name (as scikit-learn's estimators give them)."""
        return {name: getattr(self, name) for name in _PARAMETERS}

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
        run = self._started()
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
        if use_path:
            run.schedule.record(path)
        if run.greedy is not None:
            run.greedy.partial_fit(point, direction, path)
        neighbours = self._closest(point)
        every = self.record == "candidates"
        candidates, scores = run.scorer.candidates(run.state, neighbours, point, direction, every)
        best = _first_least(scores, self.tie_tolerance)
        offset = run.scorer.offset(run.state) if every else 0.0
        operation, change = candidates[best]
        change = run.scorer.built(run.state, operation, change, neighbours, point, direction)
        refused = ()
        if self.seen_free is not None or self.max_gap is not None:
            candidates, scores, best, change, refused = self._not_refused(candidates, scores, best, change,
                                                                          neighbours, point, direction)
        run.state.apply(change)
        run.n_points += 1
        if run.schedule.due(run.n_points):
            self.refine_model()
        if self.record:
            self.history_.append(StepRecord(
                step=self.n_points_,
                point=tuple(float(c) for c in point),
                operation=candidates[best][0].name,
                f_err=self.f_err_,
                m=len(self.primitives_),
                forced_splits=forced,
                refused=refused,
                candidates=(
                    {op.name: float(s) + offset for (op, _), s in zip(candidates, scores)}
                    if self.record == "candidates" else None
                ),
            ))
        return self

    # -- what the model is ----------------------------------------------------

    @property
    def run_(self) -> Run:
        """What the identifier holds of the stream (:class:`~cmaplib.method.schedule.Run`): state, schedule, counts."""
        return self._started()

    @property
    def n_points_(self) -> int:
        """Points integrated so far (or the model's when continued, :meth:`start_from`)."""
        return self._started().n_points

    @property
    def n_forced_splits_(self) -> int:
        """Forced splits applied so far (4.2.4)."""
        return self._started().n_forced_splits

    @property
    def n_refined_(self) -> int:
        """Changes the refinement applied (beyond the paper)."""
        return self._started().schedule.applied

    @property
    def _state(self):
        return self._started().state

    @property
    def _scorer(self):
        return self._started().scorer

    @property
    def primitives_(self) -> list:
        """The model G(n): its primitives (the model state's list)."""
        return self._state.primitives

    @property
    def f_err_(self) -> float:
        """Eq. (4) of the current model, from the cached err_j."""
        return self._state.f_err(self.alpha)

    @property
    def model_(self) -> ConstraintModel:
        """The current G(n) as an immutable :class:`ConstraintModel`."""
        return ConstraintModel(tuple(self.primitives_), self.alpha, self.beta)

    def start_from(self, model, n_points: int | None = None):
        """Make ``model`` the current G(n), to integrate the rest of a stream with :meth:`partial_fit`.

        ``model`` (a :class:`ConstraintModel`, as :func:`cmaplib.formats.geojson.read_map`
        reads it saved with its points) holds what an identifier had after
        ``n_points`` points (its n by default); the primitives take their
        places in its order. Continuing the stream from there gives the model
        the uninterrupted run gives, bit for bit (tested), for the paper's
        greedy; a refining identifier would lack the paths before the save,
        so it is refused.
        """
        self._reset()
        if self._run.schedule.active:
            raise InputError("parameters", "refine", self.refine,
                             "a model cannot be continued with refinement (the paths before it are not kept)")
        for index, primitive in enumerate(model.primitives):
            if primitive.kind not in self._kinds:
                raise InputError("map", f"features[{index}].properties.kind", primitive.kind,
                                 f"not in the identifier's primitives {list(self._kinds)}")
            if len(primitive.points) != primitive.n_points:
                raise InputError("map", f"features[{index}].properties.points", None,
                                 "the map was saved without its points: it can be evaluated, not continued "
                                 "(save it with --with-points)")
            self._state.apply(Change((), (primitive,)))
        self._run.n_points = model.n if n_points is None else int(n_points)
        return self

    def refine_model(self, whole: bool = False) -> int:
        """Refine the model now (:func:`.refine.refine`): the primitives changed since the last refinement.

        The whole model the first time, or with ``whole``. Returns the number of changes applied.
        """
        run = self._started()
        return run.schedule.refine(run.state, self._kinds, self.alpha, self.beta, self.eps,
                                   self.scoring_ == "compiled", whole)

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
        planar = self._period is None and self._dimension == 2  # (where the grid applies)
        self.scoring_ = _part("scoring", self.scoring, SCORERS, "compiled", True)
        self.neighbours_ = _part("neighbours", self.neighbours, NEIGHBOURS, "grid" if planar else "scan", planar)
        scorer = SCORERS[self.scoring_]
        scorer = (scorer(self._operations, self.alpha, self.beta, self._period, self.tie_tolerance)
                  if scorer is CompiledScorer else scorer(self._operations, self.alpha, self.beta, self._period))
        schedule = RefinementSchedule(self.refine, self._period)
        check_refusals(self.seen_free, self.max_gap, self._dimension, self._period, schedule.active,
                       self._operations)
        self._run = Run(scorer, ModelState(self.beta, NEIGHBOURS[self.neighbours_](self._dimension, self._period)),
                        schedule)
        self.schedule_ = None
        self.history_ = []

    def _started(self) -> Run:
        """The run of the stream, begun (:meth:`_reset`) by the first call that needs one."""
        if self._run is None:
            self._reset()
        return self._run

    def _not_refused(self, candidates, scores, best, change, neighbours, point, direction):
        """The least-f_err candidate that neither option refuses (``seen_free``, ``max_gap``).

        When Eq. (7)'s choice is refused, every candidate is scored (the
        scorer's pruning drops those that cannot be the least, one of which
        may be the next) and they are tried in the order of the choice
        (score, then the operation's place, as :func:`_first_least` breaks
        ties); an add (one point, touching nothing) is never refused, so one
        is always found (:func:`.refusals.check_refusals` asks for one). Returns ``(candidates,
        scores, best, change, refused)``, ``refused`` the names of the operations
        passed over.
        """
        if not self._refused(change, point):
            return candidates, scores, best, change, ()
        candidates, scores = self._scorer.candidates(self._state, neighbours, point, direction, True)
        trial, refused = np.array(scores, dtype=float), []
        while np.isfinite(trial).any():
            best = _first_least(trial, self.tie_tolerance)
            operation, change = candidates[best]
            change = self._scorer.built(self._state, operation, change, neighbours, point, direction)
            if not self._refused(change, point):
                return candidates, scores, best, change, tuple(refused)
            refused.append(operation.name)
            trial[best] = np.inf
        raise InputError("parameters", "operations", self.operations, "every candidate was refused (no add)")

    def _refused(self, change, point) -> bool:
        """Whether ``seen_free`` or ``max_gap`` refuses ``change`` (:func:`.refusals.refused`)."""
        return refused(change, point, self._state.primitives, self.seen_free, self.max_gap)

    def _closest(self, point: np.ndarray) -> list[int]:
        """Indices of the closest primitives (up to the third), by (distance, index)."""
        if not self._state.primitives:
            return []
        return self._state.neighbours.closest(self._state, point)

    def _forced_splits(self, path) -> int:
        """Split every primitive the robot has passed through (4.1.1, 4.2.4).

        The robot passed through a primitive when its path since the previous
        constrained point intersects the primitive while both of the path's
        ends lie farther than ``eps`` from it (shapely decides what the
        neighbour index leaves undecided). The primitive's points are divided at the
        crossing and each split variant (one per enabled kind) is scored by
        Eq. (4); the best is kept.
        """
        path = np.asarray(path, dtype=float).reshape(-1, 2)
        primitives = self._state.primitives
        if len(path) < 2 or not primitives:
            return 0
        vertices = path.tolist()  # (Python's checks are quicker than numpy's on a few vertices)
        if not all(math.isfinite(c) for vertex in vertices for c in vertex) or all(
                vertex == vertices[0] for vertex in vertices):
            return 0  # (the last: a path of length 0)
        passed, undecided = self._state.neighbours.crossings(self._state, path, self.eps)
        if not passed and not undecided:
            return 0
        travelled = shapely.linestrings(path)
        if undecided:
            passed = sorted(passed + pass_through.passed(primitives, undecided, travelled, path_ends(path), self.eps))
        count = 0
        for index in passed:
            primitive = primitives[index]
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
            self._state.apply(changes[_first_least(self._scorer.scores(self._state, changes), self.tie_tolerance)])
            count += 1
        self._run.n_forced_splits += count
        return count


def reference_identifier(**parameters) -> ConstraintIdentifier:
    """The literal reference of Eq. (6)-(7), the test oracle: the identifier with the literal parts.

    It finds the closest primitives by computing the distance to every one
    (:class:`~cmaplib.method.neighbours.BruteNeighbours`), tests every primitive for
    forced splits with shapely, and scores every candidate by building the
    whole model G_k(n) and evaluating Eq. (4) on it from scratch
    (:class:`~cmaplib.method.scoring.LiteralScorer`). It is slow by design.
    ``parameters`` are the :class:`ConstraintIdentifier`'s others.
    """
    return ConstraintIdentifier(**parameters, scoring="literal", neighbours="brute")


def _part(name: str, value, choices: dict, auto: str, fast: bool) -> str:
    """The part ``value`` names (``"auto"``: ``auto``); ``fast`` says whether the grid applies."""
    chosen = auto if value == "auto" else value
    if chosen not in choices:
        raise InputError("parameters", name, value, f"choose one of {['auto', *choices]}")
    if chosen == "grid" and not fast:
        raise InputError("parameters", name, value, "applies to 2-D primitives without a periodic axis only")
    return chosen


def _first_least(scores, tolerance: float) -> int:
    """Index of the first score within ``tolerance`` of the least (Eq. 7 with ties)."""
    bound = min(scores) + tolerance
    return next(i for i, score in enumerate(scores) if score <= bound)


def _check_parameters(alpha, beta, eps) -> None:
    for name, value in (("alpha", alpha), ("beta", beta), ("eps", eps)):
        check("parameters", name, value)
