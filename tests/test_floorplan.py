"""Real-building maps (issue 17): generated buildings, crops, specks removed, and the explorer on them."""

import json
from pathlib import Path

import numpy as np
import pytest

from cmaplib.cli import main
from cmaplib.errors import InputError
from cmaplib.formats.geojson import read_map
from cmaplib.formats.map_server import grid_image, write_grid
from cmaplib.replication.experiment import RunSettings, controller_of
from cmaplib.sim import load_world
from cmaplib.sim.floorplan import crop, generated_building, remove_specks


def _write(tmp_path, free, name="b", resolution=0.05, origin=(0.0, 0.0)):
    return str(write_grid(grid_image(free), tmp_path / f"{name}.yaml", resolution, origin)[0])


def test_specks_below_the_area_are_made_free_and_counted_and_the_outside_is_kept():
    free = np.ones((20, 30), dtype=bool)
    free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = False  # the outside: touches the border
    free[5, 5] = False  # 1 cell
    free[10:12, 10:12] = False  # 4 cells
    free[3, 20] = free[4, 21] = False  # 2 cells, 8-connected: one component
    free[14:18, 3:8] = False  # 20 cells
    cell = 0.1 ** 2
    cleaned, removed = remove_specks(free, 0.1, 4.5 * cell)  # below 4.5 cells: the 1-, 2- and 4-cell ones
    assert removed == 3
    assert cleaned[5, 5] and cleaned[10:12, 10:12].all() and cleaned[3, 20] and cleaned[4, 21]
    assert not cleaned[14:18, 3:8].any() and not cleaned[0].any()
    assert remove_specks(free, 0.1, 4.0 * cell)[1] == 2  # (4 cells is not below 4 cells)
    assert remove_specks(free, 0.1, 0.0) == (free, 0)
    with pytest.raises(InputError, match="min_obstacle_area"):
        remove_specks(free, 0.1, -1.0)


def test_the_loader_removes_specks_on_request_and_says_how_many(tmp_path):
    free = generated_building(seed=1, rooms=(2, 1), specks=12, islands=1)
    path = _write(tmp_path, free)
    plain, cleaned = load_world(path), load_world(path, min_obstacle_area=0.01)
    # 12 single cells of 0.0025 m^2 (some may touch a room's wall, so fewer stand alone)
    assert plain.specks_removed == 0 and 0 < cleaned.specks_removed <= 12
    assert cleaned.boundary.area > plain.boundary.area
    assert cleaned.boundary.area - plain.boundary.area == pytest.approx(cleaned.specks_removed * 0.0025, rel=1e-9)
    with pytest.raises(InputError, match="min_obstacle_area"):
        load_world("aaai1994", min_obstacle_area=0.01)


