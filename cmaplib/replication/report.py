"""The rendered report: one offline site (Sphinx with myst-nb) of the executed notebooks, the docs and the API.

:func:`build_report` assembles a Sphinx source tree in ``out_dir/report_source``
and builds it into ``out_dir/report`` (opened from ``report/index.html`` with
a file URL, no server):

- the front page (:func:`front_page`), generated from ``tables/summary.csv``:
  the counts of reproduced / differs / not measured / not comparable at both
  alphas, per paper section the claims with our numbers and verdicts, the
  figures linking to their notebooks, and the commit the results come from;
- every executed notebook of ``out_dir/notebooks`` as it ran (myst-nb, no
  re-execution), each opened by its summary rows (:func:`notebook_preface`)
  and with its code cells collapsed behind a toggle (the ``hide-input`` tag,
  added to the copies: the code stays);
- the pages of ``docs/``, and the API reference from the numpydoc docstrings
  (autodoc with napoleon, one page per part of ARCHITECTURE.md).

The commit is the one ``make reproduce`` recorded in ``out_dir/commit.txt``
(:func:`record_commit`), so that ``make docs`` rebuilding the site from
committed results names the commit those results come from.
"""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd

from ..atomic import atomic_write_text
from .article import GLOSSARY, abstract, badge, cell, checks_section, claims_section, not_reproduced_page, rules_page
from .article import verdict_counts as verdict_counts
from .provenance import environment_page, read_environment
from .rules import MAIN_CONTACT_MODEL, MAIN_CONTACT_REASON, VERDICTS, rules_table
from .studies import STUDIES, Tables, notebook_titles, notebooks, study_of
from .studies.gap_anatomy import gap_anatomy_findings

__all__ = ["NOTEBOOKS", "build_report", "front_page", "notebook_preface", "readme_table", "record_commit",
           "source_commit", "verdict_counts", "write_generated_tables", "write_readme_table", "VERDICTS", "API_PARTS",
           "README_MARKERS"]

ROOT = Path(__file__).resolve().parents[2]
#: summary.csv's columns of our number and its verdict at the paper's alpha.
OURS_PAPER, VERDICT_PAPER = "ours at the paper's alpha", "verdict at the paper's alpha"
#: The API reference's pages: a part of ARCHITECTURE.md and its modules.
API_PARTS = {
    "method": ["cmaplib.method.identify", "cmaplib.method.model", "cmaplib.method.operations", "cmaplib.method.scoring",
               "cmaplib.method.alpha", "cmaplib.method.refine", "cmaplib.method.schedule", "cmaplib.method.refusals",
               "cmaplib.method.periodic",
               "cmaplib.method.primitives.line", "cmaplib.method.primitives.arc", "cmaplib.method.primitives.cubic",
               "cmaplib.method.primitives.polygon"],
    "geometry": ["cmaplib.geometry.segments", "cmaplib.geometry.hull", "cmaplib.geometry.cells"],
    "planning": ["cmaplib.planning", "cmaplib.planning.visibility", "cmaplib.planning.implied",
                 "cmaplib.planning.search", "cmaplib.planning.crossing"],
    "formats": ["cmaplib.formats.geojson", "cmaplib.formats.stream", "cmaplib.formats.compact",
                "cmaplib.formats.map_server", "cmaplib.formats.scans", "cmaplib.formats.range_streams",
                "cmaplib.formats.occupancy"],
    "sim": ["cmaplib.sim", "cmaplib.sim.controllers", "cmaplib.sim.floorplan", "cmaplib.sim.halls",
            "cmaplib.sim.range_sensor"],
    "evaluation": ["cmaplib.evaluation.quality", "cmaplib.evaluation.quality3d", "cmaplib.evaluation.pieces",
                   "cmaplib.evaluation.ground_truth", "cmaplib.evaluation.ceiling", "cmaplib.evaluation.log_measures",
                   "cmaplib.evaluation.line_extraction", "cmaplib.evaluation.planning_baselines",
                   "cmaplib.evaluation.log_planning"],
    "replication": ["cmaplib.replication.experiment", "cmaplib.replication.sweep", "cmaplib.replication.rules",
                    "cmaplib.replication.real_logs",
                    "cmaplib.replication.verdicts", "cmaplib.replication.studies", "cmaplib.replication.compare",
                    "cmaplib.replication.notebook_parameters", "cmaplib.replication.report"],
}
#: The notebooks, in the order the site lists them and `make reproduce` runs them when it has no durations: the
#: studies' notebooks in the paper's order (cmaplib.replication.studies), then the interactive one and the summary.
NOTEBOOKS = notebooks()
#: The docs pages the site carries, in its sidebar's order (a study's own docs page joins its notebook's page).
DOC_PAGES = tuple(page for page in ("glossary", "refinement", "cli", "log-formats", "sensor-model", "map-format",
                                    "notebooks", "performance", "decisions", "layout")
                  if not any(study.doc_page == page and study.notebooks for study in STUDIES))
