"""A notebook's parameters checked against its own defaults, as papermill passes them (``-p``, ``-y``).

Each notebook calls :func:`check_parameters` right after its ``parameters``
cell (and papermill's injected one). The kinds come from the defaults
themselves, the literals of that cell: a number, a string, a boolean, a list
or a dict of what the default holds. ``papermill -p seeds "[0, 1]"`` passes
the *string* ``"[0, 1]"``: a string that parses (YAML, as ``-y`` reads it)
as the expected kind is taken as that value; anything else is refused with
one line naming the notebook, the parameter, the value and what to write
instead. Numbers named in :data:`cmaplib.parameters.CONSTRAINTS` (and lists
of them, ``alphas`` of ``alpha``) are checked against its ranges too.
"""

from __future__ import annotations

import ast
import json
from pathlib import Path

import numpy as np
import yaml

from ..errors import InputError
from ..parameters import CONSTRAINTS, check

__all__ = ["check_parameters", "notebook_defaults", "NOTEBOOK_DIR"]

#: Where the notebooks are (the project's ``notebooks/``).
NOTEBOOK_DIR = Path(__file__).resolve().parents[2] / "notebooks"


def notebook_defaults(notebook: str) -> dict:
    """The parameters of ``notebook`` (a name in ``notebooks/``) and their defaults, from its ``parameters`` cell.

    The cell's assignments of literals, read as papermill reads them (``ast``; papermill's own reader,
    ``papermill.inspect_notebook``, gives the same names and costs the kernel an import of papermill,
    seconds, for it). A default that is not a literal (an expression) is left out: its kind is not known.
    """
    path = NOTEBOOK_DIR / f"{notebook}.ipynb"
    if not path.exists():
        raise InputError(str(path), "notebook", notebook, "no such notebook in notebooks/")
    cells = json.loads(path.read_text())["cells"]
    tagged = [c for c in cells if "parameters" in c.get("metadata", {}).get("tags", [])]
    defaults = {}
    for statement in ast.parse("".join(tagged[0]["source"]) if tagged else "").body:
        if isinstance(statement, ast.Assign) and len(statement.targets) == 1 and \
                isinstance(statement.targets[0], ast.Name):
            try:
                defaults[statement.targets[0].id] = ast.literal_eval(statement.value)
            except ValueError:
                continue
    return defaults


def _kind(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "boolean"
    if isinstance(value, (int, np.integer)):
        return "integer"
    if isinstance(value, (float, np.floating)):
        return "number"
    return {str: "string", list: "list", tuple: "list", dict: "mapping"}.get(type(value), type(value).__name__)


def _article(kind: str) -> str:
    return f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"


def _fits(value, default) -> bool:
    """Whether ``value`` is of the default's kind (an integer where a number is: yes), element by element."""
    if default is None or value is None:
        return True
    expected, found = _kind(default), _kind(value)
    if expected == "number" and found == "integer":
        return True
    if expected != found:
        return False
    if expected == "list" and len(default):
        return all(any(_fits(v, d) for d in default) for v in value)
    if expected == "mapping" and len(default):
        return all(any(_fits(v, d) for d in default.values()) for v in value.values())
    return True


def _ranges(notebook: str, name: str, value) -> None:
    """The ranges of :data:`CONSTRAINTS`, for a number by that name or a list named by its plural."""
    source = f"notebooks/{notebook}.ipynb"
    if name in CONSTRAINTS and _kind(value) in ("integer", "number"):
        check(source, name, value)
    elif name.endswith("s") and name[:-1] in CONSTRAINTS and _kind(value) == "list":
        for index, item in enumerate(value):
            check(source, name[:-1], item, f"{name}[{index}]")


def check_parameters(notebook: str, namespace: dict) -> None:
    """Check the parameters in ``namespace`` (the notebook's ``globals()``) against ``notebook``'s defaults.

    A string that parses as the expected kind replaces itself in ``namespace``
    by what it parses to.

    Raises
    ------
    InputError
        One line: the notebook, the parameter, its value, the kind expected
        and how to pass it (``-y "name: value"``).
    """
    for name, default in notebook_defaults(notebook).items():
        if name not in namespace:
            continue
        value = namespace[name]
        if not _fits(value, default) and isinstance(value, str):
            try:
                parsed = yaml.safe_load(value)
            except yaml.YAMLError:
                parsed = value
            if _fits(parsed, default):
                value = namespace[name] = parsed
        if not _fits(value, default):
            example = repr(default).replace("'", '"')
            raise InputError(f"notebooks/{notebook}.ipynb", name, value,
                             f"must be {_article(_kind(default))} like {example} (papermill: -y '{name}: {example}')")
        _ranges(notebook, name, value)
