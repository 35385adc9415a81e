"""Beyond the paper's figures, its motivation: paths planned on the map (Abstract, Sections 1 and 6)."""

from __future__ import annotations

import numpy as np

from ...paper import PAPER_MAPS
from ..rules import NOT_MEASURED, rule, verdict
from ..verdicts import ALPHA_EPS, PAPER_ALPHA, claim_row, range_text
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "planning"
#: The planner every claim is judged on (the map with the disc behind each constraint blocked), and the map alone.
WITH_DISCS, ALONE = "map + discs", "map ("


def _maps(table, alpha, planner):
    part = table[np.isclose(table["alpha"], alpha) & table["environment"].isin(PAPER_MAPS)
                 & (table["controller"] == "random")]
    return part[part["planner"].str.startswith(planner)]


def _claims(tables) -> list[dict]:
    table = tables(NOTEBOOK)
    if table is None:
        return []
    judged = ("the random controller's maps of both paper worlds (exact contacts at the paper's alpha, stepping at "
              "alpha = eps, as the planning notebook builds them), the map with the disc behind each constraint "
              "blocked; the map alone beside it; a path valid when it stays in the true free space within eps")
    tolerance = rule("facilitates planning").tolerance
    memory = rule("considerably less memory").tolerance
    text, valid, small = {}, {}, {}
    for alpha in (PAPER_ALPHA, ALPHA_EPS):
        discs, alone = _maps(table, alpha, WITH_DISCS), _maps(table, alpha, ALONE)
        if discs.empty:
            text[alpha] = valid[alpha] = small[alpha] = None
            continue
        alone_text = (f"; the map alone {range_text(alone['valid_within_eps_percent'], 1, '%')}" if len(alone)
                      else "; the map alone not run")
        text[alpha] = (f"map + discs: {range_text(discs['valid_within_eps_percent'], 1, '%')} of paths valid "
                       "within eps "
                       f"({range_text(discs['valid_percent'], 1, '%')} strictly), length "
                       f"at most {discs['length_over_optimum'].max():.3f} of the optimum{alone_text}",
                       f"the 5 cm grid {range_text(discs['grid5_bytes_over_this'], 2)} times the bytes of the map and "
                       f"its graph")
        valid[alpha] = verdict((discs["valid_within_eps_percent"] >= tolerance).all()
                               and (discs["length_over_optimum"] <= 1.02).all())
        small[alpha] = verdict((discs["grid5_bytes_over_this"] >= memory).all())
    low, high = PAPER_ALPHA, ALPHA_EPS
    if text[low] is None:
        return []
    others = table[table["controller"] == "explore"]
    others = others[others["planner"].str.startswith(WITH_DISCS)]
    other_text = "; ".join(f"{r.map}: {r.valid_within_eps_percent:.1f}% valid, the grid {r.grid5_bytes_over_this:.2f}"
                           " times the bytes" for r in others.itertuples())
    return [
        claim_row("planning_facilitated", "facilitates planning", judged, NOTEBOOK, text[low][0], valid[low],
                  text[high][0] if text[high] else None, valid[high] or NOT_MEASURED, [("density", float("nan"))],
                  "paths through the map's gaps (coverage below 100%) and cut corners leave the true free space: the "
                  "planner takes the map's primitives, and the discs behind them, for all the constraints",
                  others=other_text, explains="differs" if "differs" in (valid[low], valid[high]) else None),
        claim_row("planning_less_computation", "considerably less memory", judged, NOTEBOOK, text[low][1], small[low],
                  text[high][1] if text[high] else None, small[high] or NOT_MEASURED,
                  [("planning graph", float("nan"))],
                  "the map's visibility graph (its nodes and edges, and the crossing test's grid of edges) outweighs "
                  "the map itself, and with it the 5 cm grid where the map holds hundreds of primitives; the query "
                  "times, which vary from run to run, are on the planning page",
                  others=other_text, explains="differs" if "differs" in (small[low], small[high]) else None),
    ]


def _finding(tables) -> str:
    table = tables(NOTEBOOK)
    if table is None:
        return ""
    ours = table[table["planner"].str.startswith(WITH_DISCS) & (table["controller"] == "explore")]
    alone = table[table["planner"].str.startswith(ALONE) & (table["controller"] == "explore")].set_index("map")
    return "; ".join(f"{r.map} ({r.coverage_percent:.1f}% coverage): {r.valid_within_eps_percent:.1f}% of the paths "
                     f"valid with the discs blocked, "
                     f"{alone.loc[r.map, 'valid_within_eps_percent'] if r.map in alone.index else float('nan'):.1f}% "
                     f"on the map alone" for r in ours.itertuples()) + ("." if len(ours) else "")


def _doc_table(table) -> str:
    lines = ["| map | coverage | planner | found | valid (strict / within eps) | length / optimum | query ms | build s "
             "| bytes | 5 cm A* query / ours | 5 cm grid bytes / ours |", "|---" * 11 + "|"]
    previous = None
    for r in table.itertuples():
        if r.planner.startswith("grid 0.1"):  # (the 10 cm rows: in the CSV)
            continue
        first, previous = r.map != previous, r.map
        planner = r.planner.replace(" (gap 0 m)", "")
        exact = planner.startswith("grid") or planner == "optimum"
        valid = "100%" if exact else f"{r.valid_percent:.1f}% / {r.valid_within_eps_percent:.1f}%"
        ratios = "  |  |" if planner.startswith("grid") else \
            f" {r.grid5_query_over_this:.1f} | {r.grid5_bytes_over_this:.2f} |"
        name = f"{r.map} (exact)" if r.alpha < 0.01 else r.map
        lines.append(f"| {name if first else ''} | {f'{r.coverage_percent:.1f}%' if first else ''} | {planner} | "
                     f"{r.found_percent:.1f}% | {valid} | {r.length_over_optimum:.4f} | {r.query_ms:.2f} | "
                     f"{r.seconds_build:.2f} | {r.bytes:,.0f} |{ratios}")
    return "\n".join(lines)


STUDY = Study(name="planning", title="Beyond the paper: planning on the map", order=23, notebooks=(NOTEBOOK,),
              claims=_claims, finding=_finding, doc_page="planning-on-the-map",
              doc_tables={"planning": ("planning-on-the-map.md", "planning.csv", _doc_table)})
