"""Planning on the constraint map (beyond the paper): shortest paths for the robot's centre.

:func:`plan` takes a model (or a saved map) and two points; :class:`VisibilityPlanner`
keeps its graph for many queries. docs/decisions.md, "Planning on the constraint map".
"""

from __future__ import annotations

from ..errors import InputError
from ..paper import DEFAULTS
from .implied import implied_obstacles
from .visibility import CURVE_TOLERANCE, PlannedPath, VisibilityPlanner

__all__ = ["plan", "planner_for", "PlannedPath", "VisibilityPlanner"]


def planner_for(map_or_model, *, clearance: float | None = None, gap: float = 0.0,
                robot_radius: float | None = None, implied: bool = True) -> VisibilityPlanner:
    """The planner of a model or a saved map (:class:`cmaplib.formats.geojson.SavedMap`).

    ``clearance`` defaults to the map's eps (the paper's, 0.01 m, for a model
    or a map that does not record one). With ``implied`` and a robot radius
    (``robot_radius``, else the map's), the disc behind every constraint is
    blocked too (:mod:`cmaplib.planning.implied`).
    """
    model = getattr(map_or_model, "model", map_or_model)
    if clearance is None:
        clearance = getattr(map_or_model, "eps", None) or DEFAULTS["eps"]
    if robot_radius is None:
        robot_radius = getattr(map_or_model, "robot_radius", None)
    primitives = list(model.primitives)
    if any(p.dimension != 2 for p in primitives):
        raise InputError(getattr(map_or_model, "source", "map"), "kind", primitives[0].kind,
                         "planning needs a 2-D map (lines, arcs, cubics)")
    blocked = None
    if implied and robot_radius is not None:
        blocked = implied_obstacles(primitives, robot_radius, clearance, CURVE_TOLERANCE * clearance)
    return VisibilityPlanner(primitives, clearance=clearance, gap=gap, blocked=blocked)


def plan(map_or_model, start, goal, *, clearance: float | None = None, gap: float = 0.0,
         robot_radius: float | None = None, implied: bool = True) -> PlannedPath | None:
    """The shortest path from ``start`` to ``goal`` that keeps ``clearance`` off every primitive; None if none.

    Examples
    --------
    Across a wall from (0, 0) to (2, 0), keeping 0.1 m off it: round its end at x = 2.

    >>> import numpy as np
    >>> from cmaplib import ConstraintIdentifier
    >>> wall = np.column_stack([np.linspace(0.0, 2.0, 41), np.zeros(41)])
    >>> model = ConstraintIdentifier(alpha=0.01, eps=0.01, primitives="lines").fit(wall).model_
    >>> path = plan(model, (1.0, -0.5), (1.0, 0.5), clearance=0.1)
    >>> bool(path.points[1:-1, 0].min() > 2.1), round(path.length, 2)
    (True, 2.65)
    """
    planner = planner_for(map_or_model, clearance=clearance, gap=gap, robot_radius=robot_radius, implied=implied)
    return planner.plan(start, goal)
