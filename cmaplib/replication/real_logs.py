"""Maps of real buildings from laser logs (beyond the paper): the paper's method, what fragments it, the recipe.

A log's returns are constrained points (:func:`cmaplib.formats.range_streams.scan_stream`, ``d = 0``: the map
is of the obstacles' boundary) and its beams the forced split's paths (4.2.4). :func:`identify_scans` runs one
setting, a :class:`LogSetting`, on a log's scans and measures the map against the scans themselves
(:func:`cmaplib.evaluation.log_measures.log_measures`: inliers, support, false walls, and the bytes of the
log's 5 cm grid as a PNG). :data:`PAPER` is the paper's method as it stands; :data:`LASER` the recipe the
anatomy (:data:`ANATOMY`: one factor changed at a time) points to; :func:`baseline_rows` the grid and the
split-and-merge pile on the same scans and measures. ``cmap identify LOG`` runs :func:`identify_scans` too.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..evaluation.line_extraction import line_pile
from ..evaluation.log_measures import false_wall_crossings, log_endpoints, log_measures, sampled_beams
from ..formats.compact import compact_bytes
from ..formats.occupancy import OCCUPIED_THRESH, SeenFree, logit, occupancy_logodds
from ..formats.range_streams import scan_stream
from ..formats.scans import read_scans
from ..method.identify import ConstraintIdentifier

__all__ = ["LogSetting", "PAPER", "LASER", "ANATOMY", "LOGS", "log_file", "identify_scans", "identify_stream",
           "identifier_for", "log_row", "baseline_rows", "grid_crossings_percent", "growth", "read_log",
           "false_wall_layers", "walls_seen", "simulated_log", "goals_table", "GOALS", "PLANNING_GOAL"]

#: The shared logs by the names the study uses (``../shared/logs/NAME-corrected.log.gz``).
LOGS = ("orebro", "seattle", "freiburg-101", "csail", "freiburg-079")


@dataclass(frozen=True, kw_only=True)
class LogSetting:
    """How a log's scans are identified: the paper's method and the options beyond it.

    Attributes
    ----------
    primitives : str
        The primitive set (the paper's default: all three kinds).
    decimation : str
        ``scan_stream``'s: ``"none"`` (every return), ``"cell"`` (the first in each cell of side eps).
    seen_free : bool
        Refuse primitives through the cells the whole log saw free, and leave out the returns in them
        (:class:`cmaplib.formats.occupancy.SeenFree`).
    max_gap_eps : float or None
        Refuse a join or merge across a gap longer than this many eps (None: the paper's, no such rule).
    beam_paths : bool
        The beams are the forced split's paths (4.2.4, the paper's).
    """

    primitives: str = "lines+arcs+cubics"
    decimation: str = "none"
    seen_free: bool = False
    max_gap_eps: float | None = None
    beam_paths: bool = True

    def changed(self, **changes) -> LogSetting:
        """This setting with some fields changed."""
        return dataclasses.replace(self, **changes)


#: The paper's method as it stands on a log (every return a point, every beam a path).
PAPER = LogSetting()
#: The recipe the anatomy points to (docs/decisions.md, "Maps of real buildings").
LASER = LogSetting(primitives="lines", decimation="cell", seen_free=True, max_gap_eps=4.0, beam_paths=False)
#: The anatomy: from the paper's method to the recipe one factor at a time, then the recipe less each factor.
ANATOMY = {
    "paper": PAPER,
    "lines only": PAPER.changed(primitives="lines"),
    "+ seen free": PAPER.changed(primitives="lines", seen_free=True),
    "+ max gap 4 eps": PAPER.changed(primitives="lines", seen_free=True, max_gap_eps=4.0),
    "+ no beam paths": PAPER.changed(primitives="lines", seen_free=True, max_gap_eps=4.0, beam_paths=False),
    "laser recipe (+ cell decimation)": LASER,
    "recipe, every kind": LASER.changed(primitives="lines+arcs+cubics"),
    "recipe, no seen free": LASER.changed(seen_free=False),
    "recipe, no max gap": LASER.changed(max_gap_eps=None),
    "recipe, beam paths": LASER.changed(beam_paths=True),
    "recipe, every return": LASER.changed(decimation="none"),
}


def log_file(log_dir, name: str) -> Path:
    """The shared log ``name`` in ``log_dir`` (``NAME-corrected.log.gz``)."""
    return Path(log_dir) / f"{name}-corrected.log.gz"


def identifier_for(setting: LogSetting, *, eps: float, alpha: float, beta: float = 0.1, operations="E",
                   seen_free=None) -> ConstraintIdentifier:
    """The identifier ``setting`` asks for, at ``eps`` [m] (its max gap in eps), with the log's ``seen_free``."""
    return ConstraintIdentifier(alpha=alpha, beta=beta, eps=eps, primitives=setting.primitives, operations=operations,
                                seen_free=seen_free,
                                max_gap=None if setting.max_gap_eps is None else setting.max_gap_eps * eps)


def identify_scans(scans, setting: LogSetting = PAPER, *, eps: float, alpha: float, beta: float = 0.1,
                   operations="E", min_distance: float = 0.0, every: int = 1, points: int | None = None,
                   travelled=None, progress=None, source: str = "log"):
    """Identify the map of ``scans`` with ``setting``: ``(identifier, stream, seconds)``.

    The stream is :func:`~cmaplib.formats.range_streams.scan_stream`'s (``min_distance``, ``every`` and
    ``travelled`` passed on; ``points``: its first ones only); with ``setting.seen_free`` the cells of side
    eps the log saw free (:class:`~cmaplib.formats.occupancy.SeenFree`) refuse and carve, which needs the
    returns themselves (``min_distance`` 0: a contact kept at d from a wall lies in a free cell). ``seconds``
    covers the seen-free cells, the stream and the identification; reading the log is the caller's.
    ``progress``: :meth:`ConstraintIdentifier.fit`'s, called with the identifier as a third argument (the
    growth curve reads its model). ``cmap identify LOG`` runs this function.

    Raises
    ------
    InputError
        ``seen_free`` with ``min_distance`` > 0, or no point to identify (named after ``source``).
    """
    scans = list(scans)
    if setting.seen_free and min_distance > 0:
        raise InputError("arguments", "--seen-free", True,
                         f"needs --min-distance 0 (not {min_distance:g}): the cells are of the returns, and a "
                         "contact kept a distance from a wall lies in a free one")
    started = time.perf_counter()
    seen_free = SeenFree.from_scans(scans, eps) if setting.seen_free else None
    stream = scan_stream(scans, min_distance=min_distance, eps=eps, decimation=setting.decimation, every=every,
                         seen_free=seen_free, travelled=travelled)
    identifier, stream = identify_stream(stream, setting, eps=eps, alpha=alpha, beta=beta, operations=operations,
                                         seen_free=seen_free, points=points, progress=progress, source=source)
    return identifier, stream, time.perf_counter() - started


def identify_stream(stream, setting: LogSetting = PAPER, *, eps: float, alpha: float, beta: float = 0.1,
                    operations="E", seen_free=None, points: int | None = None, progress=None, source: str = "log"):
    """Identify a log's ``stream`` (its first ``points``) with ``setting``: ``(identifier, stream)``.

    The beams are the forced split's paths when ``setting.beam_paths``; ``progress`` as in :func:`identify_scans`.

    Raises
    ------
    InputError
        No point to identify (named after ``source``).
    """
    if points is not None:
        stream = stream.head(points)
    if len(stream) == 0:
        raise InputError(source, "points", 0, "no constrained point to identify")
    identifier = identifier_for(setting, eps=eps, alpha=alpha, beta=beta, operations=operations,
                                seen_free=seen_free)
    report = None if progress is None else (lambda done, total: progress(done, total, identifier))
    identifier.fit(stream.points, directions=stream.directions, paths=stream.paths if setting.beam_paths else None,
                   progress=report)
    return identifier, stream


def _per_second(count: int, seconds: float) -> float:
    return count / seconds if seconds > 0 else math.inf


def _judged(model, scans, eps: float) -> dict:
    """A map's columns judged by its log: its compact bytes, the three measures (with the grid PNG's bytes), and
    its bytes over the grid's."""
    row = {"map_bytes_compact": compact_bytes(model, eps), **log_measures(model, scans, eps)}
    row["compact_over_grid_png"] = row["map_bytes_compact"] / row["grid_png_bytes"]
    return row


def log_row(scans, setting: LogSetting = PAPER, *, eps: float, alpha: float, beta: float = 0.1,
            progress=None, travelled=None) -> tuple[dict, object, object]:
    """One setting on one log: the table row (counts, seconds, bytes, the three measures), the model, the stream."""
    identifier, stream, seconds = identify_scans(scans, setting, eps=eps, alpha=alpha, beta=beta, progress=progress,
                                                 travelled=travelled)
    model = identifier.model_
    endpoints = int(stream.info["returns"])
    counts = model.counts_by_kind()
    row = {"scans": len(scans), "endpoints": endpoints, "points": len(stream), "carved": stream.info["carved"],
           "primitives": len(model.primitives),
           **{f"{kind}s": counts.get(kind, 0) for kind in ("line", "arc", "cubic")},
           "forced_splits": identifier.n_forced_splits_, "seconds": seconds,
           "endpoints_per_second": _per_second(endpoints, seconds),
           "single_points": sum(1 for p in model.primitives if p.n_points == 1), **_judged(model, scans, eps)}
    return row, model, stream


def grid_crossings_percent(scans, eps: float, resolution: float = 0.05, sample: int = 2000, seed: int = 0) -> float:
    """The grid's own false walls: % of the same sample of beams as ``false_walls_percent`` that pass an occupied
    cell of the log's grid more than ``2 eps`` before their return (sampled every resolution / 5 along the beam).

    A floor for any map drawn where the grid is occupied: no angle is asked (a cell has no direction), so it
    counts the beams glancing along a wall too.
    """
    logodds, (x0, y0) = occupancy_logodds(scans, resolution)
    occupied = logodds > logit(OCCUPIED_THRESH)
    origins, directions, ranges = sampled_beams(scans, sample, seed)
    if len(ranges) == 0:
        return float("nan")
    crossed = 0
    rows, cols = occupied.shape
    for o, u, r in zip(origins, directions, ranges):
        reach = r - 2.0 * eps
        if reach <= 0:
            continue
        t = np.arange(0.0, reach, resolution / 5.0)
        cells = np.floor((o + t[:, None] * u - (x0, y0)) / resolution).astype(np.int64)
        cells = np.clip(cells, 0, [cols - 1, rows - 1])
        crossed += bool(occupied[cells[:, 1], cells[:, 0]].any())
    return 100.0 * crossed / len(ranges)


def false_wall_layers(model, scans, eps: float, within_eps: float = 4.0) -> dict:
    """What the false walls are: of the beams :func:`false_walls_percent` counts, the share whose return lies
    within ``within_eps`` eps of the line of a piece they cross (a layer of the wall the beam ends on: the same
    wall seen from two poses a few centimetres apart), and the share crossing at under 30 degrees.

    Returns ``{"counted": beams counted, "layer_percent": ..., "shallow_percent": ...}`` (NaN when none).
    """
    crossings = false_wall_crossings(model, scans, eps)
    beams = crossings["beams"]
    if len(beams) == 0:
        return {"counted": 0, "layer_percent": float("nan"), "shallow_percent": float("nan")}
    a, b = crossings["pieces"][:, :2], crossings["pieces"][:, 2:]
    edge = b - a
    length = np.hypot(edge[:, 0], edge[:, 1])
    returns = crossings["origins"] + crossings["ranges"][:, None] * crossings["directions"]
    off = np.abs((returns[:, 0] - a[:, 0]) * edge[:, 1] - (returns[:, 1] - a[:, 1]) * edge[:, 0]) / length
    u = crossings["directions"]
    sine = np.abs(u[:, 0] * edge[:, 1] - u[:, 1] * edge[:, 0]) / length
    counted = np.unique(beams)
    layer = np.unique(beams[off <= within_eps * eps])
    shallow = np.unique(beams[sine < np.sin(np.radians(30.0))])
    return {"counted": len(counted), "layer_percent": 100.0 * len(layer) / len(counted),
            "shallow_percent": 100.0 * len(shallow) / len(counted)}


def walls_seen(scans, resolution: float = 0.05) -> list:
    """``(the log's returns so far, 5 cm cells they hit so far)`` after each scan: the wall seen, for the growth."""
    cells, total, curve = set(), 0, []
    for scan in scans:
        ends = scan.endpoints()
        total += len(ends)
        cells.update(map(tuple, np.floor(ends / resolution).astype(np.int64).tolist()))
        curve.append((total, len(cells)))
    return curve


def baseline_rows(scans, *, eps: float) -> list[dict]:
    """The occupancy grid and the split-and-merge pile on the same scans: their rows of the table.

    The pile's are the map measures (:func:`log_row`'s columns); the grid's its PNG's bytes and its own false
    walls (:func:`grid_crossings_percent`), the measures that apply to cells.
    """
    started = time.perf_counter()
    pile = line_pile(scans, eps=eps)
    seconds = time.perf_counter() - started
    endpoints = len(log_endpoints(scans))
    pile_row = {"scans": len(scans), "endpoints": endpoints, "points": endpoints, "primitives": len(pile.primitives),
                "lines": len(pile.primitives), "arcs": 0, "cubics": 0, "seconds": seconds,
                "endpoints_per_second": _per_second(endpoints, seconds), **_judged(pile, scans, eps)}
    grid_row = {"scans": len(scans), "endpoints": endpoints, "map_bytes_compact": pile_row["grid_png_bytes"],
                "grid_png_bytes": pile_row["grid_png_bytes"], "compact_over_grid_png": 1.0,
                "false_walls_percent": grid_crossings_percent(scans, eps)}
    return [{"method": "split-and-merge pile", **pile_row}, {"method": "occupancy grid (5 cm, PNG)", **grid_row}]


def growth(scans, setting: LogSetting = PAPER, *, eps: float, alpha: float, beta: float = 0.1):
    """:func:`log_row` with the model's size after every :data:`~cmaplib.method.identify.PROGRESS_EVERY` points:
    ``(row, model, curve)``.

    ``curve`` holds ``(points integrated, the log's endpoints up to the scan of the last of them,
    primitives)``: the endpoints are the log's returns whether the setting thins them or not, so that two
    settings share the axis.
    """
    sizes = []

    def record(done, total, identifier):
        sizes.append((done, len(identifier.primitives_)))

    # (each point's "travelled" is its scan's index: the curve's axis, the returns up to that scan)
    row, model, stream = log_row(scans, setting, eps=eps, alpha=alpha, beta=beta, progress=record,
                                 travelled=np.arange(len(scans), dtype=float))
    returns = np.cumsum([int(scan.valid.sum()) for scan in scans])
    return row, model, [(done, int(returns[int(stream.travelled[done - 1])]), m) for done, m in sizes]


def read_log(path, every: int = 1) -> list:
    """The scans of the log at ``path``, every ``every``-th (0, k, 2k, ...)."""
    return list(read_scans(path))[::every]


def simulated_log(*, environment: str = "aaai1994", n_scans: int = 240, seed: int = 0, noise_std: float = 0.01,
                  beams: int = 361, max_range: float = 8.0) -> list:
    """A simulated log, when the shared logs are absent: the wandering robot's laser in ``environment``.

    :func:`cmaplib.sim.range_sensor.scans_along_path` with the random controller, a scan every 0.25 m,
    ``beams`` over 180 degrees with Gaussian range noise of ``noise_std`` [m].
    """
    from ..sim.range_sensor import scans_along_path
    from .experiment import RunSettings

    space = RunSettings(environment, points=1, seed=seed).space()
    return scans_along_path(space, n_scans=n_scans, seed=seed, beams=beams, max_range=max_range,
                            noise_std=noise_std, robot_radius=space.robot_radius)


#: The study's goals for the recipe on every log: (goal, column, target, at least?). The rate (10,000 returns a
#: second) is a timing, not a result: the table's endpoints per second and the benchmark give it, not this table,
#: whose every number the same seed repeats.
GOALS = (("inliers >= 98%", "inliers_percent", 98.0, True),
         ("support >= 95%", "support_percent", 95.0, True),
         ("false walls <= 1%", "false_walls_percent", 1.0, False),
         ("bytes <= 1/5 of the grid's PNG", "compact_over_grid_png", 0.2, False))
#: The planning goal: % of the paths found that the log's grid holds valid.
PLANNING_GOAL = 99.0


def goals_table(table, planning=None):
    """The recipe's row of every log against :data:`GOALS` (and the planning goal, and fewer bytes than the pile at
    equal or better inliers and false walls): ``log, goal, measured, target, met, short_by``.

    ``short_by`` is how far the measure is from its target, in its unit (0 when met); for the pile's goal, the
    bytes over the pile's, NaN when the bytes are fewer but the inliers or the false walls are worse.
    """
    import pandas as pd

    rows = []
    recipe = table[table["method"] == "laser recipe"].set_index("log")
    pile = table[table["method"] == "split-and-merge pile"].set_index("log")
    for log, row in recipe.iterrows():
        for goal, column, target, at_least in GOALS:
            value = float(row[column])
            met = value >= target if at_least else value <= target
            rows.append({"log": log, "goal": goal, "measured": value, "target": target, "met": bool(met),
                         "short_by": 0.0 if met else abs(value - target)})
        if log in pile.index:
            other = pile.loc[log]
            better = (row["inliers_percent"] >= other["inliers_percent"]
                      and row["false_walls_percent"] <= other["false_walls_percent"])
            smaller = row["map_bytes_compact"] < other["map_bytes_compact"]
            rows.append({"log": log, "goal": "fewer bytes than the pile at equal or better inliers and false walls",
                         "measured": float(row["map_bytes_compact"]), "target": float(other["map_bytes_compact"]),
                         "met": bool(better and smaller),
                         "short_by": (0.0 if better else float("nan")) if smaller
                         else float(row["map_bytes_compact"] - other["map_bytes_compact"])})
        if planning is not None and log in set(planning["log"]):
            valid = float(planning.set_index("log").loc[log, "valid_percent"])
            met = valid >= PLANNING_GOAL
            rows.append({"log": log, "goal": f"planning: >= {PLANNING_GOAL:g}% of paths valid on the log's grid",
                         "measured": valid, "target": PLANNING_GOAL, "met": bool(met),
                         "short_by": 0.0 if met else PLANNING_GOAL - valid})
    return pd.DataFrame(rows, columns=["log", "goal", "measured", "target", "met", "short_by"])
