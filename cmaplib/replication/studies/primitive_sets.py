"""Figs. 5 and 6: the primitive sets (lines; lines and arcs; lines, arcs and cubics) on both worlds (4.2.5)."""

from __future__ import annotations

import numpy as np

from ..rules import MAIN_CONTACT_MODEL, NOT_MEASURED, fig5_verdict, fig6_verdict
from ..verdicts import (
    ALPHA_EPS,
    ON_MEANS,
    PAPER_ALPHA,
    claim_row,
    greedy_rows,
    judged_models,
    main_judged_on,
    rows_at,
    trend_cause,
)
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "fig05_06_primitive_sets"
SETS = ("lines", "lines+arcs", "lines+arcs+cubics")
#: What this notebook's sweep runs on (its parameters cell).
JUDGED_ON = main_judged_on("mean of the seeds, last checkpoint")


def _text(counts) -> str:
    return f"lines {counts[0]:.0f}, +arcs {counts[1]:.0f}, +cubics {counts[2]:.0f} primitives"


def _claims(tables) -> list[dict]:
    table = tables(NOTEBOOK)
    if table is None:
        return []
    table = greedy_rows(table)
    final = table[table["points"] == table.groupby("environment")["points"].transform("max")]
    models = judged_models(final)
    if not models:
        return []

    def counts(environment, alpha, column="primitives_mean", model=MAIN_CONTACT_MODEL):
        part = rows_at(models[model], alpha, environment=environment).set_index("primitive_set")
        return [part.loc[s, column] if s in part.index else np.nan for s in SETS]

    rows = []
    for key, environment, rule, judge in [("fig5", "aaai1994", "little difference", lambda c: fig5_verdict(c[0], c[1])),
                                          ("fig6", "nmah", "dramatic difference", lambda c: fig6_verdict(*c))]:
        if environment not in set(final["environment"]):
            continue
        low, high = counts(environment, PAPER_ALPHA), counts(environment, ALPHA_EPS)
        truth = counts(environment, PAPER_ALPHA, "truth_primitives_mean")
        measured_eps = bool(np.isfinite(high).all())
        rows.append(claim_row(
            key, rule, JUDGED_ON, NOTEBOOK, _text(low), judge(low), _text(high) if measured_eps else None,
            judge(high) if measured_eps else NOT_MEASURED, trend_cause(judge(truth) == "reproduced"),
            f"the same rule on the ground-truth models of the same points: {_text(truth)}, {judge(truth)}",
            every_seed=ON_MEANS, others="; ".join(
                f"{m} contacts: {_text(counts(environment, PAPER_ALPHA, model=m))}, "
                f"{judge(counts(environment, PAPER_ALPHA, model=m))}" for m in models if m != MAIN_CONTACT_MODEL)))
    return rows


STUDY = Study(name="primitive_sets", title="Figs. 5 and 6: the primitive sets", order=5,
              notebooks=(NOTEBOOK,), claims=_claims)
