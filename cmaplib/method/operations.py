"""Operations that integrate a new constrained point into the model (Section 4.2).

An operation is data: a name, the action it performs, which of the closest
primitives it uses (rank 0 is the closest) and, for the actions that build a
primitive, the kind it builds. Each operation proposes a :class:`Change` to
the model; the identifier keeps the change that minimises Eq. (7).

``ACTIONS`` is the one table of the actions, the greedy's (Section 4.2: the
argmin of Eq. 7 around the newest point) and the refinement's (beyond the
paper: the same kinds of change anywhere in the model,
:mod:`cmaplib.method.refine`): what each adds and builds, where it applies,
and its two forms named as a pair, the literal one that builds the change
and the compiled one that scores it without building it (tested equal, to
the bit).

``OPERATIONS`` lists the operations of Table 1 and Table 2 by name and
``OPERATION_SETS`` names the sets A-E of Table 1 and the eight operations of
Table 2. :func:`expand` turns a set into its variants for a primitive set
("merge closest two" becomes one operation per enabled primitive kind).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from . import periodic
from .model import replace_in_place
from .primitives import PRIMITIVE_TYPES, Primitive, primitive_set

__all__ = [
    "Action",
    "ACTIONS",
    "Operation",
    "Change",
    "OPERATIONS",
    "OPERATION_SETS",
    "expand",
    "propose",
    "apply_change",
    "split_at_deviation",
    "split_at_parameter",
]


@dataclass(frozen=True)
class Operation:
    """One operation oper_k of Eq. (6).

    Attributes
    ----------
    name : str
        Unique name, e.g. ``"merge_closest_two:arc"``.
    action : {"add", "join", "merge", "join_split"}
    ranks : tuple of int
        Ranks of the closest primitives it uses (0 = closest).
    kind : str or None
        Kind of primitive it builds; ``None`` for a join, which refits the
        primitive it joins with its own kind (docs/decisions.md).
    """

    name: str
    action: str
    ranks: tuple[int, ...]
    kind: str | None = None


@dataclass(frozen=True)
class Change:
    """What an operation does to the model: remove some primitives, add others.

    The first added primitive takes the place of the lowest removed index and
    the others are appended, so the order of the model is deterministic.
    """

    removed: tuple[int, ...]
    added: tuple[Primitive, ...]


@dataclass(frozen=True)
class Action:
    """What an action does to the model, once for both of its forms (the literal and the compiled).

    Attributes
    ----------
    code : int or None
        The action's code in the greedy's compiled scoring
        (:func:`cmaplib.method.scoring.candidate_scores`); None for the
        refinement's moves, which :func:`cmaplib.method.refine.move_gains`
        scores in its own order.
    adds : int
        Primitives it adds (it removes those it uses).
    builds : bool
        Whether it builds a primitive of each enabled kind (one operation
        variant per kind, :func:`expand`); a join (and a handover) refits the
        primitive it joins with that primitive's own kind.
    scope : {"greedy", "refine"}
        Where it applies: to the newest point (Eq. 7) or anywhere in the model.
    literal, compiled : str
        The pair of its forms, ``module.function`` below :mod:`cmaplib.method`:
        the one that builds the change, the one that scores it without building.
    """

    code: int | None
    adds: int
    builds: bool
    scope: str = "greedy"
    literal: str = "operations.propose"
    compiled: str = "scoring.candidate_scores"


_REFINE = {"scope": "refine", "literal": "refine.moves", "compiled": "refine.move_gains"}

#: The actions of Section 4.2: add (4.2.1), join (4.2.2), merge (4.2.3), join and split (4.2.4); and the
#: refinement's moves of a primitive (beyond the paper): merged with its nearest neighbours (4.2.3), an end point
#: handed over to a neighbour (a join, 4.2.2, with the point taken from where it was), split at its largest
#: deviation (4.2.4).
ACTIONS = {
    "add": Action(0, 1, True),
    "join": Action(1, 1, False),
    "merge": Action(2, 1, True),
    "join_split": Action(3, 2, True),
    "merge_neighbours": Action(None, 1, True, **_REFINE),
    "handover": Action(None, 2, False, **_REFINE),
    "split": Action(None, 2, True, **_REFINE),
}

#: The operations of Tables 1 and 2: name -> (action, ranks of the closest primitives used).
OPERATIONS = {
    "add": ("add", ()),
    "join_closest": ("join", (0,)),
    "join_second_closest": ("join", (1,)),
    "join_third_closest": ("join", (2,)),
    "merge_closest_two": ("merge", (0, 1)),
    "merge_second_third": ("merge", (1, 2)),
    "merge_closest_three": ("merge", (0, 1, 2)),
    "join_and_split": ("join_split", (0,)),
}

_TABLE1_D = ("add", "join_closest", "join_second_closest", "join_third_closest",
             "merge_closest_two", "merge_closest_three")

#: Table 1 (sets A-E, Section 4.2.6) and Table 2 (the 3-DOF experiments, Section 5.2).
OPERATION_SETS = {
    "A": ("add", "join_closest"),
    "B": ("add", "join_closest", "join_second_closest"),
    "C": ("add", "join_closest", "join_second_closest", "merge_closest_two"),
    "D": _TABLE1_D,
    "E": _TABLE1_D + ("join_and_split",),
    "table2": ("add", "join_closest", "join_second_closest", "join_third_closest",
               "merge_closest_two", "merge_second_third", "merge_closest_three", "join_and_split"),
}


def expand(operation_set, primitives) -> tuple[Operation, ...]:
    """The operations of a set, one variant per primitive kind where they build one.

    Parameters
    ----------
    operation_set : str or sequence of str
        A key of ``OPERATION_SETS`` or a sequence of keys of ``OPERATIONS``.
    primitives : str or sequence of str
        A primitive set name or primitive kinds (see ``primitive_set``).

    Raises
    ------
    ValueError
        For an unknown operation set or operation name.
    """
    kinds = primitive_set(primitives)
    if isinstance(operation_set, str):
        if operation_set not in OPERATION_SETS:
            raise InputError("parameters", "operations", operation_set,
                             f"unknown operation set; choose one of {sorted(OPERATION_SETS)}")
        names = OPERATION_SETS[operation_set]
    else:
        names = tuple(operation_set)
    unknown = [n for n in names if n not in OPERATIONS]
    if unknown or not names:
        raise InputError("parameters", "operations", unknown or names,
                         f"unknown operation; choose from {sorted(OPERATIONS)}")
    expanded = []
    for name in names:
        action, ranks = OPERATIONS[name]
        if ACTIONS[action].builds:
            expanded.extend(Operation(f"{name}:{kind}", action, ranks, kind) for kind in kinds)
        else:
            expanded.append(Operation(name, action, ranks, None))
    return tuple(expanded)


def propose(operation: Operation, primitives, neighbours, point, direction, memo=None,
            period=None) -> Change | None:
    """The change ``operation`` makes to integrate ``point``, or None if it cannot apply.

    Parameters
    ----------
    operation : Operation
    primitives : sequence of Primitive
        The model G(n-1).
    neighbours : sequence of int
        Indices of the closest primitives to ``point``, closest first.
    point, direction : ndarray, shape (d,)
        The new constrained point x_n [m] and the robot's motion direction.
    memo : dict, optional
        Shared by the operations of one step, so that "join closest" and the
        join-and-split variants fit the joined primitive once.
    period : ndarray, shape (d,), optional
        Periods of the periodic axes (:mod:`cmaplib.method.periodic`): the new point
        joins through its image nearest the primitive, merged primitives are
        brought next to the closest one, and results are made canonical.
    """
    if len(neighbours) < len(operation.ranks) or (
        operation.ranks and max(operation.ranks) >= len(neighbours)
    ):
        return None
    used = tuple(int(neighbours[r]) for r in operation.ranks)
    point, direction = np.asarray(point).reshape(1, -1), np.asarray(direction).reshape(1, -1)
    if operation.action == "add":
        return Change((), (_fitted(operation.kind, point, direction, period),))
    if operation.action == "join":
        return Change(used, (_joined(primitives, used[0], point, direction, memo, period),))
    if operation.action == "merge":
        # the merged primitive depends only on the combined points (4.2.3)
        first = primitives[used[0]]
        points = np.concatenate([first.points] + [periodic.align(primitives[i].points, first.points, period)
                                                   for i in used[1:]]
                                + [periodic.nearest_image(first, point[0], period)[None, :]])
        directions = np.concatenate([primitives[i].directions for i in used] + [direction])
        return Change(tuple(sorted(used)), (_fitted(operation.kind, points, directions, period),))
    if operation.action == "join_split":
        joined = _joined(primitives, used[0], point, direction, memo, period)
        parts = split_at_deviation(joined)
        if parts is None:
            return None
        return Change(used, tuple(_fitted(operation.kind, joined.points[p], joined.directions[p], period)
                                  for p in parts))
    raise ValueError(f"operations: unknown action {operation.action!r} in {operation.name!r}")


def _fitted(kind, points, directions, period):
    """A primitive of ``kind`` fitted to the points (moved to canonical position on a periodic axis)."""
    return PRIMITIVE_TYPES[kind].from_arrays(periodic.canonical(points, period), directions)


def _joined(primitives, index, point, direction, memo, period):
    """``primitives[index]`` refitted with the new point, computed once per step."""
    if memo is not None and index in memo:
        return memo[index]
    primitive = primitives[index]
    image = periodic.nearest_image(primitive, point[0], period)[None, :]
    joined = _fitted(primitive.kind, np.concatenate([primitive.points, image]),
                     np.concatenate([primitive.directions, direction]), period)
    if memo is not None:
        memo[index] = joined
    return joined


def split_at_deviation(primitive) -> tuple[np.ndarray, np.ndarray] | None:
    """Split a primitive's points at the point toward the middle with the largest deviation (4.2.4).

    The points are ordered along the primitive (its ``parameter``); "toward the
    middle" is the central half of that order, and the split point is the one
    there with the largest distance to the primitive. It ends the first part
    (``primitive.split_order``, the compiled scoring's split).

    Returns
    -------
    (first, second) : two index arrays into ``primitive.points``, both non-empty,
        or None when the primitive has fewer than two points.
    """
    if primitive.n_points < 2:
        return None
    order, cut = primitive.split_order()
    return order[: int(cut) + 1], order[int(cut) + 1:]


def split_at_parameter(primitive, t: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Split a primitive's points at position ``t`` along it (a forced split, 4.2.4).

    Returns the index arrays of the points before and from ``t``, or None if
    either side would be empty.
    """
    before = primitive.parameter(primitive.points) < t
    if before.all() or not before.any():
        return None
    return np.flatnonzero(before), np.flatnonzero(~before)


def apply_change(primitives, change: Change) -> list:
    """The primitive list after ``change`` (see :class:`Change` for the order)."""
    result = list(primitives)
    replace_in_place(result, change.removed, change.added)
    return result