#: The pages the site generates from the tables: the rules, what does not reproduce, the environment.
GENERATED_PAGES = ("verdict-rules", "not-reproduced", "environment")
_CSS = """
.verdict { border-radius: .6em; padding: 0 .5em; font-size: 85%; white-space: nowrap; color: #fff; }
.verdict.reproduced { background: #2e7d32; } .verdict.differs { background: #c62828; }
.verdict.not-comparable { background: #6d4c41; } .verdict.not-measured { background: #757575; }
div.cell_output, .output, .bd-article table { overflow-x: auto; max-width: 100%; display: block; }
.bd-page-width { max-width: 100%; } .bd-main .bd-content .bd-article-container { max-width: 100%; }
table.reader-table { font-size: 92%; }
table.reader-table th, table.reader-table td { padding: .15em .4em; text-align: right; white-space: nowrap; }
table.reader-table th { white-space: normal; vertical-align: bottom; min-width: 4em; }
p.table-link { font-size: 85%; color: #555; }
.bd-article table td, .bd-article table th { vertical-align: top; }
.gallery { display: flex; flex-wrap: wrap; gap: 1em; }
.gallery a { width: 15em; text-align: center; font-size: 85%; }
.gallery img { width: 100%; border: 1px solid #ddd; }
a.thumb img { width: 16em; border: 1px solid #ddd; margin-bottom: .5em; }
.gallery a { width: 18em; } p.abstract { font-size: 105%; }
"""
_CONF = '''project = "cmaplib"
author = "the cmaplib authors"
extensions = ["myst_nb", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
html_theme = "sphinx_book_theme"
html_title = "cmaplib: a replication"
html_static_path = ["_static"]
html_css_files = ["cmaplib.css"]
html_theme_options = {"show_toc_level": 2, "use_download_button": False,
                      "secondary_sidebar_items": {"**": []}}
nb_execution_mode = "off"
nb_output_stderr = "remove"
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3
napoleon_numpy_docstring = True
# (a class's Attributes section as fields: its properties document themselves, once)
napoleon_use_ivar = True
autodoc_member_order = "bysource"
# (ref.python: a unit in a docstring's type, "[m]", is not a cross-reference to the attributes named m)
suppress_warnings = ["myst.header", "myst.xref_missing", "misc.highlighting_failure", "mystnb.unknown_mime_type",
                     "ref.python"]
exclude_patterns = ["_build"]
smartquotes = False
html_copy_source = False
html_show_sourcelink = False
'''


def source_commit(root=None) -> str:
    """The commit the code is at (``+ local changes`` when the tree is dirty)."""
    root = Path(root or ROOT)
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True,
                                check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "cmaplib", "notebooks", "environments"],
                               cwd=root, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"
    return commit + (" + local changes" if dirty else "")


def record_commit(out_dir) -> str:
    """Write the code's commit (:func:`source_commit`) to ``out_dir/commit.txt``: the results' provenance."""
    commit = source_commit()
    atomic_write_text(Path(out_dir) / "commit.txt", commit + "\n")
    return commit


