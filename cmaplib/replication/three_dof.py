"""Section 5's study: the car in (x, y, theta) against the disc, the paper's points, and the seam of theta (Fig. 12)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import shapely

from ..paper import PAPER
from .experiment import RunSettings, run_identification
from .sweep import run_result

__all__ = ["checkpoints_of", "configuration_name", "first_complete", "points_to_goal", "paper_comparison",
           "model_after", "in_box", "seam_study"]


def checkpoints_of(checkpoints, points: int) -> tuple:
    """The checkpoints of a run of ``points`` points: those it reaches, and its end."""
    return tuple(sorted({int(c) for c in checkpoints if c <= points} | {int(points)}))


def configuration_name(row: dict) -> str:
    """A run's configuration as the study names it: the car's primitives, alpha and seam, or the disc's settings."""
    if row.get("dof") == 3:
        seam = "periodic theta" if row["periodic"] else "theta in [0, 2 pi)"
        return f"3-D {row['primitive_set']}, alpha {row['alpha']:g}, {seam}"
    return f"2-D disc r = {row['robot_radius']:g} m, {row['contact_model']} contact, alpha {row['alpha']:g}"


def first_complete(rows, coverage: float) -> int | None:
    """The fewest points at which a configuration's mean coverage reaches ``coverage`` [%]; None if it never does."""
    done = rows[rows["coverage_percent_mean"] >= coverage]
    return int(done["points"].min()) if len(done) else None


def points_to_goal(summary, coverage: float, precision: float) -> pd.DataFrame:
    """The fewest points at which each 3-D configuration's mean coverage and mean precision both reach the goal.

    One row per configuration of the car: the first checkpoint where
    ``coverage_percent_mean >= coverage`` and ``precision_percent_mean >=
    precision`` (None where none does: ``within`` then says how far it ran),
    and the means at its last checkpoint.
    """
    table = []
    for name, rows in summary[summary["configuration"].str.startswith("3-D")].groupby("configuration", sort=False):
        rows = rows.sort_values("points")
        met = rows[(rows["coverage_percent_mean"] >= coverage) & (rows["precision_percent_mean"] >= precision)]
        last = rows.iloc[-1]
        table.append({"configuration": name, f"points to {coverage:g}% coverage at {precision:g}% precision":
                      int(met["points"].iloc[0]) if len(met) else None, "within": int(last["points"]),
                      "runs": int(last["runs"]), "final coverage_percent": round(last["coverage_percent_mean"], 1),
                      "final precision_percent": round(last["precision_percent_mean"], 1),
                      "final coverage_ceiling_percent": round(last["coverage_ceiling_percent_mean"], 1)})
    return pd.DataFrame(table)


def paper_comparison(summary, complete_coverage: float) -> pd.DataFrame:
    """Each configuration beside the paper's points for its model (Section 5.3: 350 in 2-D, 500 in 3-D)."""
    compare = []
    for name, rows in summary.groupby("configuration", sort=False):
        at = rows.set_index("points")
        paper_points = PAPER["room3dof_points_2d" if name.startswith("2-D") else "room3dof_points_3d"]["value"]
        near = at.index[np.argmin(np.abs(at.index - paper_points))]
        compare.append({
            "configuration": name,
            "paper: points for its model": paper_points,
            f"ours: points to {complete_coverage:g}% coverage": first_complete(rows, complete_coverage),
            "ours: at points": int(near),
            "primitives": round(at.loc[near, "primitives_mean"], 1),
            "coverage_percent": round(at.loc[near, "coverage_percent_mean"], 1),
            "precision_percent": round(at.loc[near, "precision_percent_mean"], 1),
        })
    return pd.DataFrame(compare)


def model_after(settings: RunSettings, n: int, cache):
    """The row and the model after the first ``n`` points of the run's stream (all of it: the sweep's own)."""
    if n == settings.points:
        rows, model, _ = run_result(settings, cache)  # the sweep's run, not identified again
        return rows[-1], model
    rows, identifier, _ = run_identification(dataclasses.replace(settings, points=n, checkpoints=()))
    return rows[-1], identifier.model_


def in_box(model, box):
    """The model of the primitives of ``model`` whose x-y projection meets the box (x0, y0, x1, y1)."""
    box = shapely.box(*box)
    return dataclasses.replace(model, primitives=tuple(p for p in model.primitives if p.geometry.intersects(box)))


def seam_study(runs, figure_points: int, seam_box, cache):
    """Fig. 12's numbers and panels: for theta in [0, 2 pi) and periodic, the polygons in the box and across the seam.

    ``runs``: the study's runs of one primitive kind; the first of each
    ``periodic`` value is shown. Returns the table (one row per panel) and
    the panels for :func:`cmaplib.replication.plotting.seam_figure`.
    """
    rows, panels = [], []
    for periodic in (False, True):
        run = [r for r in runs if r.periodic == periodic][0]
        row, model = model_after(run, figure_points, cache)
        boxed = in_box(model, seam_box)
        crossing = sum(1 for p in model.primitives if p.points[:, 2].min() < 0 or p.points[:, 2].max() >= np.pi)
        rows.append({"periodic": periodic, "primitives": row["primitives"], "polygons_in_box": boxed.m,
                     "polygons_across_the_seam": crossing, "coverage_percent": row["coverage_percent"]})
        panels.append((periodic, boxed, crossing, run))
    return pd.DataFrame(rows), panels
