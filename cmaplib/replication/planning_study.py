"""The planning study (beyond the paper): paths on the constraint map against paths on grids, and the optimum.

The paper motivates geometric maps by path planning (Section 1: grids
"prohibit the use of many path-planning algorithms"; geometric maps need
"considerably less memory and hence less computation for path planning").
:func:`query_pairs` draws start and goal pairs in the reachable free space;
:func:`planning_rows` plans each pair with every planner and measures it:
found (where the optimum exists), valid (inside the true free configuration
space), length over the optimum's, time per query; :func:`planner_rows` the
time to build each planner and its memory. The notebook ``planning`` runs it.
"""

from __future__ import annotations

import time

import numpy as np
import shapely

from ..errors import InputError
from ..evaluation.planning_baselines import GridPlanner, optimum_planner, path_is_valid
from ..planning import VisibilityPlanner

__all__ = ["query_pairs", "build_planners", "planning_rows", "INSET"]

#: Starts and goals lie at least this far inside the free configuration space [m] (off the constraints).
INSET = 0.1


def query_pairs(space, count: int, seed: int = 0) -> np.ndarray:
    """``count`` start / goal pairs, shape (count, 2, 2), each in one connected part of the free space.

    Uniform over the free configuration space shrunk by ``INSET`` (rejection
    sampling); the goal is drawn in the start's part, so that a path exists.
    """
    rng = np.random.default_rng(seed)
    inner = space.free.buffer(-INSET)
    parts = [p for p in getattr(inner, "geoms", [inner]) if not p.is_empty]
    if not parts:
        raise InputError(space.world.source, "free", "empty", f"no free space {INSET} m inside the constraints")
    weights = np.array([p.area for p in parts]) / sum(p.area for p in parts)
    pairs = np.empty((count, 2, 2))
    for k in range(count):
        part = parts[rng.choice(len(parts), p=weights)]
        x0, y0, x1, y1 = part.bounds
        for end in range(2):
            while True:
                point = rng.uniform((x0, y0), (x1, y1))
                if shapely.intersects_xy(part, *point):
                    pairs[k, end] = point
                    break
    return pairs


def build_planners(model, space, clearance: float, gaps=(0.0,), resolutions=(0.1, 0.05)) -> tuple[dict, list]:
    """The planners of one map and world, and a row each: build time and memory.

    ``map (gap D)`` for each D of ``gaps`` (:class:`cmaplib.planning.VisibilityPlanner`
    on the model's primitives, the map's own bytes added to the planner's);
    ``grid R m`` for each resolution (:class:`GridPlanner`); ``optimum``.
    """
    from ..method.model import map_bytes

    planners, rows = {}, []
    builders = {f"map (gap {gap:g} m)": (lambda g=gap: VisibilityPlanner(model.primitives, clearance, g))
                for gap in gaps}
    builders.update({f"grid {r:g} m": (lambda r=r: GridPlanner(space, r)) for r in resolutions})
    builders["optimum"] = lambda: optimum_planner(space)
    for name, build in builders.items():
        started = time.perf_counter()
        planner = build()
        seconds = time.perf_counter() - started
        planners[name] = planner
        structure = planner.nbytes + (map_bytes(model.primitives)["ours"] if name.startswith("map") else 0)
        rows.append({"planner": name, "seconds_build": seconds, "bytes": int(structure),
                     "nodes": len(getattr(planner, "nodes", ())), "edges": len(getattr(planner, "edges", ()))})
    return planners, rows


def planning_rows(planners: dict, pairs: np.ndarray, space) -> list[dict]:
    """One row per planner and pair: found, valid, length, the optimum's length, seconds."""
    optimum = planners["optimum"]
    rows = []
    for k, (start, goal) in enumerate(pairs):
        best = optimum.plan(start, goal)
        for name, planner in planners.items():
            started = time.perf_counter()
            try:
                path = planner.plan(start, goal)
                refused = False
            except InputError:  # (a start or goal within the clearance of a primitive of the map)
                path, refused = None, True
            seconds = time.perf_counter() - started
            rows.append({"planner": name, "pair": k, "exists": best is not None, "found": path is not None,
                         "refused": refused, "valid": bool(path is not None and path_is_valid(path, space)),
                         "length": np.nan if path is None else path.length,
                         "optimum_length": np.nan if best is None else best.length, "seconds": seconds})
    return rows
