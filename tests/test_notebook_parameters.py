"""The notebooks' parameters: checked against their defaults, as papermill passes them; the docs' commands run."""

import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from cmaplib.errors import InputError
from cmaplib.replication.notebook_parameters import NOTEBOOK_DIR, check_parameters, notebook_defaults
from cmaplib.replication.reproduce import QUICK_PARAMETERS, SOURCES, ensure_kernel

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted(p.stem for p in NOTEBOOK_DIR.glob("*.ipynb"))
#: The sizes a docs command's run takes from QUICK_PARAMETERS (the rest as the docs give them).
SIZES = ("points", "counts", "ceiling_counts", "pairs", "environments")


def test_a_string_that_parses_as_the_list_is_taken_and_a_bad_one_is_refused_in_one_line():
    namespace = {"seeds": "[0, 1]", "points": 2000, "alphas": [0.002, 0.01]}
    check_parameters("map_study", namespace)
    assert namespace["seeds"] == [0, 1] and namespace["points"] == 2000  # (papermill -p gives "[0, 1]")
    with pytest.raises(InputError) as error:
        check_parameters("map_study", {"seeds": "[0, 1"})
    assert str(error.value) == ("notebooks/map_study.ipynb: seeds = '[0, 1': must be a list like [0, 1, 2] "
                                "(papermill: -y 'seeds: [0, 1, 2]')")
    with pytest.raises(InputError, match=r"points = 'many': must be an integer like 4000"):
        check_parameters("map_study", {"points": "many"})
    with pytest.raises(InputError, match=r"contact_models = 'exact': must be a list"):
        check_parameters("map_study", {"contact_models": "exact"})  # (a list of one: -y 'contact_models: [exact]')
    with pytest.raises(InputError, match=r"alphas\[1\] = -1: must be a finite number > 0"):
        check_parameters("map_study", {"alphas": [0.01, -1]})  # (the ranges of cmaplib.parameters)
    with pytest.raises(InputError, match=r"eps = 0.0: must be"):
        check_parameters("map_study", {"eps": 0.0})
    namespace = {"alphas": [0.002, 1], "seeds": [0.5]}
    with pytest.raises(InputError, match=r"seeds = \[0.5\]: must be a list like \[0, 1, 2\]"):
        check_parameters("map_study", namespace)  # (an integer where a number is expected: yes; not the reverse)


@pytest.mark.parametrize("notebook", NOTEBOOKS)
def test_every_notebook_checks_its_parameters_right_after_them_and_its_defaults_and_quick_pass(notebook):
    cells = json.loads((NOTEBOOK_DIR / f"{notebook}.ipynb").read_text())["cells"]
    at = next(i for i, c in enumerate(cells) if "parameters" in c["metadata"].get("tags", []))
    check = "".join(cells[at + 1]["source"])
    assert f'check_parameters("{notebook}", globals())' in check
    defaults = notebook_defaults(notebook)
    check_parameters(notebook, dict(defaults))
    for name, (source, parameters) in [(notebook, (notebook, {}))] + list(SOURCES.items()):
        if source == notebook:
            check_parameters(notebook, {**defaults, **parameters, **QUICK_PARAMETERS.get(name, {})})


def _docs_commands():
    """Every papermill command the README and docs/ show (in backticks, perhaps over two lines)."""
    commands = []
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = page.read_text()
        for match in re.finditer(r"`((?:\.venv/bin/)?papermill [^`]+)`", text):
            commands.append(pytest.param(" ".join(match.group(1).split()), id=f"{page.name}:{match.start()}"))
    return commands


@pytest.mark.slow
@pytest.mark.parametrize("command", _docs_commands())
def test_every_papermill_command_of_the_docs_runs_at_quick_sizes(command, tmp_path):
    words = shlex.split(command)
    notebook = Path(words[1]).stem
    given, k = {}, 3
    while k < len(words):
        if words[k] == "-p":
            given[words[k + 1]] = words[k + 2]
            k += 3
        elif words[k] == "-y":
            given.update(yaml.safe_load(words[k + 1]))
            k += 2
        else:
            k += 1
    ensure_kernel()  # (the docs' -k cmaplib: make reproduce registers it)
    out = tmp_path / "out"
    arguments = [sys.executable, "-m", "papermill", str(ROOT / words[1]), str(tmp_path / "run.ipynb")]
    arguments += [w for w in words[3:]]  # (as the docs give them; the output dir and sizes below win)
    arguments = [str(out) if w in ("/tmp/mine",) else w for w in arguments]
    runs_as = [name for name, (source, _) in SOURCES.items() if source == notebook]  # (map_study: fig03's QUICK)
    quick = QUICK_PARAMETERS.get(notebook, QUICK_PARAMETERS.get(runs_as[0] if runs_as else notebook, {}))
    for name, value in quick.items():
        if name not in given or name in SIZES:
            arguments += ["-y", yaml.safe_dump({name: value}, default_flow_style=True).strip()]
    arguments += ["-p", "out_dir", str(out)]
    done = subprocess.run(arguments, cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    environment = given.get("environment")
    tables = sorted(p.name for p in (out / "tables").glob("*.csv"))
    assert tables
    if notebook == "map_study" and environment:
        assert f"map_study_{environment}.csv" in tables and not any(t.startswith("fig03") for t in tables)


def test_the_notebooks_and_the_cli_page_default_to_the_one_settings_record_of_each_dimension():
    from cmaplib.paper import DIMENSION_DEFAULTS

    checked = 0
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        defaults = notebook_defaults(path.stem)
        if "operations" in defaults:  # (fig07 sweeps the operation sets on the paper's lines alone)
            record = DIMENSION_DEFAULTS[defaults.get("dof", 2)]
            assert (defaults["primitives"], defaults["operations"]) == (record["primitives"], record["operations"])
            checked += 1
    assert checked >= 5
    cli = (ROOT / "docs" / "cli.md").read_text().replace("\n", " ")
    three = DIMENSION_DEFAULTS[3]
    assert f"(defaults `--primitives {three['primitives']} --operations {three['operations']}`)" in cli
