"""The arithmetic the paper states: Eq. (5)'s combinations and the bytes of each primitive (3.2, 4.2)."""

from __future__ import annotations

from ...method.model import n_combinations
from ...method.primitives import ArcSegment, CubicSegment, LineSegment
from ...paper import PAPER
from ..verdicts import check_row
from . import Study

__all__ = ["STUDY"]


def _checks(tables) -> list[dict]:
    n20 = f"{n_combinations(20):.3e}"
    rows = [check_row("n_combinations_20", n20, n20.startswith("3.23"), "api",
                      "Eq. (5) evaluated exactly for n = 20 (cmaplib.method.model.n_combinations)")]
    for key, cls in [("bytes_line", LineSegment), ("bytes_arc", ArcSegment), ("bytes_cubic", CubicSegment)]:
        primitive = cls.from_points([[0, 0], [1, 0.2], [2, 0]])
        rows.append(check_row(key, primitive.paper_nbytes, primitive.paper_nbytes == PAPER[key]["value"], "api",
                              f"the paper's accounting; our primitive's parameters take {primitive.nbytes} bytes as "
                              "float64 (the compact encoding of a map far fewer: docs/map-format.md)"))
    return rows


STUDY = Study(name="accounting", title="Eq. (5) and the bytes of a primitive", order=3.5, checks=_checks)
