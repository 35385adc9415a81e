"""``cmap identify ENV``: simulate (or replay) a stream in a world, identify its map and report its quality.

A laser log (a CARMEN log or a ROS bag) or a stream a log wrote goes to :mod:`.log` instead.
"""

from __future__ import annotations

import sys

from ..errors import InputError
from ..formats.geojson import read_map, write_map
from ..formats.stream import read_stream
from ..method.identify import REFINE_EVERY
from ..method.operations import OPERATION_SETS
from ..method.primitives import PRIMITIVE_SETS
from ..paper import DEFAULTS
from ..replication.experiment import replayed, run_identification
from .log import add_log_options, identify_log, is_log, is_recorded_stream
from .shared import (
    ProgressBar,
    check_memory,
    check_plot_path,
    fragmentation_hint,
    json_line,
    refine_schedule,
    run_settings,
    save_plot,
    world_options,
)

__all__ = ["add_parser", "run", "summary", "plot"]


def add_parser(commands) -> None:
    """The ``identify`` command's options (a log's too: :func:`.log.add_log_options`)."""
    ident = commands.add_parser("identify", help="identify a map and report its quality")
    world_options(ident, None)  # (1000, or the whole --replay stream)
    ident.add_argument("--replay", default=None, help="a recorded stream CSV instead of simulating")
    ident.add_argument("--primitives", choices=sorted(PRIMITIVE_SETS), default=None,
                       help="default: lines+arcs+cubics in 2-D, polygons in 3-D")
    ident.add_argument("--operations", choices=sorted(OPERATION_SETS), default=None,
                       help="default: E in 2-D, table2 in 3-D")
    ident.add_argument("--periodic", action="store_true", help="3-D: treat theta as periodic (no seam)")
    ident.add_argument("--alpha", type=float, default=DEFAULTS["alpha"])
    ident.add_argument("--beta", type=float, default=DEFAULTS["beta"])
    ident.add_argument("--eps", type=float, default=DEFAULTS["eps"])
    ident.add_argument("--refine", type=refine_schedule, nargs="?", const=REFINE_EVERY, default=0, metavar="K|end",
                       help="beyond the paper: refine every K points and at the end, keeping the lower f_err of "
                            f"that and of the greedy refined once (the flag alone: the studies' K = {REFINE_EVERY}); "
                            "'end': once, at the end only, faster and further from the optimum")
    ident.add_argument("--json", action="store_true", help="print one JSON object")
    ident.add_argument("--quiet", action="store_true", help="no progress bar on a terminal")
    ident.add_argument("--map-out", default=None, metavar="MAP.geojson", help="save the identified map")
    ident.add_argument("--with-points", action="store_true", help="save the constrained points in the map too")
    ident.add_argument("--continue", dest="resume", default=None, metavar="MAP.geojson",
                       help="start from a map saved with --with-points; --replay gives the whole stream")
    ident.add_argument("--plot", default=None, metavar="FILE.png|svg", help="draw the map over the world")
    add_log_options(ident)


