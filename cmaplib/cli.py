"""The ``cmap`` command line: simulate streams, identify maps, save, evaluate, export and plan on them.

    cmap simulate ENV --points N --seed S [--controller random|wall|explore] [--robot-radius R]
                      [--contact-model M] [--dof 2|3] --out FILE.csv
    cmap identify ENV [--points N] [--seed S] [--controller random|wall|explore] [--replay FILE.csv]
                      [--primitives SET] [--operations A-E|table2] [--alpha A] [--beta B] [--eps E]
                      [--robot-radius R] [--contact-model M] [--dof 2|3] [--periodic] [--refine [K]] [--json]
                      [--map-out MAP.geojson [--with-points]] [--continue MAP.geojson] [--plot FILE.png|svg]
    cmap evaluate ENV MAP.geojson [--json] [--plot FILE.png|svg]
    cmap export MAP.geojson --map-server OUT.yaml --resolution R
    cmap plan MAP.geojson --from X Y --to X Y [--clearance C] [--gap D] [--no-discs] [--out PATH.geojson]
              [--plot FILE]

``--refine K`` (beyond the paper) refines the model every K points and at the
end, keeping Eq. (4) (:mod:`cmaplib.method.refine`) and the lower f_err of that
schedule and the greedy refined once: never worse than the greedy. The flag
alone is the studies' schedule, K = ``REFINE_EVERY`` (500); ``--refine end``
refines once, at the end only.
``--dof 3`` drives the 0.4 m x 0.2 m car-like robot of Section 5 and
identifies planar polygons in (x, y, theta / 2) (defaults: ``polygons``,
operation set ``table2``). ``--replay`` identifies the whole recorded stream
unless ``--points N`` asks for its first N.

``--map-out`` saves the identified map as GeoJSON (:mod:`cmaplib.formats.geojson`;
``--with-points`` keeps the constrained points, so that ``--continue`` can
integrate the rest of a replayed stream into it, giving the model the
uninterrupted run gives). ``evaluate`` measures a saved map against a world:
the numbers ``identify`` reported for it. ``export`` writes a map_server
occupancy grid of the configuration space (:mod:`cmaplib.formats.map_server`: plan on
it with zero inflation).

``--json`` prints strict JSON: a number that is not finite (``travelled`` of
a stream recorded without it, say) is null. On a terminal ``identify`` shows
a progress bar on stderr (``--quiet``: none); a run of a million points or
more says first what memory it needs, and one the machine cannot hold is
refused with the numbers. Ctrl-C ends a run with status 130 and one line;
every file is written atomically, so none is left half-written.

Bad input exits with status 2 and one line naming the file, field and value.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

from .atomic import atomic_write_text
from .cli_log import add_log_options, identify_log, is_log, is_recorded_stream
from .errors import InputError
from .formats.geojson import read_map, write_map
from .formats.map_server import write_map_server
from .formats.stream import read_stream
from .method.identify import REFINE_EVERY
from .method.operations import OPERATION_SETS
from .method.primitives import PRIMITIVE_SETS
from .paper import DEFAULTS, DIMENSION_DEFAULTS
from .replication.experiment import RunSettings, measure_map, replayed, run_identification, simulate_to
from .sim import load_world, robot_space
from .sim.controllers import CONTACT_MODELS, CONTROLLERS

__all__ = ["main", "build_parser"]

#: Keys of ``cmap identify --json`` whose values are timings, not results.
TIMING_KEYS = ("seconds_simulate", "seconds_identify", "points_per_second")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2, no usage dump
        self.exit(2, f"cmap: error: arguments: {message}\n")


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a whole number > 0") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{value}: must be a whole number > 0")
    return value


def _schedule(text):
    """``--refine``'s value: K points, or "end" (once, at the end only)."""
    return text if text == "end" else _positive_int(text)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="cmap", description="Geometric constraint identification and mapping.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def world_options(sub, points_default):
        sub.add_argument("environment", metavar="ENV",
                         help="a name in environments/, a .geojson or map_server .yaml path, or (identify) a "
                              "laser log: a CARMEN log or a ROS bag")
        sub.add_argument("--points", type=_positive_int, default=points_default)
        sub.add_argument("--seed", type=int, default=0)
        sub.add_argument("--controller", choices=sorted(CONTROLLERS), default="random")
        sub.add_argument("--robot-radius", type=float, default=DEFAULTS["robot_radius"])
        sub.add_argument("--contact-model", choices=CONTACT_MODELS, default="stepping")
        sub.add_argument("--step", type=float, default=DEFAULTS["step"])
        sub.add_argument("--start", type=float, nargs=2, metavar=("X", "Y"), default=None)
        sub.add_argument("--min-obstacle-area", type=float, default=0.0, metavar="A",
                         help="map_server maps: make occupied specks smaller than A m^2 free (default 0: keep them)")
        sub.add_argument("--trace-spacing", type=float, default=None, metavar="R",
                         help="--controller explore: contacts along a trace at most R robot radii apart (default 0.4; "
                              "below alpha / beta, every contact R radii from the last)")
        sub.add_argument("--boundary-loss", type=float, default=None, metavar="F",
                         help="--controller explore: contacts along a trace at most 2 eps + F x the model's mean "
                              "primitive length apart, so that the boundaries between primitives leave at most a "
                              "share F uncovered (default 0.03, where alpha / beta > 2 eps; inf: off)")
        sub.add_argument("--dof", type=int, choices=(2, 3), default=2,
                         help="2: circular robot (x, y); 3: rectangular car-like robot (x, y, theta)")

    sim = commands.add_parser("simulate", help="record a stream of constrained points")
    world_options(sim, None)
    sim.add_argument("--out", required=True, help="CSV file to write (row by row; it appears when complete)")
    sim.add_argument("--quiet", action="store_true", help="no progress bar on a terminal")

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
    ident.add_argument("--refine", type=_schedule, nargs="?", const=REFINE_EVERY, default=0, metavar="K|end",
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
    export = commands.add_parser("export", help="write a saved map for other tools")
    export.add_argument("map", metavar="MAP.geojson")
    export.add_argument("--map-server", required=True, metavar="OUT.yaml",
                        help="a map_server occupancy grid of the configuration space (PGM beside it)")
    export.add_argument("--resolution", type=float, default=0.05, help="cell size [m] (0.05)")
    return parser


def _settings(args) -> RunSettings:
    fields = dict(environment=args.environment, seed=args.seed, controller=args.controller,
                  contact_model=args.contact_model, robot_radius=args.robot_radius, step=args.step,
                  start=tuple(args.start) if args.start else None, dof=args.dof,
                  min_obstacle_area=args.min_obstacle_area, trace_spacing=args.trace_spacing,
                  boundary_loss=args.boundary_loss)
    if args.points is not None:
        fields["points"] = args.points
    defaults = DIMENSION_DEFAULTS[args.dof]
    fields.update(primitives=getattr(args, "primitives", None) or defaults["primitives"],
                  operations=getattr(args, "operations", None) or defaults["operations"])
    if args.command == "identify":
        fields.update(alpha=args.alpha, beta=args.beta, eps=args.eps, replay=args.replay, periodic=args.periodic,
                      refine=args.points if args.refine == "end" else args.refine)  # (K >= points: the end)
    return RunSettings(**fields)


def _summary(result: dict) -> str:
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


#: Memory a run needs for each constrained point, measured (docs/decisions.md, "Long runs") [bytes].
BYTES_PER_POINT = 4096


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    done = {"points": 0}
    try:
        return _main(args, done)
    except KeyboardInterrupt:  # (every file is written atomically: nothing half-written is left)
        print(f"cmap: interrupted after {done['points']} points; no file written", file=sys.stderr)
        return 130


def _main(args, done) -> int:
    try:
        if args.command == "evaluate":
            return _evaluate(args)
        if args.command == "export":
            return _export(args)
        if args.command == "plan":
            return _plan(args)
        recorded = None
        if args.command == "identify" and (is_log(args.environment) or is_recorded_stream(args.environment)):
            with _progress_bar(None, args.quiet, done) as progress:
                result = identify_log(args, progress)
            print(json.dumps(strict_json(result), allow_nan=False) if args.json else
                  f"{result['log']}: {result['scans']} scans, {result['points']} constrained points, "
                  f"{result['primitives']} primitives, {result['map_bytes_compact']} bytes (compact), "
                  f"{result['points_per_second']:.0f} points/s")
            return 0
        if args.command == "identify" and args.replay:  # the whole stream unless --points asks for fewer
            recorded = read_stream(args.replay)
            length = len(recorded)
            if args.points is not None and args.points > length:
                print(f"cmap: note: {args.replay} holds {length} points, fewer than --points {args.points}: "
                      f"identifying all {length}", file=sys.stderr)
            args.points = length if args.points is None else min(args.points, length)
        elif args.command == "identify" and args.points is None:
            args.points = 1000
        settings = _settings(args)
        if args.command == "simulate":
            if settings.points is None or args.points is None:
                raise InputError("arguments", "--points", None, "simulate needs --points N")
            _check_memory(1)  # (a stream written as it goes: flat memory)
            with _progress_bar(settings.points, args.quiet, done) as progress:
                count = simulate_to(settings, args.out, progress=progress)
            print(f"wrote {count} constrained points to {args.out}")
            return 0
        if args.with_points and not args.map_out:
            raise InputError("arguments", "--with-points", True, "saves points in the map of --map-out MAP")
        resume = None
        if args.resume:
            if not args.replay:
                raise InputError("arguments", "--continue", args.resume, "continues a recorded stream: give --replay")
            resume = read_map(args.resume)
        _check_memory(settings.points)
        space = settings.space()
        stream = None if recorded is None else replayed(settings, space, recorded)
        with _progress_bar(settings.points, args.quiet, done) as progress:
            rows, identifier, _ = run_identification(settings, stream, space, resume=resume, progress=progress)
        result = rows[-1]
        if args.map_out:
            write_map(identifier.model_, args.map_out, eps=settings.eps, robot_radius=space.robot_radius,
                      world=settings.environment, period=settings.period, points_seen=result["points"],
                      with_points=args.with_points, min_obstacle_area=settings.min_obstacle_area)
        if args.plot:
            _plot(args.plot, space, identifier.model_, f"{space.world.name}: {result['primitives']} primitives, "
                  f"coverage {result['coverage_percent']:.1f}%", settings.period)
    except InputError as error:
        print(f"cmap: error: {error}", file=sys.stderr)
        return 2
    except RuntimeError as error:  # (a simulation that cannot go on: one line, not a traceback)
        print(f"cmap: error: {' '.join(str(error).split())}", file=sys.stderr)
        return 1
    print(json.dumps(strict_json(result), allow_nan=False) if args.json else _summary(result))
    hint = fragmentation_hint(result)
    if hint:
        print(hint, file=sys.stderr)
    return 0


def _check_memory(points: int) -> None:
    """Say what a long run needs; refuse one the machine cannot hold (an InputError with the numbers)."""
    need = points * BYTES_PER_POINT
    available = _available_memory()
    if available is not None and need > available:
        raise InputError("arguments", "--points", points,
                         f"needs about {need / 2**30:.1f} GiB ({BYTES_PER_POINT} bytes a point), more than the "
                         f"{available / 2**30:.1f} GiB this machine has available")
    if points >= 1_000_000:
        shown = "" if available is None else f" of the {available / 2**30:.1f} GiB available"
        print(f"cmap: note: {points} points need about {need / 2**30:.1f} GiB{shown}", file=sys.stderr)


def _available_memory() -> int | None:
    """Bytes of memory available to a new process (Linux's MemAvailable), or None where unknown."""
    try:
        for line in open("/proc/meminfo", encoding="ascii"):
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


class _progress_bar:
    """``progress(count, total)`` for a run: it records the count in ``done`` (what Ctrl-C reports) and
    advances a tqdm bar on stderr when that is a terminal (not with --quiet)."""

    def __init__(self, total: int, quiet: bool, done: dict):
        self.bar, self.done = None, done
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit=" points", file=sys.stderr, leave=False, dynamic_ncols=True)

    def __enter__(self):
        return self.update

    def update(self, count: int, total: int) -> None:
        self.done["points"] = count
        if self.bar is not None:
            self.bar.update(count - self.bar.n)

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.close()
        return False


