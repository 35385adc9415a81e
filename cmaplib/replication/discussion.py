"""The front page's account of the studies beyond the paper, each sentence from its result table.

The paper's *future work* (4.2.8, 5.3, 6) names a controller that explores with the map it builds,
and its motivation (Abstract, Sections 1 and 6) planning on a geometric map; the studies of those,
of refinement and of real buildings write tables under ``results/tables``. :func:`beyond_the_paper`
reads them and says, one bullet a study, what each measured, so that the front page types no number.
A table that is absent (a partial run) leaves its bullet out.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

__all__ = ["beyond_the_paper", "gap_anatomy_findings", "STUDY_PAGES"]

def beyond_the_paper(tables) -> list[str]:
    """MyST bullets, one per study whose table ``tables`` (a directory) holds, each linking its page.

    Parameters
    ----------
    tables : path-like
        ``results/tables`` (or the QUICK run's).

    Returns
    -------
    list of str
        The bullets' lines (empty when no study's table is there).
    """
    tables = Path(tables)
    lines = []
    for page, (title, table, say) in STUDY_PAGES.items():
        path = tables / table
        if path.exists():
            text = say(pd.read_csv(path))
            if text:
                lines.append(f"- [{title.capitalize()}]({page}.md): {text}")
    return lines


def gap_anatomy_findings(tables, points: int = 4000) -> list[str]:
    """MyST bullets of what the gap anatomy measured at ``points`` points, a world each (``gap_anatomy*.csv``).

    Per world, at the paper's alpha and at alpha = eps (the smallest and largest alpha of the table): the
    greedy's primitives beside the ground-truth model's of the same points, the greedy's f_err above or
    below that model's (the optimiser's share), and the coverage ceiling; then the density the ceiling
    needs to reach the paper's coverage (``gap_anatomy_density.csv``). Empty when the table is absent or
    has no row at ``points``.
    """
    tables = Path(tables)
    path = tables / "gap_anatomy.csv"
    if not path.exists():
        return []
    table = pd.read_csv(path)
    table = table[(table["points"] == points) & (table.get("refine", 0) == 0)]
    density = tables / "gap_anatomy_density.csv"
    needed = pd.read_csv(density) if density.exists() else None
    lines = []
    for world, rows in table.groupby("environment", sort=False):
        parts = []
        for alpha, label in ((rows["alpha"].min(), "the paper's alpha"), (rows["alpha"].max(), "alpha = eps")):
            for r in rows[rows["alpha"] == alpha].itertuples():
                excess = r.optimiser_excess_percent_mean
                parts.append(f"{r.contact_model} contacts at {label}: the greedy {r.primitives_mean:.0f} primitives, "
                             f"the ground-truth model {r.truth_primitives_mean:.0f}, the greedy's f_err "
                             f"{abs(excess):.0f}% {'above' if excess > 0 else 'below'} it")
        ceiling = rows["coverage_ceiling_percent_mean"].max()
        line = (f"- *{world}, {points} points:* " + "; ".join(parts)
                + f". The coverage these points allow (the ceiling) is at most {ceiling:.1f}%")
        if needed is not None and (needed["environment"] == world).any():
            n = needed[needed["environment"] == world]
            line += (f"; the paper's {n['paper_coverage_percent'].iloc[0]:g}% needs "
                     f"{n['points_per_metre_needed'].min():.0f}-{n['points_per_metre_needed'].max():.0f} points per "
                     f"metre, where the paper reports it at {n['paper_points_per_metre'].iloc[0]:.1f}")
        lines.append(line + ".")
    return lines


def _exploration(table) -> str:
    parts = [f"{r.world} {r.points_ratio_mean:.1f} times fewer points to {r.goal:g}% coverage than the random "
             f"controller (at least {r.points_ratio_min:.1f} on every seed)"
             for r in table.itertuples() if r.bound == "="]
    return "; ".join(parts) + "." if parts else ""


def _refinement(table) -> str:
    exact = table[(table["contact_model"] == "exact") & (table["alpha"] == table["alpha"].min())]
    greedy, refined = exact[exact["refine"] == 0], exact[exact["refine"] > 0]
    if greedy.empty or refined.empty:
        return ""
    g, r = greedy.iloc[0], refined.iloc[0]
    return (f"the paper's objective minimised further on the same points (aaai1994, exact contacts, alpha "
            f"{g['alpha']:g}): {g['primitives_mean']:.0f} primitives and {g['coverage_percent_mean']:.1f}% "
            f"coverage for the greedy, {r['primitives_mean']:.0f} and {r['coverage_percent_mean']:.1f}% refined "
            f"(f_err {g['f_err_mean']:.3f} to {r['f_err_mean']:.3f}); never above the greedy's f_err.")


def _real_buildings(table) -> str:
    covered = table[table["coverage_percent"] >= 90]
    if covered.empty:
        return ""
    best = covered.loc[covered["map_bytes_compact"].idxmin()]
    return (f"on Willow Garage's map the smallest map at 90% coverage or more ({best['setting']}: "
            f"{best['coverage_percent']:.1f}%, {best['primitives']:.0f} primitives) takes "
            f"{best['map_bytes_compact']:,.0f} compact bytes, {best['compact_over_png_5cm']:.2f} of the 5 cm "
            f"grid's PNG.")


def _planning(table) -> str:
    ours = table[table["planner"].str.startswith("map + discs") & table["map"].str.contains("explore")]
    if ours.empty:
        return ""
    return ("on the exploring controller's maps, with the disc behind every constraint blocked, "
            + "; ".join(f"{r.map} ({r.coverage_percent:.1f}% coverage): {r.valid_within_eps_percent:.1f}% of the "
                        f"paths valid, {r.length_over_optimum:.4f} of the optimum's length, queries "
                        f"{r.grid5_query_over_this:.1f} times faster than A* on the 5 cm grid"
                        for r in ours.itertuples()) + ".")


#: Each study's page in the site (the docs page of the same name), the table its bullet reads and what it says.
STUDY_PAGES = {
    "exploring-controller": ("the exploring controller", "exploration.csv", _exploration),
    "refinement": ("refinement", "fig03_aaai_map.csv", _refinement),
    "real-buildings": ("real buildings", "real_buildings_bytes.csv", _real_buildings),
    "planning-on-the-map": ("planning on the constraint map", "planning.csv", _planning),
}
