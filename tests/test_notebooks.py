"""Every notebook runs headless in QUICK mode through papermill and writes sane tables."""

import ast
import json
import os
import re
from pathlib import Path

import nbformat
import pandas as pd
import pytest

from cmaplib.replication.reproduce import NOTEBOOK_DIR, NOTEBOOKS, QUICK_PARAMETERS, RUN_LAST, run_notebooks, schedule
from cmaplib.replication.reproduce import source as notebook_source

pytestmark = pytest.mark.slow


@pytest.fixture(scope="session")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("quick")
    lines = []
    # (a QUICK cell takes seconds: a client left waiting, as interactive's widgets cell did before batch runs left
    # the widgets out, then fails the run within 10 minutes instead of holding it for the default 2 hours)
    assert run_notebooks(out, quick=True, log=lines.append, timeout=600) == 0, "\n".join(lines)
    return out


def table(out, name):
    return pd.read_csv(out / "tables" / f"{name}.csv")


def test_sources_have_no_outputs_and_literal_parameters():
    assert sorted(p.stem for p in NOTEBOOK_DIR.glob("*.ipynb")) == sorted({notebook_source(n)[0] for n in NOTEBOOKS})
    for name in NOTEBOOKS:
        notebook, own = notebook_source(name)
        book = json.loads((NOTEBOOK_DIR / f"{notebook}.ipynb").read_text())
        code = [c for c in book["cells"] if c["cell_type"] == "code"]
        assert all(not c.get("outputs") and c.get("execution_count") is None for c in code), name
        assert book["cells"][0]["cell_type"] == "markdown", name
        tagged = [c for c in code if "parameters" in c.get("metadata", {}).get("tags", [])]
        assert len(tagged) == 1, name
        for statement in ast.parse("".join(tagged[0]["source"])).body:
            assert isinstance(statement, ast.Assign), name
            ast.literal_eval(statement.value)  # literals only: derived values go in the next cell
        names = {t.id for s in ast.parse("".join(tagged[0]["source"])).body for t in s.targets}
        assert "out_dir" in names and set(QUICK_PARAMETERS[name]) | set(own) <= names, name


def test_one_map_study_runs_as_both_of_the_papers_maps():
    # Figs. 3 and 4 are one parameterised notebook; its defaults are Fig. 3's (its name the world's by default)
    assert notebook_source("fig03_aaai_map")[0] == notebook_source("fig04_museum_map")[0] == "map_study"
    assert notebook_source("fig04_museum_map")[1] == {"name": "fig04_museum_map", "environment": "nmah", "points": 3500}
    assert notebook_source("summary") == ("summary", {})
    book = json.loads((NOTEBOOK_DIR / "map_study.ipynb").read_text())
    tagged = next(c for c in book["cells"] if "parameters" in c.get("metadata", {}).get("tags", []))
    defaults = {t.id: ast.literal_eval(s.value) for s in ast.parse("".join(tagged["source"])).body for t in s.targets}
    own = notebook_source("fig03_aaai_map")[1]
    assert {k: defaults[k] for k in own if k != "name"} == {k: v for k, v in own.items() if k != "name"}
    assert defaults["name"] is None  # (map_study_aaai1994: the tables named after what ran)


def test_every_notebook_executed_and_reported(quick):
    for name in NOTEBOOKS:
        book = nbformat.read(quick / "notebooks" / f"{name}.ipynb", as_version=4)
        errors = [o for c in book.cells if c.cell_type == "code" for o in c.get("outputs", [])
                  if o.get("output_type") == "error"]
        assert not errors, name
        # the notebook records no absolute path of this machine (parameters, papermill's metadata);
        # a relative path that climbs to the root ("../../tmp/...") spells the same characters
        text = (quick / "notebooks" / f"{name}.ipynb").read_text()
        for path in (quick, NOTEBOOK_DIR.parent):
            assert not re.search(r"(?<!\.\.)" + re.escape(str(path)), text), (name, str(path))
    index = (quick / "report" / "index.html").read_text()
    for name in NOTEBOOKS:
        assert f'href="{name}.html"' in index
        assert (quick / "report" / f"{name}.html").stat().st_size > 10_000
    assert "from commit <code" in index and (quick / "commit.txt").read_text().strip()[:7] in index


