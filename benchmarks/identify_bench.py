"""Points per second of the identifier for every primitive set and operation set.

Replays one stream (a CSV recorded by ``cmap simulate``, given by --replay, or a
seeded synthetic stream) through the fast identifier, and, on its first
--reference-points points, through the literal reference, reporting the
ratio measured in the same run.

    python benchmarks/identify_bench.py [--points 2000] [--replay FILE.csv] [--out results/tables/bench_identify.csv]
"""

from __future__ import annotations

import argparse
import platform
import time

import pandas as pd
import shapely

from cmaplib import ConstraintIdentifier, reference_identifier
from cmaplib.formats.stream import read_stream
from cmaplib.method.primitives import primitive_sets_of_dimension
from cmaplib.sim.synthetic import points_on_curves


def synthetic_stream(n: int, seed: int = 0):
    """A 20 m x 12 m hall with two round pillars, points 0-5 mm off the constraints."""
    hall = shapely.box(0, 0, 20, 12).difference(
        shapely.union(shapely.Point(6, 6).buffer(1.5, quad_segs=64), shapely.Point(14, 5).buffer(1.0, quad_segs=64)))
    points, paths = points_on_curves(hall, n, noise=0.005, seed=seed)
    return points, None, paths


def replayed_stream(path: str):
    stream = read_stream(path)
    return stream.points, stream.directions, stream.paths


def timed_fit(cls, points, directions, paths, **kwargs):
    start = time.perf_counter()
    ident = cls(**kwargs).fit(points, directions=directions, paths=paths)
    return ident, time.perf_counter() - start


def main(argv=None) -> pd.DataFrame:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=2000)
    parser.add_argument("--replay", default=None)
    parser.add_argument("--reference-points", type=int, default=300)
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    points, directions, paths = (replayed_stream(args.replay) if args.replay else synthetic_stream(args.points))
    points = points[: args.points]
    rows = []
    for primitives in primitive_sets_of_dimension(2):
        for operations in "ABCDE":
            ident, seconds = timed_fit(ConstraintIdentifier, points, directions, paths,
                                       primitives=primitives, operations=operations)
            rows.append({"primitives": primitives, "operations": operations, "points": len(points),
                         "primitives_out": len(ident.primitives_), "seconds": seconds,
                         "points_per_second": len(points) / seconds})
    table = pd.DataFrame(rows)
    k = args.reference_points
    sub = (points[:k], None if directions is None else directions[:k], None if paths is None else paths[:k])
    fast, t_fast = timed_fit(ConstraintIdentifier, *sub, record=True)
    ref, t_ref = timed_fit(reference_identifier, *sub, record=True)
    same = [s.operation for s in fast.history_] == [s.operation for s in ref.history_]
    print(f"machine: {platform.machine()}, {platform.python_implementation()} {platform.python_version()}")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(f"reference vs fast on the first {k} points (lines+arcs+cubics, E): "
          f"{t_ref:.2f} s vs {t_fast:.2f} s, ratio {t_ref / t_fast:.1f}x, identical choices: {same}")
    if args.out:
        table.to_csv(args.out, index=False)
    return table


if __name__ == "__main__":
    main()
