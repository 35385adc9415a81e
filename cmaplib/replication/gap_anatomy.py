"""Where the distance to the paper's numbers comes from: the greedy against the ground-truth model, and density.

For runs of a sweep (rows carrying ``cmaplib.evaluation.ground_truth.GAP_KEYS``) these
functions put the greedy model beside the ground-truth assignment model of the
same points, against points per metre of constraint, and find the density of
points the coverage ceiling needs to reach the paper's coverage.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from ..evaluation.ceiling import coverage_ceiling_percent
from ..evaluation.pieces import assign_points, constraint_pieces
from ..evaluation.quality import constraint_samples
from .experiment import RunSettings, simulate
from .summaries import summarize
from .sweep import default_workers

__all__ = ["GAP_METRICS", "anatomy_table", "ceiling_curve", "ceiling_curves", "density_to_reach",
           "optimiser_excess_percent"]

#: The greedy's numbers and the ground-truth model's, side by side (greedy first).
GAP_METRICS = ("primitives", "truth_primitives", "f_err", "truth_f_err", "coverage_percent",
               "truth_coverage_percent", "coverage_ceiling_percent")


def optimiser_excess_percent(f_err, truth_f_err):
    """How far the greedy's f_err lies above the ground-truth model's, in percent of the latter."""
    return 100.0 * (np.asarray(f_err, dtype=float) / np.asarray(truth_f_err, dtype=float) - 1.0)


def anatomy_table(table: pd.DataFrame,
                  by=("environment", "contact_model", "alpha", "refine", "points")) -> pd.DataFrame:
    """Mean and spread over seeds of ``GAP_METRICS`` and of the optimiser's excess, per group.

    Adds ``points_per_metre`` (points over the constraint length) and
    ``optimiser_excess_percent`` (per run, then averaged). ``refine`` is 0
    (the paper's greedy) where the table has no such column; the refined
    runs' (``refine`` > 0, :mod:`cmaplib.method.refine`) excess is the refined
    model's f_err against the same ground-truth model.
    """
    table = table.copy()
    if "refine" not in table:
        table["refine"] = 0
    table["points_per_metre"] = table["points"] / table["constraint_length"]
    table["optimiser_excess_percent"] = optimiser_excess_percent(table["f_err"], table["truth_f_err"])
    summary = summarize(table, list(by), (*GAP_METRICS, "optimiser_excess_percent", "points_per_metre"))
    return summary


def ceiling_curve(settings: RunSettings, counts) -> pd.DataFrame:
    """The coverage ceiling after each of ``counts`` points of the settings' stream (no identification).

    The ceiling depends on the points only, so a long stream is simulated
    once and measured at each count; this reaches densities an
    identification sweep would take long to run.
    """
    counts = sorted(int(c) for c in counts)
    space = settings.space()
    stream = simulate(dataclasses.replace(settings, points=counts[-1]), space)
    pieces = constraint_pieces(space)
    samples = constraint_samples(space.constraints, settings.sample_spacing)
    owner = assign_points(pieces, stream.points)
    rows = []
    for count in counts:
        rows.append({"environment": space.world.name, "contact_model": settings.contact_model, "seed": settings.seed,
                     "points": count, "points_per_metre": count / space.constraint_length,
                     "coverage_ceiling_percent": coverage_ceiling_percent(space, stream.points[:count], settings.eps,
                                                                          samples, owner[:count])})
    return pd.DataFrame(rows)


def ceiling_curves(runs, counts, n_jobs: int | None = None) -> pd.DataFrame:
    """:func:`ceiling_curve` of each settings object of ``runs``, on ``n_jobs`` worker processes, in their order.

    ``n_jobs``: ``cmaplib.replication.sweep.default_workers()`` by default.
    """
    from joblib import Parallel, delayed

    runs = list(runs)
    n_jobs = default_workers() if n_jobs is None else n_jobs
    if n_jobs == 1 or len(runs) == 1:
        curves = [ceiling_curve(run, counts) for run in runs]
    else:
        curves = Parallel(n_jobs=n_jobs)(delayed(ceiling_curve)(run, counts) for run in runs)
    return pd.concat(curves, ignore_index=True)


def density_to_reach(curve: pd.DataFrame, goal: float, x: str = "points_per_metre",
                     y: str = "coverage_ceiling_percent") -> float:
    """The least ``x`` at which ``y`` (a mean over seeds, rising with x) reaches ``goal``, linearly interpolated.

    Returns inf when the curve stays below the goal (the caller says "more than its last x").
    """
    curve = curve.sort_values(x)
    xs, ys = curve[x].to_numpy(float), curve[y].to_numpy(float)
    above = np.flatnonzero(ys >= goal)
    if not len(above):
        return float("inf")
    i = int(above[0])
    if i == 0:
        return float(xs[0])
    return float(xs[i - 1] + (goal - ys[i - 1]) * (xs[i] - xs[i - 1]) / (ys[i] - ys[i - 1]))
