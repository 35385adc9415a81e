"""Figs. 3 and 4: the maps of the two worlds, their primitives, coverage and bytes (Section 4.2)."""

from __future__ import annotations

import numpy as np

from ...paper import PAPER, paper_map
from ..rules import CONTACT_MODELS, MAIN_CONTACT_MODEL, NOT_MEASURED, below_verdict, count_verdict, percent_verdict
from ..verdicts import (
    ALPHA_EPS,
    PAPER_ALPHA,
    claim_row,
    count_causes,
    coverage_causes,
    greedy_rows,
    ground_truth_text,
    mean_of,
    mean_std_text,
    row_at,
)
from . import Study

__all__ = ["STUDY", "map_claims"]

#: The notebook of each world's map.
NOTEBOOK = {"aaai1994": "fig03_aaai_map", "nmah": "fig04_museum_map"}

#: Each measure: the key's suffix in PAPER, the rule, the column, the text of a summary row and the judge.
_MEASURES = {
    "primitives": ("count", "primitives", lambda r: mean_std_text(r, "primitives"),
                   lambda value, paper: count_verdict(value, paper["primitives"]), " primitives"),
    "coverage": ("percent", "coverage_percent", lambda r: mean_std_text(r, "coverage_percent", 1) + "%",
                 lambda value, paper: percent_verdict(value, paper["coverage_percent"]), " points"),
    "bytes": ("below", "map_kB", lambda r: f"{mean_of(r, 'map_kB'):.1f} kB",
              lambda value, paper: below_verdict(1000 * value, paper["map_bytes_max"]), " primitives"),
}


def _every_seed(runs, environment, column, judge, paper) -> str:
    """How many seeds of the main contact model meet the rule, at each alpha (``runs``: the runs table)."""
    if runs is None:
        return ""
    if "refine" in runs:
        runs = runs[runs["refine"] == 0]
    said = []
    for alpha, name in ((PAPER_ALPHA, "paper's alpha"), (ALPHA_EPS, "alpha = eps")):
        part = runs[(runs["contact_model"] == MAIN_CONTACT_MODEL) & np.isclose(runs["alpha"], alpha)]
        if len(part):
            met = sum(judge(v, paper) == "reproduced" for v in part[column])
            said.append(f"{name}: {'yes' if met == len(part) else 'no'}, {met} of {len(part)} seeds")
    return "; ".join(said)


def map_claims(tables, environment: str) -> list[dict]:
    """The claims of one world's map: primitives, coverage and bytes, on the main contact model."""
    notebook = NOTEBOOK[environment]
    table = tables(notebook)
    if table is None:
        return []
    table = greedy_rows(table)
    paper = paper_map(environment)
    prefix = {"aaai1994": "aaai", "nmah": "nmah"}[environment]
    low, high = (row_at(table, a, contact_model=MAIN_CONTACT_MODEL) for a in (PAPER_ALPHA, ALPHA_EPS))
    if low is None:
        return []
    rows = []
    for measure, (rule, column, text, judge, unit) in _MEASURES.items():
        others = []
        for model in CONTACT_MODELS[1:]:
            other = row_at(table, PAPER_ALPHA, contact_model=model)
            if other is not None:
                others.append(f"{model}: {text(other)}, {judge(mean_of(other, column), paper)}")
        causes = (coverage_causes(paper["coverage_percent"], low) if measure == "coverage"
                  else count_causes(paper["primitives"], low))
        why = ground_truth_text(low)
        if measure == "bytes":
            why = "the bytes follow the primitives (48, 56, 72 bytes a primitive): the causes of the count; " + why
        rows.append(claim_row(
            f"{prefix}_{measure}", rule, f"{MAIN_CONTACT_MODEL} contacts, mean of {int(low.get('runs', 0))} seeds",
            notebook, text(low), judge(mean_of(low, column), paper), text(high) if high else None,
            judge(mean_of(high, column), paper) if high else NOT_MEASURED, causes, why, unit,
            _every_seed(tables(f"{notebook}_runs"), environment, column, judge, paper),
            "; ".join(others) + (" (at the paper's alpha)" if others else "")))
    return rows


def _claims(tables) -> list[dict]:
    return map_claims(tables, "aaai1994") + map_claims(tables, "nmah")


STUDY = Study(
    name="maps", title="Figs. 3 and 4: the maps of the two worlds", order=3,
    notebooks=("fig03_aaai_map", "fig04_museum_map"),
    titles={"fig03_aaai_map": "Fig. 3: the map of the AAAI 1994 competition arena",
            "fig04_museum_map": "Fig. 4: the map of the National Museum of American History"},
    sources={"fig03_aaai_map": ("map_study", {"name": "fig03_aaai_map", "environment": "aaai1994",
                                              "points": PAPER["aaai_points"]["value"]}),
             "fig04_museum_map": ("map_study", {"name": "fig04_museum_map", "environment": "nmah",
                                                "points": PAPER["nmah_points"]["value"]})},
    claims=_claims)
