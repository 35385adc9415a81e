"""Section 5.3 and Figs. 11-12: the rectangular car in (x, y, theta), beside the 2-D disc in the same room."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...paper import PAPER
from ..rules import MAIN_CONTACT_MODEL, NOT_MEASURED, rule, verdict
from ..verdicts import ALPHA_EPS, PAPER_ALPHA, claim_row, coverage_causes, ground_truth_text, mean_of
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "fig11_12_three_dof"
#: The paper's own 3-D configuration (its polygons, theta in one period), and the others beside it.
MAIN_3D = "3-D polygons, alpha {alpha:g}, theta in [0, 2 pi)"


def _curve_causes(curves: pd.DataFrame | None, configuration: str, points: int):
    """The coverage causes of a configuration at the checkpoint nearest ``points``, and their text."""
    if curves is None:
        return [("not explained", float("nan"))], ""
    run = curves[curves["configuration"] == configuration]
    run = run.loc[(run["points"] - points).abs().sort_values().index[:1]]
    if not len(run) or "truth_coverage_percent_mean" not in run or run["truth_coverage_percent_mean"].isna().all():
        return [("not explained", float("nan"))], ""
    row = run.iloc[0].to_dict()
    joins = f", {mean_of(row, 'false_joins'):.0f} false joins" if np.isfinite(mean_of(row, "false_joins")) else ""
    return (coverage_causes(rule("complete").tolerance, row),
            ground_truth_text(row) + joins + f" at {int(row['points'])} points")


def _claims(tables) -> list[dict]:
    compare, curves = tables("fig11_12_paper_comparison"), tables(NOTEBOOK)
    if compare is None:
        return []
    done_col = next(c for c in compare.columns if c.startswith("ours: points to"))
    by_name = compare.set_index("configuration")
    goal_2d, goal_3d = PAPER["room3dof_points_2d"]["value"], PAPER["room3dof_points_3d"]["value"]
    rows = []

    def two_d(model, alpha):
        name = next((n for n in by_name.index if n.startswith("2-D") and f"{model} contact, alpha {alpha:g}" in n),
                    None)
        return None if name is None else (name, by_name.loc[name])

    def two_d_text(found):
        name, r = found
        done = f"complete at {int(r[done_col])} points" if pd.notna(r[done_col]) else "not complete"
        return f"{done}; {r['coverage_percent']:.1f}% at {int(r['ours: at points'])} points"

    def two_d_verdict(found):
        return verdict(pd.notna(found[1][done_col]) and found[1][done_col] <= goal_2d)

    low, high = two_d(MAIN_CONTACT_MODEL, PAPER_ALPHA), two_d(MAIN_CONTACT_MODEL, ALPHA_EPS)
    if low is not None:
        causes, why = _curve_causes(curves, low[0], goal_2d)
        other = two_d("exact", PAPER_ALPHA)
        rows.append(claim_row(
            "room3dof_points_2d", "complete", f"the 2-D disc of the car's circumradius, {MAIN_CONTACT_MODEL} "
            "contacts, mean of the seeds", NOTEBOOK, two_d_text(low), two_d_verdict(low),
            two_d_text(high) if high else None, two_d_verdict(high) if high else NOT_MEASURED, causes, why,
            " points", others=f"exact contacts: {two_d_text(other)}, {two_d_verdict(other)}" if other else ""))

    def three_d_text(name):
        r = by_name.loc[name]
        return (f"{r['primitives']:.0f} polygons, {r['coverage_percent']:.1f}% coverage, "
                f"{r['precision_percent']:.1f}% precision at {int(r['ours: at points'])} points")

    def three_d_verdict(name):
        return verdict(by_name.loc[name, "coverage_percent"] >= rule("complete").tolerance)

    main, main_eps = MAIN_3D.format(alpha=PAPER_ALPHA), MAIN_3D.format(alpha=ALPHA_EPS)
    if main in by_name.index:
        causes, why = _curve_causes(curves, main, goal_3d)
        others = [n for n in by_name.index if n.startswith("3-D") and n not in (main, main_eps)]
        rows.append(claim_row(
            "room3dof_points_3d", "complete", f"the paper's polygons, theta in [0, 2 pi), {MAIN_CONTACT_MODEL} "
            "contacts, mean of the seeds", NOTEBOOK, three_d_text(main), three_d_verdict(main),
            three_d_text(main_eps) if main_eps in by_name.index else None,
            three_d_verdict(main_eps) if main_eps in by_name.index else NOT_MEASURED, causes, why, " points",
            others="; ".join(f"{n[len('3-D '):]}: {three_d_text(n)}, {three_d_verdict(n)}" for n in others)))
    return rows


STUDY = Study(name="three_dof", title="Section 5.3: the car in (x, y, theta)", order=11, notebooks=(NOTEBOOK,),
              claims=_claims)
