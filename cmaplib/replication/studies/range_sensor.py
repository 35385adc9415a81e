"""Section 2: a range sensor with a minimum distance requirement instead of the bumper, side by side."""

from __future__ import annotations

import numpy as np

from ..rules import MAIN_CONTACT_MODEL, NOT_MEASURED, count_verdict, percent_verdict, verdict
from ..verdicts import ALPHA_EPS, PAPER_ALPHA, claim_row, main_judged_on
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "range_sensor"
BUDGETS = ("same points", "same distance")


def _pair(table, world, alpha, model):
    """The bumper's row and the range sensor's rows by budget, at ``alpha`` for the bumper's ``model``."""
    at = table[(table["environment"] == world) & np.isclose(table["alpha"], alpha) & (table["bumper_model"] == model)]
    bumper = at[at["sensor"] == "bumper"]
    if bumper.empty:
        return None, {}
    ranged = {b: at[(at["sensor"] == "range sensor") & (at["budget"] == b)] for b in BUDGETS}
    return bumper.iloc[0], {b: r.iloc[0] for b, r in ranged.items() if len(r)}


def _same(bumper, ranged) -> bool:
    return all(count_verdict(r["primitives"], bumper["primitives"]) == "reproduced"
               and percent_verdict(r["coverage_percent"], bumper["coverage_percent"]) == "reproduced"
               for r in ranged.values())


def _text(table, alpha, model) -> tuple[str, str, list]:
    parts, verdicts, found = [], [], []
    for world in dict.fromkeys(table["environment"]):
        bumper, ranged = _pair(table, world, alpha, model)
        if bumper is None or len(ranged) < len(BUDGETS):
            continue
        found.append((world, bumper, ranged))
        verdicts.append(_same(bumper, ranged))
        parts.append(f"{world}: bumper {bumper['primitives']:.0f} primitives, {bumper['coverage_percent']:.1f}%; "
                     + "; ".join(f"range sensor at the {b} ({r['points']:.0f} points) {r['primitives']:.0f}, "
                                 f"{r['coverage_percent']:.1f}%" for b, r in ranged.items()))
    return " | ".join(parts), (verdict(all(verdicts)) if verdicts else NOT_MEASURED), found


def _claims(tables) -> list[dict]:
    table = tables(NOTEBOOK)
    if table is None or MAIN_CONTACT_MODEL not in set(table["bumper_model"]):
        return []
    low, low_verdict, found = _text(table, PAPER_ALPHA, MAIN_CONTACT_MODEL)
    if not found:
        return []
    high, high_verdict, _ = _text(table, ALPHA_EPS, MAIN_CONTACT_MODEL)
    others = []
    for model in dict.fromkeys(table["bumper_model"]):
        if model != MAIN_CONTACT_MODEL:
            _, other_verdict, _ = _text(table, PAPER_ALPHA, model)
            others.append(f"{model} bumper: {other_verdict}")
    world, bumper, ranged = found[0]
    same = ranged["same points"]
    why = (f"the range sensor's points lie on the constraint it builds (a disc of the robot's radius touching what "
           f"the laser saw) where {MAIN_CONTACT_MODEL} contacts lie up to eps off it, and they follow the walls the "
           f"laser sees: on {world} at the same points the coverage ceiling of its points is "
           f"{same['coverage_ceiling_percent']:.1f}% (the bumper's {bumper['coverage_ceiling_percent']:.1f}%) and the "
           f"ground-truth model leaves {same['truth_single_points']:.0f} points single (the bumper's "
           f"{bumper['truth_single_points']:.0f})")
    return [claim_row("range_sensor", "without changing the results",
                      main_judged_on("the bumper's stream against the range sensor's of the same robot, one seed"),
                      NOTEBOOK, low, low_verdict, high or None, high_verdict, [("sensor", float("nan"))], why,
                      every_seed="yes: 1 of 1 seed" if low_verdict == "reproduced" else "no: 0 of 1 seed",
                      others="; ".join(others))]


STUDY = Study(name="range_sensor", title="Section 2: a range sensor instead of the bumper", order=1,
              notebooks=(NOTEBOOK,), claims=_claims, doc_page="sensor-model")
