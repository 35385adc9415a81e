"""The worlds: our reconstructions of the paper's two maps, their constraints and coverage samples (4.2)."""

from __future__ import annotations

from ...paper import PAPER
from ..verdicts import check_row
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "environments"


def _checks(tables) -> list[dict]:
    environments = tables(NOTEBOOK)
    if environments is None:
        return []
    rows = []
    for key, name in [("aaai_samples", "aaai1994"), ("nmah_samples", "nmah")]:
        row = environments[environments["environment"] == name].iloc[0]
        length, samples = float(row["constraint_length_m"]), int(row["coverage_samples"])
        spacing, matching = length / samples, length / PAPER[key]["value"]  # (the paper gives no spacing)
        rows.append(check_row(key, samples, False, NOTEBOOK,
                              f"the paper does not give its samples' spacing; ours is {spacing:.2f} m along our "
                              f"{name}'s {length:.1f} m of constraints, and {PAPER[key]['value']} samples would "
                              f"mean one every {matching:.2f} m", verdict_text="not comparable"))
    return rows


STUDY = Study(name="environments", title="The worlds and their constraints", order=2.5, notebooks=(NOTEBOOK,),
              checks=_checks)
