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


def test_the_wheel_installs_and_identifies_a_named_world_outside_the_checkout(tmp_path):
    # as a new user would: build the wheel, install it into a fresh environment, run cmap from another folder
    import json
    import shutil
    import subprocess
    import sys

    import pytest

    uv = shutil.which("uv", path=str(Path(sys.executable).parent)) or shutil.which("uv")
    if uv is None:
        pytest.skip("uv builds and installs the wheel from its cache (make venv installs it)")
    subprocess.run([uv, "build", "--wheel", "--quiet", "--out-dir", str(tmp_path / "dist"), str(ROOT)], check=True,
                   capture_output=True)
    wheel, = (tmp_path / "dist").glob("cmaplib-*.whl")
    subprocess.run([uv, "venv", "--quiet", "--python", sys.executable, str(tmp_path / "env")], check=True)
    python = tmp_path / "env" / "bin" / "python"
    subprocess.run([uv, "pip", "install", "--quiet", "--python", str(python), str(wheel)], check=True,
                   capture_output=True)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    clean = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}  # (no PYTHONPATH, no virtual environment of ours)
    run = subprocess.run([str(tmp_path / "env" / "bin" / "cmap"), "identify", "aaai1994", "--points", "300", "--json"],
                         cwd=elsewhere, capture_output=True, text=True, env=clean)
    assert run.returncode == 0, run.stderr
    answer = json.loads(run.stdout)
    assert answer["points"] == 300 and answer["primitives"] > 0
    # the worlds came from the wheel, not from this checkout
    where = subprocess.run([str(python), "-c", "from cmaplib.sim.world import ENVIRONMENTS_DIR as d; print(d)"],
                           cwd=elsewhere, capture_output=True, text=True, check=True, env=clean).stdout.strip()
    assert Path(where).parts[-2:] == ("cmaplib", "environments") and not Path(where).is_relative_to(ROOT)
