"""``cmap identify LOG``: a map from a robot's laser log (a CARMEN log or a ROS bag) instead of a simulated world.

The scans are read lazily (:func:`cmaplib.formats.scans.read_scans`, the format told from the content),
turned into constrained points by the range-sensor construction of Section 2
(:func:`cmaplib.formats.range_streams.scan_stream`: each return a constrained point, or with
``--min-distance D`` the constraint on a robot that keeps D from what the laser saw), each beam being the
free path of the paper's forced split (4.2.4), and identified by the paper's method (Eq. 7); ``--recipe
laser`` is the real-log study's settings beyond the paper (:data:`cmaplib.replication.real_logs.LASER`),
both run by :func:`cmaplib.replication.real_logs.identify_scans`. The JSON has ``scans, endpoints, points,
seconds, points_per_second, endpoints_per_second, primitives, map_bytes`` (the endpoints are the log's
returns, the points those identified, which a decimation or ``--seen-free`` may thin; and the compact
encoding's bytes) and, for a log, the measures that need no ground truth (``inliers_percent``,
``support_percent``, ``false_walls_percent``: :mod:`cmaplib.evaluation.log_measures`) and the bytes of the
log's 5 cm occupancy grid as a PNG (``grid_png_bytes``); ``--map-out`` saves the map for ``cmap plan`` and
``cmap export``; ``--stream-out`` the stream of constrained points, which ``cmap identify STREAM.csv``
replays without a world. ``seconds`` is the whole of it: reading the log (``seconds_read``), building the
stream and identifying.
"""

from __future__ import annotations

import time
from pathlib import Path

from ..errors import InputError
from ..formats.compact import compact_bytes
from ..formats.geojson import write_map
from ..formats.range_streams import DECIMATIONS
from ..formats.scans import log_kind, read_scans
from ..formats.stream import read_stream, write_stream
from ..paper import DIMENSION_DEFAULTS
from ..parameters import check
from ..replication.real_logs import LASER, PAPER, LogSetting, identify_scans, identify_stream

__all__ = ["is_log", "is_recorded_stream", "identify_log", "add_log_options", "RECIPES"]

#: ``--recipe``'s values: the paper's method as it stands, or the real-log study's settings (``real_logs.LASER``).
RECIPES = ("paper", "laser")

def is_log(path: str) -> bool:
    """Whether ``path`` is a laser log (a ROS bag, or a CARMEN log plain or gzip), not a world's name or file
    (:func:`cmaplib.formats.scans.log_kind`)."""
    return Path(path).suffix not in (".geojson", ".yaml", ".yml", ".csv") and log_kind(path) is not None


def is_recorded_stream(path: str) -> bool:
    """Whether ``path`` is a stream of constrained points written by ``--stream-out`` (a CSV file)."""
    return Path(path).suffix == ".csv" and Path(path).is_file()


def add_log_options(ident) -> None:
    """The options of ``cmap identify`` that only a log uses."""
    ident.add_argument("--min-distance", type=float, default=0.0, metavar="D",
                       help="a log: the constraint on a robot that keeps D [m] from what the laser saw (Section 2; "
                            "default 0: each return is a constrained point)")
    ident.add_argument("--scan-topic", default=None, help="a bag: the sensor_msgs/LaserScan topic")
    ident.add_argument("--pose-topic", default=None,
                       help="a bag: the laser's pose (nav_msgs/Odometry, geometry_msgs/PoseStamped or /tf)")
    ident.add_argument("--decimation", default=None, choices=DECIMATIONS,
                       help="a log: which points are kept: all (none), every K-th scan or beam (scans, beams, "
                            "with --every K), the first in each cell of side eps (cell); docs/sensor-model.md")
    ident.add_argument("--every", type=int, default=1, metavar="K", help="a log: the K of --decimation scans|beams")
    ident.add_argument("--stream-out", default=None, metavar="STREAM.csv",
                       help="a log: write its constrained points, which `cmap identify STREAM.csv` replays")
    ident.add_argument("--seen-free", action="store_true",
                       help="a log, beyond the paper: refuse a primitive through a cell the whole log saw free, and "
                            "leave out the returns in such cells (docs/real-logs.md)")
    ident.add_argument("--max-gap", type=float, default=None, metavar="G",
                       help="a log, beyond the paper: refuse a join or merge across a gap longer than G [m]")
    ident.add_argument("--no-beam-paths", action="store_true",
                       help="a log: the beams are not the forced split's paths (4.2.4; the paper's: they are)")
    ident.add_argument("--recipe", choices=RECIPES, default="paper",
                       help="a log: 'laser' is the real-log study's settings: lines, --decimation cell, --seen-free, "
                            "--max-gap 4 eps, --no-beam-paths (an explicit --primitives, --decimation or --max-gap "
                            "wins); 'paper' (the default): the paper's method as it stands")


