"""The notebooks' words: a title in words saying what of the paper each regenerates, a caption under each figure,
no variable names in the prose, no measured number typed in a caption."""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
#: Notebooks whose words another study owns (the summary's are the claims table's), left to its own tests.
OWNED_ELSEWHERE = {"summary"}
#: Names the prose may use as they are: the paper's symbols, and a ROS package.
SYMBOLS = {"f_err", "err_j", "n_j", "map_server"}
#: What a caption may say in digits: references to the paper, dimensions and theta's period.
REFERENCE = re.compile(r"\b(Figs?\.|Eqs?\.|Sections?|Table)\s*\(?\d+(\.\d+)*\)?(\([a-z]\))?"
                       r"((,| and)\s*\(?\d+(\.\d+)*\)?(\([a-z]\))?)*|\b[23]-D\b|\b2 pi\b|theta / 2")
FIGURE_CALLS = ("save_figure(", "View3D().show(", "show_step(")


def _cells(path):
    return [(c["cell_type"], "".join(c["source"])) for c in json.loads(path.read_text())["cells"]]


def _markdown(path):
    return [text for kind, text in _cells(path) if kind == "markdown"]


def test_each_notebook_opens_with_its_own_title_in_words():
    titles = {}
    for path in NOTEBOOKS:
        first = _markdown(path)[0].splitlines()[0]
        assert first.startswith("# "), path.name
        titles.setdefault(first, []).append(path.stem)
        if path.stem not in OWNED_ELSEWHERE:  # (what of the paper it regenerates, by figure, section or equation)
            assert re.search(r"\b(Figs?\.|Sections?|Eqs?\.)", first), (path.name, first)
        assert "`" not in first and not re.search(r"\b\w+_\w+\b", first), (path.name, first)
    assert all(len(names) == 1 for names in titles.values()), titles


@pytest.mark.parametrize("path", [p for p in NOTEBOOKS if p.stem not in OWNED_ELSEWHERE], ids=lambda p: p.stem)
def test_the_prose_names_no_variable(path):
    for text in _markdown(path):
        names = {n for n in re.findall(r"\b\w+_\w+\b", text) if n not in SYMBOLS}
        spans = {s for s in re.findall(r"`([^`]+)`", text) if not s.startswith("make ")}
        assert not names and not spans, (path.name, sorted(names | spans), text[:80])
        for heading in re.findall(r"^#+ .*$", text, flags=re.M):  # (numbers in a list say what they number: "4.2.8, 6")
            assert not re.search(r"\d+(\.\d+)*, \d", heading) or re.search(r"Figs\.|Sections", heading), heading


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_figure_has_a_caption_in_words_under_it(path):
    cells = _cells(path)
    for i, (kind, text) in enumerate(cells):
        if kind == "code" and any(call in text for call in FIGURE_CALLS):
            assert i + 1 < len(cells), (path.name, "a figure's cell ends the notebook")
            following_kind, caption = cells[i + 1]
            assert following_kind == "markdown" and caption.startswith("**Figure.** "), (path.name, text[:60])
            # (numbers change from run to run: a caption says them in words, or the figure prints them)
            assert not re.search(r"\d", REFERENCE.sub("", caption)), (path.name, caption)