def _evaluate(args) -> int:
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
    space = robot_space(world, dimension, radius if dimension == 2 else None)
    result = {"environment": space.world.name, "map": args.map, "alpha": saved.model.alpha,
              "beta": saved.model.beta, "eps": eps, "robot_radius": radius, "min_obstacle_area": area,
              "f_err": saved.f_err,
              **measure_map(saved.model, space, eps)}
    if args.plot:
        _plot(args.plot, space, saved.model, f"{space.world.name}: {result['primitives']} primitives, "
              f"coverage {result['coverage_percent']:.1f}%", saved.period)
    if args.json:
        print(json.dumps(strict_json(result), allow_nan=False))
    else:
        print(f"{args.map} on {space.world.name}: {result['primitives']} primitives, coverage "
              f"{result['coverage_percent']:.1f}%, precision {result['precision_percent']:.1f}%, "
              f"{result['false_joins']} false joins; {result['map_bytes_ours']} bytes ours, "
              f"{result['map_bytes_compact']} compact")
    return 0


def _export(args) -> int:
    """``cmap export``: a saved map for other tools (a map_server grid)."""
    saved = read_map(args.map)
    yaml_path, pgm = write_map_server(saved.model, args.map_server, args.resolution, source=args.map)
    print(f"wrote {yaml_path} and {pgm} (configuration space at {args.resolution:g} m: plan with zero inflation)")
    return 0


