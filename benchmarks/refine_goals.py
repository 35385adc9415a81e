"""The refinement's goals, measured: greedy vs refined vs the ground-truth model over seeds and settings.

    python benchmarks/refine_goals.py [--seeds 0 1 2 3 4] [--refine K] [--out results] [--processes 2]

For aaai1994 (4000 points) and nmah (3500), stepping and exact contacts,
alpha 0.002 and 0.01, all primitives, set E: each run identified by the
paper's greedy and with ``refine=K``, and the ground-truth assignment model
of the same points (``cmaplib.evaluation.ground_truth``). Writes
``tables/refine_goals.csv`` (one row per run and method) and prints the
goals of the refinement (f_err at most 1.02 x the ground truth's, primitives
at most 1.2 x, coverage at least the ground truth's minus 1 point, at least
1000 points/s). Timings are wall-clock on this machine, after each worker
process has loaded the compiled kernels (as ``benchmarks/run.py`` does).
"""

from __future__ import annotations

import argparse
import itertools
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]

from cmaplib.method.identify import REFINE_EVERY  # noqa: E402
from cmaplib.replication.experiment import RunSettings, run_identification  # noqa: E402
from cmaplib.replication.outputs import save_table  # noqa: E402
from cmaplib.replication.warmup import warm_up  # noqa: E402

WORLDS = {"aaai1994": 4000, "nmah": 3500}


def _ready():
    """Load the compiled kernels in a worker before its first run, so that no run's rate includes it."""
    warm_up(processes=1)


def _run(arguments):
    environment, seed, contact_model, alpha, refine = arguments
    settings = RunSettings(environment, points=WORLDS[environment], seed=seed, contact_model=contact_model,
                           alpha=alpha, refine=refine)
    row = run_identification(settings)[0][-1]
    return {"environment": environment, "seed": seed, "contact_model": contact_model, "alpha": alpha,
            "method": "refined" if refine else "greedy", "primitives": row["primitives"], "f_err": row["f_err"],
            "coverage_percent": row["coverage_percent"], "points_per_second": row["points_per_second"],
            "truth_primitives": row["truth_primitives"], "truth_f_err": row["truth_f_err"],
            "truth_coverage_percent": row["truth_coverage_percent"]}


def main(argv=None) -> pd.DataFrame:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="*", default=[0, 1, 2, 3, 4])
    parser.add_argument("--refine", type=int, default=REFINE_EVERY)
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--out", default=str(ROOT / "results"))
    args = parser.parse_args(argv)
    grid = list(itertools.product(WORLDS, args.seeds, ("stepping", "exact"), (0.002, 0.01), (0, args.refine)))
    with ProcessPoolExecutor(args.processes, initializer=_ready) as pool:
        table = pd.DataFrame(list(pool.map(_run, grid)))
    table["f_err_over_truth"] = table["f_err"] / table["truth_f_err"]
    table["primitives_over_truth"] = table["primitives"] / table["truth_primitives"]
    table["coverage_minus_truth"] = table["coverage_percent"] - table["truth_coverage_percent"]
    save_table(table, args.out, "refine_goals")
    refined = table[table["method"] == "refined"]
    goals = {"f_err <= 1.02 x truth": (refined["f_err_over_truth"] <= 1.02).mean(),
             "primitives <= 1.2 x truth": (refined["primitives_over_truth"] <= 1.2).mean(),
             "coverage >= truth - 1": (refined["coverage_minus_truth"] >= -1.0).mean(),
             "points/s >= 1000": (refined["points_per_second"] >= 1000).mean()}
    summary = table.groupby(["environment", "contact_model", "alpha", "method"])[
        ["primitives", "f_err", "coverage_percent", "points_per_second", "truth_primitives", "truth_f_err",
         "truth_coverage_percent"]].mean()
    print(summary.round(3).to_string())
    for goal, share in goals.items():
        print(f"{goal}: {share:.0%} of the {len(refined)} refined runs")
    return table


if __name__ == "__main__":
    sys.exit(main() is None)
