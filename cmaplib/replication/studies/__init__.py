"""The studies of the replication, one module each: its claims, rules, tables, figures and page.

A study module defines ``STUDY``, a :class:`Study`: its title, its place in
the paper's order, the notebooks that measure it (and the sources of those
run from another notebook), the claims of the paper it judges and the
arithmetic checks it makes (each a function of the result tables returning
rows of :data:`~cmaplib.replication.verdicts.CLAIM_COLUMNS` /
:data:`~cmaplib.replication.verdicts.CHECK_COLUMNS`), the sentence the front
page says of it, the docs page it carries and the docs tables it generates.
:data:`STUDIES` finds every module of this package, in the paper's order;
the summary, the report, the docs tables and ``make reproduce`` iterate over
it, so that adding a study is its module and its notebook.

>>> [study.name for study in STUDIES][:4]
['range_sensor', 'false_joining', 'environments', 'maps']
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..rules import DIFFERS, REPRODUCED, VERDICTS
from ..verdicts import CAUSES, CHECK_COLUMNS, CLAIM_COLUMNS, ON_MEANS, UNEXPLAINED

__all__ = ["Study", "STUDIES", "Tables", "summary_table", "checks_table", "claim_problems", "notebooks",
           "notebook_sources", "notebook_titles", "study_of"]


class Tables:
    """The result tables of a run (``results/tables``), read when asked; None for one that is absent."""

    def __init__(self, directory):
        self.directory = Path(directory)
        self._read = {}

    def __call__(self, name: str) -> pd.DataFrame | None:
        if name not in self._read:
            path = self.directory / f"{name}.csv"
            self._read[name] = pd.read_csv(path) if path.exists() else None
        return self._read[name]


@dataclass(frozen=True)
class Study:
    """One study: what it measures, where, and what it says.

    Attributes
    ----------
    name : str
        The module's name.
    title : str
        The study's title in words (its page's heading).
    order : float
        Its place in the paper's order (figure or section number; beyond the paper after 20).
    notebooks : tuple of str
        The executed notebooks it writes, in order.
    titles : dict
        A page title for a notebook run from another's source (``map_study`` as Figs. 3 and 4).
    sources : dict
        Notebook name -> (source notebook, parameters) for a notebook run from another's source.
    claims : callable or None
        ``claims(tables) -> list of dict``: its claims of the paper, judged (rows of ``CLAIM_COLUMNS``).
    checks : callable or None
        ``checks(tables) -> list of dict``: its arithmetic and accounting checks (``CHECK_COLUMNS``).
    finding : callable or None
        ``finding(tables) -> str``: what it measured, for the front page (empty when its table is absent).
    doc_page : str or None
        Its docs page (``docs/NAME.md``), carried into its notebook's page in the site.
    doc_tables : dict
        Table name -> (docs page, result table, ``make(table) -> markdown``): tables generated into docs pages.
    """

    name: str
    title: str
    order: float
    notebooks: tuple = ()
    titles: dict = field(default_factory=dict)
    sources: dict = field(default_factory=dict)
    claims: Callable | None = None
    checks: Callable | None = None
    finding: Callable | None = None
    doc_page: str | None = None
    doc_tables: dict = field(default_factory=dict)


def _discover() -> tuple:
    found = []
    for info in pkgutil.iter_modules(__path__):
        module = importlib.import_module(f"{__name__}.{info.name}")
        study = getattr(module, "STUDY", None)
        if isinstance(study, Study):
            found.append(study)
    return tuple(sorted(found, key=lambda s: (s.order, s.name)))


#: Every study, in the paper's order.
STUDIES = _discover()


def study_of(notebook: str) -> Study | None:
    """The study whose notebooks include ``notebook``."""
    return next((s for s in STUDIES if notebook in s.notebooks), None)


def notebooks() -> tuple:
    """Every study's notebooks, in the paper's order (the site's and ``make reproduce``'s order)."""
    return tuple(name for study in STUDIES for name in study.notebooks)


def notebook_sources() -> dict:
    """Notebook -> (source, parameters) for the notebooks run from another's source."""
    return {name: source for study in STUDIES for name, source in study.sources.items()}


def notebook_titles() -> dict:
    """Notebook -> page title, where a study gives one (a notebook run from another's source)."""
    return {name: title for study in STUDIES for name, title in study.titles.items()}


def summary_table(tables_dir) -> pd.DataFrame:
    """Every claim of the paper, one row each, judged on the main setting (results/tables/summary.csv).

    Reads the tables the notebooks wrote into ``tables_dir``; a study whose tables are absent leaves its
    claims out.
    """
    tables = Tables(tables_dir)
    rows = [row for study in STUDIES if study.claims is not None for row in study.claims(tables)]
    return pd.DataFrame(rows, columns=CLAIM_COLUMNS)


def checks_table(tables_dir) -> pd.DataFrame:
    """The arithmetic and accounting the paper states, checked (results/tables/checks.csv)."""
    tables = Tables(tables_dir)
    rows = [row for study in STUDIES if study.checks is not None for row in study.checks(tables)]
    return pd.DataFrame(rows, columns=CHECK_COLUMNS)


def claim_problems(summary: pd.DataFrame) -> list[str]:
    """What makes a claim row contradict itself; empty for a consistent table.

    - a verdict that is not one of ``VERDICTS``; a cause that is not one of ``CAUSES``;
    - a cause beside a reproduced verdict, or no cause beside "differs" at the paper's alpha;
    - ``not explained`` as the only cause with a *why* that does not begin "unexplained:";
    - "reproduced" at the paper's alpha unless the *every seed* column says every seed meets the rule, or
      that the rule compares means (:data:`ON_MEANS`); at alpha = eps, where the column speaks of it,
      unless it says how many seeds do;
    - a claim listed twice.
    """
    problems = []
    for _, r in summary.iterrows():
        name = r["claim"]
        for column in ("verdict at the paper's alpha", "verdict at alpha = eps"):
            if r[column] not in VERDICTS:
                problems.append(f"{name}: {column} is {r[column]!r}")
        causes = [c for c in str(r["cause"] or "").split("; ") if c]
        unknown = [c for c in causes if c not in CAUSES]
        if unknown:
            problems.append(f"{name}: unknown causes {unknown}")
        verdict = r["verdict at the paper's alpha"]
        if verdict == REPRODUCED and causes and r["verdict at alpha = eps"] != DIFFERS:
            problems.append(f"{name}: reproduced with a cause ({r['cause']})")
        if verdict == DIFFERS and not causes:
            problems.append(f"{name}: differs without a cause")
        if causes == ["not explained"] and not str(r["why"]).startswith(UNEXPLAINED):
            problems.append(f"{name}: 'not explained' beside a why that explains: {str(r['why'])[:60]!r}")
        seeds = str(r["every seed"] or "")
        low, _, high = seeds.removeprefix("paper's alpha: ").partition("; alpha = eps: ")
        if verdict == REPRODUCED and not (low.startswith("yes") or seeds.startswith(ON_MEANS)):
            problems.append(f"{name}: reproduced, but not on every seed ({seeds or 'not said'})")
        if r["verdict at alpha = eps"] == REPRODUCED and high and not (high.startswith("yes") or " of " in high):
            problems.append(f"{name}: reproduced at alpha = eps without saying how many seeds meet the rule")
        if "=" in str(r["ours at the paper's alpha"]).split(" ")[:1]:
            problems.append(f"{name}: a stray '=' opens its number")
    duplicated = summary["claim"][summary["claim"].duplicated()].tolist()
    problems += [f"{name}: listed twice" for name in duplicated]
    return problems
