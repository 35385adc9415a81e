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


def _claims():
    from cmaplib.replication.verdicts import CLAIM_COLUMNS

    rows = [{"claim": "aaai_primitives", "where": "Fig. 3", "the paper says": "197 primitives", "paper": 197,
             "rule": "count", "ours at the paper's alpha": "2179 ± 22", "verdict at the paper's alpha": "differs",
             "ours at alpha = eps": "151 ± 1", "verdict at alpha = eps": "reproduced", "cause": "objective",
             "why": "objective +1900 primitives", "page": "fig03"},
            {"claim": "fig6", "where": "Fig. 6", "the paper says": "arcs fewer", "paper": "arcs fewer",
             "rule": "dramatic difference", "ours at the paper's alpha": "lines 777, +arcs 473",
             "verdict at the paper's alpha": "reproduced", "ours at alpha = eps": "lines 303, +arcs 65",
             "verdict at alpha = eps": "reproduced", "cause": "", "why": "", "page": "other"},
            {"claim": "fig9", "where": "Fig. 9", "the paper says": "good beta", "paper": "(0.05, 0.15)",
             "rule": "range", "ours at the paper's alpha": "beta = 0.01", "verdict at the paper's alpha": "differs",
             "ours at alpha = eps": "beta = 0.01", "verdict at alpha = eps": "differs", "cause": "objective",
             "why": "", "page": "fig09"}]
    return pd.DataFrame([{c: r.get(c, "") for c in CLAIM_COLUMNS} for r in rows])


def test_the_front_page_opens_with_an_abstract_of_the_claims_and_names_the_commit():
    summary = _claims()
    assert verdict_counts(summary)["verdict at alpha = eps"] == {"reproduced": 2, "differs": 1,
                                                                 "not comparable": 0, "not measured": 0}
    page = front_page(summary, {"fig03": "Fig. 3"}, {"fig03": ["fig03.png"]}, "abc1234")
    first_screen = page.split("## The claims")[0]
    assert "Of its 3 claims" in first_screen and "1 reproduce at the paper's alpha = 0.002 and 2 at alpha = eps" \
        in first_screen
    assert "At the paper's alpha: Fig. 6 (arcs fewer)." in first_screen
    assert "At alpha = eps only: Fig. 3 (197 primitives)." in first_screen
    assert "1 claim differs at the paper's alpha and does not reproduce at alpha = eps; the largest measured cause " \
        "of each: [objective](glossary.md#objective) (1)." in first_screen
    assert "commit `abc1234`" in page and "[stepping](glossary.md#stepping)" in first_screen
    assert "| 197 |" in page and "[count](verdict-rules.md)" in page
    assert "[197 primitives](fig03.ipynb)" in page and "[arcs fewer]" not in page  # (links the measuring page)
    assert '<a href="fig03.html"><img src="_static/figures/fig03.png"' in page
    assert "mean ± the standard deviation over the seeds" in page  # (± defined where it first appears)


def test_the_abstract_names_the_claims_measured_at_alpha_eps_only_that_differ():
    from cmaplib.replication.article import abstract
    from cmaplib.replication.verdicts import CLAIM_COLUMNS

    real = {"claim": "compact_real", "where": "Section 1", "the paper says": "much more compact (on real logs)",
            "rule": "considerably less memory", "ours at the paper's alpha": "not measured",
            "verdict at the paper's alpha": "not measured", "ours at alpha = eps": "orebro 31.9 kB",
            "verdict at alpha = eps": "differs", "cause": "objective; registration", "page": "real_logs"}
    summary = pd.concat([_claims(), pd.DataFrame([{c: real.get(c, "") for c in CLAIM_COLUMNS}])], ignore_index=True)
    text = abstract(summary, None, [])
    assert "1 claim, measured at alpha = eps only, differs: Section 1 (much more compact (on real logs)), cause " \
        "[objective](glossary.md#objective)." in text
    assert "1 claim, measured at alpha = eps only" not in abstract(_claims(), None, [])


