"""Summaries of sweep tables: means and spreads over seeds, the alpha study's knee, the exploration rule."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .rules import rule

__all__ = ["summarize", "METRICS", "knee", "first_reaching", "exploration_ratios", "spacing_ratios",
           "EXPLORATION_POINTS_RATIO"]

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


#: The exploring controller's goal: the goal coverage with at least this many times fewer constrained
#: points than the random controller (and less distance travelled): the rule "many times faster".
EXPLORATION_POINTS_RATIO = rule("many times faster").tolerance


def exploration_ratios(curves: pd.DataFrame, goal: float,
                       points_ratio: float = EXPLORATION_POINTS_RATIO) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The random controller's points and distance to ``goal`` coverage over the exploring controller's.

    Parameters
    ----------
    curves : DataFrame
        Rows per checkpoint with ``world``, ``controller``, ``seed``,
        ``points``, ``travelled`` and ``coverage_percent``.
    goal : float
        Coverage [%].
    points_ratio : float
        The least ratio of points that meets the goal.

    Returns
    -------
    per_seed : DataFrame
        Per world and seed with both controllers: each one's points and
        distance at the first checkpoint reaching the goal (``first_reaching``:
        its last checkpoint when it never does, ``*_reached`` False), the
        ratios random / explore and each one's final coverage.
    per_world : DataFrame
        Mean, spread and minimum of the ratios over seeds; ``bound`` is ``=``
        when both reached the goal in every seed, ``>=`` when a random run did
        not (its budget bounds the ratio from below), ``unreached`` when an
        exploring run did not (compare the final coverages); ``goal_met``:
        every exploring run reached the goal, with a points ratio of at least
        ``points_ratio`` and a distance ratio above 1 in every seed.
    """
    reached = first_reaching(curves, ["world", "controller", "seed"], "coverage_percent", goal)
    final = curves.sort_values("points", kind="stable").groupby(["world", "controller", "seed"]).tail(1)
    final = final.set_index(["world", "controller", "seed"])["coverage_percent"]
    rows = []
    for world, group in reached.groupby("world", sort=False):
        by = group.set_index(["controller", "seed"])
        for seed in sorted(set(group["seed"])):
            if ("random", seed) not in by.index or ("explore", seed) not in by.index:
                continue
            r, e = by.loc[("random", seed)], by.loc[("explore", seed)]
            rows.append({"world": world, "seed": seed,
                         "random_points": r["points"], "random_reached": r["reached"],
                         "explore_points": e["points"], "explore_reached": e["reached"],
                         "points_ratio": r["points"] / e["points"],
                         "random_travelled": r["travelled"], "explore_travelled": e["travelled"],
                         "travelled_ratio": r["travelled"] / e["travelled"],
                         "random_final_coverage": final[(world, "random", seed)],
                         "explore_final_coverage": final[(world, "explore", seed)]})
    per_seed = pd.DataFrame(rows)
    per_world = per_seed.groupby("world").agg(
        seeds=("seed", "size"), points_ratio_mean=("points_ratio", "mean"), points_ratio_std=("points_ratio", "std"),
        points_ratio_min=("points_ratio", "min"), travelled_ratio_mean=("travelled_ratio", "mean"),
        travelled_ratio_std=("travelled_ratio", "std"), travelled_ratio_min=("travelled_ratio", "min"),
        random_points_mean=("random_points", "mean"), explore_points_mean=("explore_points", "mean"),
        random_all_reached=("random_reached", "all"), explore_all_reached=("explore_reached", "all"),
        random_final_coverage_mean=("random_final_coverage", "mean"),
        explore_final_coverage_mean=("explore_final_coverage", "mean"),
    ).reset_index()
    per_world["bound"] = np.where(~per_world["explore_all_reached"], "unreached",
                                  np.where(per_world["random_all_reached"], "=", ">="))
    per_world["goal"] = goal
    per_world["goal_met"] = (per_world["explore_all_reached"] & (per_world["points_ratio_min"] >= points_ratio)
                             & (per_world["travelled_ratio_min"] > 1.0))
    return per_seed, per_world


def spacing_ratios(random_curves: pd.DataFrame, explored: pd.DataFrame, goal: float, spacing: float) -> pd.DataFrame:
    """:func:`exploration_ratios` of exploring curves at one trace spacing against the same random runs.

    The summary's rows, with the column ``trace_spacing`` [robot radii].
    """
    mixed = pd.concat([random_curves, explored], ignore_index=True)
    return exploration_ratios(mixed, goal)[1].assign(trace_spacing=spacing)
