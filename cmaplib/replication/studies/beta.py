"""Fig. 9: the choice of beta, the length penalty of Eq. (3) (4.2.7)."""

from __future__ import annotations

from ...paper import PAPER
from ..rules import MAIN_CONTACT_MODEL, NOT_MEASURED, range_verdict
from ..verdicts import (
    ALPHA_EPS,
    ON_MEANS,
    PAPER_ALPHA,
    claim_row,
    judged_models,
    main_judged_on,
    rows_at,
    trend_cause,
)
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "fig09_beta"


def _claims(tables) -> list[dict]:
    models = judged_models(tables(NOTEBOOK))
    if not models:
        return []
    low_beta, high_beta = PAPER["fig9"]["value"]

    def best(alpha, column="coverage_percent_mean", model=MAIN_CONTACT_MODEL):
        part = rows_at(models[model], alpha)
        return None if part.empty else float(part.loc[part[column].idxmax(), "beta"])

    low, high, truth = best(PAPER_ALPHA), best(ALPHA_EPS), best(PAPER_ALPHA, "truth_coverage_percent_mean")
    if low is None:
        return []
    others = "; ".join(f"{m} contacts: best coverage at beta = {best(PAPER_ALPHA, model=m):g}, "
                       f"{range_verdict(best(PAPER_ALPHA, model=m), low_beta, high_beta)}"
                       for m in models if m != MAIN_CONTACT_MODEL)
    return [claim_row("fig9", "range", main_judged_on("mean of the seeds"),
                      NOTEBOOK, f"best coverage at beta = {low:g}",
                      range_verdict(low, low_beta, high_beta),
                      f"best coverage at beta = {high:g}" if high else None,
                      range_verdict(high, low_beta, high_beta) if high else NOT_MEASURED,
                      trend_cause(low_beta <= truth <= high_beta),
                      f"the ground-truth models' coverage is best at beta = {truth:g}", every_seed=ON_MEANS,
                      others=others)]


STUDY = Study(name="beta", title="Fig. 9: the choice of beta", order=9, notebooks=(NOTEBOOK,), claims=_claims)