def _results_commit(out_dir) -> str:
    path = Path(out_dir) / "commit.txt"
    return path.read_text().strip() if path.exists() else source_commit()


def _title(notebook: dict, fallback: str) -> str:
    for each in notebook.get("cells", []):
        if each.get("cell_type") == "markdown":
            for line in "".join(each.get("source", "")).splitlines():
                if line.startswith("#"):
                    return line.lstrip("# ").strip()
    return fallback


def _retitle(notebook: dict, title: str) -> None:
    """Replace the first heading of the notebook's first markdown cell that has one by ``# title``."""
    for each in notebook.get("cells", []):
        if each.get("cell_type") == "markdown":
            lines = "".join(each.get("source", "")).splitlines()
            for i, line in enumerate(lines):
                if line.startswith("#"):
                    lines[i] = f"# {title}"
                    each["source"] = "\n".join(lines)
                    return


def _page_of(study) -> str:
    """The page a study's link goes to: its last notebook's (which carries its docs page), else its docs page."""
    return f"{study.notebooks[-1]}.ipynb" if study.notebooks else f"{study.doc_page}.md"


def front_page(summary, notebooks: dict, figures: dict, commit: str, tables=None, checks=None) -> str:
    """The site's front page (MyST markdown): the replication's abstract, its claims, figures and discussion.

    ``summary`` is summary.csv (the claims) as a DataFrame, ``checks`` checks.csv; ``notebooks`` the executed
    notebooks' titles by name; ``figures`` each notebook's figure files (in ``_static/figures``) by name;
    ``tables`` the directory of the result tables, for the studies' sentences. Every number comes from
    those tables.
    """
    read = Tables(tables) if tables is not None else None
    beyond = [(study, study.finding(read)) for study in STUDIES if study.finding is not None and read is not None]
    beyond = [(study, text) for study, text in beyond if text]
    pages = [(study.title.removeprefix("Beyond the paper: "), _page_of(study)) for study, _ in beyond]
    lines = [
        "# cmaplib: a replication of *Geometric Constraint Identification and Mapping for Mobile Robots*", "",
        "## Abstract", "", abstract(summary, checks, pages), "",
        f"Generated by `make reproduce` from commit `{commit}`, in [this environment](environment.md). The paper "
        "is cited by its title, the only bibliographic fact its text gives; the replication is cited by its "
        "`CITATION.cff`. [What does not reproduce](not-reproduced.md), claim by claim, with the measured cause "
        f"and what would settle it; [the rules of every verdict](verdict-rules.md); [the words]({GLOSSARY}).", "",
        "## The claims", "",
        f"One row per claim of the paper, in its order, judged on the [{MAIN_CONTACT_MODEL}]({GLOSSARY}#stepping) "
        f"contact model ({MAIN_CONTACT_REASON}); the other contact models are a sensitivity, on each claim's "
        "page. A number *a ± b* is the mean ± the standard deviation over the seeds its claim names (three "
        "unless said). The rule of each verdict links to its definition; the cause is the largest measured share "
        f"of the difference ([causes]({GLOSSARY}#causes)).", "",
        *claims_section(summary, notebooks), "",
    ]
    if checks is not None and len(checks):
        lines += ["## Arithmetic and accounting", "",
                  "The paper's numbers that follow from its definitions, checked apart from its claims:", "",
                  *checks_section(checks), ""]
    lines += ["## Figures", "", '<div class="gallery">']
    for name, files in figures.items():
        for file in files[:1]:
            lines.append(f'<a href="{name}.html"><img src="_static/figures/{file}" alt="{html.escape(name)}"/>'
                         f"<br/>{html.escape(notebooks.get(name, name))}</a>")
    lines += ["</div>", "", "## Discussion", "",
              "The gap anatomy separates the causes on the same streams: the "
              f"[ground-truth model]({GLOSSARY}#ground-truth-model) of the points says what Eq. (3)-(4) itself "
              "prefers, the greedy's f_err beside it what the optimiser leaves, and the "
              f"[coverage ceiling]({GLOSSARY}#coverage-ceiling) what the points allow any model that follows the "
              "constraint between them. At 4000 points "
              "(the paper ran 4000 on aaai1994 and 3500 on nmah):", "",
              *(gap_anatomy_findings(read) if read is not None else []), "",
              "Beyond the paper, each study has its page:", ""]
    for study, text in beyond:
        lines.append(f"- [{study.title}]({_page_of(study)}): {text}")
    lines += ["", "```{toctree}", ":hidden:", ":caption: The paper's figures and the studies", "", *notebooks, "```",
              "", "```{toctree}", ":hidden:", ":caption: Reading the results", "", *GENERATED_PAGES, "```", "",
              "```{toctree}", ":hidden:", ":caption: Documentation", "", *DOC_PAGES, "api", "```", ""]
    return "\n".join(lines)


