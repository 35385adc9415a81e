"""``cmap plan MAP.geojson --from X Y --to X Y``: a shortest path for the robot's centre on a saved map."""

from __future__ import annotations

import json
import sys
import time

from ..atomic import atomic_write_text
from ..formats.geojson import read_map
from .shared import check_plot_path, json_line, save_plot

__all__ = ["add_parser", "run", "draw_path"]


def add_parser(commands) -> None:
    """The ``plan`` command's options."""
    planner = commands.add_parser("plan", help="a shortest path for the robot's centre on a saved map")
    planner.add_argument("map", metavar="MAP.geojson")
    planner.add_argument("--from", dest="start", type=float, nargs=2, required=True, metavar=("X", "Y"))
    planner.add_argument("--to", dest="goal", type=float, nargs=2, required=True, metavar=("X", "Y"))
    planner.add_argument("--clearance", type=float, default=None, help="least distance to a constraint [m] "
                         "(default: the map's eps)")
    planner.add_argument("--gap", type=float, default=0.0, metavar="D",
                         help="ends of primitives nearer than D count as joined [m] (0: none)")
    planner.add_argument("--no-discs", action="store_true",
                         help="do not block the robot's disc behind each constraint (the primitives alone)")
    planner.add_argument("--out", default=None, metavar="PATH.geojson", help="write the path as a GeoJSON LineString")
    planner.add_argument("--plot", default=None, metavar="FILE.png|svg", help="draw the map and the path")
    planner.add_argument("--json", action="store_true", help="print one JSON object")


def run(args, done=None) -> int:
    """``cmap plan``: the shortest path on a saved map (:mod:`cmaplib.planning`); exit 1 when there is none."""
    from ..planning import planner_for

    saved = read_map(args.map)
    if args.plot:
        check_plot_path(args.plot)
    started = time.perf_counter()
    planner = planner_for(saved, clearance=args.clearance, gap=args.gap, implied=not args.no_discs)
    built = time.perf_counter() - started
    path = planner.plan(args.start, args.goal)
    seconds = time.perf_counter() - started - built
    if path is None:
        print(f"cmap: no path from {args.start} to {args.goal} on {args.map}: "
              f"the map's constraints (and gaps under --gap {args.gap:g}) enclose one of them", file=sys.stderr)
        return 1
    if args.out:
        feature = {"type": "Feature", "properties": {"length": path.length, "clearance": planner.clearance,
                                                     "gap": planner.gap, "map": args.map},
                   "geometry": {"type": "LineString", "coordinates": path.points.tolist()}}
        atomic_write_text(args.out, json.dumps({"type": "FeatureCollection", "features": [feature]}) + "\n")
    if args.plot:
        draw_path(args.plot, saved.model, path, f"{args.map}: a path of {path.length:.2f} m")
    result = {"map": args.map, "from": list(args.start), "to": list(args.goal), "length": path.length,
              "vertices": len(path.points), "clearance": planner.clearance, "gap": planner.gap,
              "nodes": len(planner.nodes), "edges": len(planner.edges), "planner_bytes": planner.nbytes,
              "seconds_build": built, "seconds_query": seconds}
    if args.json:
        print(json_line(result))
    else:
        print(f"{args.map}: a path of {path.length:.2f} m through {len(path.points) - 2} corners "
              f"(clearance {planner.clearance:g} m; {len(planner.nodes)} nodes, {len(planner.edges)} edges, "
              f"built in {built:.2f} s, found in {1e3 * seconds:.1f} ms)")
    return 0


def draw_path(path: str, model, planned, title: str) -> None:
    """Draw the map's primitives and the planned path into ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..replication.plotting import plot_model

    fig, ax = plt.subplots(figsize=(8, 8))
    plot_model(model, ax)
    ax.plot(*planned.points.T, color="tab:red", linewidth=2, label="path")
    ax.plot(*planned.points[[0, -1]].T, "o", color="tab:red")
    ax.set_aspect("equal")
    ax.set_title(title)
    save_plot(fig, path)
