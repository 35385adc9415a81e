"""Fig. 10: the wall-following controller on nmah, 969 points (4.2.8)."""

from __future__ import annotations

from ...paper import PAPER
from ..rules import MAIN_CONTACT_MODEL, NOT_MEASURED, count_verdict, percent_verdict, rule
from ..verdicts import (
    ALPHA_EPS,
    PAPER_ALPHA,
    claim_row,
    contact_models_of,
    count_causes,
    coverage_causes,
    ground_truth_text,
    judged_models,
    main_judged_on,
    mean_of,
    mean_std_text,
    row_at,
)
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "fig10_wall_following"


def _claims(tables) -> list[dict]:
    everything = tables(NOTEBOOK)
    models = judged_models(everything)
    if not models:
        return []
    points = PAPER["fig10_points"]["value"]
    table = models[MAIN_CONTACT_MODEL]
    at = table[table["points"] == table.loc[(table["points"] - points).abs().idxmin(), "points"]]
    spacing = at["wall_spacing"].max()
    low, high = row_at(at, PAPER_ALPHA, wall_spacing=spacing), row_at(at, ALPHA_EPS, wall_spacing=spacing)
    if low is None:
        return []
    coverage, count = PAPER["fig10_coverage"]["value"], PAPER["fig10_primitives"]["value"]
    tolerance = rule("wall follower percent").tolerance
    judged = main_judged_on(f"contacts every {spacing:g} m, the mean over the first headings")
    rows = []
    for key, rule_name, metric, judge, causes, unit in [
            ("fig10_coverage", "wall follower percent", "coverage_percent",
             lambda r: percent_verdict(mean_of(r, "coverage_percent"), coverage, tolerance),
             lambda r: coverage_causes(coverage, r), " points"),
            ("fig10_primitives", "count", "primitives", lambda r: count_verdict(mean_of(r, "primitives"), count),
             lambda r: count_causes(count, r), " primitives")]:
        digits = 1 if metric == "coverage_percent" else 0

        def text(r, metric=metric, digits=digits):
            return f"{mean_std_text(r, metric, digits)}{'%' if digits else ''} at {int(r['points'])} points"

        others = []
        for model, part in contact_models_of(everything).items():
            other = row_at(part[part["points"] == low["points"]], PAPER_ALPHA, wall_spacing=spacing)
            if model != MAIN_CONTACT_MODEL and other is not None:
                others.append(f"{model} contacts: {text(other)}, {judge(other)}")
        rows.append(claim_row(key, rule_name, judged, NOTEBOOK, text(low), judge(low), text(high) if high else None,
                              judge(high) if high else NOT_MEASURED, causes(low), ground_truth_text(low), unit,
                              others="; ".join(others)))
    return rows


STUDY = Study(name="wall_following", title="Fig. 10: the wall-following controller", order=10,
              notebooks=(NOTEBOOK,), claims=_claims)
