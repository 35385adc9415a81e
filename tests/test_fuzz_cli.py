"""The command line end to end over generated bad files: exit 0 or 2 with one line, never a traceback.

Every file a user can hand ``cmap`` (a stream, a GeoJSON world, a map_server YAML and its image, a saved
map) is generated broken in the ways files break: arbitrary bytes, text in another encoding, a valid
file cut short, a valid file with one value replaced by any JSON or YAML value. ``main`` runs in this
process, so an exception other than the documented exit is a failing test with its traceback.
"""

import json
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cmaplib.cli import main

FUZZ = settings(max_examples=80, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

ROOT = Path(__file__).resolve().parents[1]

values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.floats(allow_nan=True, allow_infinity=True),
              st.integers(-10**15, 10**15), st.text(max_size=6)),
    lambda children: st.one_of(st.lists(children, max_size=3), st.dictionaries(st.text(max_size=5), children,
                                                                                max_size=3)),
    max_leaves=8,
)


VALID = {}  # (a module's dictionary, not a fixture argument: hypothesis would print it with every example)


@pytest.fixture(scope="module", autouse=True)
def valid(tmp_path_factory):
    """One valid file of each kind, made by the command line itself, into ``VALID``."""
    folder = tmp_path_factory.mktemp("valid")
    stream, saved, grid = folder / "s.csv", folder / "m.geojson", folder / "g.yaml"
    assert main(["simulate", "fig1_office", "--points", "60", "--out", str(stream)]) == 0
    assert main(["identify", "fig1_office", "--replay", str(stream), "--alpha", "0.01", "--map-out", str(saved),
                 "--with-points", "--json"]) == 0
    assert main(["export", str(saved), "--map-server", str(grid), "--resolution", "0.1"]) == 0
    VALID.update(stream=stream.read_bytes(), map=saved.read_bytes(), yaml=grid.read_bytes(),
                 world=(ROOT / "environments" / "fig1_office.geojson").read_bytes(),
                 pgm=grid.with_suffix(".pgm").read_bytes())


def _run(capsys, argv):
    """``main(argv)``: it returns 0 or 2, and 2 comes with one line on stderr naming what is wrong."""
    capsys.readouterr()
    status = main(argv)
    err = capsys.readouterr().err
    assert status in (0, 2), (status, err)
    if status == 2:
        lines = [line for line in err.splitlines() if line.startswith("cmap: error:")]
        assert len(lines) == 1 and "Traceback" not in err, err
    return status


def _command(kind: str, path: Path, folder: Path) -> list[str]:
    """The command that reads a file of ``kind`` at ``path``."""
    if kind == "stream":
        return ["identify", "fig1_office", "--replay", str(path), "--points", "30", "--json"]
    if kind == "world":
        return ["identify", str(path), "--points", "20", "--robot-radius", "0.3", "--json"]
    if kind == "yaml":
        return ["identify", str(path), "--points", "20", "--robot-radius", "0.05", "--json"]
    return ["evaluate", "fig1_office", str(path), "--json"]


def _write(folder: Path, kind: str, content: bytes) -> Path:
    suffix = {"stream": ".csv", "world": ".geojson", "yaml": ".yaml", "map": ".geojson"}[kind]
    path = folder / f"fuzz{suffix}"
    path.write_bytes(content)
    if kind == "yaml":  # (its image beside it, as the valid file names it)
        (folder / "g.pgm").write_bytes(VALID["pgm"])
    return path

kinds = st.sampled_from(["stream", "world", "yaml", "map"])


@FUZZ
@given(kind=kinds, content=st.binary(max_size=300))
def test_arbitrary_bytes(tmp_path, capsys, kind, content):
    _run(capsys, _command(kind, _write(tmp_path, kind, content), tmp_path))


@FUZZ
@given(kind=kinds, cut=st.floats(0.0, 1.0), encoding=st.sampled_from(["utf-8", "latin-1", "utf-16"]))
def test_valid_files_cut_short_or_in_another_encoding(tmp_path, capsys, kind, cut, encoding):
    text = VALID[kind].decode("utf-8")
    content = text.encode(encoding) if encoding != "utf-8" else VALID[kind][:int(cut * len(VALID[kind]))]
    _run(capsys, _command(kind, _write(tmp_path, kind, content), tmp_path))


def _replace(document, path, value):
    """``document`` with the value at ``path`` (a list of indices into dicts and lists) replaced."""
    node = document
    for step in path[:-1]:
        node = node[step % len(node)] if isinstance(node, list) else node[list(node)[step % len(node)]]
        if not isinstance(node, (dict, list)) or not node:
            return document
    if isinstance(node, list) and node:
        node[path[-1] % len(node)] = value
    elif isinstance(node, dict) and node:
        node[list(node)[path[-1] % len(node)]] = value
    return document


@FUZZ
@given(kind=st.sampled_from(["world", "map", "yaml"]), path=st.lists(st.integers(0, 50), min_size=1, max_size=6),
       value=values)
def test_valid_files_with_one_value_replaced(tmp_path, capsys, kind, path, value):
    if kind == "yaml":
        document = _replace(yaml.safe_load(VALID["yaml"]), path, value)
        content = yaml.safe_dump(document).encode()
    else:
        document = _replace(json.loads(VALID[kind]), path, value)
        content = json.dumps(document).encode()
    _run(capsys, _command(kind, _write(tmp_path, kind, content), tmp_path))
