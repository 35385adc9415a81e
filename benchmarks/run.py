"""The performance table of issue 6: every workload against its goal, measured in one run.

    python benchmarks/run.py [--quick] [--only NAME ...] [--out results/tables/benchmarks.csv]

Workloads (``WORKLOADS``): the first use of the compiled kernels (always run
first, so that the rates after it do not include it); identification of
4000 recorded random points of aaai1994 with all primitives and with lines
only (set E); the fast identifier against the literal reference on the same
stream in the same run;
the random controller's simulation rate; 100,000 points on a world that
grows with the stream (aaai1994 tiled along x, one tile per 4000 points);
a fixed world from 4000 to 40,000 points; long curved walls (the round hall, greedy and
refined; aaai1994 at alpha = eps to 40,000 points); the car (room3dof, 8000 points:
each polygon variant, periodic theta and the refinement); the exploring controller on
Willow Garage (``../shared/maps``, skipped when absent); and a whole real laser log (freiburg-079,
``../shared/logs``, skipped when absent). Each row gives the measured
value, the goal and whether it is met. Timings are wall-clock on this
machine; nothing here is asserted by a test.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from cmaplib import ConstraintIdentifier, reference_identifier
from cmaplib.compiled import COMPILED
from cmaplib.formats.stream import Stream
from cmaplib.method.identify import REFINE_EVERY
from cmaplib.replication.experiment import RunSettings, simulate
from cmaplib.replication.outputs import save_table
from cmaplib.replication.warmup import warm_up as use_kernels_once

ROOT = Path(__file__).resolve().parents[1]
#: Width of one tile of the growing world: aaai1994 is 32 m wide, so tiles never touch [m].
TILE_WIDTH = 40.0
POINTS_PER_TILE = 4000


def _stream(points: int, seed: int = 0, environment: str = "aaai1994") -> Stream:
    return simulate(RunSettings(environment, points=points, seed=seed))


def _identify(stream: Stream, cls=ConstraintIdentifier, every: int | None = None, **kwargs):
    """Fit the stream point by point; seconds in total and per block of ``every`` points."""
    identifier = cls(**kwargs)
    blocks, started = [], time.perf_counter()
    block_start = started
    for i in range(len(stream)):
        identifier.partial_fit(stream.points[i], stream.directions[i], stream.paths[i])
        if every and (i + 1) % every == 0:
            now = time.perf_counter()
            blocks.append((i + 1, now - block_start, len(identifier.primitives_)))
            block_start = now
    return identifier, time.perf_counter() - started, blocks


def warm_up(quick: bool):
    """The first use of the compiled kernels in a process (numba compiles them, or loads its cache)."""
    seconds = use_kernels_once()
    return [{"workload": "compiled kernels: first use in a process (100 points simulated and identified)",
             "measured": seconds, "unit": "s", "goal": float("nan"), "met": None,
             "detail": f"compiled: {COMPILED}; numba compiles on the first run after an install (about a "
                       "minute), later processes load its on-disk cache; not counted in the rates below"}]


def identification(quick: bool):
    n = 1000 if quick else 4000
    stream = _stream(n)
    rows = []
    for primitives, goal in (("lines+arcs+cubics", 2000.0), ("lines", 5000.0)):
        identifier, seconds, _ = _identify(stream, primitives=primitives, operations="E")
        rows.append({"workload": f"identify aaai1994, {n} random points, {primitives}, set E",
                     "measured": n / seconds, "unit": "points/s", "goal": goal, "met": n / seconds >= goal,
                     "detail": f"{len(identifier.primitives_)} primitives, {seconds:.1f} s"})
    # beyond the paper: refined every REFINE_EVERY points and at the end, the lower of that and of the greedy's
    # model refined at the end kept (cmaplib.method.refine; the greedy runs beside it)
    for contact_model in ("stepping", "exact"):
        refined_stream = stream if contact_model == "stepping" else simulate(
            RunSettings("aaai1994", points=n, seed=0, contact_model="exact"))
        started = time.perf_counter()
        identifier = ConstraintIdentifier(refine=REFINE_EVERY).fit(refined_stream.points, refined_stream.directions,
                                                                    refined_stream.paths)
        seconds = time.perf_counter() - started
        rows.append({"workload": f"identify aaai1994, {n} random points ({contact_model} contact), lines+arcs+cubics, "
                                 f"set E, refined every {REFINE_EVERY} points (guarded: the greedy beside it)",
                     "measured": n / seconds, "unit": "points/s", "goal": 1000.0, "met": n / seconds >= 1000.0,
                     "detail": f"{len(identifier.primitives_)} primitives, f_err {identifier.f_err_:.3f}, "
                               f"{identifier.n_refined_} refinement changes, {seconds:.1f} s"})
    return rows


def reference_ratio(quick: bool):
    n = 200 if quick else 500
    stream = _stream(n)
    fast, t_fast, _ = _identify(stream, record=True)
    reference, t_reference, _ = _identify(stream, cls=reference_identifier, record=True)
    same = [s.operation for s in fast.history_] == [s.operation for s in reference.history_]
    ratio = t_reference / t_fast
    return [{"workload": f"fast vs reference, aaai1994, first {n} random points, all primitives, set E",
             "measured": ratio, "unit": "x", "goal": 10.0, "met": ratio >= 10.0 and same,
             "detail": f"reference {t_reference:.1f} s, fast {t_fast:.1f} s, identical choices: {same}"}]


def simulation(quick: bool):
    n = 5000 if quick else 20000
    started = time.perf_counter()
    _stream(n)
    seconds = time.perf_counter() - started
    return [{"workload": f"random controller, aaai1994, {n} constrained points (stepping contact)",
             "measured": n / seconds, "unit": "points/s", "goal": 20000.0, "met": n / seconds >= 20000.0,
             "detail": f"{seconds:.2f} s, configuration space included"}]


def tiled_stream(tiles: int, per_tile: int) -> Stream:
    """aaai1994 repeated along x, ``per_tile`` random points in each tile in turn (a growing world)."""
    parts = [_stream(per_tile, seed=t) for t in range(tiles)]
    shift = [np.array([TILE_WIDTH * t, 0.0]) for t in range(tiles)]
    points = np.vstack([p.points + s for p, s in zip(parts, shift)])
    directions = np.vstack([p.directions for p in parts])
    paths = tuple(path + s for p, s in zip(parts, shift) for path in p.paths)
    travelled = np.concatenate([p.travelled for p in parts])
    return Stream(points, directions, paths, travelled, {"environment": f"aaai1994 x {tiles}"})


def _growth(blocks, first: int, last: int):
    """Per-point seconds of the first and last ``first``/``last``-sized stretches of blocks."""
    size = blocks[0][0]
    head = sum(b[1] for b in blocks[: first // size]) / first
    tail = sum(b[1] for b in blocks[-(last // size):]) / last
    return head, tail


def scale(quick: bool):
    tiles, window = (3, 1000) if quick else (25, 10000)
    per_tile = 1000 if quick else POINTS_PER_TILE
    stream = tiled_stream(tiles, per_tile)
    identifier, seconds, blocks = _identify(stream, every=window // 10)
    head, tail = _growth(blocks, window, window)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB on Linux -> MiB
    n = len(stream)
    return [
        {"workload": f"growing world, {n} points ({tiles} tiles of aaai1994): "
                     f"last/first {window} points per-point cost",
         "measured": tail / head, "unit": "ratio", "goal": 1.5, "met": tail / head <= 1.5,
         "detail": f"{1e3 * head:.2f} ms -> {1e3 * tail:.2f} ms per point; {len(identifier.primitives_)} primitives; "
                   f"{n / seconds:.0f} points/s overall"},
        {"workload": f"growing world, {n} points: peak memory of the benchmark process",
         "measured": peak, "unit": "MiB", "goal": 1024.0, "met": peak < 1024.0, "detail": "ru_maxrss"},
    ]


def fixed_world(quick: bool):
    n, window = (8000, 2000) if quick else (40000, 4000)
    stream = _stream(n)
    identifier, seconds, blocks = _identify(stream, every=window)
    head, tail = _growth(blocks, window, window)
    points_per_primitive = [b[0] / b[2] for b in blocks]
    return [{"workload": f"fixed world aaai1994, {window} -> {n} points: last/first {window} points per-point cost",
             "measured": tail / head, "unit": "ratio", "goal": float("nan"), "met": None,
             "detail": f"{1e3 * head:.2f} ms -> {1e3 * tail:.2f} ms per point; points per primitive "
                       f"{points_per_primitive[0]:.1f} -> {points_per_primitive[-1]:.1f} "
                       f"({blocks[0][2]} -> {blocks[-1][2]} primitives)"}]


def long_walls(quick: bool):
    """Long curved walls (issue 34): the round hall (``cmaplib.sim.halls``), exact contacts, primitives of hundreds
    of points, greedy and refined (at the end; every REFINE_EVERY points, guarded); and aaai1994 at alpha = eps with
    stepping contacts over a long run (few primitives, long ones)."""
    rows = []
    for n in (3000,) if quick else (3000, 20000):
        stream = simulate(RunSettings("round_hall", points=n, seed=0, contact_model="exact"))
        for refine, goal in ((False, 1500.0), ("end", 1000.0), (REFINE_EVERY, 1000.0)):
            started = time.perf_counter()
            identifier = ConstraintIdentifier(refine=refine).fit(stream.points, stream.directions, stream.paths)
            seconds = time.perf_counter() - started
            goal = goal if n == 3000 else float("nan")
            named = {False: "greedy", "end": "refined at the end",
                     REFINE_EVERY: f"refined every {REFINE_EVERY} points (guarded)"}[refine]
            longest = max(p.n_points for p in identifier.primitives_)
            rows.append({"workload": f"identify round_hall, {n} random points (exact contact), all primitives, set E, "
                                     f"{named}",
                         "measured": n / seconds, "unit": "points/s", "goal": goal,
                         "met": None if np.isnan(goal) else n / seconds >= goal,
                         "detail": f"{len(identifier.primitives_)} primitives (the longest {longest} points), "
                                   f"f_err {identifier.f_err_:.4f}, {seconds:.1f} s"})
    n = 8000 if quick else 40000
    stream = simulate(RunSettings("aaai1994", points=n, seed=0, alpha=0.01))
    identifier, seconds, _ = _identify(stream, alpha=0.01)
    longest = max(p.n_points for p in identifier.primitives_)
    goal = 2500.0
    rows.append({"workload": f"identify aaai1994 at alpha = eps = 0.01, {n} random points (stepping contact), greedy",
                 "measured": n / seconds, "unit": "points/s", "goal": goal, "met": n / seconds >= goal,
                 "detail": f"{len(identifier.primitives_)} primitives (the longest {longest} points), {seconds:.1f} s"})
    return rows


#: The real building of the exploring controller's workload (data beside the project; skipped when absent).
WILLOW = ROOT.parent / "shared" / "maps" / "willow_garage" / "willow-full.yaml"


def real_building(quick: bool):
    """The exploring controller on the whole of Willow (r = 0.25 m, alpha = eps = 0.01), to its finish (issue 17's
    budget of 100,000 points): points/s, identification included; by default (the boundaries' cap on the spacing,
    ``BOUNDARY_LOSS``) and with that cap off (contacts 0.1 m apart, the spacing before it: docs/decisions.md)."""
    if not WILLOW.exists():
        return [{"workload": "explore Willow Garage", "measured": float("nan"), "unit": "points/s", "goal": 300.0,
                 "met": None, "detail": f"skipped: {WILLOW.name} is absent (../shared/maps)"}]
    n = 1000 if quick else 100_000
    rows = []
    for boundary_loss in (None, float("inf")):
        settings = RunSettings(str(WILLOW), points=n, controller="explore", robot_radius=0.25, alpha=0.01, eps=0.01,
                               boundary_loss=boundary_loss)
        space = settings.space()
        started = time.perf_counter()
        stream = simulate(settings, space)  # (the explorer identifies every point as it goes)
        seconds = time.perf_counter() - started
        identifier, identify_seconds, _ = _identify(stream, alpha=0.01, eps=0.01)
        total = seconds + identify_seconds
        spacing = "" if boundary_loss is None else ", the boundaries' cap off"
        rows.append({"workload": f"explore Willow Garage (r 0.25 m, alpha = eps = 0.01{spacing}), {len(stream)} "
                                 "points, stepping contact, the run's identification included",
                     "measured": len(stream) / total, "unit": "points/s", "goal": 300.0,
                     "met": len(stream) / total >= 300.0,
                     "detail": f"simulate (exploring, its own identification included) {seconds:.1f} s, identify "
                               f"again {identify_seconds:.1f} s; {len(identifier.primitives_)} primitives, "
                               f"{stream.travelled[-1]:.0f} m travelled"
                               + ("; finished by itself" if stream.info.get("finished") else "")})
    return rows


#: The shared laser logs (data beside the project; skipped when absent): the largest, freiburg-079, for the rate.
LOGS = ROOT.parent / "shared" / "logs"


def real_logs(quick: bool):
    """A whole real laser log (freiburg-079, 4791 scans, 1.7 M beams) read and identified by ``cmap identify LOG``'s
    path: the laser recipe (every return counted, those it leaves out too) and the paper's method on its first
    scans (a step's cost grows with the returns a wall carries: the rate falls as the log goes on)."""
    from cmaplib.replication.real_logs import LASER, PAPER, identify_scans, log_file, read_log

    path = log_file(LOGS, "freiburg-079")
    if not path.exists():
        return [{"workload": "freiburg-079, laser recipe", "measured": float("nan"), "unit": "endpoints/s",
                 "goal": 10000.0, "met": None, "detail": f"skipped: {path.name} is absent (../shared/logs)"}]
    started = time.perf_counter()
    scans = read_log(path)
    read = time.perf_counter() - started
    rows = []
    for name, setting, count in (("laser recipe", LASER, 500 if quick else len(scans)),
                                 ("the paper's method", PAPER, 100 if quick else 400)):
        part = scans[:count]
        identifier, stream, seconds = identify_scans(part, setting, eps=0.05, alpha=0.05)
        endpoints = int(stream.info["returns"])
        share = read * count / len(scans)  # (reading the log, in proportion to the scans used)
        rate = endpoints / (seconds + share)
        rows.append({"workload": f"freiburg-079, {name}, {count} of {len(scans)} scans, eps = alpha = 5 cm, reading "
                                 "the log included", "measured": rate, "unit": "endpoints/s", "goal": 10000.0,
                     "met": rate >= 10000.0,
                     "detail": f"{endpoints:,} endpoints, {len(stream):,} points identified, "
                               f"{len(identifier.primitives_):,} primitives; read {share:.1f} s, stream and "
                               f"identify {seconds:.1f} s"})
    return rows


def three_dof(quick: bool):
    """The car (Section 5): room3dof's constrained points identified with each polygon variant, and refined."""
    n = 2000 if quick else 8000
    base = RunSettings("room3dof", dof=3, points=n, seed=0, alpha=0.01, primitives="polygons", operations="table2")
    space = base.space()
    started = time.perf_counter()
    stream = simulate(base, space)
    seconds = time.perf_counter() - started
    rows = [{"workload": f"random car, room3dof, {n} constrained points (stepping contact)",
             "measured": n / seconds, "unit": "points/s", "goal": float("nan"), "met": None,
             "detail": f"{seconds:.1f} s, collision tests included"}]
    points = space.to_identification(stream.points)
    variants = (("polygons", {}, 3000.0), ("bounded_polygons", {}, 3000.0), ("polygons", {"periodic": True}, 3000.0),
                ("polygons", {"refine": REFINE_EVERY}, 1000.0), ("bounded_polygons", {"refine": REFINE_EVERY}, 1000.0))
    for primitives, extra, goal in variants:
        settings = RunSettings("room3dof", dof=3, points=n, seed=0, alpha=0.01, primitives=primitives,
                               operations="table2", **extra)
        started = time.perf_counter()
        identifier = ConstraintIdentifier(**settings.identifier_options()).fit(points, stream.directions)
        seconds = time.perf_counter() - started
        named = ", ".join([primitives] + [{"periodic": "periodic theta",
                                           "refine": f"refined every {REFINE_EVERY} points and at the end"}[k]
                                          for k in extra])
        rows.append({"workload": f"identify room3dof (the car), {n} random points, alpha 0.01, Table 2, {named}",
                     "measured": n / seconds, "unit": "points/s", "goal": goal, "met": n / seconds >= goal,
                     "detail": f"{len(identifier.primitives_)} polygons, f_err {identifier.f_err_:.3f}, "
                               f"scoring {identifier.scoring_}, {seconds:.1f} s"})
    # the compiled scoring against building every candidate (the oracle it equals), same stream, same run
    settings = RunSettings("room3dof", dof=3, points=n, seed=0, alpha=0.01, primitives="polygons", operations="table2")
    timed = {}
    for scoring in ("compiled", "building"):
        started = time.perf_counter()
        timed[scoring] = ConstraintIdentifier(**settings.identifier_options(), scoring=scoring).fit(
            points, stream.directions)
        timed[scoring + " seconds"] = time.perf_counter() - started
    same = timed["compiled"].f_err_ == timed["building"].f_err_
    ratio = timed["building seconds"] / timed["compiled seconds"]
    rows.append({"workload": f"identify room3dof, {n} points, polygons: building each candidate over the compiled "
                             "scoring", "measured": ratio, "unit": "x", "goal": float("nan"), "met": None,
                 "detail": f"building {timed['building seconds']:.1f} s, compiled {timed['compiled seconds']:.1f} s, "
                           f"the same f_err to the bit: {same}"})
    return rows


WORKLOADS = {"warm_up": warm_up, "identification": identification, "reference": reference_ratio,
             "simulation": simulation, "three_dof": three_dof, "long_walls": long_walls, "scale": scale,
             "fixed_world": fixed_world, "real_building": real_building, "real_logs": real_logs}


def main(argv=None) -> pd.DataFrame:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes: a minute, for a first look")
    parser.add_argument("--only", nargs="*", choices=sorted(WORKLOADS), default=None)
    parser.add_argument("--out", default=str(ROOT / "results"), help="results directory (tables/benchmarks.csv)")
    args = parser.parse_args(argv)
    rows = []
    for name, workload in WORKLOADS.items():
        if args.only and name not in args.only and name != "warm_up":
            continue
        print(f"benchmark: {name} ...", file=sys.stderr, flush=True)
        rows.extend(workload(args.quick))
    table = pd.DataFrame(rows)
    machine = (f"{platform.machine()}, {os.cpu_count()} cores, "
               f"{platform.python_implementation()} {platform.python_version()}")
    table["machine"] = machine
    print(f"machine: {machine}")
    with pd.option_context("display.max_colwidth", 200, "display.width", 250):
        print(table.drop(columns="machine").to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    name = "benchmarks_quick" if args.quick else "benchmarks"
    save_table(table, args.out, name)
    return table


if __name__ == "__main__":
    main()
