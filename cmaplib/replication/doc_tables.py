"""The docs pages' tables of results, generated from the result tables so that no number in them is typed.

Each table of :data:`DOC_TABLES` (every study's ``doc_tables``, :mod:`cmaplib.replication.studies`) sits in
its page between two markers, ``<!-- table: NAME -->`` and
``<!-- end of the table -->``; :func:`write_doc_tables` writes what :func:`doc_table` generates from
``results/tables`` between them (``python -m cmaplib.replication.report --readme`` does it with README's
headline table), and a test keeps the committed pages equal to what the committed tables give.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..atomic import atomic_write_text
from .studies import STUDIES

__all__ = ["DOC_TABLES", "doc_table", "write_doc_tables", "write_between", "markers"]

#: Each generated table: its name, the docs page holding it, the result table it is made from and how.
DOC_TABLES = {name: table for study in STUDIES for name, table in study.doc_tables.items()}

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
