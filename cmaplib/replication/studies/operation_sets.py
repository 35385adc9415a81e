"""Fig. 7: the five operation sets of Table 1 on aaai1994, lines only, 1500 points (4.2.6)."""

from __future__ import annotations

from ...paper import PAPER
from ..rules import MAIN_CONTACT_MODEL, NOT_COMPARABLE, NOT_MEASURED, percent_verdict, verdict
from ..verdicts import (
    ALPHA_EPS,
    PAPER_ALPHA,
    claim_row,
    coverage_causes,
    greedy_rows,
    ground_truth_text,
    judged_models,
    main_judged_on,
    mean_of,
    mean_std_text,
    row_at,
)
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "fig07_operation_sets"
JUDGED_ON = main_judged_on("mean of the seeds")


def _claims(tables) -> list[dict]:
    table = tables(NOTEBOOK)
    models = judged_models(None if table is None else greedy_rows(table))
    if not models:
        return []
    table = models[MAIN_CONTACT_MODEL]
    paper = PAPER["fig7_coverage_DE"]["value"]
    low = {k: row_at(table, PAPER_ALPHA, operation_set=k) for k in ("D", "E")}
    high = {k: row_at(table, ALPHA_EPS, operation_set=k) for k in ("D", "E")}
    if any(r is None for r in low.values()):
        return []

    def text(rows):
        return "; ".join(f"set {k}: {mean_std_text(r, 'coverage_percent', 1)}%" for k, r in rows.items())

    def judge(rows):
        return verdict(all(percent_verdict(mean_of(r, "coverage_percent"), paper) == "reproduced"
                           for r in rows.values()))

    measured_eps = all(r is not None for r in high.values())
    worse = min(low.values(), key=lambda r: mean_of(r, "coverage_percent"))
    others = []
    for model, rows in models.items():
        if model != MAIN_CONTACT_MODEL:
            other = {k: row_at(rows, PAPER_ALPHA, operation_set=k) for k in ("D", "E")}
            if all(r is not None for r in other.values()):
                others.append(f"{model} contacts: {text(other)}, {judge(other)}")
    e_low, e_high = low["E"], high["E"]

    def joins(r):
        return (f"set E: {mean_of(r, 'forced_splits'):.1f} forced splits, {mean_of(r, 'false_joins'):.1f} false "
                "joins left")

    return [
        claim_row("fig7_coverage_DE", "percent", JUDGED_ON, NOTEBOOK, text(low), judge(low),
                  text(high) if measured_eps else None, judge(high) if measured_eps else NOT_MEASURED,
                  coverage_causes(paper, worse), ground_truth_text(worse), " points", others="; ".join(others)),
        claim_row("fig7_false_joins", "another measure", JUDGED_ON, NOTEBOOK, joins(e_low), NOT_COMPARABLE,
                  joins(e_high) if e_high else None, NOT_COMPARABLE if e_high else NOT_MEASURED, (),
                  "the paper's 7 are one run's false joins that set E's splits corrected; we count the forced splits "
                  "and the false joins left (a primitive farther than 3 eps from every constraint), not the "
                  "corrections"),
    ]


STUDY = Study(name="operation_sets", title="Fig. 7: the five operation sets", order=7, notebooks=(NOTEBOOK,),
              claims=_claims)