def test_the_report_is_a_site_whose_front_page_counts_are_the_summarys_and_whose_links_resolve(quick):
    import html as html_module
    from urllib.parse import unquote, urlparse

    from cmaplib.replication.report import verdict_counts

    site = quick / "report"
    summary = pd.read_csv(quick / "tables" / "summary.csv")
    index = html_module.unescape(re.sub(r"<[^>]+>", "", (site / "index.html").read_text()))
    counts = verdict_counts(summary)
    low, high = (counts[c]["reproduced"] for c in ("verdict at the paper's alpha", "verdict at alpha = eps"))
    assert f"Of its {len(summary)} claims" in index
    assert f"{low} reproduce at the paper's alpha = 0.002 and {high} at alpha = eps" in index
    for page in ("not-reproduced", "verdict-rules", "environment", "glossary"):
        assert (site / f"{page}.html").exists(), page
    from cmaplib.replication.report import DOC_PAGES

    for page in ["api", *DOC_PAGES, *NOTEBOOKS]:
        assert (site / f"{page}.html").exists(), page
    # the sidebar lists the notebooks in the reading order, and a page shows its figure before its table
    raw = (site / "index.html").read_text()
    assert sorted(NOTEBOOKS, key=lambda n: raw.index(f'href="{n}.html"')) == list(NOTEBOOKS)
    page = (site / "fig05_06_primitive_sets.html").read_text()
    assert page.index("<img") < page.index('class="reader-table"') < page.index("fig05_06_primitive_sets.csv")
    api = (site / "api.html").read_text()
    assert 'id="cmaplib.method.identify.ConstraintIdentifier"' in api  # (the docstrings, rendered)
    broken = []
    for page in site.glob("*.html"):
        text = re.sub(r"<script.*?</script>", "", page.read_text(), flags=re.S)  # (plotly's inline code)
        for target in re.findall(r'(?:href|src)="([^"#?]+)[^"]*"', text):
            parsed = urlparse(target)
            if parsed.scheme or target.startswith("//") or target.startswith("mailto:"):
                continue
            if not (page.parent / unquote(parsed.path)).exists():
                broken.append((page.name, target))
    assert not broken, broken[:10]


def test_the_site_is_the_same_site_when_built_again(quick):
    import filecmp
    import shutil

    from cmaplib.replication.report import build_report

    first = quick.parent / f"{quick.name}-site"
    shutil.copytree(quick / "report", first)
    said = []
    build_report(quick, log=said.append)
    assert not [line for line in said if "sphinx warned" in line], said  # (docstrings and pages build cleanly)
    compared = filecmp.dircmp(first, quick / "report")
    differing = []

    def walk(c):
        differing.extend(Path(c.left, f).name for f in c.diff_files + c.left_only + c.right_only)
        for sub in c.subdirs.values():
            walk(sub)

    walk(compared)
    assert differing in ([], [".buildinfo"]), differing[:10]
    assert not (quick / "jupyter_execute").exists()  # (the build's by-products stay out of results/)


def test_environment_table(quick):
    t = table(quick, "environments")
    assert list(t["environment"]) == ["fig1_office", "fig2_false_join", "aaai1994", "nmah"]
    assert (t["constraint_length_m"] > 0).all()
    assert (t["coverage_samples"] == (t["constraint_length_m"] / 0.5).round().astype(int)).all() or (
        (t["coverage_samples"] - t["constraint_length_m"] / 0.5).abs() <= t["constraint_rings"]).all()
    row = t[t["environment"] == "aaai1994"].iloc[0]
    assert row["grid_bytes_10cm"] == 320 * 230


def test_map_tables(quick):
    for name, paper in [("fig03_aaai_map", 197), ("fig04_museum_map", 125)]:
        everything = table(quick, name)
        assert list(everything["refine"]) == [0] * 4 + [500] * 4  # the paper's greedy, then refined
        refined, t = everything[everything["refine"] > 0], everything[everything["refine"] == 0]
        contact_models = QUICK_PARAMETERS[name]["contact_models"]
        assert list(t["contact_model"]) == contact_models * 2 and list(t["alpha"]) == [0.002] * 2 + [0.01] * 2
        assert list(refined["contact_model"]) == contact_models * 2
        # fewer points than 500: the refinement runs once, at the end, on the greedy's model, so never higher
        assert (refined["f_err_mean"].to_numpy() <= t["f_err_mean"].to_numpy()).all()
        assert t["coverage_percent_mean"].between(0, 100).all()
        assert t["precision_percent_mean"].between(0, 100).all()
        assert (t["paper_primitives"] == paper).all()
        runs = table(quick, f"{name}_runs")
        assert len(runs) == 2 * 2 * len(contact_models)
        assert (runs["points"] == QUICK_PARAMETERS[name]["points"]).all()
        # the ground truth beside every run: a model of the same points, within the ceiling
        assert (runs["truth_primitives"] <= runs["points"]).all()
        assert (runs["truth_coverage_percent"] <= runs["coverage_ceiling_percent"] + 1e-9).all()
        assert (runs["f_err"] > 0).all() and (runs["truth_f_err"] > 0).all()


