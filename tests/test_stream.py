"""Recording and replaying streams (4.2.5)."""

import numpy as np
import pytest

from cmaplib.errors import InputError
from cmaplib.formats.stream import read_stream, write_stream
from cmaplib.sim import configuration_space, load_world, make_controller


def test_round_trip_is_exact(tmp_path):
    space = configuration_space(load_world("fig1_office"), 0.5)
    stream = make_controller("wall", space, seed=4).run(50)
    write_stream(tmp_path / "s.csv", stream)
    again = read_stream(tmp_path / "s.csv")
    assert again.points.tobytes() == stream.points.tobytes()
    assert again.directions.tobytes() == stream.directions.tobytes()
    assert again.travelled.tobytes() == stream.travelled.tobytes()
    assert all(np.array_equal(a, b) for a, b in zip(again.paths, stream.paths))


def test_a_path_of_many_thousand_moves_reads_back(tmp_path):
    # (an exploring run on nmah recorded 4195 moves between two contacts: 151,131 characters in one field)
    from cmaplib.formats.stream import Stream

    path = np.cumsum(np.random.default_rng(2).normal(size=(20_000, 2)), axis=0)
    stream = Stream(path[[-1, -1]], np.array([[1.0, 0.0], [0.0, 1.0]]), [path, path[-1:]], np.array([1.0, 2.0]))
    write_stream(tmp_path / "s.csv", stream)
    assert len((tmp_path / "s.csv").read_text()) > 131072 * 4
    again = read_stream(tmp_path / "s.csv")
    assert np.array_equal(again.paths[0], path) and again.points.tobytes() == stream.points.tobytes()


def test_minimal_stream_needs_only_x_and_y(tmp_path):
    (tmp_path / "s.csv").write_text("x,y\n1.5,2\n3,4\n")
    stream = read_stream(tmp_path / "s.csv")
    np.testing.assert_array_equal(stream.points, [[1.5, 2], [3, 4]])
    np.testing.assert_array_equal(stream.directions, np.zeros((2, 2)))


@pytest.mark.parametrize(
    "text, field",
    [
        ("a,b\n1,2\n", "header = ['a', 'b']"),
        ("x,y\n1,2\n3,nan\n", "line 3, column y = 'nan'"),
        ("x,y\n1,2\n3,inf\n", "line 3, column y = 'inf'"),
        ("x,y\n1,two\n", "line 2, column y = 'two'"),
        ("x,y\n", "rows = 0"),
    ],
)
def test_bad_streams_are_named(tmp_path, text, field):
    path = tmp_path / "s.csv"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        read_stream(path)
    assert str(caught.value).startswith(f"{path}: {field}"), str(caught.value)


def test_write_is_atomic(tmp_path, monkeypatch):
    space = configuration_space(load_world("fig1_office"), 0.5)
    stream = make_controller("random", space, seed=4).run(20)
    target = tmp_path / "s.csv"
    target.write_text("x,y\n0,0\n")
    import cmaplib.atomic as module

    def explode(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(module.os, "replace", explode)
    with pytest.raises(OSError, match="disk full"):
        write_stream(target, stream)
    assert target.read_text() == "x,y\n0,0\n"
    assert [p.name for p in tmp_path.iterdir()] == ["s.csv"]