def test_what_does_not_reproduce_lists_each_differing_claim_with_its_cause_and_what_would_settle_it():
    from cmaplib.replication.article import not_reproduced_page

    page = not_reproduced_page(_claims())
    assert page.count("\n## ") == 2 and "## Fig. 6" not in page
    assert "## Fig. 3: 197 primitives" in page and "reproduces at alpha = eps" in page
    assert "- **Measured cause:** objective (objective +1900 primitives)." in page
    assert "**What would settle it:** the paper's own contact points" in page


def test_the_rules_page_is_the_rules_table_with_the_claims_using_each():
    from cmaplib.replication.article import rules_page
    from cmaplib.replication.rules import RULES, rules_table

    page = rules_page(rules_table(), _claims())
    assert all(f"| {r.name} |" in page for r in RULES)
    assert "| count | a count (primitives, polygons) against the paper's, relatively | 0.25 of the paper's count |" \
        in page
    assert page.split("| count |")[1].split("\n")[0].endswith("| Fig. 3 |")


def test_every_claim_names_a_rule_of_the_table_and_every_committed_claim_is_consistent():
    from cmaplib.replication.rules import RULES
    from cmaplib.replication.studies import claim_problems

    summary = pd.read_csv(SUMMARY).fillna("")
    assert set(summary["rule"]) <= {r.name for r in RULES}
    assert claim_problems(summary) == []
    assert summary["claim"].is_unique and len(summary) >= 18


def test_the_committed_summary_carries_no_timing():
    from cmaplib.replication.compare import timing_columns

    summary = pd.read_csv(SUMMARY).fillna("")
    assert timing_columns(summary.columns) == []
    measured_in_time = r"\d ms\b|query time \d|\d(?:\.\d+)? ?x faster"
    timed = summary.apply(lambda c: c.astype(str).str.contains(measured_in_time, regex=True))
    assert not timed.any().any()  # (no number measured in time: those vary from run to run)


def test_compare_finds_a_changed_number_and_ignores_timing(tmp_path):
    from cmaplib.replication.compare import compare_tables, main

    for run, (primitives, seconds) in {"a": (10, 1.5), "b": (10, 2.5)}.items():
        (tmp_path / run / "tables").mkdir(parents=True)
        pd.DataFrame({"primitives": [primitives, 3], "seconds_identify": [seconds, 1.0], "query_ms": [seconds, 1]}
                     ).to_csv(tmp_path / run / "tables" / "t.csv", index=False)
    assert compare_tables(tmp_path / "a", tmp_path / "b") == []
    pd.DataFrame({"primitives": [11, 3], "seconds_identify": [1.0, 1.0], "query_ms": [1, 1]}).to_csv(
        tmp_path / "b" / "tables" / "t.csv", index=False)
    assert compare_tables(tmp_path / "a", tmp_path / "b") == [
        "t.csv: column 'primitives' differs in 1 rows, the first row 0: 10 against 11"]
    assert main([str(tmp_path / "a"), str(tmp_path / "b")]) == 1


def test_each_notebook_belongs_to_one_study_and_each_study_module_declares_one():
    import importlib
    import pkgutil

    from cmaplib.replication import studies
    from cmaplib.replication.reproduce import NOTEBOOK_DIR, NOTEBOOKS

    modules = {m.name for m in pkgutil.iter_modules(studies.__path__)}
    assert modules == {s.name for s in studies.STUDIES}  # (every module of the package is a study, by its name)
    for name in modules:
        assert isinstance(importlib.import_module(f"cmaplib.replication.studies.{name}").STUDY, studies.Study)
    owned = [n for s in studies.STUDIES for n in s.notebooks]
    assert len(owned) == len(set(owned)) and tuple(owned) == NOTEBOOKS
    sources = {studies.notebook_sources().get(n, (n,))[0] for n in NOTEBOOKS}
    assert sources == {p.stem for p in NOTEBOOK_DIR.glob("*.ipynb")}
    orders = [s.order for s in studies.STUDIES]
    assert orders == sorted(orders)
    titles = [studies.notebook_titles().get(n) for n in ("fig03_aaai_map", "fig04_museum_map")]
    assert titles[0].startswith("Fig. 3:") and titles[1].startswith("Fig. 4:")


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