def test_sweep_tables(quick):
    t = table(quick, "fig05_06_primitive_sets")
    assert len(t) == 2 * 2 * 2 * 2 * 3 * 2 and set(t["points"]) == {200, 400} and set(t["alpha"]) == {0.002, 0.01}
    assert set(t["refine"]) == {0, 500}  # the paper's greedy and the refined rows beside it
    assert list(dict.fromkeys(t["contact_model"])) == ["stepping", "exact"]  # (the main contact model first)
    keys = ["environment", "contact_model", "alpha", "primitive_set", "points"]
    paired = t[t["refine"] == 0].merge(t[t["refine"] == 500], on=keys, suffixes=("", "_refined"))
    assert len(paired) == 48  # (400 points < 500: refined once, at the end, on the greedy's model: never higher)
    assert (paired["f_err_mean_refined"] <= paired["f_err_mean"] + 1e-12).all()
    before = paired[paired["points"] == 200]
    assert (before["f_err_mean_refined"] == before["f_err_mean"]).all()  # (not refined yet at 200)
    t = table(quick, "fig07_operation_sets")
    assert list(t["refine"]) == ([0] * 10 + [500] * 10) * 2  # the paper's greedy, then refined
    assert list(t["contact_model"]) == ["stepping"] * 20 + ["exact"] * 20
    assert list(t["operation_set"]) == list("ABCDE") * 8 and list(t["alpha"]) == ([0.002] * 5 + [0.01] * 5) * 4
    assert (t["primitives_mean"] >= 1).all()
    t = table(quick, "fig08_alpha")
    assert len(t) == 2 * 4
    study = table(quick, "fig08_alpha_study")
    assert set(study["knee_alpha"]) <= {0.001, 0.002, 0.01, 0.05}
    assert study["alpha_rule_mean"].between(0.001, 0.01).all()
    beta = table(quick, "fig09_beta")
    assert list(beta["beta"]) == [0.02, 0.1, 0.5] * 4
    assert list(beta["contact_model"]) == ["stepping"] * 6 + ["exact"] * 6
    fig10 = table(quick, "fig10_wall_following")
    assert list(fig10["contact_model"]) == ["stepping"] * 12 + ["exact"] * 12
    assert list(fig10["points"]) == [100, 200, 300] * 8 and sorted(set(fig10["wall_spacing"])) == [0.03, 0.25]
    assert sorted(set(fig10["alpha"])) == [0.002, 0.01]


def test_three_dof_tables(quick):
    t = table(quick, "fig11_12_three_dof")
    configurations = list(dict.fromkeys(t["configuration"]))
    assert len(configurations) == 2 + 3 + 4  # paper alpha x seam; ours: each polygon kind, bounded periodic; 2-D
    assert sum(c.startswith("3-D") and "periodic" in c for c in configurations) == 2
    long = t["configuration"].str.contains("3-D .*alpha 0.01")  # (to `points`; the others to `short_points`)
    assert set(t.loc[long, "points"]) == {100, 200, 300, 600} and set(t.loc[~long, "points"]) == {100, 200, 300}
    assert t["coverage_percent_mean"].between(0, 100).all() and t["precision_percent_mean"].between(0, 100).all()
    goal = table(quick, "fig11_12_points_to_goal")
    assert len(goal) == 5 and sorted(goal["within"]) == [300] * 2 + [600] * 3
    reached = goal.iloc[:, 1].notna()  # (a run that reaches the goal says where; QUICK's 600 points do not)
    assert not reached.any() and (goal["final coverage_percent"] < 90).all()
    compare = table(quick, "fig11_12_paper_comparison")
    assert set(compare["paper: points for its model"]) == {350, 500}
    seam = table(quick, "fig12_seam")
    assert list(seam["periodic"]) == [False, True]
    assert seam.loc[0, "polygons_across_the_seam"] == 0  # without the option nothing can cross theta = 0
    summary = table(quick, "summary")
    assert summary.loc[summary["where"] == "Section 5.3", "claim"].tolist() == ["room3dof_points_2d",
                                                                               "room3dof_points_3d"]  # (a row a claim)