def _setting(args) -> LogSetting:
    """The :class:`~cmaplib.replication.real_logs.LogSetting` of ``cmap identify LOG``'s options: the paper's
    method, or with ``--recipe laser`` the study's recipe (``real_logs.LASER``), an option given explicitly
    winning over either."""
    base = LASER if args.recipe == "laser" else PAPER
    given = {"primitives": args.primitives, "decimation": args.decimation,
             "max_gap_eps": None if args.max_gap is None else args.max_gap / args.eps}
    changes = {name: value for name, value in given.items() if value is not None}
    if args.seen_free:
        changes["seen_free"] = True
    if args.no_beam_paths:
        changes["beam_paths"] = False
    return base.changed(**changes)


def identify_log(args, progress=None) -> dict:
    """Identify the map of the log ``args.environment`` with the options of ``cmap identify``; its numbers.

    ``progress``: a function ``progress(count, total)`` (:meth:`ConstraintIdentifier.fit`'s). For a log (not a
    replayed stream) the numbers also hold the measures that need no ground truth
    (:func:`cmaplib.evaluation.log_measures.log_measures`: ``inliers_percent``, ``support_percent``,
    ``false_walls_percent``, and ``grid_png_bytes`` of the log's 5 cm occupancy grid); ``seconds`` covers
    reading the log, building its stream and identifying, the measures' time aside.

    Raises
    ------
    InputError
        A bad log (the reader names the file, the line or topic and the field) or a bad option.
    """
    if args.min_distance < 0:
        raise InputError("arguments", "--min-distance", args.min_distance, "must be 0 or more [m]")
    if args.max_gap is not None:
        check("arguments", "max_gap", args.max_gap, field="--max-gap")
    setting = _setting(args)
    operations = args.operations or DIMENSION_DEFAULTS[2]["operations"]
    report = None if progress is None else (lambda done, total, _: progress(done, total))  # (no identifier asked)
    started = time.perf_counter()
    if is_recorded_stream(args.environment):  # (a log's stream, replayed: no scans to read, no cells to refuse)
        if setting.seen_free or setting.decimation != "none":
            raise InputError("arguments", "--seen-free" if setting.seen_free else "--decimation",
                             True if setting.seen_free else setting.decimation,
                             "needs the log's scans, not a replayed stream (which keeps the points it was written "
                             "with)")
        scans = []
        identifier, stream = identify_stream(
            read_stream(args.environment), setting, eps=args.eps, alpha=args.alpha, beta=args.beta,
            operations=operations, points=args.points, source=args.environment, progress=report)
        read, seconds = 0.0, time.perf_counter() - started
    else:
        scans = list(read_scans(args.environment, scan_topic=args.scan_topic, pose_topic=args.pose_topic))
        read = time.perf_counter() - started
        identifier, stream, seconds = identify_scans(
            scans, setting, eps=args.eps, alpha=args.alpha, beta=args.beta, operations=operations,
            min_distance=args.min_distance, every=args.every, points=args.points, source=args.environment,
            progress=report)
    if args.stream_out:
        write_stream(args.stream_out, stream)
    seconds += read
    model = identifier.model_
    if args.map_out:
        write_map(model, args.map_out, eps=args.eps, robot_radius=args.min_distance or None, world=None,
                  points_seen=len(stream))
    endpoints = int(stream.info.get("returns", len(stream)))
    result = {"log": str(args.environment), "scans": len(scans), "endpoints": endpoints, "points": len(stream),
              "carved": int(stream.info.get("carved", 0)), "seconds": seconds, "seconds_read": read,
              "points_per_second": len(stream) / seconds if seconds > 0 else float("inf"),
              # (with --points the log's returns are not all used: no rate of them)
              "endpoints_per_second": None if args.points is not None else
              (endpoints / seconds if seconds > 0 else float("inf")),
              "primitives": len(model.primitives), "counts_by_kind": model.counts_by_kind(),
              "map_bytes": model.map_bytes()["paper"], "map_bytes_compact": compact_bytes(model, args.eps),
              "alpha": args.alpha, "eps": args.eps, "min_distance": args.min_distance, "recipe": args.recipe,
              "primitive_set": setting.primitives, "decimation": setting.decimation, "seen_free": setting.seen_free,
              "max_gap": None if setting.max_gap_eps is None else setting.max_gap_eps * args.eps,
              "beam_paths": setting.beam_paths}
    if scans:  # (a log, not a replayed stream: the measures against its own scans, and its grid's bytes)
        from ..evaluation.log_measures import log_measures

        result.update(log_measures(model, scans, args.eps))
    return result
