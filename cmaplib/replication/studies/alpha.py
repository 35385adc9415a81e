"""Fig. 8 and Eq. (8): where the trade-off between primitives and coverage turns with alpha (4.2.7, 3.3)."""

from __future__ import annotations

import numpy as np

from ...paper import PAPER
from ..rules import CONTACT_MODELS, MAIN_CONTACT_MODEL, range_verdict, verdict
from ..summaries import knee
from ..verdicts import ALPHA_EPS, ON_MEANS, PAPER_ALPHA, claim_row, trend_cause
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "fig08_alpha"


def _claims(tables) -> list[dict]:
    study, sweep = tables("fig08_alpha_study"), tables(NOTEBOOK)
    if study is None:
        return []
    by_model = study.set_index("contact_model")
    if MAIN_CONTACT_MODEL not in by_model.index:
        return []
    low_eq8, high_eq8 = PAPER["alpha_range"]["value"]

    def fig8(model):
        return verdict(bool(by_model.loc[model, "paper_alpha_at_or_above_knee"]))

    def eq8(model):
        return range_verdict(by_model.loc[model, "knee_alpha"], low_eq8 * ALPHA_EPS, high_eq8 * ALPHA_EPS)

    r = by_model.loc[MAIN_CONTACT_MODEL]
    causes, why = [("not explained", float("nan"))], ""
    if sweep is not None and "truth_coverage_percent_mean" in sweep:
        part = sweep[sweep["contact_model"] == MAIN_CONTACT_MODEL]
        truth_knee = knee(part["alpha"], part["truth_coverage_percent_mean"])
        causes = trend_cause(PAPER_ALPHA >= truth_knee)
        at = part[np.isclose(part["alpha"], PAPER_ALPHA)]
        single = float(at["truth_single_points_mean"].iloc[0]) if len(at) else float("nan")
        why = (f"the ground-truth models' coverage turns at alpha = {truth_knee:g}; at 0.002 they leave "
               f"{single:.0f} points single (mean over seeds)")
    others = [m for m in CONTACT_MODELS[1:] if m in by_model.index]
    judged = f"{MAIN_CONTACT_MODEL} contacts, the means over seeds of the alpha sweep"
    ours = (f"knee at alpha = {r['knee_alpha']:g}; rule of Eq. (8) from the points: alpha = {r['alpha_rule_mean']:.4f}"
            f", coverage {r['coverage_with_rule']:.1f}% against {r['coverage_at_0.002']:.1f}% at 0.002")
    eps_text = f"alpha = eps {'at or above' if ALPHA_EPS >= r['knee_alpha'] else 'below'} the knee"
    knee_text = f"knee at alpha = {r['knee_alpha']:g}"
    return [
        claim_row("fig8", "knee", judged, NOTEBOOK, ours, fig8(MAIN_CONTACT_MODEL), eps_text,
                  verdict(ALPHA_EPS >= r["knee_alpha"]), causes, why, every_seed=ON_MEANS,
                  others="; ".join(f"{m}: knee {by_model.loc[m, 'knee_alpha']:g}, {fig8(m)}" for m in others)),
        claim_row("alpha_range", "knee in Eq. (8)", judged, NOTEBOOK, knee_text, eq8(MAIN_CONTACT_MODEL), knee_text,
                  eq8(MAIN_CONTACT_MODEL), causes, why, every_seed=ON_MEANS,
                  others="; ".join(f"{m}: knee {by_model.loc[m, 'knee_alpha']:g}, {eq8(m)}" for m in others)),
    ]


STUDY = Study(name="alpha", title="Fig. 8 and Eq. (8): the choice of alpha", order=8, notebooks=(NOTEBOOK,),
              claims=_claims)