def test_exploration_tables(quick):
    curves = table(quick, "exploration_curves")
    assert set(curves["controller"]) == {"random", "wall", "explore"}
    assert curves["coverage_percent"].between(0, 100).all()
    explore = curves[curves["controller"] == "explore"]
    assert explore["points"].max() < 600  # the office is explored before the budget: the stream ends early
    ratios = table(quick, "exploration")
    assert list(ratios["world"]) == ["fig1_office"] and ratios.loc[0, "bound"] in ("=", ">=", "unreached")
    assert ratios.loc[0, "points_ratio_mean"] > 0 and ratios.loc[0, "travelled_ratio_mean"] > 0
    # the exploring controller's claim is judged on the paper's worlds: QUICK explores the office only
    assert "explore_faster" not in set(table(quick, "summary")["claim"])


def test_real_buildings_tables(quick):
    # a window of Willow where ../shared/maps is beside the project, a generated building elsewhere (CI)
    curves = table(quick, "real_buildings")
    settings = [tuple(row[:3]) for row in QUICK_PARAMETERS["real_buildings"]["studies"]]  # (controller, alpha, eps)
    assert list(dict.fromkeys(zip(curves["controller"], curves["alpha"], curves["eps"]))) == settings
    assert curves.groupby("setting")["points"].apply(lambda p: p.is_monotonic_increasing).all()
    assert curves["coverage_percent"].between(0, 100).all() and (curves["map_bytes_compact"] > 0).all()
    grids = table(quick, "real_buildings_grids").set_index("resolution_m")
    assert grids.loc[0.05, "cells"] > 3.9 * grids.loc[0.1, "cells"]  # (a quarter of the cell, about 4 x the cells)
    assert ((grids["png_bytes"] < grids["bits_bytes"]) & (grids["bits_bytes"] * 8 >= grids["bytes"])).all()
    specks = table(quick, "real_buildings_specks")
    assert specks["min_obstacle_area"].tolist() == [0.0, 0.05] and specks.loc[0, "specks_removed"] == 0
    assert specks.loc[1, "specks_removed"] > 0  # (Willow's window and the generated building both have specks)
    passages = table(quick, "real_buildings_passages")
    assert passages.loc[0, "passage_width_m"] == 0.0 and passages.loc[0, "reach_percent"] == pytest.approx(100.0)
    assert passages["reach_percent"].between(0, 100 + 1e-9).all()
    reach = table(quick, "real_buildings_reach")
    final = curves.groupby("setting", sort=False).tail(1)
    assert reach["setting"].tolist() == final["setting"].tolist()
    assert reach["points"].tolist() == final["points"].tolist()
    within = reach[["reached_1cm_percent", "reached_5cm_percent", "reached_10cm_percent", "reached_25cm_percent"]]
    assert within.apply(lambda row: row.is_monotonic_increasing, axis=1).all() and within.stack().between(0, 100).all()
    executed = nbformat.read(quick / "notebooks" / "real_buildings.ipynb", as_version=4)
    assert "The claim" in "".join(o.get("text", "") for c in executed.cells for o in c.get("outputs", []))


def test_memory_table(quick):
    t = table(quick, "memory")
    assert len(t) == 4 + 2
    assert (t["grid_bytes_3dof_10deg"] == 36 * t["grid_bytes_10cm"]).all()
    assert (t["map_bytes"] < t["grid_bytes_1cm"]).all()
    scaled = t.iloc[4:]
    assert scaled["area_m2"].tolist() == pytest.approx([0.25 * 32 * 23, 32 * 23])


def test_summary_table(quick):
    from cmaplib.replication.studies import claim_problems
    from cmaplib.replication.verdicts import CHECK_COLUMNS, CLAIM_COLUMNS

    t = table(quick, "summary").fillna("")
    assert list(t.columns) == CLAIM_COLUMNS
    assert claim_problems(t) == []  # (every verdict a verdict, every cause a cause, every "differs" explained)
    assert len(t) >= 15 and t["claim"].is_unique
    checks = table(quick, "checks").fillna("")
    assert list(checks.columns) == CHECK_COLUMNS
    assert checks.set_index("check").loc["n_combinations_20", "verdict"] == "reproduced"
    assert set(table(quick, "rules")["rule"]) >= set(t["rule"])


