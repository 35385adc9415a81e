"""The planning study on a real building: Willow Garage's map, explored at alpha = eps (issue 33).

    python tools/planning_real_building.py [--map PATH.yaml] [--alpha 0.05] [--points 100000] [--pairs 200]

Explores the building to its finish (the exploring controller, r = 0.25 m, stepping contacts,
alpha = eps), then plans ``pairs`` random start / goal pairs on the identified map (with the discs
behind the constraints, and without), on the occupancy grids at 10 and 5 cm and the optimum
(``cmaplib.replication.planning_study``), and prints the summary table. Not in ``make reproduce``
(its budget): its rows are in the note of the change. The map is data beside the project
(``../shared/maps``); absent, the script says so and exits 1.
"""

import argparse
import sys
import tempfile
from pathlib import Path

import pandas as pd

from cmaplib.replication.experiment import RunSettings
from cmaplib.replication.planning_study import study, summarize

ROOT = Path(__file__).resolve().parents[1]
WILLOW = ROOT.parent / "shared" / "maps" / "willow_garage" / "willow-full.yaml"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default=str(WILLOW))
    parser.add_argument("--alpha", type=float, default=0.05, help="alpha = eps [m]")
    parser.add_argument("--points", type=int, default=100_000, help="the exploring controller's budget")
    parser.add_argument("--pairs", type=int, default=200)
    args = parser.parse_args(argv)
    if not Path(args.map).exists():
        print(f"{args.map} is absent (../shared/maps): nothing to measure", file=sys.stderr)
        return 1
    run = RunSettings(args.map, points=args.points, controller="explore", robot_radius=0.25, alpha=args.alpha,
                      eps=args.alpha)
    with tempfile.TemporaryDirectory() as cache:
        per_pair, built, _ = study([run], args.pairs, 0, cache)
    summary = summarize(per_pair, built, tolerance=args.alpha)
    columns = ["map", "coverage_percent", "primitives", "planner", "found_percent", "valid_percent",
               "valid_within_eps_percent", "length_over_optimum", "query_ms", "seconds_build", "bytes", "nodes",
               "edges", "grid5_query_over_this", "grid5_bytes_over_this"]
    with pd.option_context("display.width", 250, "display.max_columns", 20):
        print(summary[columns].round(4).to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
