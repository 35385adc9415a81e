"""Section 1's memory arithmetic and the bytes of maps against grids."""

from __future__ import annotations

from ..verdicts import check_row
from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "memory"


def _checks(tables) -> list[dict]:
    table = tables(NOTEBOOK)
    if table is None:
        return []
    factor = table["grid_bytes_3dof_10deg"] / table["grid_bytes_10cm"]
    ours = f"{factor.min():.0f}" if factor.min() == factor.max() else f"{factor.min():.0f}-{factor.max():.0f}"
    return [check_row("grid_3dof_factor", ours, factor.min() == factor.max() == 36, NOTEBOOK,
                      "a 10 cm grid with 360 / 10 orientation cells a cell, over the same grid in 2-D (memory.csv)")]


STUDY = Study(name="memory", title="Memory: maps and grids", order=12, notebooks=(NOTEBOOK,), checks=_checks)
