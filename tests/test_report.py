"""The report's pieces that need no executed notebooks: README's headline table, the front page's numbers."""

from pathlib import Path

import pandas as pd

from cmaplib.replication.report import README_MARKERS, front_page, readme_table, verdict_counts

ROOT = Path(__file__).resolve().parents[1]
SUMMARY = ROOT / "results" / "tables" / "summary.csv"


def test_the_readmes_headline_table_is_the_one_generated_from_the_committed_summary():
    summary = pd.read_csv(SUMMARY).fillna("")
    text = (ROOT / "README.md").read_text()
    start, end = README_MARKERS
    assert text.split(start, 1)[1].split(end, 1)[0].strip() == readme_table(summary).strip(), \
        "README.md's table is stale: python -m cmaplib.replication.report --readme"
    assert len(text.splitlines()) < 150


def test_the_front_page_counts_each_verdict_and_names_the_commit():
    summary = pd.DataFrame({"where": ["Fig. 3", "Fig. 3", "Fig. 4"], "paper says": ["a", "b", "c"],
                            "paper": [1.0, 323000000000.0, ""], "ours (paper's alpha)": [2, 3, 4],
                            "ours (alpha = eps)": [1, 1, "x"], "notebook": ["fig03", "fig03", "other"],
                            "verdict_paper_alpha": ["differs", "reproduced", "not comparable"],
                            "verdict_alpha_eps": ["reproduced", "reproduced", "not measured"],
                            "cause": ["objective", "", ""], "why": ["", "", ""]})
    assert verdict_counts(summary)["verdict_alpha_eps"] == {"reproduced": 2, "differs": 0, "not comparable": 0,
                                                             "not measured": 1}
    page = front_page(summary, {"fig03": "Fig. 3"}, {"fig03": ["fig03.png"]}, "abc1234")
    assert "At the paper's alpha: 1 reproduced, 1 differs, 1 not comparable." in page
    assert "At alpha = eps: 2 reproduced, 1 not measured." in page
    assert "states 3 numbers across 2 sections" in page and "commit `abc1234`" in page
    assert "| 3.23e+11 |" in page and "| 1 |" in page  # (numbers to the digits that mean something)
    assert "[a](fig03.ipynb)" in page and "[c]" not in page  # (a claim links to the notebook that measured it)
    assert '<a href="fig03.html"><img src="_static/figures/fig03.png"' in page
    # the section of fig03's rows opens with its figure, linking the page; the other section has none
    assert page.count('<a class="thumb" href="fig03.html"><img src="_static/figures/fig03.png" alt="Fig. 3"/></a>') == 1


def test_no_docs_page_shares_a_notebooks_name():
    # (the site's source holds both: NAME.md and NAME.ipynb would be one page, the other lost)
    from cmaplib.replication.report import DOC_PAGES, NOTEBOOKS

    assert not set(DOC_PAGES) & set(NOTEBOOKS) and "api" not in NOTEBOOKS and "index" not in NOTEBOOKS


def test_the_docs_tables_are_the_ones_generated_from_the_committed_results():
    from cmaplib.replication.doc_tables import DOC_TABLES, doc_table, markers

    for name, (page, _, _) in DOC_TABLES.items():
        text = (ROOT / "docs" / page).read_text()
        start, end = markers(name)
        assert start in text, f"docs/{page} lost the markers of its table {name}"
        assert text.split(start, 1)[1].split(end, 1)[0].strip() == doc_table(name, SUMMARY.parent).strip(), \
            f"docs/{page}'s table {name} is stale: python -m cmaplib.replication.report --readme"


def test_a_doc_table_by_hand(tmp_path):
    from cmaplib.replication.doc_tables import doc_table, write_doc_tables

    pd.DataFrame({"workload": ["identify x"], "measured": [12303.4], "unit": ["points/s"], "goal": [2000.0],
                  "met": [True], "detail": ["0.3 s"]}).to_csv(tmp_path / "benchmarks.csv", index=False)
    assert doc_table("benchmarks", tmp_path).splitlines()[2] == "| identify x | 12 303 points/s | 2000 (met) | 0.3 s |"
    page = tmp_path / "performance.md"
    page.write_text("before\n<!-- table: benchmarks (python -m cmaplib.replication.report --readme) -->\nold\n"
                    "<!-- end of the table -->\nafter\n")
    assert write_doc_tables(tmp_path, tmp_path) == ["performance.md"] and write_doc_tables(tmp_path, tmp_path) == []
    assert page.read_text().startswith("before\n<!-- table: benchmarks") and page.read_text().endswith("after\n")
    assert "| identify x |" in page.read_text() and "old" not in page.read_text()