#: The lines around README.md's headline table (:func:`readme_table` writes what is between them).
README_MARKERS = ("<!-- headline table: python -m cmaplib.replication.report --readme -->", "<!-- end of the table -->")


def readme_table(summary) -> str:
    """README's headline table from summary.csv: the claims' verdict counts, then each claim in one line."""
    counts = verdict_counts(summary)
    columns = list(counts)
    lines = ["| claims | at the paper's alpha (0.002) | at alpha = eps (0.01) |", "|---|---|---|"]
    lines += [f"| {v} | {counts[columns[0]][v]} | {counts[columns[1]][v]} |" for v in VERDICTS]
    lines += ["", "| where | the paper says | paper | at alpha 0.002 | at alpha = eps |", "|---|---|---|---|---|"]
    for _, r in summary.iterrows():
        lines.append(f"| {r['where']} | {cell(r['the paper says'], markup=False)} | {cell(r['paper'], markup=False)} "
                     f"| {r[columns[0]]} | {r[columns[1]]} |")
    return "\n".join(lines)


def write_readme_table(summary, readme=ROOT / "README.md") -> bool:
    """Put :func:`readme_table` between README's markers; whether it changed."""
    from .doc_tables import write_between

    return write_between(readme, *README_MARKERS, readme_table(summary))


def write_generated_tables(out_dir, log=print) -> None:
    """Write README's headline table and the docs pages' tables from ``out_dir/tables`` (the checkout's).

    ``make reproduce`` calls it after a full run into ``results/``, so that the committed pages and
    results change together; ``python -m cmaplib.replication.report --readme`` on its own.
    """
    import pandas as pd

    from .doc_tables import write_doc_tables

    tables = Path(out_dir) / "tables"
    changed = write_readme_table(pd.read_csv(tables / "summary.csv").fillna(""))
    log("README.md: the headline table " + ("written" if changed else "was up to date"))
    pages = write_doc_tables(tables, ROOT / "docs")
    log("docs: the tables of " + (", ".join(pages) + " written" if pages else "every page were up to date"))


def notebook_preface(summary, name: str) -> str:
    """The markdown opening a notebook's page: the paper's claims it measures, the rule of each, our verdicts."""
    rows = summary[summary["page"] == name] if summary is not None else []
    if not len(rows):
        return ""
    lines = [f"**The paper's claims measured here** (judged on the [{MAIN_CONTACT_MODEL}]({GLOSSARY}#stepping) "
             "contact model unless said; [the rules](verdict-rules.md)):", ""]
    for _, r in rows.iterrows():
        lines.append(f"- *{cell(r['where'])}*: {cell(r['the paper says'])}. Rule: *{cell(r['rule'])}*, on "
                     f"{cell(r['judged on'])}. Ours: {cell(r[OURS_PAPER])} {badge(r[VERDICT_PAPER])} at the paper's "
                     f"alpha, {cell(r['ours at alpha = eps'])} {badge(r['verdict at alpha = eps'])} at alpha = eps."
                     + (f" Every seed: {cell(r['every seed'])}." if r["every seed"] else "")
                     + (f" Other settings: {cell(r['other settings'])}." if r["other settings"] else "")
                     + (f" Cause: {cell(r['cause'])}; {cell(r['why'])}." if r["cause"] else ""))
    return "\n".join(lines) + "\n"


