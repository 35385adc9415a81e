"""Loading worlds: GeoJSON, map_server grids, and the named environments."""

import json
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image

from cmaplib.errors import InputError
from cmaplib.sim import configuration_space, load_world
from cmaplib.sim.world import ENVIRONMENTS_DIR

WILLOW = Path(__file__).resolve().parents[2] / "shared" / "maps" / "willow_garage" / "willow-full.yaml"


def test_geojson_world(square_room):
    world = load_world(square_room)
    assert world.name == "test world"
    assert world.boundary.equals(shapely.box(0, 0, 4, 3))
    assert world.obstacles.area == pytest.approx(1.0)
    assert world.start.coords[0] == (1.0, 1.0)


@pytest.mark.parametrize("name", ["fig1_office", "fig2_false_join", "aaai1994", "nmah"])
def test_named_environments_load(name):
    world = load_world(name)
    space = configuration_space(world, 0.5)
    assert space.free.area > 0 and space.constraint_length > 0
    assert (ENVIRONMENTS_DIR / f"{name}.geojson").exists()


def test_environment_sizes_are_the_papers():
    minx, miny, maxx, maxy = load_world("aaai1994").bounds
    assert (maxx - minx, maxy - miny) == (32.0, 23.0)
    minx, _, maxx, _ = load_world("nmah").bounds
    assert maxx - minx == pytest.approx(85.0)


def test_nmah_small_circles_one_passable_one_not():
    space = configuration_space(load_world("nmah"), 0.5)
    # midway between each small circle and the display case (x = 9)
    upper_gap = [(7.85 + 9.0) / 2, 11.0]
    lower_gap = [(8.15 + 9.0) / 2, 5.0]
    assert space.is_free([upper_gap, lower_gap]).tolist() == [True, False]