def test_gap_anatomy_tables(quick):
    t = table(quick, "gap_anatomy")
    parameters = QUICK_PARAMETERS["gap_anatomy"]
    assert sorted(set(t["points"])) == parameters["counts"] and set(t["alpha"]) == {0.002, 0.01}
    assert (t["coverage_ceiling_percent_mean"] >= t["truth_coverage_percent_mean"] - 1e-9).all()
    # the refined curve: the same streams (the same ground-truth model at every count), exact contacts
    assert set(t["refine"]) == {0, 500}
    keys = ["environment", "contact_model", "alpha", "points"]
    paired = t[t["refine"] == 0].merge(t[t["refine"] == 500], on=keys, suffixes=("", "_refined"))
    assert len(paired) == len(t[t["refine"] == 500]) > 0 and set(paired["contact_model"]) == {"exact"}
    assert (paired["truth_f_err_mean"] == paired["truth_f_err_mean_refined"]).all()
    # the ceiling rises with the points
    ceiling = table(quick, "gap_anatomy_ceiling").sort_values("points")
    assert ceiling["points"].tolist() == parameters["ceiling_counts"]
    assert ceiling["coverage_ceiling_percent"].is_monotonic_increasing
    density = table(quick, "gap_anatomy_density")
    assert list(density["environment"]) == ["aaai1994"] and density["paper_coverage_percent"].item() == 99.3


def _books(tmp_path, sources):
    books = tmp_path / "books"
    books.mkdir()
    for name, source in sources:
        book = nbformat.v4.new_notebook()
        book.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        parameters = nbformat.v4.new_code_cell("out_dir = '.'")
        parameters.metadata["tags"] = ["parameters"]
        book.cells = [nbformat.v4.new_markdown_cell(f"# {name}"), parameters, nbformat.v4.new_code_cell(source)]
        nbformat.write(book, books / f"{name}.ipynb")
    out = tmp_path / "out"
    out.mkdir()
    return books, out


def test_a_failing_notebook_stops_the_run_and_names_its_cell(tmp_path):
    books, out = _books(tmp_path, [("good", "import pathlib\npathlib.Path(out_dir, 'good.txt').write_text('kept')"),
                                   ("bad", "raise RuntimeError('boom')"), ("never", "pass")])
    lines = []
    code = run_notebooks(out, log=lines.append, notebook_dir=books, names=("good", "bad", "never"), jobs=1)
    assert code == 1
    assert any("notebooks/bad.ipynb failed in cell" in line and "RuntimeError: boom" in line for line in lines)
    assert (out / "good.txt").read_text() == "kept"
    assert not (out / "notebooks" / "never.ipynb").exists()


def test_a_cell_over_the_timeout_stops_the_run_with_one_line(tmp_path):
    books, out = _books(tmp_path, [("slow", "import time\ntime.sleep(30)"), ("never", "pass")])
    lines = []
    assert run_notebooks(out, log=lines.append, notebook_dir=books, names=("slow", "never"), timeout=2,
                         jobs=1) == 1
    assert any("notebooks/slow.ipynb: a cell ran longer than --timeout 2 s" in line for line in lines)
    assert not (out / "notebooks" / "never.ipynb").exists()


def test_notebooks_run_together_and_the_summary_last(tmp_path, monkeypatch):
    # each of a and b waits for the other's file: both finish only if they run at the same time
    wait = ("import pathlib, time\nout = pathlib.Path(out_dir)\n(out / '{me}.started').write_text('')\n"
            "deadline = time.time() + 60\n"
            "while not (out / '{other}.started').exists() and time.time() < deadline:\n    time.sleep(0.05)\n"
            "assert (out / '{other}.started').exists()\n(out / '{me}.done').write_text('')")
    summary = ("import pathlib\nout = pathlib.Path(out_dir)\n"
               "assert (out / 'a.done').exists() and (out / 'b.done').exists()")
    books, out = _books(tmp_path, [("a", wait.format(me="a", other="b")), ("b", wait.format(me="b", other="a")),
                                   ("summary", summary)])
    lines = []
    assert RUN_LAST == ("summary",)

    here = Path.cwd().resolve()

    def no_chdir(path):  # a chdir moves every thread: relative paths of the other notebook break
        if Path(path).resolve() != here:  # (papermill's file handler "changes" to where it is)
            raise AssertionError(f"os.chdir({path!r}) while notebooks run together")

    monkeypatch.setattr(os, "chdir", no_chdir)
    assert run_notebooks(out, log=lines.append, notebook_dir=books, names=("summary", "a", "b"), jobs=2) == 0, lines
    assert [line for line in lines if line.endswith("...")][-1] == "reproduce: summary.ipynb ..."


