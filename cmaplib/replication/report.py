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

from ..atomic import atomic_write_text
from .discussion import beyond_the_paper, gap_anatomy_findings

__all__ = ["NOTEBOOKS", "build_report", "front_page", "notebook_preface", "readme_table", "record_commit",
           "source_commit", "verdict_counts", "write_generated_tables", "write_readme_table", "VERDICTS", "API_PARTS",
           "README_MARKERS"]

ROOT = Path(__file__).resolve().parents[2]
#: summary.csv's column of our number at the paper's alpha.
OURS_PAPER = "ours (paper's alpha)"
#: The verdicts of summary.csv, in the order the front page counts them.
VERDICTS = ("reproduced", "differs", "not comparable", "not measured")
#: The API reference's pages: a part of ARCHITECTURE.md and its modules.
API_PARTS = {
    "method": ["cmaplib.method.identify", "cmaplib.method.model", "cmaplib.method.operations", "cmaplib.method.scoring",
               "cmaplib.method.alpha", "cmaplib.method.refine", "cmaplib.method.periodic",
               "cmaplib.method.primitives.line", "cmaplib.method.primitives.arc", "cmaplib.method.primitives.cubic",
               "cmaplib.method.primitives.polygon"],
    "planning": ["cmaplib.planning", "cmaplib.planning.visibility", "cmaplib.planning.implied",
                 "cmaplib.planning.search", "cmaplib.planning.crossing"],
    "formats": ["cmaplib.formats.geojson", "cmaplib.formats.stream", "cmaplib.formats.compact",
                "cmaplib.formats.map_server"],
    "sim": ["cmaplib.sim", "cmaplib.sim.controllers", "cmaplib.sim.floorplan", "cmaplib.sim.halls"],
    "evaluation": ["cmaplib.evaluation.quality", "cmaplib.evaluation.quality3d", "cmaplib.evaluation.ground_truth",
                   "cmaplib.evaluation.planning_baselines"],
    "replication": ["cmaplib.replication.experiment", "cmaplib.replication.sweep", "cmaplib.replication.verdicts",
                    "cmaplib.replication.notebook_parameters", "cmaplib.replication.report"],
}
#: The notebooks, in the order the site lists them and `make reproduce` runs them when it has no durations: the
#: paper's figures in its order, why ours differ, the studies beyond it, the interactive one, the summary.
NOTEBOOKS = (
    "environments",
    "fig02_false_joining",
    "fig03_aaai_map",
    "fig04_museum_map",
    "fig05_06_primitive_sets",
    "fig07_operation_sets",
    "fig08_alpha",
    "fig09_beta",
    "fig10_wall_following",
    "fig11_12_three_dof",
    "memory",
    "gap_anatomy",
    "exploration",
    "real_buildings",
    "planning",
    "interactive",
    "summary",
)
#: The docs pages the site carries, in its sidebar's order.
DOC_PAGES = ("results", "exploring-controller", "real-buildings", "refinement", "planning-on-the-map", "cli",
             "map-format", "notebooks", "performance", "decisions", "layout")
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
"""
_CONF = '''project = "cmaplib"
author = "the cmaplib authors"
extensions = ["myst_nb", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
html_theme = "sphinx_book_theme"
html_title = "cmaplib: a replication"
html_static_path = ["_static"]
html_css_files = ["cmaplib.css"]
html_theme_options = {"show_toc_level": 2, "use_download_button": False,
                      "secondary_sidebar_items": {"**": [], "index": ["page-toc"]}}
nb_execution_mode = "off"
nb_output_stderr = "remove"
myst_enable_extensions = ["colon_fence"]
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


def verdict_counts(summary) -> dict:
    """For each alpha's column, how many rows have each verdict of :data:`VERDICTS`."""
    return {column: {v: int((summary[column] == v).sum()) for v in VERDICTS}
            for column in ("verdict_paper_alpha", "verdict_alpha_eps")}


def _badge(verdict: str) -> str:
    return f'<span class="verdict {verdict.replace(" ", "-")}">{html.escape(verdict)}</span>'


def _cell(value, markup: bool = True) -> str:
    """A table cell: numbers to the digits that mean something, nothing for a missing value; escaped for HTML
    (``markup``) or plain markdown."""
    if value is None or (isinstance(value, float) and value != value):
        return ""
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = None
    if number is not None and number == number and not isinstance(value, bool):
        value = f"{int(number)}" if number.is_integer() and abs(number) < 1e7 else f"{number:.4g}"
    return html.escape(str(value)).replace("|", "&#124;") if markup else str(value).replace("|", "\\|")


def _counts_sentence(counts: dict) -> str:
    return ", ".join(f"{n} {v}" for v, n in counts.items() if n)


