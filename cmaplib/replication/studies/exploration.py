"""Beyond the paper (its future work, 4.2.8, 5.3 and 6): a controller that explores with the map it builds."""

from __future__ import annotations

from ...paper import PAPER_MAPS
from ..rules import NOT_MEASURED, rule, verdict
from ..summaries import exploration_ratios
from ..verdicts import claim_row
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "exploration"


def _world_text(r) -> str:
    if r["bound"] == "unreached":
        return (f"{r['world']}: neither reaches {r['goal']:.0f}% in its budget (explore "
                f"{r['explore_final_coverage_mean']:.1f}% at {r['explore_points_mean']:.0f} points, random "
                f"{r['random_final_coverage_mean']:.1f}% at {r['random_points_mean']:.0f})")
    bound = "" if r["bound"] == "=" else "at least "
    return (f"{r['world']}: {bound}{r['points_ratio_mean']:.1f} times fewer points (least {r['points_ratio_min']:.1f}),"
            f" {bound}{r['travelled_ratio_mean']:.1f} times less distance to {r['goal']:.0f}% coverage")


def _claims(tables) -> list[dict]:
    table = tables(NOTEBOOK)
    if table is None:
        return []
    paper_worlds = table[table["world"].isin(PAPER_MAPS)]
    if paper_worlds.empty:
        return []
    others = table[~table["world"].isin(PAPER_MAPS)]
    met = bool(paper_worlds["goal_met"].all())
    seeds = ""
    curves = tables("exploration_curves")
    if curves is not None:
        per_seed, _ = exploration_ratios(curves, float(paper_worlds["goal"].iloc[0]))
        per_seed = per_seed[per_seed["world"].isin(PAPER_MAPS)]
        ok = per_seed["points_ratio"] >= rule("many times faster").tolerance
        seeds = f"{'yes' if ok.all() else 'no'}: {int(ok.sum())} of {len(ok)} runs (both worlds)"
    causes, why = [("not explained", float("nan"))], ""
    spacing = tables("exploration_spacing")
    missed = paper_worlds.loc[~paper_worlds["goal_met"], "world"].tolist()
    if not met and spacing is not None:
        wider = spacing[spacing["world"].isin(missed) & spacing["goal_met"]]
        if set(wider["world"]) == set(missed):
            other = wider.iloc[0]
            causes = [("trace spacing", float("nan"))]
            radii = "robot radius" if other["trace_spacing"] == 1 else "robot radii"
            why = (f"with contacts at most {other['trace_spacing']:g} {radii} apart (not its default, chosen for "
                   f"real buildings' doors) it is met on {', '.join(missed)}: {other['points_ratio_mean']:.1f} times "
                   f"fewer points (least {other['points_ratio_min']:.1f}), {other['travelled_ratio_mean']:.1f} times "
                   "less distance")
    return [claim_row("explore_faster", "many times faster",
                      f"exact contacts, the paper's alpha, {int(paper_worlds['seeds'].iloc[0])} seeds on each of the "
                      "paper's worlds", NOTEBOOK, "; ".join(_world_text(r) for _, r in paper_worlds.iterrows()),
                      verdict(met), None, NOT_MEASURED, causes, why, every_seed=seeds,
                      others="; ".join(_world_text(r) for _, r in others.iterrows()))]


def _finding(tables) -> str:
    table = tables(NOTEBOOK)
    if table is None:
        return ""
    parts = [f"{r.world} {r.points_ratio_mean:.1f} times fewer points to {r.goal:g}% coverage than the random "
             f"controller (at least {r.points_ratio_min:.1f} on every seed)"
             for r in table.itertuples() if r.bound == "="]
    return "; ".join(parts) + "." if parts else ""


STUDY = Study(name="exploration", title="Beyond the paper: the exploring controller", order=21,
              notebooks=(NOTEBOOK,), claims=_claims, finding=_finding, doc_page="exploring-controller")
