"""The environment record of a run (replication/provenance.py) and the lock file that make reproduce installs."""

import json
import platform
import re
from pathlib import Path

import numpy as np
import pytest

from cmaplib.replication.provenance import (
    ENVIRONMENT_FILE,
    environment_page,
    environment_record,
    read_environment,
    write_environment,
)

ROOT = Path(__file__).resolve().parents[1]


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _versions(record) -> dict[str, str]:
    return {_canonical(p["name"]): p["version"] for p in record["packages"]}


def test_the_record_has_the_running_python_and_numpy_exact_version():
    record = environment_record()
    assert record["python"] == platform.python_version()
    assert record["implementation"] == platform.python_implementation()
    assert _versions(record)["numpy"] == np.__version__
    assert record["cpu_count"] >= record["cpus_usable"] >= 1


def test_the_record_lists_each_package_once_sorted_and_names_no_host():
    record = environment_record()
    names = [_canonical(p["name"]) for p in record["packages"]]
    assert names == sorted(set(names))
    assert set(record) == {"python", "implementation", "system", "release", "machine", "cpu_count", "cpus_usable",
                           "packages"}  # (no host name, no time)
    assert record == environment_record()  # (no timestamp: the same record twice)


def test_the_page_lists_every_package_of_the_record():
    record = environment_record()
    page = environment_page(record)
    assert page.startswith("# The environment that made these results\n")
    rows = dict(re.findall(r"^\| (\S+) \| (\S+) \|$", page, flags=re.MULTILINE))
    rows.pop("package")  # (the header)
    assert rows == {p["name"]: p["version"] for p in record["packages"]}
    assert f"**Python**: {record['python']} ({record['implementation']})" in page
    assert f"**Cores**: {record['cpu_count']} " in page


def test_write_environment_writes_json_equal_to_the_record(tmp_path):
    path = write_environment(tmp_path / "run")
    assert path == tmp_path / "run" / ENVIRONMENT_FILE
    assert json.loads(path.read_text()) == environment_record() == read_environment(tmp_path / "run")
    assert [p.name for p in path.parent.iterdir()] == [ENVIRONMENT_FILE]  # (no temporary file left)


def _requirement_lines(path: Path) -> list[str]:
    lines = [line.split("#")[0].strip() for line in path.read_text().splitlines()]
    return [line for line in lines if line]


def test_the_lock_pins_every_requirement_within_its_range():
    # a requirement added or a range changed without `make lock` fails here
    specifiers = pytest.importorskip("packaging.specifiers")
    requirements = pytest.importorskip("packaging.requirements")
    pins = {}
    for line in _requirement_lines(ROOT / "requirements-lock.txt"):
        pinned = requirements.Requirement(line)
        version, = [s.version for s in pinned.specifier if s.operator == "=="]
        pins[_canonical(pinned.name)] = version
    assert len(pins) == len(_requirement_lines(ROOT / "requirements-lock.txt")), "a package pinned twice"
    for line in _requirement_lines(ROOT / "requirements.txt"):
        wanted = requirements.Requirement(line)
        name = _canonical(wanted.name)
        assert name in pins, f"{wanted.name} is in requirements.txt but not in requirements-lock.txt: run make lock"
        assert specifiers.SpecifierSet(str(wanted.specifier)).contains(pins[name], prereleases=True), (
            f"requirements-lock.txt pins {wanted.name}=={pins[name]} outside {wanted.specifier}: run make lock")


def test_the_lock_names_no_index_and_no_local_path():
    text = (ROOT / "requirements-lock.txt").read_text()
    assert not re.search(r"^\s*-|://|file:|(^|\s)/\w", text, flags=re.MULTILINE)
    assert all("==" in line for line in _requirement_lines(ROOT / "requirements-lock.txt"))


def _citation() -> dict:
    yaml = pytest.importorskip("yaml")
    return yaml.safe_load((ROOT / "CITATION.cff").read_text())


def test_the_citation_has_the_package_version_and_cites_the_paper_by_its_title_only():
    from cmaplib.version import __version__

    citation = _citation()
    assert citation["cff-version"] == "1.2.0" and citation["version"] == __version__
    paper, = citation["references"]
    assert paper["title"] == "Geometric Constraint Identification and Mapping for Mobile Robots"
    assert set(paper) == {"type", "title", "authors", "notes"}  # (no venue, year or names the source lacks)


def test_readme_cites_the_paper_as_the_citation_does():
    readme = (ROOT / "README.md").read_text()
    citing = readme[readme.index("\n## Citing\n"):]
    assert _citation()["references"][0]["title"] in citing and "CITATION.cff" in citing