def _rasterise(world_polygon, obstacles, resolution, tmp_path, name="grid"):
    minx, miny, maxx, maxy = world_polygon.bounds
    width = int(round((maxx - minx) / resolution))
    height = int(round((maxy - miny) / resolution))
    xs = minx + (np.arange(width) + 0.5) * resolution
    ys = maxy - (np.arange(height) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    free = shapely.contains_xy(world_polygon, gx, gy) & ~shapely.contains_xy(obstacles, gx, gy)
    image = np.where(free, 254, 0).astype(np.uint8)
    image[:3, :3] = 205  # a little unknown in a corner
    Image.fromarray(image).save(tmp_path / f"{name}.pgm")
    (tmp_path / f"{name}.yaml").write_text(
        f"image: {name}.pgm\nresolution: {resolution}\norigin: [{minx}, {miny}, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return tmp_path / f"{name}.yaml"


def test_map_server_world_matches_its_source(tmp_path, make_world_file):
    room, box = shapely.box(-1, -1, 5, 3), shapely.box(2, 0, 3, 1)
    path = _rasterise(room.buffer(-0.1, join_style="mitre"), box, 0.05, tmp_path)
    world = load_world(path)
    assert world.bounds == pytest.approx((-0.9, -0.9, 4.9, 2.9))
    # free cells only: the box and the 3 x 3 unknown cells in a corner are not free
    expected = room.buffer(-0.1, join_style="mitre").area - box.area - 9 * 0.05**2
    assert world.boundary.area == pytest.approx(expected, abs=1e-9)
    space = configuration_space(world, 0.3)
    shrunk = room.buffer(-0.1, join_style="mitre")
    world_file = make_world_file(tmp_path / "w.geojson", shrunk, [box], [tuple(space.start)])
    exact = configuration_space(load_world(world_file), 0.3)
    assert space.free.symmetric_difference(exact.free).area < 0.05 * exact.free.area
    # the start is the free cell farthest from anything non-free
    assert space.free.covers(shapely.Point(space.start))


def test_map_server_start_can_be_given(tmp_path):
    path = _rasterise(shapely.box(0, 0, 4, 4), shapely.box(1.5, 1.5, 2.5, 2.5), 0.1, tmp_path)
    assert load_world(path, start=(0.6, 0.6)).start.coords[0] == (0.6, 0.6)


@pytest.mark.skipif(not WILLOW.exists(), reason="shared/maps/willow_garage not present")
def test_willow_garage_map():
    world = load_world(WILLOW)
    minx, miny, maxx, maxy = world.bounds
    assert maxx <= 58.4 + 1e-9 and maxy <= 52.6 + 1e-9 and minx >= 0 and miny >= 0
    space = configuration_space(world, 0.25)
    assert space.free.area > 100.0  # a building's worth of free space [m^2]
    assert space.constraint_length > 200.0


# -- bad input names the file, the field and the value -----------------------------------------


def _bad(tmp_path, data, name="bad.geojson"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def _collection(*features):
    return {"type": "FeatureCollection", "features": list(features)}


def _feature(role, geometry):
    return {"type": "Feature", "properties": {"role": role}, "geometry": geometry}


BOX = {"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]]}
START = {"type": "Point", "coordinates": [1, 1]}


@pytest.mark.parametrize(
    "data, field, fragment",
    [
        ("{not json", "file", "not valid JSON"),
        ({"type": "Feature"}, "type = 'Feature'", "FeatureCollection"),
        (_collection(_feature("door", BOX)), "features[0].properties.role = 'door'", "must be one of"),
        (_collection(_feature("start", START)), "features (role 'boundary') = 0", "exactly one boundary"),
        (_collection(_feature("boundary", BOX)), "features (role 'start') = 0", "exactly one start"),
        (_collection(_feature("boundary", BOX), _feature("start", START), _feature("start", START)),
         "features (role 'start') = 2", "exactly one start"),
        (_collection(_feature("boundary", BOX), _feature("start", {"type": "Point", "coordinates": [9, 9]})),
         "features[1].geometry.coordinates = [9.0, 9.0]", "outside the boundary"),
        (_collection(_feature("boundary", BOX), _feature("obstacle", {"type": "Polygon", "coordinates": [
            [[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5], [0.5, 0.5]]]}), _feature("start", START)),
         "features[2].geometry.coordinates = [1.0, 1.0]", "inside an obstacle"),
        (_collection(_feature("boundary", {"type": "Polygon", "coordinates": [
            [[0, 0], [4, 3], [4, 0], [0, 3], [0, 0]]]}), _feature("start", START)),
         "features[0].geometry = 'Polygon'", "Self-intersection"),
        (_collection(_feature("boundary", {"type": "Polygon", "coordinates": [
            [[0, 0], [1e9, 0], [1e9, 3], [0, 3], [0, 0]]]}), _feature("start", START)),
         "features[0].geometry.coordinates = 1000000000.0", "are the units metres"),
        (_collection(_feature("boundary", {"type": "Polygon", "coordinates": [
            [[0, 0], [float("nan"), 0], [4, 3], [0, 0]]]}), _feature("start", START)),
         "features[0].geometry.coordinates", "finite"),
        (_collection(_feature("boundary", START), _feature("start", START)),
         "features[0].geometry.type = 'Point'", "must be a Polygon"),
    ],
)
def test_bad_geojson_is_named(tmp_path, data, field, fragment):
    path = _bad(tmp_path, data)
    with pytest.raises(InputError) as caught:
        load_world(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: {field}"), message
    assert fragment in message
    assert "\n" not in message


@pytest.mark.parametrize(
    "yaml_text, field, fragment",
    [
        ("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n", "free_thresh", "missing"),
        ("image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
         "resolution = 'fine'", "finite number"),
        ("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 1.5\nfree_thresh: 0.2\n",
         "occupied_thresh = 1.5", "<= 1"),
        ("image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
         "image = 'missing.pgm'", "cannot read"),
        ("image: full.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
         "image = 'full.pgm'", "no free cell"),
    ],
)
def test_bad_map_server_yaml_is_named(tmp_path, yaml_text, field, fragment):
    Image.fromarray(np.zeros((10, 10), dtype=np.uint8)).save(tmp_path / "full.pgm")
    path = tmp_path / "map.yaml"
    path.write_text(yaml_text)
    with pytest.raises(InputError) as caught:
        load_world(path)
    assert str(caught.value).startswith(f"{path}: {field}"), str(caught.value)
    assert fragment in str(caught.value)


def test_unknown_environment_name():
    with pytest.raises(InputError, match="arguments: ENV = 'atlantis': not an environment name"):
        load_world("atlantis")


def test_unreadable_image_is_named(tmp_path):
    (tmp_path / "broken.pgm").write_bytes(b"P5\n this is not an image")
    path = tmp_path / "map.yaml"
    path.write_text("image: broken.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n")
    with pytest.raises(InputError, match=r"map.yaml: image = 'broken.pgm': cannot read the image"):
        load_world(path)


def test_cli_reports_a_bad_world_file_in_one_line(tmp_path, capsys):
    from cmaplib.cli import main

    path = tmp_path / "bad.geojson"
    path.write_text('{"type": "FeatureCollection", "features": [{"type": "Feature", '
                    '"properties": {"role": "wall"}, "geometry": null}]}')
    assert main(["identify", str(path)]) == 2
    err = capsys.readouterr().err
    assert err == f"cmap: error: {path}: features[0].properties.role = 'wall': must be one of " \
                  f"['boundary', 'obstacle', 'start']\n"
