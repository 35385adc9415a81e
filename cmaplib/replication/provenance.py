"""The environment that made a run's results: Python, the platform and every installed package's version.

``make reproduce`` writes it beside the results (``results/environment.json``,
:func:`write_environment`), and the report renders it as a page
(:func:`environment_page`). The record holds no timestamp and no host name:
two runs on the same machine with the same packages write the same file.
"""

from __future__ import annotations

import json
import os
import platform
import re
from importlib import metadata
from pathlib import Path

from ..atomic import atomic_write_text

__all__ = ["ENVIRONMENT_FILE", "environment_record", "write_environment", "read_environment", "environment_page"]

#: The record's file name inside a run's output folder.
ENVIRONMENT_FILE = "environment.json"


def _canonical(name: str) -> str:
    """A distribution's name as the package index compares them (PEP 503: case and ``-_.`` ignored)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def _usable_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def environment_record() -> dict:
    """The running interpreter, its platform and every installed distribution.

    Returns
    -------
    dict
        ``python`` (its version, ``3.11.7``), ``implementation`` (``CPython``),
        ``system``, ``release`` and ``machine`` (the OS, its kernel release and
        the processor architecture, from :mod:`platform`), ``cpu_count`` (the
        machine's cores) and ``cpus_usable`` (those this process may run on),
        and ``packages``: one ``{"name", "version"}`` per distribution that
        :mod:`importlib.metadata` finds, sorted by name. A distribution found
        twice on ``sys.path`` is listed once, as the import system would load it.
    """
    packages = {}
    for distribution in metadata.distributions():
        name = distribution.metadata["Name"]
        if name and _canonical(name) not in packages:  # (the first on sys.path is the one imported)
            packages[_canonical(name)] = {"name": name, "version": distribution.version}
    return {
        "python": platform.python_version(),
        "implementation": platform.python_implementation(),
        "system": platform.system(),
        "release": platform.release(),
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "cpus_usable": _usable_cores(),
        "packages": [packages[key] for key in sorted(packages)],
    }


def write_environment(out_dir) -> Path:
    """Write :func:`environment_record` to ``out_dir/environment.json``, all or nothing; return its path."""
    path = Path(out_dir) / ENVIRONMENT_FILE
    atomic_write_text(path, json.dumps(environment_record(), indent=1) + "\n")
    return path


def read_environment(out_dir) -> dict:
    """The record that :func:`write_environment` wrote to ``out_dir`` (``FileNotFoundError`` if none)."""
    return json.loads((Path(out_dir) / ENVIRONMENT_FILE).read_text())


def environment_page(record: dict) -> str:
    """``record`` (:func:`environment_record`) as a MyST markdown page: the interpreter, then a table of packages."""
    lines = [
        "# The environment that made these results",
        "",
        "The interpreter, the platform and every package installed where `make reproduce` ran the notebooks "
        "(recorded by the run in `environment.json`). `requirements-lock.txt` pins the versions that "
        "`make reproduce` installs.",
        "",
        f"- **Python**: {record['python']} ({record['implementation']})",
        f"- **Platform**: {record['system']} {record['release']} ({record['machine']})",
        f"- **Cores**: {record['cpu_count']} ({record['cpus_usable']} usable by the run)",
        "",
        f"{len(record['packages'])} packages:",
        "",
        "| package | version |",
        "|---|---|",
    ]
    lines += [f"| {package['name']} | {package['version']} |" for package in record["packages"]]
    return "\n".join(lines) + "\n"
