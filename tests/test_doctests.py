"""The examples in the docstrings run as written (doctest), and every module that has one is run."""

import doctest
import importlib
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "cmaplib"
#: The modules whose docstrings hold examples (``>>>``), found in the sources.
WITH_EXAMPLES = sorted(
    ".".join(("cmaplib", *path.relative_to(PACKAGE).with_suffix("").parts)).removesuffix(".__init__")
    for path in PACKAGE.rglob("*.py") if ">>> " in path.read_text())


def test_the_public_names_have_examples():
    assert {"cmaplib.method.identify", "cmaplib.formats.occupancy", "cmaplib.formats.geojson", "cmaplib.planning",
            "cmaplib.replication.experiment"} <= set(WITH_EXAMPLES)  # (the identifier, a map file, planning, a run)


@pytest.mark.parametrize("name", WITH_EXAMPLES)
def test_the_examples_run_as_written(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0, result