def _title(notebook: dict, fallback: str) -> str:
    for cell in notebook.get("cells", []):
        if cell.get("cell_type") == "markdown":
            for line in "".join(cell.get("source", "")).splitlines():
                if line.startswith("#"):
                    return line.lstrip("# ").strip()
    return fallback


def _retitle(notebook: dict, title: str) -> None:
    """Replace the first heading of the notebook's first markdown cell that has one by ``# title``."""
    for cell in notebook.get("cells", []):
        if cell.get("cell_type") == "markdown":
            lines = "".join(cell.get("source", "")).splitlines()
            for i, line in enumerate(lines):
                if line.startswith("#"):
                    lines[i] = f"# {title}"
                    cell["source"] = "\n".join(lines)
                    return


def front_page(summary, notebooks: dict, figures: dict, commit: str, tables=None) -> str:
    """The site's front page (MyST markdown): the replication article's abstract, results and figures.

    ``summary`` is summary.csv as a DataFrame; ``notebooks`` the executed
    notebooks' titles by name; ``figures`` each notebook's figure files (in
    ``_static/figures``) by name; ``tables`` the directory of the studies'
    tables beyond the paper (:func:`cmaplib.replication.discussion.beyond_the_paper`).
    Every number comes from ``summary`` or those tables.
    """
    counts = verdict_counts(summary)
    paper, eps = counts["verdict_paper_alpha"], counts["verdict_alpha_eps"]
    sections = list(dict.fromkeys(summary["where"]))
    lines = [
        "# cmaplib: a replication of *Geometric Constraint Identification and Mapping for Mobile Robots*", "",
        "## Abstract", "",
        f"We re-implemented the paper's method (Sections 3-5) and re-ran every experiment it reports, on our "
        f"reconstructions of its worlds, from parameterised notebooks executed headless. The paper states "
        f"{len(summary)} numbers across {len(sections)} sections, figures and equations; beside each we give ours "
        f"at the paper's alpha = 0.002 and at alpha = eps = 0.01, the top of its own Eq. (8) range. At the "
        f"paper's alpha: {_counts_sentence(paper)}. At alpha = eps: {_counts_sentence(eps)}. Each difference names "
        f"its measured cause (the objective, the optimiser, the density of points, our reconstruction of a "
        f"world), and the studies beyond the paper (exploration, refinement, real buildings, planning on the map) "
        f"follow the paper's own *future work*.", "",
        f"Generated by `make reproduce` from commit `{commit}`.", "",
        "## Results, claim by claim", "",
        "Each row: what the paper says, its number, ours at both alphas with the verdicts, and the cause where "
        "ours differs (the full row, with its *why*, in `results/tables/summary.csv` and on the notebook's page).",
        "",
    ]
    for where in sections:
        rows = summary[summary["where"] == where]
        lines += [f"### {where}", ""]
        shown = next((str(n) for n in rows["notebook"] if figures.get(str(n))), None)
        if shown is not None:  # (the section's figure, a thumbnail linking its notebook's page)
            lines += [f'<a class="thumb" href="{shown}.html"><img src="_static/figures/{figures[shown][0]}" '
                      f'alt="{html.escape(notebooks.get(shown, shown))}"/></a>', ""]
        lines += ["| the paper says | paper | ours (alpha 0.002) | ours (alpha = eps) | cause |",
                  "|---|---|---|---|---|"]
        for _, r in rows.iterrows():
            notebook = str(r["notebook"])
            said = _cell(r["paper says"])
            if notebook in notebooks:
                said = f"[{said}]({notebook}.ipynb)"
            lines.append(f"| {said} | {_cell(r['paper'])} | {_cell(r[OURS_PAPER])} "
                         f"{_badge(r['verdict_paper_alpha'])} | {_cell(r['ours (alpha = eps)'])} "
                         f"{_badge(r['verdict_alpha_eps'])} | {_cell(r['cause'])} |")
        lines.append("")
    lines += ["## Figures", "", '<div class="gallery">']
    for name, files in figures.items():
        for file in files[:1]:
            lines.append(f'<a href="{name}.html"><img src="_static/figures/{file}" alt="{html.escape(name)}"/>'
                         f"<br/>{html.escape(notebooks.get(name, name))}</a>")
    lines += ["</div>", "", "## Discussion", ""]
    causes = summary.loc[summary["verdict_paper_alpha"] == "differs", "cause"].dropna().str.split("; ").explode()
    named = causes[causes != ""].value_counts()
    lines += [
        "Where our numbers differ from the paper's at its alpha, the measured causes are, by the rows naming "
        "them: " + ", ".join(f"{c} ({n})" for c, n in named.items()) + ". The gap anatomy (its page) separates "
        "them on the same streams: the ground-truth model of the points says what Eq. (3)-(4) itself prefers, the "
        "greedy's f_err beside it what the optimiser leaves, and the coverage ceiling what the density of points "
        "allows. At 4000 points (the paper ran 4000 on aaai1994 and 3500 on nmah):", "",
        *(gap_anatomy_findings(tables) if tables is not None else []), "",
        "Beyond the paper, each study has its page (and [the map file](map-format.md) its own); the docs give the "
        "decisions taken where the paper is silent ([decisions](decisions.md)):", "",
        *(beyond_the_paper(tables) if tables is not None else []), "",
        "```{toctree}", ":hidden:", ":caption: Notebooks", "", *notebooks, "```", "",
        "```{toctree}", ":hidden:", ":caption: Documentation", "", *DOC_PAGES, "api", "```", ""]
    return "\n".join(lines)


