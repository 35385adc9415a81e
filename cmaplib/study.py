"""Summaries of sweep tables: means and spreads over seeds, and the alpha study's knee."""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["summarize", "METRICS", "knee", "first_reaching"]

#: The quality numbers a reproduction reports (Section 3.4, plus precision and size).
METRICS = ("primitives", "coverage_percent", "precision_percent", "map_bytes")


def summarize(table: pd.DataFrame, by, metrics=METRICS) -> pd.DataFrame:
    """Mean, standard deviation and count of ``metrics`` over the rows of each group.

    Returns a flat table: the ``by`` columns, then ``<metric>_mean``,
    ``<metric>_std`` (sample standard deviation, 0 for a single seed) and ``runs``.
    """
    by = [by] if isinstance(by, str) else list(by)
    grouped = table.groupby(by, sort=False)[list(metrics)]
    means = grouped.mean().add_suffix("_mean")
    stds = grouped.std(ddof=1).fillna(0.0).add_suffix("_std")
    counts = grouped.size().rename("runs")
    summary = pd.concat([means, stds, counts], axis=1).reset_index()
    order = by + [f"{m}_{s}" for m in metrics for s in ("mean", "std")] + ["runs"]
    return summary[order]


def knee(x, coverage, fraction: float = 0.95) -> float:
    """The smallest x whose coverage reaches ``fraction`` of the best coverage along x.

    Used for the alpha trade-off: below the knee the model fragments (coverage
    falls), above it coverage is within (1 - fraction) of its best.
    """
    x = np.asarray(x, dtype=float)
    coverage = np.asarray(coverage, dtype=float)
    order = np.argsort(x)
    x, coverage = x[order], coverage[order]
    reached = np.flatnonzero(coverage >= fraction * coverage.max())
    return float(x[reached[0]])


def first_reaching(table: pd.DataFrame, by, metric: str, goal: float, order: str = "points") -> pd.DataFrame:
    """Per group, the first row (by ``order``) whose ``metric`` reaches ``goal``, or the last row.

    Returns the group's columns, then every other column of that row and
    ``reached`` (False where the group never reached the goal: its last row,
    i.e. its budget, stands in, so a ratio against it is a bound).
    """
    by = [by] if isinstance(by, str) else list(by)
    rows = []
    for _, group in table.sort_values(order, kind="stable").groupby(by, sort=True):
        hit = np.flatnonzero(group[metric].to_numpy() >= goal)
        row = group.iloc[hit[0] if len(hit) else -1].to_dict()
        row["reached"] = bool(len(hit))
        rows.append(row)
    return pd.DataFrame(rows, columns=[*table.columns, "reached"])
