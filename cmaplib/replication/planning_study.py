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
from pathlib import Path

import numpy as np
import shapely

from ..errors import InputError
from ..evaluation.planning_baselines import FreeSpace, GridPlanner, optimum_planner
from ..planning import planner_for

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


def build_planners(model, space, clearance: float, gaps=(0.0,), resolutions=(0.1, 0.05),
                   implied=(False, True)) -> tuple[dict, list]:
    """The planners of one map and world, and a row each: build time and memory.

    ``map (gap D m)`` and ``map + discs (gap D m)`` for each D of ``gaps`` and
    each of ``implied`` (:func:`cmaplib.planning.planner_for` on the model,
    the discs behind the constraints blocked or not, with the world's robot
    radius; the map's own bytes added to the planner's); ``grid R m`` for
    each resolution (:class:`GridPlanner`); ``optimum``.
    """
    from ..method.model import map_bytes

    planners, rows = {}, []
    builders = {f"map{' + discs' if discs else ''} (gap {gap:g} m)":
                (lambda g=gap, d=discs: planner_for(model, clearance=clearance, gap=g,
                                                    robot_radius=space.robot_radius, implied=d))
                for discs in implied for gap in gaps}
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
    optimum, free = planners["optimum"], FreeSpace(space)
    rows = []
    for k, (start, goal) in enumerate(pairs):
        best = optimum.plan(start, goal)
        for name, planner in planners.items():
            started = time.perf_counter()
            path, refused = _refusable_plan(planner, start, goal)
            seconds = time.perf_counter() - started
            rows.append({"planner": name, "pair": k, "exists": best is not None, "found": path is not None,
                         "refused": refused, "valid": path is not None and free.is_valid(path),
                         "depth": np.nan if path is None else free.depth(path),
                         "length": np.nan if path is None else path.length,
                         "optimum_length": np.nan if best is None else best.length, "seconds": seconds})
    return rows


def study(runs, pairs: int, seed: int, cache_dir, clearance: float | None = None, implied=(False, True)):
    """Plan ``pairs`` queries on the map of each run (``RunSettings``) and on its world's grids; the tables.

    The maps come from :func:`cmaplib.replication.sweep.run_result` (cached);
    the map planners keep ``clearance`` (the run's eps by default) off the
    primitives, with and without the discs behind them (``implied``, as
    :func:`build_planners`). Returns the per-pair
    table, the planners' table (build time, bytes) and, per run, the first
    pair's paths (for the figure).
    """
    import pandas as pd

    from .sweep import run_result

    per_pair, built, examples = [], [], {}
    for run in runs:
        rows, model, _ = run_result(run, cache_dir)
        space = run.space()
        world = Path(str(run.environment)).stem  # (a map file by its name)
        label = {"map": f"{world}, {run.controller}, alpha {run.alpha:g}",
                 "environment": run.environment, "controller": run.controller, "alpha": run.alpha,
                 "contact_model": run.contact_model, "points": rows[-1]["points"],
                 "coverage_percent": rows[-1]["coverage_percent"], "primitives": rows[-1]["primitives"]}
        planners, planner_rows = build_planners(model, space, run.eps if clearance is None else clearance,
                                                implied=implied)
        queries = query_pairs(space, pairs, seed)
        per_pair += [{**label, **row} for row in planning_rows(planners, queries, space)]
        built += [{**label, **row} for row in planner_rows]
        start, goal = queries[0]
        paths = {name: _refusable_plan(planner, start, goal)[0] for name, planner in planners.items()}
        examples[label["map"]] = (run, model, paths)
    return pd.DataFrame(per_pair), pd.DataFrame(built), examples


def _refusable_plan(planner, start, goal):
    """The planner's path (or None), and whether it refused the query (a start or goal within its clearance)."""
    try:
        return planner.plan(start, goal), False
    except InputError:
        return None, True


def summarize(per_pair, built, tolerance: float = 0.01):
    """Per map and planner: found, valid (strictly; within ``tolerance``), length over the optimum, query ms,
    build s and bytes; and beside each map planner, the 5 cm grid's query time and bytes over its."""
    import pandas as pd

    table = per_pair[per_pair["exists"]].copy()
    table["valid_within"] = table["depth"] <= tolerance
    table["over_optimum"] = table["length"] / table["optimum_length"]
    keys = ["map", "environment", "controller", "alpha", "coverage_percent", "primitives", "planner"]
    summary = table.groupby(keys, sort=False).agg(
        pairs=("pair", "size"), found_percent=("found", lambda v: 100 * v.mean()),
        valid_percent=("valid", lambda v: 100 * v.mean()),
        valid_within_eps_percent=("valid_within", lambda v: 100 * v.mean()),
        query_ms=("seconds", lambda v: 1e3 * v.mean())).reset_index()
    valid = table[table["valid_within"]].groupby(keys, sort=False)["over_optimum"].mean().rename("length_over_optimum")
    summary = summary.merge(valid.reset_index(), on=keys, how="left")
    planners = built[["map", "planner", "seconds_build", "bytes", "nodes", "edges"]]
    summary = summary.merge(planners, on=["map", "planner"])
    grid = summary[summary["planner"] == "grid 0.05 m"].set_index("map")
    summary["grid5_query_over_this"] = summary["map"].map(grid["query_ms"]) / summary["query_ms"]
    summary["grid5_bytes_over_this"] = summary["map"].map(grid["bytes"]) / summary["bytes"]
    return pd.DataFrame(summary)
