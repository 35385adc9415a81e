"""``cmap evaluate ENV MAP.geojson``: the quality numbers of a saved map against a world (Eq. 9-11)."""

from __future__ import annotations

from ..errors import InputError
from ..formats.geojson import read_map
from ..replication.experiment import measure_map
from ..sim import load_world, robot_space
from .identify import plot
from .shared import json_line

__all__ = ["add_parser", "run"]


def add_parser(commands) -> None:
    """The ``evaluate`` command's options."""
    evaluate = commands.add_parser("evaluate", help="measure a saved map against a world")
    evaluate.add_argument("environment", metavar="ENV",
                          help="a name in environments/, or a .geojson or map_server .yaml path")
    evaluate.add_argument("map", metavar="MAP.geojson")
    evaluate.add_argument("--robot-radius", type=float, default=None, help="default: the map's")
    evaluate.add_argument("--eps", type=float, default=None, help="default: the map's")
    evaluate.add_argument("--min-obstacle-area", type=float, default=None, metavar="A",
                          help="as for identify: the world the map was identified in (default: the map's, else 0)")
    evaluate.add_argument("--json", action="store_true", help="print one JSON object")
    evaluate.add_argument("--plot", default=None, metavar="FILE.png|svg", help="draw the map over the world")



def run(args, done=None) -> int:
    """``cmap evaluate``: the quality numbers of a saved map against a world."""
    saved = read_map(args.map)
    eps = args.eps if args.eps is not None else saved.eps
    if eps is None:
        raise InputError(args.map, "eps", None, "the map does not say its eps: give --eps")
    dimension = saved.model.primitives[0].dimension if saved.model.primitives else 2
    radius = args.robot_radius if args.robot_radius is not None else saved.robot_radius
    if dimension == 2 and radius is None:
        raise InputError(args.map, "robot_radius", None, "the map does not say its robot radius: give --robot-radius")
    area = args.min_obstacle_area if args.min_obstacle_area is not None else (saved.min_obstacle_area or 0.0)
    world = load_world(args.environment, min_obstacle_area=area)
    space = robot_space(world, dof=dimension, robot_radius=radius if dimension == 2 else None)
    result = {"environment": space.world.name, "map": args.map, "alpha": saved.model.alpha,
              "beta": saved.model.beta, "eps": eps, "robot_radius": radius, "min_obstacle_area": area,
              "f_err": saved.f_err,
              **measure_map(saved.model, space, eps)}
    if args.plot:
        plot(args.plot, space, saved.model, f"{space.world.name}: {result['primitives']} primitives, "
              f"coverage {result['coverage_percent']:.1f}%", saved.period)
    if args.json:
        print(json_line(result))
    else:
        joins = f"{result['false_joins']} false joins; " if "false_joins" in result else ""  # (2-D only)
        print(f"{args.map} on {space.world.name}: {result['primitives']} primitives, coverage "
              f"{result['coverage_percent']:.1f}%, precision {result['precision_percent']:.1f}%, "
              f"{joins}{result['map_bytes_ours']} bytes ours, {result['map_bytes_compact']} compact")
    return 0