def _notebook_copy(path: Path, preface: str) -> dict:
    """The executed notebook with its code collapsed (``hide-input``) and ``preface`` after its title cell."""
    book = json.loads(path.read_text())
    for each in book["cells"]:
        if each["cell_type"] == "code":
            tags = each.setdefault("metadata", {}).setdefault("tags", [])
            if "hide-input" not in tags:
                tags.append("hide-input")
            each["outputs"] = [o for o in each.get("outputs", []) if not _shows_nothing(o)]
    if preface:
        at = next((i + 1 for i, c in enumerate(book["cells"]) if c["cell_type"] == "markdown"), 0)
        book["cells"].insert(at, {"cell_type": "markdown", "id": f"{path.stem}-preface", "metadata": {},
                                  "source": preface})
    return book


def _shows_nothing(output: dict) -> bool:
    """Whether a cell's output is empty text only (a sweep's progress line, emptied when the sweep ended)."""
    data = output.get("data")
    return data is not None and set(data) <= {"text/plain"} and not "".join(data.get("text/plain", ""))


def _site_links(text: str) -> str:
    """A docs page with its links to the project's files outside docs/ as paths (the site does not carry them),
    and its links to a docs page that joined its study's notebook page as links to that page."""
    text = re.sub(r"\[([^\]]+)\]\(\.\./([^)]+)\)", lambda m: f"{m.group(1)} (`{m.group(2)}`)", text)
    for study in STUDIES:
        if study.doc_page and study.notebooks:
            text = re.sub(rf"\]\({re.escape(study.doc_page)}\.md(#[^)]*)?\)",
                          lambda m, s=study: f"]({s.notebooks[-1]}.ipynb)", text)
    return text


def _demoted(text: str) -> str:
    """A docs page's markdown under a heading of its host page: its headings one level down, its title dropped."""
    lines = text.splitlines()
    if lines and lines[0].startswith("# "):
        lines = lines[1:]
    return "\n".join("#" + line if re.match(r"#+ ", line) else line for line in lines)


def _generated_pages(out_dir: Path, summary, titles: dict) -> dict:
    """The pages generated from the tables: the verdict rules, what does not reproduce, the environment."""
    pages = {}
    rules_path = out_dir / "tables" / "rules.csv"
    rules = pd.read_csv(rules_path) if rules_path.exists() else rules_table()
    empty = summary if summary is not None else pd.DataFrame(columns=["rule", "where"])
    pages["verdict-rules"] = rules_page(rules, empty)
    pages["not-reproduced"] = (not_reproduced_page(summary, titles) if summary is not None
                               else "# What does not reproduce\n\n(the summary notebook has not run)\n")
    try:
        pages["environment"] = environment_page(read_environment(out_dir))
    except FileNotFoundError:
        pages["environment"] = ("# The environment that made these results\n\n(not recorded: `make reproduce` "
                                "writes it)\n")
    return pages


def _api_page() -> str:
    lines = ["# API reference", "", "Generated from the docstrings, by part (ARCHITECTURE.md).", ""]
    for part, modules in API_PARTS.items():
        lines += [f"## {part}", ""]
        for module in modules:
            lines += [f"### `{module}`", "", "```{eval-rst}", f".. automodule:: {module}", "   :members:", "```", ""]
    return "\n".join(lines)


