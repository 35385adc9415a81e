"""The set-up files agree with each other (conda is not available to run them here)."""

import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def _requirements():
    specs = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, spec = re.match(r"([A-Za-z0-9_.-]+)\s*(.*)", line).groups()
            specs[name.lower()] = spec.replace(" ", "")
    return specs


def test_environment_yml_names_the_same_packages_and_ranges():
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    conda = {}
    for dep in env["dependencies"]:
        if isinstance(dep, str) and not dep.startswith(("python", "pip")):
            name, spec = re.match(r"([A-Za-z0-9_.-]+)\s*(.*)", dep).groups()
            conda[name.lower()] = spec.replace(" ", "")
    assert conda == _requirements()
    assert "python=3.11" in env["dependencies"]


def test_pyproject_runtime_dependencies_are_in_requirements():
    text = (ROOT / "pyproject.toml").read_text()
    block = text[text.index("dependencies = ["): text.index("]", text.index("dependencies = ["))]
    runtime = dict(re.match(r"([A-Za-z0-9_.-]+)(.*)", d).groups() for d in re.findall(r'"([^"]+)"', block))
    reqs = _requirements()
    assert {k.lower(): v for k, v in runtime.items()} == {k: reqs[k] for k in map(str.lower, runtime)}


def test_pandas_is_held_below_3():
    assert "<3" in _requirements()["pandas"]
