"""The best the paper's objective can reach on a stream: a known model of the same points.

The greedy argmin of Eq. (7) gives one model of the constrained points. To
tell how far it is from the optimum of Eq. (4), the *ground-truth assignment
model*: every point assigned to its constraint piece (``pieces``); each piece
becomes one primitive of its kind fitted to its points (a line where the
primitive set has no arcs), or its points stay single primitives, whichever
Eq. (3)-(4) prices lower. It is made of the library's primitives, so its
f_err bounds the optimum of Eq. (4) on these points from above.
:func:`gap_report` gives it beside the greedy's model and the coverage
ceiling (``ceiling``). docs/decisions.md ("Why the numbers differ, measured")
gives the reasons for each definition.
"""

from __future__ import annotations

from math import fsum

import numpy as np
from scipy.spatial import cKDTree

from ..method.model import ConstraintModel, map_bytes, primitive_errors
from ..method.primitives import PRIMITIVE_TYPES, LineSegment, primitive_set
from ..paper import DEFAULTS
from .ceiling import coverage_ceiling_percent
from .pieces import _groups, assign_points, constraint_pieces
from .quality import SAMPLE_SPACING, constraint_samples

__all__ = ["ground_truth_model", "gap_report", "single_points", "GAP_KEYS"]

GAP_KEYS = ("f_err", "single_points", "constraint_pieces", "truth_primitives", "truth_f_err", "truth_coverage_percent",
            "truth_map_bytes", "truth_single_points", "pieces_reached", "coverage_ceiling_percent")



def _piece_class(kind: str, primitives):
    kinds = primitive_set(primitives)
    return PRIMITIVE_TYPES[kind if kind in kinds else "line"]



def _piece_primitives(space, points, directions, alpha, beta, primitives, owner, memo=None):
    """Per piece with points: its indices, and its primitive, or None where its points stay single (Eq. 3-4).

    ``memo`` (one dict per stream, kept across its prefixes) holds each
    piece's latest primitive with the number of its points: a prefix's piece
    with as many points has the same points.
    """
    pieces = constraint_pieces(space)
    memo = {} if memo is None else memo
    chosen = []
    for j, index in _groups(owner):
        kept = memo.get(("primitive", j))
        if kept is None or kept[0] != len(index):
            primitive = _piece_class(pieces[j].kind, primitives).from_arrays(points[index], directions[index])
            kept = memo[("primitive", j)] = (len(index), primitive if primitive.error(beta) + alpha < len(index) * alpha
                                             else None)
        chosen.append((index, kept[1]))
    return chosen


def _as_stream(points, directions):
    points = np.ascontiguousarray(np.reshape(np.asarray(points, dtype=float), (-1, 2)))
    directions = (np.zeros_like(points) if directions is None else
                  np.ascontiguousarray(np.reshape(np.asarray(directions, dtype=float), (-1, 2))))
    return points, directions


def ground_truth_model(space, points, directions=None, alpha: float = DEFAULTS["alpha"], beta: float = DEFAULTS["beta"],
                       primitives="lines+arcs+cubics", assignment=None) -> ConstraintModel:
    """The ground-truth assignment model of a 2-D stream (see the module docstring).

    Each piece with points becomes one primitive of its kind (a line when
    ``primitives`` has no arcs) when ``err_j + alpha`` (Eq. 3-4) is below
    ``n_j * alpha``, what its points cost as single primitives (a single
    point's err_j is 0); otherwise its points stay single.

    Parameters
    ----------
    space : ConfigurationSpace
    points : array_like, shape (n, 2)
    directions : array_like, shape (n, 2), optional
        The robot's motion at each point (which side is constrained).
    alpha, beta : float
        Eq. (4) and Eq. (3).
    primitives : str
        The primitive set of the run it is compared with.
    assignment : ndarray, optional
        :func:`assign_points` of these points, when the caller has it.

    Returns
    -------
    ConstraintModel
        Piece by piece, each piece's single points in stream order.
    """
    points, directions = _as_stream(points, directions)
    owner = assign_points(constraint_pieces(space), points) if assignment is None else assignment
    model = []
    for index, primitive in _piece_primitives(space, points, directions, alpha, beta, primitives, owner):
        if primitive is not None:
            model.append(primitive)
        else:
            model.extend(LineSegment.from_arrays(points[i:i + 1].copy(), directions[i:i + 1].copy()) for i in index)
    return ConstraintModel(tuple(model), alpha, beta)