def test_the_command_line_takes_min_obstacle_area(tmp_path, capsys):
    path = _write(tmp_path, generated_building(seed=2, rooms=(2, 1), specks=8))
    assert main(["identify", path, "--robot-radius", "0.1", "--points", "50", "--json", "--quiet",
                 "--min-obstacle-area", "0.01", "--alpha", "0.01"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["specks_removed"] == load_world(path, min_obstacle_area=0.01).specks_removed > 0
    # the saved map evaluated in the same cleaned world gives the same numbers; in the raw world, others
    saved = str(tmp_path / "m.geojson")
    assert main(["identify", path, "--robot-radius", "0.1", "--points", "200", "--json", "--quiet",
                 "--min-obstacle-area", "0.01", "--alpha", "0.01", "--map-out", saved]) == 0
    identified = json.loads(capsys.readouterr().out)
    assert read_map(saved).min_obstacle_area == 0.01  # (the map keeps the world it was identified in)
    assert main(["evaluate", path, saved, "--json"]) == 0
    evaluated = json.loads(capsys.readouterr().out)
    assert evaluated["min_obstacle_area"] == 0.01
    assert all(evaluated[k] == identified[k] for k in ("coverage_percent", "samples", "constraint_length"))
    assert main(["evaluate", path, saved, "--json", "--min-obstacle-area", "0"]) == 0
    assert json.loads(capsys.readouterr().out)["samples"] > identified["samples"]  # (the specks' constraints too)
    # continuing it in the world with its specks: refused, naming the field
    stream = str(tmp_path / "s.csv")
    assert main(["simulate", path, "--robot-radius", "0.1", "--points", "300", "--out", stream]) == 0
    assert main(["identify", path, "--robot-radius", "0.1", "--points", "250", "--alpha", "0.01", "--map-out", saved,
                 "--with-points", "--replay", stream, "--min-obstacle-area", "0.01", "--quiet"]) == 0
    capsys.readouterr()
    assert main(["identify", path, "--robot-radius", "0.1", "--alpha", "0.01", "--replay", stream, "--continue",
                 saved, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "min_obstacle_area" in err
    # a map written before the area was recorded reads as None (evaluated in the world as given); a bad one is named
    document = json.loads(Path(saved).read_text())
    del document["min_obstacle_area"]
    Path(saved).write_text(json.dumps(document))
    assert read_map(saved).min_obstacle_area is None
    document["min_obstacle_area"] = -1
    Path(saved).write_text(json.dumps(document))
    with pytest.raises(InputError, match="min_obstacle_area"):
        read_map(saved)


def test_a_crop_keeps_the_cells_and_places_them_where_they_were():
    rng = np.random.default_rng(0)
    free = rng.random((50, 80)) < 0.5
    part, origin = crop(free, (10.0, 20.0), 0.1, (12.0, 21.0, 14.05, 23.0))
    # columns 20..41 (x 12.0 to 14.1), rows from the top: y 21..23 is rows 50 - 30 .. 50 - 10
    assert part.shape == (20, 21) and origin == pytest.approx((12.0, 21.0))
    assert np.array_equal(part, free[20:40, 20:41])
    with pytest.raises(InputError, match="box"):
        crop(free, (10.0, 20.0), 0.1, (0.0, 0.0, 1.0, 1.0))


def test_a_generated_building_has_rooms_joined_by_doors_and_is_one_free_region():
    from scipy import ndimage

    for seed in range(6):
        free = generated_building(seed=seed, rooms=(3, 2), specks=0, islands=2)
        labels, count = ndimage.label(free)
        assert count == 1  # every room reachable through the doors
        assert generated_building(seed=seed).tobytes() == generated_building(seed=seed).tobytes()
    assert generated_building(seed=0, open_border=True)[:, 0].any() and not generated_building(seed=0)[:, 0].any()


@pytest.mark.parametrize("seed", range(6))
def test_the_explorer_never_raises_on_generated_buildings(tmp_path, seed):
    # doors down to three robot radii, islands, clutter, and (odd seeds) free space out to the image border
    rng = np.random.default_rng(seed)
    free = generated_building(seed=seed, rooms=(int(rng.integers(1, 4)), int(rng.integers(1, 3))), door_cells=(6, 14),
                              specks=int(rng.integers(0, 30)), open_border=bool(seed % 2))
    settings = RunSettings(_write(tmp_path, free), points=600, seed=seed, controller="explore", robot_radius=0.1,
                           alpha=0.01)
    controller = controller_of(settings)
    stream = controller.run(settings.points)
    assert 0 < len(stream) <= 600
    space, known = controller.space, controller.explorer.known
    assert all(space.is_free(path).all() for path in stream.paths if path is not None)  # (it stayed inside)
    # at a plan, everything it marks lies on its planning grid: nothing falls outside it
    known.plan_state(controller.explorer.position, controller.explorer.traced)
    grid = known.grid
    for points in (known.moved(), np.array(known.bumps).reshape(-1, 2), np.array(known.given_up).reshape(-1, 2)):
        cells = np.floor((points - grid.origin) / grid.size)
        assert np.all(cells >= 0) and np.all(cells < np.array(grid.shape))
