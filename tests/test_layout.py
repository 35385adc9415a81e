"""docs/layout.md's table of the tree against the package itself: every subpackage a row, every module named."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "cmaplib"


def _rows() -> dict[str, str]:
    """The table's rows by their path cell."""
    rows = {}
    for line in (ROOT / "docs" / "layout.md").read_text().splitlines():
        match = re.match(r"\| (.+?) \| (.+) \|$", line)
        if match and match.group(1) not in ("path", "---"):
            rows[match.group(1)] = match.group(2)
    return rows


def _named(text: str) -> set[str]:
    return {name.rstrip("/") for name in re.findall(r"`([^`]+)`", text)}


def test_every_subpackage_has_a_row_that_names_each_of_its_modules():
    rows = _rows()
    for package in sorted(p for p in PACKAGE.iterdir() if (p / "__init__.py").exists()):
        row = rows.get(f"`cmaplib/{package.name}/`")
        assert row is not None, f"docs/layout.md has no row for cmaplib/{package.name}/"
        modules = {p.stem for p in package.glob("*.py") if p.stem != "__init__"}
        modules |= {p.name for p in package.iterdir() if (p / "__init__.py").exists()}
        named = _named(row)
        assert modules <= named, f"cmaplib/{package.name}/: {sorted(modules - named)} not in docs/layout.md"
        assert not {n for n in named if re.fullmatch(r"[a-z_0-9]+", n)} - modules, \
            f"cmaplib/{package.name}/: docs/layout.md names what is not there"


def test_every_top_level_module_is_in_a_row():
    named = set().union(*(_named(path) | _named(text) for path, text in _rows().items()))
    named = {Path(n).stem for n in named}
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    assert modules <= named, f"not in docs/layout.md: {sorted(modules - named)}"


def test_every_test_file_has_a_row_in_the_tests_readme_with_its_oracle():
    text = (ROOT / "tests" / "README.md").read_text()
    listed = dict(re.findall(r"^\| `(test_\w+\.py)` \| .+ \| (.+) \|$", text, flags=re.M))
    files = {p.name for p in (ROOT / "tests").glob("test_*.py")}
    assert set(listed) == files, sorted(set(listed) ^ files)
    assert all(oracle.strip() for oracle in listed.values())


def test_the_api_page_lists_modules_that_exist_in_the_parts_architecture_gives_them():
    import importlib

    from cmaplib.replication.report import API_PARTS

    text = (ROOT / "ARCHITECTURE.md").read_text()
    for part, modules in API_PARTS.items():
        assert f"| **{part}** |" in text, part
        for name in modules:
            importlib.import_module(name)  # (a module renamed or removed fails here)
            assert name.split(".")[1] == part or part == "foundation", (part, name)