def build_report(out_dir, names=None, log=print) -> Path:
    """Build the site of ``out_dir``'s executed notebooks and tables into ``out_dir/report``; its index page.

    ``names``: the notebooks, in order (by default every executed one, in :data:`NOTEBOOKS` order and
    any other after them by name).
    """
    out_dir = Path(out_dir)
    source = out_dir / "report_source"
    if source.exists():
        shutil.rmtree(source)
    (source / "_static" / "figures").mkdir(parents=True)
    executed = {p.stem: p for p in sorted((out_dir / "notebooks").glob("*.ipynb"))}
    in_order = sorted(executed, key=lambda n: (NOTEBOOKS.index(n) if n in NOTEBOOKS else len(NOTEBOOKS), n))
    names = [n for n in (names or in_order) if n in executed]
    summary_path = out_dir / "tables" / "summary.csv"
    summary = pd.read_csv(summary_path).fillna("") if summary_path.exists() else None
    books = {name: _notebook_copy(executed[name], notebook_preface(summary, name)) for name in names}
    given = notebook_titles()  # (a notebook run from another's source: each run's title, from its study)
    titles = {name: given.get(name) or _title(book, name) for name, book in books.items()}
    figures = {}
    for name, book in books.items():
        if name in given:
            _retitle(book, titles[name])
        study = study_of(name)
        if study is not None and study.doc_page and name == study.notebooks[-1]:  # (one page a subject)
            text = _site_links((ROOT / "docs" / f"{study.doc_page}.md").read_text())
            book["cells"].append({"cell_type": "markdown", "id": f"{name}-notes", "metadata": {},
                                  "source": "## Notes on this study\n\n" + _demoted(text)})
        (source / f"{name}.ipynb").write_text(json.dumps(book))
        found = sorted(p.name for p in (out_dir / "figures").glob(f"{name}*.png"))[:1]  # (its thumbnail)
        for file in found:
            shutil.copy2(out_dir / "figures" / file, source / "_static" / "figures" / file)
        if found:
            figures[name] = found
    for page in DOC_PAGES:
        (source / f"{page}.md").write_text(_site_links((ROOT / "docs" / f"{page}.md").read_text()))
    for page, text in _generated_pages(out_dir, summary, titles).items():
        (source / f"{page}.md").write_text(text)
    (source / "api.md").write_text(_api_page())
    (source / "_static" / "cmaplib.css").write_text(_CSS)
    (source / "conf.py").write_text(_CONF)
    checks_path = out_dir / "tables" / "checks.csv"
    checks = pd.read_csv(checks_path).fillna("") if checks_path.exists() else None
    front = (front_page(summary, titles, figures, _results_commit(out_dir), out_dir / "tables", checks)
             if summary is not None else "# cmaplib\n\n(the summary notebook has not run)\n")
    (source / "index.md").write_text(front)
    target = out_dir / "report"
    building = source / "_build" / "html"  # (myst-nb writes its jupyter_execute beside it: gone with the source)
    done = subprocess.run([sys.executable, "-m", "sphinx", "-b", "html", "-q", "-j", "2", "-d",
                           str(out_dir / "report_source" / "_doctrees"), str(source), str(building)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"the site did not build (sphinx): {done.stderr[-2000:]}")
    warnings = [line for line in done.stderr.splitlines() if "WARNING" in line or "ERROR" in line]
    if warnings:
        log(f"report: sphinx warned {len(warnings)} times, the first: {warnings[0]}")
    if target.exists():
        shutil.rmtree(target)
    building.rename(target)
    shutil.rmtree(source)
    log(f"report: {len(names)} notebooks, {len(DOC_PAGES)} docs pages and the API reference at {target / 'index.html'}")
    return target / "index.html"


def main(argv=None) -> int:
    """``python -m cmaplib.replication.report [DIR]``: rebuild the site of DIR (``results``) from what is there."""
    import argparse

    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("out_dir", nargs="?", default=str(ROOT / "results"))
    parser.add_argument("--readme", action="store_true",
                        help="write README.md's headline table and the docs pages' tables from DIR's tables")
    args = parser.parse_args(argv)
    if args.readme:
        write_generated_tables(args.out_dir)
        return 0
    if not (Path(args.out_dir) / "notebooks").is_dir():
        print(f"report: {args.out_dir}/notebooks: no executed notebooks (make reproduce writes them)", file=sys.stderr)
        return 2
    build_report(args.out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
