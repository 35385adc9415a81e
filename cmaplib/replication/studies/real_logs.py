"""Beyond the paper: maps of real buildings from laser logs; the compactness and planning claims on real data."""

from __future__ import annotations

import numpy as np

from ..rules import NOT_MEASURED, rule, verdict
from ..verdicts import claim_row, range_text
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "real_logs"
PAPER_METHOD, RECIPE, PILE = "paper", "laser recipe", "split-and-merge pile"
JUDGED = ("the paper's method as it stands (every return a point, every beam a path, lines, arcs and cubics, set E) "
          "on each shared laser log, eps = alpha = 5 cm, against the log's own 5 cm grid saved as a PNG")


def _real(table):
    """The rows of the shared logs (not the simulated control)."""
    return table[~table["log"].str.endswith("(simulated)")]


def _ratios(rows) -> str:
    return "; ".join(f"{r.log} {r.map_bytes_compact / 1000:.1f} kB, {1 / r.compact_over_grid_png:.2f}x smaller than "
                     f"the grid's {r.grid_png_bytes / 1000:.1f} kB" if r.compact_over_grid_png < 1 else
                     f"{r.log} {r.map_bytes_compact / 1000:.1f} kB, {r.compact_over_grid_png:.2f}x the grid's "
                     f"{r.grid_png_bytes / 1000:.1f} kB" for r in rows.itertuples())


def _claims(tables) -> list[dict]:
    table = tables(NOTEBOOK)
    if table is None or table.empty:
        return []
    real = _real(table)
    paper, recipe = real[real["method"] == PAPER_METHOD], real[real["method"] == RECIPE]
    if paper.empty:
        return []
    memory = rule("considerably less memory").tolerance
    compact = verdict(bool((1.0 / paper["compact_over_grid_png"] >= memory).all()))
    recipe_compact = verdict(bool((1.0 / recipe["compact_over_grid_png"] >= memory).all())) if len(recipe) else None
    why = ("on a wall of n_j returns the length term of Eq. (3), beta length / n_j, costs next to nothing, so joins "
           "bridge doorways and gaps that later beams cut again (forced splits "
           f"{paper['forced_splits'].min():,.0f}-{paper['forced_splits'].max():,.0f} a log), arcs and cubics bulge "
           "into free space and the map grows with the returns rather than with the walls seen "
           f"(support {range_text(paper['support_percent'], 1, '%')}); the recipe "
           "refuses what the log saw free and bridges nothing longer than 4 eps")
    rows = [claim_row("compact_real", "considerably less memory", JUDGED, NOTEBOOK, NOT_MEASURED, NOT_MEASURED,
                      _ratios(paper), compact, [("objective", float("nan"))], why,
                      others=(f"laser recipe (beyond the paper): {recipe_compact}: {_ratios(recipe)}"
                              if recipe_compact else ""), explains=compact)]
    planning = tables("real_logs_planning")
    if planning is not None and len(planning):
        planning = planning[~planning["log"].str.endswith("(simulated)")]
    if planning is not None and len(planning):
        tolerance = rule("facilitates planning").tolerance
        valid = verdict(bool((planning["valid_percent"] >= tolerance).all()))
        text = "; ".join(f"{r.log}: {r.valid_percent:.0f}% of {r.found_percent * r.pairs / 100:.0f} paths found "
                         f"valid, median length {r.length_ratio_median:.2f} of the grid's A*"
                         for r in planning.itertuples())
        seen = planning["valid_where_seen_percent"] if "valid_where_seen_percent" in planning else None
        why = ("a path planned on the map keeps the robot's radius from the primitives, and the map holds nothing "
               "of the space no beam saw, which the planner takes for free and the log's grid holds unknown")
        if seen is not None:
            why += (f": {range_text(seen, 0, '%')} of the paths found come within the robot's radius of no occupied "
                    "cell (the invalid ones only cross unknown cells)")
        rows.append(claim_row(
            "planning_real", "facilitates planning",
            "the laser recipe's map of each shared log, paths between poses the robot occupied, a path valid when "
            f"it stays in the log's free 5 cm cells farther than the robot's radius "
            f"({planning['robot_radius'].iloc[0]:g} m) from every occupied one",
            NOTEBOOK, NOT_MEASURED, NOT_MEASURED, text, valid,
            [("unknown space", float("nan"))] if valid != "reproduced" else [], why, explains=valid))
    return rows


def _finding(tables) -> str:
    table = tables(NOTEBOOK)
    if table is None or table.empty:
        return ""
    real = _real(table)
    paper, recipe = real[real["method"] == PAPER_METHOD], real[real["method"] == RECIPE]
    if paper.empty or recipe.empty:
        return ""
    return (f"on {len(paper)} real laser logs the paper's method makes maps "
            f"{paper['compact_over_grid_png'].min():.2f}-{paper['compact_over_grid_png'].max():.2f} times the bytes of "
            f"the log's 5 cm grid (support {paper['support_percent'].min():.0f}-{paper['support_percent'].max():.0f}%, "
            f"false walls {paper['false_walls_percent'].min():.1f}-{paper['false_walls_percent'].max():.1f}%); the "
            f"laser recipe {recipe['compact_over_grid_png'].min():.2f}-{recipe['compact_over_grid_png'].max():.2f} "
            f"times (support {recipe['support_percent'].min():.0f}-{recipe['support_percent'].max():.0f}%, false "
            f"walls {recipe['false_walls_percent'].min():.1f}-{recipe['false_walls_percent'].max():.1f}%) at "
            f"{recipe['endpoints_per_second'].min():,.0f} returns a second or more.")


def _doc_table(table) -> str:
    lines = ["| log | method | endpoints | primitives | kB (grid's PNG) | inliers | support | false walls | "
             "endpoints/s |", "|---|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        rate = f"{r.endpoints_per_second:,.0f}" if np.isfinite(getattr(r, "endpoints_per_second", np.nan)) else ""
        lines.append(f"| {r.log} | {r.method} | {r.endpoints:,.0f} | "
                     + (f"{r.primitives:,.0f}" if np.isfinite(r.primitives) else "") + " | "
                     f"{r.map_bytes_compact / 1000:.1f} ({r.grid_png_bytes / 1000:.1f}) | "
                     + " | ".join(f"{v:.1f}%" if np.isfinite(v) else "" for v in
                                  (r.inliers_percent, r.support_percent, r.false_walls_percent))
                     + f" | {rate} |")
    return "\n".join(lines)


STUDY = Study(name="real_logs", title="Beyond the paper: maps of real buildings from laser logs", order=22.5,
              notebooks=(NOTEBOOK,), claims=_claims, finding=_finding, doc_page="real-logs",
              doc_tables={"real-logs": ("real-logs.md", "real_logs.csv", _doc_table)})
