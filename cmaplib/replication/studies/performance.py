"""How fast: the benchmarks' table (benchmarks/, results/tables/benchmarks.csv)."""

from __future__ import annotations

import pandas as pd

from ..outputs import fixed
from . import Study

__all__ = ["STUDY"]


def _measured(value: float, unit: str) -> str:
    if unit == "points/s":
        return f"{fixed(value, 0)} points/s"
    if unit == "x":
        return f"{value:.0f}x" if value >= 10 else f"{value:.2f}x"
    if unit == "ratio":
        return f"{value:.2f}"
    if unit == "MiB":
        return f"{value:.0f} MiB"
    if unit == "s":
        return f"{value:.2f} s"
    return f"{value:g} {unit}"


def _doc_table(table) -> str:
    lines = ["| workload | measured | goal | detail |", "|---|---|---|---|"]
    for r in table.itertuples():
        goal = "" if pd.isna(r.goal) else f"{r.goal:g}" + (
            "" if pd.isna(r.met) else (" (met)" if str(r.met) == "True" else " (missed)"))
        lines.append(f"| {r.workload} | {_measured(r.measured, r.unit)} | {goal} | {r.detail} |")
    return "\n".join(lines)


STUDY = Study(name="performance", title="Performance", order=30, doc_page="performance",
              doc_tables={"benchmarks": ("performance.md", "benchmarks.csv", _doc_table)})
