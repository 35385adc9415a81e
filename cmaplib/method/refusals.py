"""What the identifier refuses beyond the paper, for laser logs: candidates through seen-free cells, or across gaps.

A candidate of Eq. (7) is refused when one of its new primitives runs
through a cell the log saw free (``seen_free``, a
:class:`cmaplib.formats.occupancy.SeenFree` or anything with its
``contradicts(primitive)``), or when it joins a point and primitives that no
chain of distances of at most ``max_gap`` links (the point to a primitive, a
primitive to another): a bridge over a stretch no return saw. The
identifier then takes the next best candidate (an add, which touches
nothing, is never refused). docs/decisions.md, "Maps of real buildings".
"""

from __future__ import annotations

import shapely

from ..errors import InputError
from ..parameters import check

__all__ = ["refused", "check_refusals"]


def refused(change, point, primitives, seen_free=None, max_gap: float | None = None) -> bool:
    """Whether ``change`` (a :class:`~cmaplib.method.operations.Change` of ``primitives``, made for ``point``)
    is refused by ``seen_free`` or by ``max_gap`` [m] (the module's rules)."""
    if seen_free is not None and any(seen_free.contradicts(p) for p in change.added if p.n_points >= 2):
        return True
    if max_gap is None or not change.removed:
        return False
    parts = [primitives[i] for i in change.removed]
    # the point and the parts, linked where nearer than max_gap (single linkage), grown from the point
    reached = {k for k, p in enumerate(parts) if float(p.distance(point[None])[0]) <= max_gap}
    frontier = list(reached)
    while frontier:
        k = frontier.pop()
        for j in range(len(parts)):
            if j not in reached and shapely.distance(parts[k].geometry, parts[j].geometry) <= max_gap:
                reached.add(j)
                frontier.append(j)
    return len(reached) < len(parts)


def check_refusals(seen_free, max_gap, dimension: int, period, refines: bool, operations) -> None:
    """``seen_free`` and ``max_gap``: 2-D without a periodic axis, max_gap > 0 [m], an add among the operations
    (the candidate never refused) and no refinement (which does not consult them).

    Raises
    ------
    InputError
        Naming the parameter and its value.
    """
    if max_gap is not None:
        check("parameters", "max_gap", max_gap)
    if seen_free is not None and not callable(getattr(seen_free, "contradicts", None)):
        raise InputError("parameters", "seen_free", type(seen_free).__name__, "must be None or a SeenFree")
    for name, value in (("seen_free", seen_free), ("max_gap", max_gap)):
        if value is None:
            continue
        if dimension != 2 or period is not None:
            raise InputError("parameters", name, value, "applies to 2-D primitives without a periodic axis only")
        if refines:
            raise InputError("parameters", name, value, "not with refine: the refinement does not consult it")
        if not any(operation.action == "add" for operation in operations):
            raise InputError("parameters", name, value, "needs an add among the operations (never refused)")