#: The lines around README.md's headline table (:func:`readme_table` writes what is between them).
README_MARKERS = ("<!-- headline table: python -m cmaplib.replication.report --readme -->", "<!-- end of the table -->")


def readme_table(summary) -> str:
    """README's headline table from summary.csv: the verdicts' counts, and the first claim of each section."""
    counts = verdict_counts(summary)
    lines = ["| | at the paper's alpha (0.002) | at alpha = eps (0.01) |", "|---|---|---|"]
    lines += [f"| {v} | {counts['verdict_paper_alpha'][v]} | {counts['verdict_alpha_eps'][v]} |" for v in VERDICTS]
    lines += ["", "| where | the paper says | paper | ours at alpha 0.002 | ours at alpha = eps |",
              "|---|---|---|---|---|"]
    for where in dict.fromkeys(summary["where"]):
        r = summary[summary["where"] == where].iloc[0]
        cells = [_cell(r[c], markup=False) for c in ("paper says", "paper", OURS_PAPER, "ours (alpha = eps)")]
        lines.append(f"| {where} | {cells[0]} | {cells[1]} | {cells[2]} ({r['verdict_paper_alpha']}) | {cells[3]} "
                     f"({r['verdict_alpha_eps']}) |")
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
    """The markdown opening a notebook's page: the paper's claims it measures, our numbers and verdicts."""
    rows = summary[summary["notebook"] == name] if summary is not None else []
    if not len(rows):
        return ""
    lines = ["**The paper's claims measured here, and ours** (from `summary.csv`):", ""]
    for _, r in rows.iterrows():
        lines.append(f"- *{_cell(r['where'])}*: {_cell(r['paper says'])}. Ours: {_cell(r[OURS_PAPER])} "
                     f"{_badge(r['verdict_paper_alpha'])} at the paper's alpha, {_cell(r['ours (alpha = eps)'])} "
                     f"{_badge(r['verdict_alpha_eps'])} at alpha = eps.")
    return "\n".join(lines) + "\n"


def _notebook_copy(path: Path, preface: str) -> dict:
    """The executed notebook with its code collapsed (``hide-input``) and ``preface`` after its title cell."""
    book = json.loads(path.read_text())
    for cell in book["cells"]:
        if cell["cell_type"] == "code":
            tags = cell.setdefault("metadata", {}).setdefault("tags", [])
            if "hide-input" not in tags:
                tags.append("hide-input")
            cell["outputs"] = [o for o in cell.get("outputs", []) if not _shows_nothing(o)]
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
    """A docs page with its links to the project's files outside docs/ as paths (the site does not carry them)."""
    return re.sub(r"\[([^\]]+)\]\(\.\./([^)]+)\)", lambda m: f"{m.group(1)} (`{m.group(2)}`)", text)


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
    import pandas as pd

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
    titles = {name: _title(book, name) for name, book in books.items()}
    repeated = [t for t in titles.values() if list(titles.values()).count(t) > 1]  # (map_study, run as two)
    figures = {}
    for name, book in books.items():
        if titles[name] in repeated:  # (its page's heading, and so its place in the sidebar, names the run)
            titles[name] = f"{titles[name]} ({name})"
            _retitle(book, titles[name])
        (source / f"{name}.ipynb").write_text(json.dumps(book))
        found = sorted(p.name for p in (out_dir / "figures").glob(f"{name}*.png"))[:1]  # (its thumbnail)
        for file in found:
            shutil.copy2(out_dir / "figures" / file, source / "_static" / "figures" / file)
        if found:
            figures[name] = found
    for page in DOC_PAGES:
        (source / f"{page}.md").write_text(_site_links((ROOT / "docs" / f"{page}.md").read_text()))
    (source / "api.md").write_text(_api_page())
    (source / "_static" / "cmaplib.css").write_text(_CSS)
    (source / "conf.py").write_text(_CONF)
    front = (front_page(summary, titles, figures, _results_commit(out_dir), out_dir / "tables")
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