def _plan(args) -> int:
    """``cmap plan``: the shortest path on a saved map (:mod:`cmaplib.planning`); exit 1 when there is none."""
    from .planning import planner_for

    saved = read_map(args.map)
    if args.plot:
        _check_plot_path(args.plot)
    started = time.perf_counter()
    planner = planner_for(saved, args.clearance, args.gap, implied=not args.no_discs)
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
        _draw_path(args.plot, saved.model, path, f"{args.map}: a path of {path.length:.2f} m")
    result = {"map": args.map, "from": list(args.start), "to": list(args.goal), "length": path.length,
              "vertices": len(path.points), "clearance": planner.clearance, "gap": planner.gap,
              "nodes": len(planner.nodes), "edges": len(planner.edges), "planner_bytes": planner.nbytes,
              "seconds_build": built, "seconds_query": seconds}
    if args.json:
        print(json.dumps(strict_json(result), allow_nan=False))
    else:
        print(f"{args.map}: a path of {path.length:.2f} m through {len(path.points) - 2} corners "
              f"(clearance {planner.clearance:g} m; {len(planner.nodes)} nodes, {len(planner.edges)} edges, "
              f"built in {built:.2f} s, found in {1e3 * seconds:.1f} ms)")
    return 0


def _check_plot_path(path: str) -> str:
    """The suffix of a ``--plot`` path, which must be .png or .svg."""
    from pathlib import Path

    suffix = Path(path).suffix.lower()
    if suffix not in (".png", ".svg"):
        raise InputError("arguments", "--plot", path, "must end in .png or .svg")
    return suffix


