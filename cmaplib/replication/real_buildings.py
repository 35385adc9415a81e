"""The real-buildings study: a SLAM map's constraints mapped by the random and the exploring controller.

The runs of a list of studies (controller, alpha, eps, points[, boundary
loss]), their names, and the tables the notebook writes: the curves, the
bytes against the building's occupancy grids, what the contacts reached. The
verdict on the paper's claim of compactness is
:func:`cmaplib.replication.verdicts.real_building_verdict`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..evaluation.quality import constraint_samples, contact_reach_percent, passage_reach_percent
from .experiment import RunSettings
from .sweep import run_result

__all__ = ["boundary_loss_of", "setting_name", "study_runs", "curves_table", "bytes_table", "passages_table",
           "reach_table", "CURVE_COLUMNS"]

#: The columns of the curves table.
CURVE_COLUMNS = ["setting", "controller", "alpha", "eps", "points", "travelled", "coverage_percent", "primitives",
                 "precision_percent", "map_bytes", "map_bytes_compact", "seconds_simulate", "seconds_identify"]


def boundary_loss_of(loss=None):
    """A study's boundary loss: ``"off"`` is inf (the exploring controller's cap off); None, its default."""
    return float("inf") if loss == "off" else loss


def setting_name(controller: str, alpha: float, eps: float, loss=None) -> str:
    """A run's setting as the tables name it: controller, alpha, eps and the boundary loss when one is set."""
    loss = "" if loss is None or np.isnan(loss) else (", boundary cap off" if np.isinf(loss)
                                                      else f", boundary loss {loss:g}")
    return f"{controller}, alpha {alpha:g}, eps {eps:g}{loss}"


def study_runs(path, studies, checkpoints: int, **settings) -> list[RunSettings]:
    """One run of the building at ``path`` per study (controller, alpha, eps, points[, loss]), ``checkpoints`` each."""
    return [RunSettings(path, points=n, controller=controller, alpha=alpha, eps=eps,
                        boundary_loss=boundary_loss_of(*loss),
                        checkpoints=tuple(int(round(n * k / checkpoints)) for k in range(1, checkpoints + 1)),
                        **settings)
            for controller, alpha, eps, n, *loss in studies]


def curves_table(table) -> pd.DataFrame:
    """The sweep's rows, named by setting (:func:`setting_name`), in ``CURVE_COLUMNS``."""
    table = table.copy()
    losses = table["boundary_loss"] if "boundary_loss" in table else [None] * len(table)
    table["setting"] = [setting_name(*s) for s in zip(table["controller"], table["alpha"], table["eps"], losses)]
    return table[CURVE_COLUMNS]


def bytes_table(final, grids) -> pd.DataFrame:
    """Each setting's final map beside the building's 10 cm and 5 cm grids: compact bytes over PNG and over bits."""
    by_resolution = grids.set_index("resolution_m")
    table = final[["points", "coverage_percent", "primitives", "map_bytes", "map_bytes_compact"]].copy()
    for name, grid in (("10cm", by_resolution.loc[0.1]), ("5cm", by_resolution.loc[0.05])):
        table[f"compact_over_png_{name}"] = table["map_bytes_compact"] / grid["png_bytes"]
        table[f"compact_over_bits_{name}"] = table["map_bytes_compact"] / grid["bits_bytes"]
    return table


def passages_table(space, widths, robot_radius: float) -> pd.DataFrame:
    """The share of the constraint reachable through passages at least each width wide [m, %]."""
    passages = pd.DataFrame({"passage_width_m": widths,
                             "reach_percent": [passage_reach_percent(space, w) for w in widths]})
    passages["width_over_radius"] = passages["passage_width_m"] / robot_radius
    return passages


def reach_table(runs, space, cache, distances=(0.01, 0.05, 0.1, 0.25)) -> pd.DataFrame:
    """For each run, the share of the constraint samples within each distance of a contact [%] (its coverage beside)."""
    samples = constraint_samples(space.constraints)  # (the samples coverage is measured on)
    reach_rows = []
    for run in runs:
        rows, _, stream = run_result(run, cache)
        reach_rows.append({"setting": setting_name(run.controller, run.alpha, run.eps, run.boundary_loss),
                           "points": len(stream.points), "coverage_percent": rows[-1]["coverage_percent"],
                           **{f"reached_{d * 100:g}cm_percent": contact_reach_percent(samples, stream.points, d)
                              for d in distances}})
    return pd.DataFrame(reach_rows)
