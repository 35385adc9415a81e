"""The rendered report: every executed notebook as HTML, and an index linking them."""

from __future__ import annotations

import html
import json
import subprocess
from pathlib import Path

from ..atomic import atomic_write_text

__all__ = ["build_report", "render_notebook", "source_commit"]


def source_commit(root=None) -> str:
    """The commit the results come from (``+ local changes`` when the tree is dirty)."""
    root = Path(root or Path(__file__).resolve().parents[2])
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True,
                                check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "cmaplib", "notebooks", "environments"],
                               cwd=root, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"
    return commit + (" + local changes" if dirty else "")


def _title(notebook: dict, fallback: str) -> str:
    for cell in notebook.get("cells", []):
        if cell.get("cell_type") == "markdown":
            for line in "".join(cell.get("source", "")).splitlines():
                if line.startswith("#"):
                    return line.lstrip("# ").strip()
    return fallback


def render_notebook(out_dir, name: str) -> Path | None:
    """Render ``out_dir/notebooks/<name>.ipynb`` to ``out_dir/report/<name>.html``; None when it has not run.

    ``make reproduce`` renders each notebook as soon as it has run, while
    the next one runs beside it; :func:`build_report` renders what is left.
    """
    import nbformat
    from nbconvert import HTMLExporter

    out_dir = Path(out_dir)
    path = out_dir / "notebooks" / f"{name}.ipynb"
    if not path.exists():
        return None
    target = out_dir / "report" / f"{name}.html"
    target.parent.mkdir(parents=True, exist_ok=True)
    body, _ = HTMLExporter(template_name="lab", embed_images=True).from_notebook_node(
        nbformat.read(path, as_version=4))
    atomic_write_text(target, body)
    return target


def build_report(out_dir, names) -> Path:
    """Render ``out_dir/notebooks/<name>.ipynb`` to ``out_dir/report/`` with an ``index.html``.

    A notebook whose page is newer than it (:func:`render_notebook` ran
    after it) is not rendered again.
    """
    out_dir = Path(out_dir)
    report = out_dir / "report"
    report.mkdir(parents=True, exist_ok=True)
    entries = []
    for name in names:
        path = out_dir / "notebooks" / f"{name}.ipynb"
        if not path.exists():
            continue
        page = report / f"{name}.html"
        if not page.exists() or page.stat().st_mtime < path.stat().st_mtime:
            render_notebook(out_dir, name)
        raw = json.loads(path.read_text())
        run = raw.get("metadata", {}).get("papermill", {})
        when = f"executed {run['end_time'][:19].replace('T', ' ')} UTC in {run['duration']:.0f} s" if run.get(
            "end_time") and run.get("duration") is not None else ""
        entries.append((name, _title(raw, name), when))
    summary = out_dir / "tables" / "summary.csv"
    summary_html = ""
    if summary.exists():
        import pandas as pd

        summary_html = pd.read_csv(summary).to_html(index=False, na_rep="", classes="summary", border=0)
    links = "\n".join(f'<li><a href="{html.escape(n)}.html">{html.escape(t)}</a> '
                      f'<code>{html.escape(n)}.ipynb</code> {html.escape(w)}</li>' for n, t, w in entries)
    index = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>cmaplib reproduction report</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto;line-height:1.4}}
table.summary{{border-collapse:collapse;font-size:90%}}
table.summary td,table.summary th{{border:1px solid #ccc;padding:.2em .5em;vertical-align:top}}</style>
</head><body>
<h1>cmaplib: reproduction of "Geometric Constraint Identification and Mapping for Mobile Robots"</h1>
<p>Generated from commit <code>{html.escape(source_commit())}</code> by <code>make reproduce</code>.
Every notebook below was executed headless with papermill; figures are embedded, so these pages
read offline.</p>
<h2>Notebooks</h2>
<ul>
{links}
</ul>
<h2>Paper vs reproduction</h2>
{summary_html or "<p>(the summary notebook has not run)</p>"}
</body></html>
"""
    atomic_write_text(report / "index.html", index)
    return report / "index.html"