def gap_report(model: ConstraintModel, space, points, directions, eps: float, primitives,
               spacing: float = SAMPLE_SPACING, assignment=None, memo=None, samples=None) -> dict:
    """The numbers that split the gap to the paper, by name (``GAP_KEYS``).

    The ground-truth model's numbers are those of :func:`ground_truth_model`
    (the same f_err to the bit), computed without building its single points.

    Parameters
    ----------
    model : ConstraintModel
        The identified model of ``points``.
    space : ConfigurationSpace
    points, directions : array_like, shape (n, 2)
    eps : float
        Eq. (9) [m].
    primitives : str
        The run's primitive set.
    spacing : float
        Of the coverage samples [m].
    assignment : ndarray, optional
        :func:`assign_points` of ``points`` (a prefix of a whole stream's is the prefix's).
    memo : dict, optional
        One per stream, kept across the checkpoints of its run: what a piece
        with as many points as at an earlier checkpoint needs is not refitted.
    samples : ndarray, optional
        ``quality.constraint_samples(space.constraints, spacing)``, when the
        caller has them.

    Returns
    -------
    dict
        ``f_err``: the model's Eq. (4); ``single_points``: its one-point
        primitives; ``truth_primitives``, ``truth_f_err``,
        ``truth_coverage_percent``, ``truth_map_bytes``: the ground-truth
        model's; ``truth_single_points``: its points left single although
        their piece has others (Eq. 4 prices the piece higher);
        ``pieces_reached`` of ``constraint_pieces``: pieces with an assigned
        point; ``coverage_ceiling_percent``.
    """
    points, directions = _as_stream(points, directions)
    pieces = constraint_pieces(space)
    report = {"f_err": model.f_err, "single_points": single_points(model), "constraint_pieces": len(pieces)}
    if len(points) == 0:
        return {**report, "truth_primitives": 0, "truth_f_err": 0.0, "truth_coverage_percent": 0.0,
                "truth_map_bytes": 0, "truth_single_points": 0, "pieces_reached": 0,
                "coverage_ceiling_percent": 0.0}
    samples = constraint_samples(space.constraints, spacing) if samples is None else samples
    owner = assign_points(pieces, points) if assignment is None else assignment
    chosen = _piece_primitives(space, points, directions, model.alpha, model.beta, primitives, owner, memo)
    kept = [primitive for _, primitive in chosen if primitive is not None]
    single = np.concatenate([index for index, primitive in chosen if primitive is None] or [np.empty(0, int)])
    errors = primitive_errors(kept, model.beta) + [0.0] * len(single)  # a single point's err_j is 0 (Eq. 3)
    covered = ConstraintModel(tuple(kept), model.alpha, model.beta).distance(samples) < eps
    if len(single):
        distance, _ = cKDTree(points[single]).query(samples, distance_upper_bound=eps)
        covered |= distance < eps  # Eq. (9) for a one-point primitive: the distance to its point
    return {
        **report,
        "truth_primitives": len(errors),
        "truth_f_err": fsum(errors) + model.alpha * len(errors),
        "truth_coverage_percent": 100.0 * float(np.mean(covered)),
        "truth_map_bytes": map_bytes(kept)["paper"] + len(single) * LineSegment.paper_nbytes,
        "truth_single_points": len(single) - int(np.sum(np.bincount(owner) == 1)),
        "pieces_reached": len(chosen),
        "coverage_ceiling_percent": coverage_ceiling_percent(space, points, eps, samples, owner, memo),
    }


def single_points(model: ConstraintModel) -> int:
    """Primitives of ``model`` that hold a single constrained point."""
    return int(sum(p.n_points == 1 for p in model.primitives))

