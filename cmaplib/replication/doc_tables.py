"""The docs pages' tables of results, generated from the result tables so that no number in them is typed.

Each table of :data:`DOC_TABLES` sits in its page between two markers, ``<!-- table: NAME -->`` and
``<!-- end of the table -->``; :func:`write_doc_tables` writes what :func:`doc_table` generates from
``results/tables`` between them (``python -m cmaplib.replication.report --readme`` does it with README's
headline table), and a test keeps the committed pages equal to what the committed tables give.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..atomic import atomic_write_text
from .outputs import fixed

__all__ = ["DOC_TABLES", "doc_table", "write_doc_tables", "write_between", "markers"]

def markers(name: str) -> tuple[str, str]:
    """The lines around the table ``name`` in its page."""
    return f"<!-- table: {name} (python -m cmaplib.replication.report --readme) -->", "<!-- end of the table -->"


def doc_table(name: str, tables) -> str:
    """The markdown table ``name`` of :data:`DOC_TABLES`, from the result tables in ``tables``."""
    _, source, make = DOC_TABLES[name]
    return make(pd.read_csv(Path(tables) / source))


def write_between(path, start: str, end: str, body: str) -> bool:
    """Put ``body`` between the lines ``start`` and ``end`` of the file ``path`` (atomically); whether it changed."""
    text = Path(path).read_text()
    head, rest = text.split(start, 1)
    _, tail = rest.split(end, 1)
    updated = f"{head}{start}\n{body}\n{end}{tail}"
    if updated != text:
        atomic_write_text(path, updated)
    return updated != text


def write_doc_tables(tables, docs) -> list[str]:
    """Write every table of :data:`DOC_TABLES` between its markers in ``docs``; the pages that changed.

    A page without its markers, or a result table that is absent, is left as it is.
    """
    changed = []
    for name, (page, source, _) in DOC_TABLES.items():
        path = Path(docs) / page
        if not path.exists() or not (Path(tables) / source).exists():
            continue
        start, end = markers(name)
        if start in path.read_text() and write_between(path, start, end, doc_table(name, tables)):
            changed.append(page)
    return changed


def _count(value) -> str:
    return f"{value:,.0f}"


def _planning(table) -> str:
    lines = ["| map | coverage | planner | found | valid (strict / within eps) | length / optimum | query ms | build s "
             "| bytes | 5 cm A* query / ours | 5 cm grid bytes / ours |", "|---" * 11 + "|"]
    previous = None
    for r in table.itertuples():
        if r.planner.startswith("grid 0.1"):  # (the 10 cm rows: in the CSV)
            continue
        first, previous = r.map != previous, r.map
        planner = r.planner.replace(" (gap 0 m)", "")
        exact = planner.startswith("grid") or planner == "optimum"
        valid = "100%" if exact else f"{r.valid_percent:.1f}% / {r.valid_within_eps_percent:.1f}%"
        ratios = "  |  |" if planner.startswith("grid") else \
            f" {r.grid5_query_over_this:.1f} | {r.grid5_bytes_over_this:.2f} |"
        name = f"{r.map} (exact)" if r.alpha < 0.01 else r.map
        lines.append(f"| {name if first else ''} | {f'{r.coverage_percent:.1f}%' if first else ''} | {planner} | "
                     f"{r.found_percent:.1f}% | {valid} | {r.length_over_optimum:.4f} | {r.query_ms:.2f} | "
                     f"{r.seconds_build:.2f} | {_count(r.bytes)} |{ratios}")
    return "\n".join(lines)


def _real_buildings(table) -> str:
    final = table.groupby("setting", sort=False).tail(1)
    lines = ["| setting | points | coverage | precision | primitives | bytes: paper's accounting / compact |",
             "|---|---|---|---|---|---|"]
    for r in final.itertuples():
        lines.append(f"| {r.setting} | {_count(r.points)} | {r.coverage_percent:.1f}% | "
                     f"{r.precision_percent:.1f}% | {r.primitives:.0f} | {_count(r.map_bytes)} / "
                     f"{_count(r.map_bytes_compact)} |")
    return "\n".join(lines)


def _refinement(table) -> str:
    means = table.groupby(["environment", "contact_model", "alpha", "method"], sort=False).mean(numeric_only=True)
    lines = ["| world, contact, alpha | greedy m / f_err / coverage | refined m / f_err / coverage "
             "| ground truth m / f_err / coverage | refined points/s |", "|---|---|---|---|---|"]
    for world, contact, alpha in table.groupby(["environment", "contact_model", "alpha"]).groups:
        g, r = means.loc[(world, contact, alpha, "greedy")], means.loc[(world, contact, alpha, "refined")]
        cells = [f"{m.primitives:.0f} / {m.f_err:.3f} / {m.coverage_percent:.1f}%" for m in (g, r)]
        cells.append(f"{g.truth_primitives:.0f} / {g.truth_f_err:.3f} / {g.truth_coverage_percent:.1f}%")
        lines.append(f"| {world}, {contact}, {alpha:g} | {' | '.join(cells)} | {r.points_per_second:.0f} |")
    return "\n".join(lines)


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


def _benchmarks(table) -> str:
    lines = ["| workload | measured | goal | detail |", "|---|---|---|---|"]
    for r in table.itertuples():
        goal = "" if pd.isna(r.goal) else f"{r.goal:g}" + (
            "" if pd.isna(r.met) else (" (met)" if str(r.met) == "True" else " (missed)"))
        lines.append(f"| {r.workload} | {_measured(r.measured, r.unit)} | {goal} | {r.detail} |")
    return "\n".join(lines)


#: Each generated table: its name, the docs page holding it, the result table it is made from and how.
DOC_TABLES = {
    "planning": ("planning-on-the-map.md", "planning.csv", _planning),
    "real-buildings": ("real-buildings.md", "real_buildings.csv", _real_buildings),
    "refinement": ("refinement.md", "refine_goals.csv", _refinement),
    "benchmarks": ("performance.md", "benchmarks.csv", _benchmarks),
}
