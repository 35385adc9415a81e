"""Planning on the constraint map (beyond the paper): shortest paths for the robot's centre.

:func:`plan` takes a model (or a saved map) and two points; :class:`VisibilityPlanner`
keeps its graph for many queries. docs/decisions.md, "Planning on the constraint map".
"""

from __future__ import annotations

from ..errors import InputError
from ..paper import DEFAULTS
from .visibility import PlannedPath, VisibilityPlanner

__all__ = ["plan", "planner_for", "PlannedPath", "VisibilityPlanner"]


def planner_for(map_or_model, clearance: float | None = None, gap: float = 0.0) -> VisibilityPlanner:
    """The planner of a model or a saved map (:class:`cmaplib.formats.geojson.SavedMap`).

    ``clearance`` defaults to the map's eps (the paper's, 0.01 m, for a model
    or a map that does not record one).
    """
    model = getattr(map_or_model, "model", map_or_model)
    if clearance is None:
        clearance = getattr(map_or_model, "eps", None) or DEFAULTS["eps"]
    primitives = list(model.primitives)
    if any(p.dimension != 2 for p in primitives):
        raise InputError(getattr(map_or_model, "source", "map"), "kind", primitives[0].kind,
                         "planning needs a 2-D map (lines, arcs, cubics)")
    return VisibilityPlanner(primitives, clearance, gap)


def plan(map_or_model, start, goal, clearance: float | None = None, gap: float = 0.0) -> PlannedPath | None:
    """The shortest path from ``start`` to ``goal`` that keeps ``clearance`` off every primitive; None if none."""
    return planner_for(map_or_model, clearance, gap).plan(start, goal)