def run(args, done) -> int:
    """``cmap identify``: a log's map (:func:`.log.identify_log`), or a world's run, its map and its numbers."""
    recorded = None
    if is_log(args.environment) or is_recorded_stream(args.environment):
        with ProgressBar(None, args.quiet, done) as progress:
            result = identify_log(args, progress)
        print(json_line(result) if args.json else
              f"{result['log']}: {result['scans']} scans, {result['points']} constrained points, "
              f"{result['primitives']} primitives, {result['map_bytes_compact']} bytes (compact), "
              f"{result['points_per_second']:.0f} points/s")
        return 0
    if args.replay:  # the whole stream unless --points asks for fewer
        recorded = read_stream(args.replay)
        length = len(recorded)
        if args.points is not None and args.points > length:
            print(f"cmap: note: {args.replay} holds {length} points, fewer than --points {args.points}: "
                  f"identifying all {length}", file=sys.stderr)
        args.points = length if args.points is None else min(args.points, length)
    elif args.points is None:
        args.points = 1000
    settings = run_settings(args)
    if args.with_points and not args.map_out:
        raise InputError("arguments", "--with-points", True, "saves points in the map of --map-out MAP")
    resume = None
    if args.resume:
        if not args.replay:
            raise InputError("arguments", "--continue", args.resume, "continues a recorded stream: give --replay")
        resume = read_map(args.resume)
    check_memory(settings.points)
    space = settings.space()
    stream = None if recorded is None else replayed(settings, space, recorded)
    with ProgressBar(settings.points, args.quiet, done) as progress:
        rows, identifier, _ = run_identification(settings, stream=stream, space=space, resume=resume, progress=progress)
    result = rows[-1]
    if args.map_out:
        write_map(identifier.model_, args.map_out, eps=settings.eps, robot_radius=space.robot_radius,
                  world=settings.environment, period=settings.period, points_seen=result["points"],
                  with_points=args.with_points, min_obstacle_area=settings.min_obstacle_area)
    if args.plot:
        plot(args.plot, space, identifier.model_, f"{space.world.name}: {result['primitives']} primitives, "
             f"coverage {result['coverage_percent']:.1f}%", settings.period)
    print(json_line(result) if args.json else summary(result))
    hint = fragmentation_hint(result)
    if hint:
        print(hint, file=sys.stderr)
    return 0


def summary(result: dict) -> str:
    """The lines ``cmap identify`` prints of a run (without ``--json``)."""
    kinds = ", ".join(f"{n} {k}s" for k, n in sorted(result["primitives_by_type"].items())) or "none"
    if result.get("dof") == 3:
        seam = "periodic theta" if result["periodic"] else "theta in [0, 2 pi)"
        robot, where = f"rectangular robot, {seam}", "on the constraint surface"
        extent, grid = "area", " and 10 degrees"
    else:
        robot = f"contact {result['contact_model']}"
        where = f"(every {result['sample_spacing']} m of {result['constraint_length']:.1f} m of constraints)"
        extent, grid = "length", ""
    paper = ("no size in the paper;" if result["map_bytes"] is None
             else f"{result['map_bytes']} bytes (paper's accounting),")
    return "\n".join([
        f"{result['environment']}: {result['points']} constrained points "
        f"({result['controller']}, seed {result['seed']}, {robot})",
        f"  model      {result['primitives']} primitives ({kinds}); {result['forced_splits']} forced splits",
        f"  coverage   {result['coverage_percent']:.1f}% of {result['samples']} samples {where}",
        f"  precision  {result['precision_percent']:.1f}% of the model's {extent} within eps",
        f"  map        {paper} {result['map_bytes_ours']} bytes ours; "
        f"occupancy grid {result['grid_bytes_10cm']} bytes at 0.1 m{grid}",
        *([] if result.get("truth_f_err") is None else [
            f"  objective  f_err {result['f_err']:.3f} (Eq. 4); the ground-truth model of the same points: "
            f"{result['truth_primitives']} primitives, f_err {result['truth_f_err']:.3f}, "
            f"{result['truth_coverage_percent']:.1f}% coverage; ceiling {result['coverage_ceiling_percent']:.1f}%"]),
        f"  time       simulate {result['seconds_simulate']:.2f} s, identify {result['seconds_identify']:.2f} s "
        f"({result['points_per_second']:.0f} points/s)",
    ])


def plot(path: str, space, model, title: str, period=None) -> None:
    """Draw the map over the world into ``path`` (.png or .svg), atomically."""
    check_plot_path(path)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..replication.plotting import plot_map, plot_polygons, plot_world

    fig, ax = plt.subplots(figsize=(8, 8))
    if model.primitives and model.primitives[0].dimension == 3:
        plot_world(space.world, ax, color="0.55", linewidth=0.8)
        plot_polygons(model, ax, period=period)
        ax.set_title(title)
    else:
        plot_map(space, model, ax, title=title)
    ax.set_aspect("equal")
    save_plot(fig, path)
