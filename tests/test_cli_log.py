"""`cmap identify LOG`: a laser log told from a world, its map, its JSON, its stream and its one-line errors."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from cmaplib.cli import main
from cmaplib.commands.log import is_log
from cmaplib.formats.geojson import read_map
from cmaplib.formats.stream import read_stream

LOGS = Path(__file__).resolve().parents[2] / "shared" / "logs"  # (the project sits beside shared/)
TAIL = "0 0 0 1.0 host 1.0"


def _room_log(path, scans=6):
    """A log of a laser at the centre of a 4 m x 4 m room turning by 30 degrees a scan: 181 beams, exact ranges."""
    lines = ["PARAM robot_front_laser_max 50 0 host 0"]
    for k in range(scans):
        theta = k * math.pi / 6
        angles = theta + np.radians(np.linspace(-90, 90, 181))
        # the distance from (0, 0) to the square |x|, |y| <= 2 along each beam
        ranges = 2.0 / np.maximum(np.abs(np.cos(angles)), np.abs(np.sin(angles)))
        lines.append("FLASER 181 " + " ".join(f"{r:.6f}" for r in ranges) + f" 0 0 {theta!r} {TAIL}")
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_log_is_told_from_a_world(tmp_path):
    log = _room_log(tmp_path / "room.log")
    assert is_log(str(log))
    assert not is_log("aaai1994") and not is_log(str(tmp_path / "missing.log"))
    world = tmp_path / "w.geojson"
    world.write_text("{}")
    assert not is_log(str(world))


def test_identify_a_log_saves_its_map_and_stream_and_says_its_numbers(tmp_path, capsys):
    log = _room_log(tmp_path / "room.log")
    out, stream_out = tmp_path / "m.geojson", tmp_path / "s.csv"
    assert main(["identify", str(log), "--eps", "0.05", "--alpha", "0.05", "--json", "--quiet",
                 "--map-out", str(out), "--stream-out", str(stream_out)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert {"scans", "points", "seconds", "points_per_second", "primitives", "map_bytes"} <= set(result)
    assert result["scans"] == 6 and result["points"] > 0
    stream = read_stream(stream_out)
    assert len(stream) == result["points"]
    # every return lies on the room's walls: |x| = 2 or |y| = 2 (the ranges are written to 1e-6)
    walls = np.max(np.abs(stream.points), axis=1)
    np.testing.assert_allclose(walls, 2.0, atol=1e-4)
    saved = read_map(out)
    assert len(saved.model.primitives) == result["primitives"] >= 4  # (at least one primitive a wall)
    # the stream replayed without a world gives the same map (the same points, directions and paths)
    assert main(["identify", str(stream_out), "--eps", "0.05", "--alpha", "0.05", "--json", "--quiet"]) == 0
    replayed = json.loads(capsys.readouterr().out)
    assert (replayed["points"], replayed["primitives"], replayed["map_bytes"]) == (
        result["points"], result["primitives"], result["map_bytes"])


def test_the_laser_recipe_keeps_one_point_a_cell_and_says_its_settings(tmp_path, capsys):
    log = _room_log(tmp_path / "room.log")
    assert main(["identify", str(log), "--eps", "0.05", "--alpha", "0.05", "--json", "--quiet", "--recipe", "laser",
                 "--map-out", str(tmp_path / "m.geojson")]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["recipe"] == "laser" and result["primitive_set"] == "lines" and result["decimation"] == "cell"
    assert result["seen_free"] is True and result["max_gap"] == pytest.approx(0.2) and result["beam_paths"] is False
    assert result["endpoints"] == 6 * 181  # (every beam returns)
    # one point in each 5 cm cell the returns hit (none in a cell the scans saw free: the walls bound them)
    assert result["points"] < result["endpoints"]
    assert result["carved"] == 0  # (nothing in the room moved)
    # each line on one wall (|x| = 2 or |y| = 2 along it), none through the room; the six scans turn 150 degrees,
    # so that no beam looked between -120 and -90 degrees: the wall there is two lines, none across the stretch
    # no return saw (max gap)
    model = read_map(tmp_path / "m.geojson").model
    assert result["primitives"] == len(model.primitives) == 5
    walls = {}
    for line in model.primitives:
        ends = np.asarray(line.geometry.coords)
        on = [axis for axis in (0, 1) if np.allclose(np.abs(ends[:, axis]), 2.0, atol=1e-3)]
        assert len(on) == 1 and np.isclose(ends[0, on[0]], ends[1, on[0]], atol=1e-3), ends
        walls.setdefault((on[0], round(float(ends[0, on[0]]))), []).append(ends[:, 1 - on[0]])
    assert sorted(len(lines) for lines in walls.values()) == [1, 1, 1, 2]
    (split,) = [lines for key, lines in walls.items() if len(lines) == 2]
    left, right = sorted(split, key=min)
    # the unseen stretch of the bottom wall (y = -2): from the beam at -120 degrees, x = -2 / tan(60 degrees),
    # to the one at -90 degrees, x = 0
    assert max(left) == pytest.approx(-2.0 / math.tan(math.radians(60.0)), abs=0.05)
    assert min(right) == pytest.approx(0.0, abs=0.05)
    assert main(["identify", str(log), "--eps", "0.05", "--alpha", "0.05", "--json", "--quiet", "--recipe", "laser",
                 "--primitives", "lines+arcs"]) == 0
    assert json.loads(capsys.readouterr().out)["primitive_set"] == "lines+arcs"  # (an explicit --primitives wins)


def test_the_seen_free_cells_need_the_returns_and_the_log(tmp_path, capsys):
    log = _room_log(tmp_path / "room.log")
    assert main(["identify", str(log), "--recipe", "laser", "--min-distance", "0.25", "--quiet"]) == 2
    assert "--seen-free" in capsys.readouterr().err
    stream = tmp_path / "s.csv"
    assert main(["identify", str(log), "--eps", "0.05", "--quiet", "--stream-out", str(stream)]) == 0
    capsys.readouterr()
    assert main(["identify", str(stream), "--recipe", "laser", "--quiet"]) == 2
    assert "a replayed stream" in capsys.readouterr().err
    assert main(["identify", str(log), "--max-gap", "-1", "--quiet"]) == 2
    assert "--max-gap" in capsys.readouterr().err


def test_a_bad_log_is_one_line_naming_the_file_and_line(tmp_path, capsys):
    log = tmp_path / "bad.log"
    log.write_text("FLASER 3 1.0 2.0 1.5 0 0 0 0 0 0 0 host 0\nFLASER 3 1.0 x 1.0 0 0 0 0 0 0 0 host 0\n")
    assert main(["identify", str(log), "--json", "--quiet"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith(f"cmap: error: {log}") and "\n" not in error and "line 2" in error


def test_a_negative_min_distance_is_refused(tmp_path, capsys):
    log = _room_log(tmp_path / "room.log", scans=1)
    assert main(["identify", str(log), "--min-distance", "-1", "--quiet"]) == 2
    assert "--min-distance" in capsys.readouterr().err


def test_every_shared_log_reads_and_identifies_its_first_scans(tmp_path, capsys):
    if not LOGS.is_dir():
        pytest.skip(f"the shared laser logs are not beside the project ({LOGS}): nothing to read")
    for log in sorted(LOGS.glob("*.log.gz")):
        out = tmp_path / "map.geojson"
        assert main(["identify", str(log), "--points", "400", "--eps", "0.05", "--alpha", "0.05", "--json",
                     "--quiet", "--map-out", str(out)]) == 0, log
        result = json.loads(capsys.readouterr().out)
        assert result["points"] == 400 and len(read_map(out).model.primitives) == result["primitives"] >= 1, log


def test_a_log_without_a_return_is_refused_naming_the_log(tmp_path, capsys):
    log = tmp_path / "no_returns.log"
    log.write_text("FLASER 3 0.0 0.0 0.0 0 0 0 0 0 0 0 nohost 0\n")  # (three beams, none returned)
    assert main(["identify", str(log), "--json"]) == 2
    assert capsys.readouterr().err.strip() == f"cmap: error: {log}: points = 0: no constrained point to identify"