def test_schedule_starts_the_longest_first_and_the_never_run_before_them(tmp_path):
    (tmp_path / "notebooks").mkdir()
    for name, seconds in (("short", 5.0), ("long", 300.0), ("middle", 40.0), ("summary", 900.0)):
        (tmp_path / "notebooks" / f"{name}.ipynb").write_text(
            json.dumps({"metadata": {"papermill": {"duration": seconds}}}))
    (tmp_path / "notebooks" / "broken.ipynb").write_text("{not json")
    names = ("short", "broken", "long", "new", "middle", "summary")
    assert schedule(names, tmp_path) == ["broken", "new", "long", "middle", "short"]
    # a first QUICK run takes the durations of the committed results where it has none of its own
    committed = tmp_path / "committed"
    (committed / "notebooks").mkdir(parents=True)
    (committed / "notebooks" / "new.ipynb").write_text(json.dumps({"metadata": {"papermill": {"duration": 100.0}}}))
    assert schedule(names, tmp_path, committed) == ["broken", "long", "new", "middle", "short"]


def test_output_of_notebooks_running_together_is_prefixed_line_by_line():
    import io

    from cmaplib.replication.reproduce import _Prefixed

    sink = io.StringIO()
    stream = _Prefixed(sink, "fig02")
    assert stream.write("runs 1/3\nruns") == len("runs 1/3\nruns")
    assert sink.getvalue() == "[fig02] runs 1/3\n"  # a partial line waits for its end
    stream.write(" 2/3\n")
    assert sink.getvalue() == "[fig02] runs 1/3\n[fig02] runs 2/3\n"


def test_executed_notebooks_hold_no_progress_lines(quick):
    # a sweep in a notebook shows one line updated in place and emptied at the end (cmaplib.replication.sweep._progress)
    progress = re.compile(r"^\s*(runs|streams): \d+/\d+", re.MULTILINE)
    for name in NOTEBOOKS:
        book = nbformat.read(quick / "notebooks" / f"{name}.ipynb", as_version=4)
        for cell in book.cells:
            for output in cell.get("outputs", []):
                text = output.get("text", "") + str(output.get("data", {}).get("text/plain", ""))
                assert not progress.search(text), (name, text[:200])


def test_a_figure_older_than_a_whole_run_is_removed_and_a_new_one_kept(tmp_path):
    import os
    import time

    from cmaplib.replication.reproduce import remove_stale_figures

    figures = tmp_path / "figures"
    figures.mkdir()
    (figures / "old_name.png").write_bytes(b"x")
    os.utime(figures / "old_name.png", (time.time() - 100, time.time() - 100))
    since = time.time() - 10
    (figures / "fig03_aaai_map.png").write_bytes(b"y")
    assert remove_stale_figures(tmp_path, since) == ["old_name.png"]
    assert sorted(p.name for p in figures.iterdir()) == ["fig03_aaai_map.png"]


def test_range_sensor_table(quick):
    # the bumper's run, then the range sensor's at its points and at its distance, for each bumper and alpha
    t = table(quick, "range_sensor")
    parameters = QUICK_PARAMETERS["range_sensor"]
    assert len(t) == 3 * 2 * len(parameters["alphas"]) and set(t["environment"]) == set(parameters["environments"])
    bumper, same_points = t[t["sensor"] == "bumper"], t[t["budget"] == "same points"]
    assert (bumper["points"] == 400).all() and (same_points["points"] == 400).all()
    same_distance = t[t["budget"] == "same distance"]
    # (the scans stop where the bumper's path ends: the laser's path is no longer than the bumper's)
    assert (same_distance["travelled"].to_numpy() <= bumper["travelled"].to_numpy() + 1e-9).all()
    assert t["coverage_percent"].between(0, 100).all()
    summary = table(quick, "summary").set_index("claim")
    assert summary.loc["range_sensor", "rule"] == "without changing the results"