def _save_figure(fig, path: str) -> None:
    """Write a figure into ``path`` (.png or .svg) atomically (:func:`~cmaplib.replication.outputs.figure_bytes`)."""
    import matplotlib.pyplot as plt

    from .replication.outputs import figure_bytes

    rendered = figure_bytes(fig, _check_plot_path(path))
    plt.close(fig)
    atomic_write_text(path, rendered)


def _draw_path(path: str, model, planned, title: str) -> None:
    """Draw the map's primitives and the planned path into ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .replication.plotting import plot_model

    fig, ax = plt.subplots(figsize=(8, 8))
    plot_model(model, ax)
    ax.plot(*planned.points.T, color="tab:red", linewidth=2, label="path")
    ax.plot(*planned.points[[0, -1]].T, "o", color="tab:red")
    ax.set_aspect("equal")
    ax.set_title(title)
    _save_figure(fig, path)


def _plot(path: str, space, model, title: str, period=None) -> None:
    """Draw the map over the world into ``path`` (.png or .svg), atomically."""
    _check_plot_path(path)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .replication.plotting import plot_map, plot_polygons, plot_world

    fig, ax = plt.subplots(figsize=(8, 8))
    if model.primitives and model.primitives[0].dimension == 3:
        plot_world(space.world, ax, color="0.55", linewidth=0.8)
        plot_polygons(model, ax, period=period)
        ax.set_title(title)
    else:
        plot_map(space, model, ax, title=title)
    ax.set_aspect("equal")
    _save_figure(fig, path)


def strict_json(value):
    """``value`` with every non-finite float (NaN, inf) as None: what ``--json`` prints is strict JSON."""
    if isinstance(value, dict):
        return {key: strict_json(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict_json(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def fragmentation_hint(result: dict) -> str:
    """One line for a run whose map is mostly single points, saying what to try ('' otherwise).

    Mostly: more than half of the primitives hold one point (docs/decisions.md, "The hint").
    """
    primitives, single = result["primitives"], result.get("single_points") or 0
    if primitives == 0 or single <= primitives / 2 or result["alpha"] >= result["eps"]:
        return ""
    return (f"cmap: note: {single} of {primitives} primitives hold a single point ({single} of {result['points']} "
            f"points): alpha {result['alpha']:g} is below what joining these contacts costs (Eq. 3-4); try "
            f"--alpha {result['eps']:g} (alpha = eps, the top of Eq. 8) and see notebooks/gap_anatomy.ipynb")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
