"""Constrained points per second of the simulator's controllers.

    python benchmarks/simulate_bench.py [--points 20000] [--out FILE.csv]

The configuration space is built once per world (not timed); each controller
then collects --points constrained points.
"""

from __future__ import annotations

import argparse
import platform
import time

import pandas as pd

from cmaplib.sim import configuration_space, load_world, make_controller

WORLDS = ("aaai1994", "nmah")


def main(argv=None) -> pd.DataFrame:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=20000)
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    rows = []
    for name in WORLDS:
        space = configuration_space(load_world(name), 0.5)
        for controller in ("random", "wall"):
            for contact_model in ("stepping", "exact"):
                robot = make_controller(controller, space, seed=0, contact_model=contact_model)
                started = time.perf_counter()
                robot.run(args.points)
                seconds = time.perf_counter() - started
                rows.append({"environment": name, "controller": controller, "contact_model": contact_model,
                             "points": args.points, "segments": len(space._segments[0]), "seconds": seconds,
                             "points_per_second": args.points / seconds})
    table = pd.DataFrame(rows)
    print(f"machine: {platform.machine()}, {platform.python_implementation()} {platform.python_version()}")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    if args.out:
        table.to_csv(args.out, index=False)
    return table


if __name__ == "__main__":
    main()
