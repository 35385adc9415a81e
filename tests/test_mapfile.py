"""Saved maps: GeoJSON round trips, evaluate, continue, the compact encoding, map_server export, bad files."""

import json

import numpy as np
import pytest
import shapely

from cmaplib.cli import main
from cmaplib.errors import InputError
from cmaplib.evaluation.quality import constraint_samples, coverage_percent
from cmaplib.formats.compact import compact_bytes, decode, encode
from cmaplib.formats.geojson import FORMAT_VERSION, read_map, write_map
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import PRIMITIVE_TYPES
from cmaplib.replication.experiment import RunSettings, run_identification
from cmaplib.sim import load_world


def _primitives(rng):
    """One primitive of every kind, and the degenerate ones (a point, a straight arc, a non-planar polygon)."""
    t = np.linspace(0.3, 2.4, 15)
    arc = np.c_[2 + 1.5 * np.cos(t), 1 + 1.5 * np.sin(t)] + rng.normal(0, 0.002, (15, 2))
    x = np.linspace(-1, 3, 20)
    cubic = np.c_[x, 0.1 * x ** 3 - 0.3 * x + 5]
    line = np.c_[np.linspace(0, 4, 10), 0.5 * np.linspace(0, 4, 10)] + rng.normal(0, 0.002, (10, 2))
    plane = np.c_[rng.uniform(0, 1, (12, 2)), np.zeros(12)] @ np.array([[1, 0, 0.2], [0, 1, 0.1], [0, 0, 1.0]])
    kinds = [("line", line), ("line", line[:1]), ("arc", arc), ("arc", line[:2]), ("cubic", cubic),
             ("polygon", plane), ("polygon_bounded", plane), ("polygon", plane[:2])]
    return [PRIMITIVE_TYPES[kind].from_points(points, np.ones_like(points)) for kind, points in kinds]


def _curve(primitive):
    """The 2-D primitive as a shapely geometry within 1e-6 m of it (a point when it has no length)."""
    vertices = primitive.polyline(1e-6)
    return shapely.Point(vertices[0]) if np.all(vertices == vertices[0]) else shapely.LineString(vertices)


@pytest.mark.parametrize("with_points", [False, True])
def test_every_kind_round_trips_bit_for_bit(tmp_path, rng, with_points):
    originals = _primitives(rng)
    for dimension in (2, 3):
        model = ConstraintModel(tuple(p for p in originals if p.dimension == dimension), alpha=0.01, beta=0.1)
        path = write_map(model, tmp_path / f"m{dimension}.geojson", eps=0.01, with_points=with_points)
        saved = read_map(path)
        assert [p.kind for p in saved.model.primitives] == [p.kind for p in model.primitives]
        queries = rng.uniform(-2, 6, (300, dimension))
        for a, b in zip(model.primitives, saved.model.primitives):
            assert a.params.tobytes() == b.params.tobytes()  # the parameters, to the bit
            assert a.distance(queries).tobytes() == b.distance(queries).tobytes()
            assert (a.length, a.n_points, a.residual) == (b.length, b.n_points, b.residual)
            assert b.error(0.1) == a.error(0.1)
            assert np.array_equal(b.points, a.points) if with_points else b.points.shape == (0, dimension)
        assert saved.f_err == model.f_err and saved.with_points is with_points  # (as written)
        assert saved.model.f_err == pytest.approx(model.f_err, rel=1e-12)  # (from the points, or the residuals)
        assert json.loads(path.read_text())["format_version"] == FORMAT_VERSION


def test_geometry_is_within_a_tenth_of_eps_and_strict_json(tmp_path, rng):
    model = ConstraintModel(tuple(p for p in _primitives(rng) if p.dimension == 2), alpha=0.01, beta=0.1)
    eps = 0.01
    text = write_map(model, tmp_path / "m.geojson", eps=eps).read_text()
    document = json.loads(text, parse_constant=lambda name: pytest.fail(f"non-strict JSON constant {name}"))
    for primitive, feature in zip(model.primitives, document["features"]):
        drawn = shapely.geometry.shape(feature["geometry"])
        assert feature["geometry"]["type"] == "LineString"
        # within eps / 10 of the primitive both ways (the primitive itself: its polyline within 1e-6)
        assert shapely.hausdorff_distance(drawn, _curve(primitive)) <= eps / 10
    assert "Infinity" not in text and '"inf"' in text  # the straight arc's radius


def test_the_car_polygon_is_a_geojson_polygon_with_z(tmp_path, rng):
    polygon = [p for p in _primitives(rng) if p.kind == "polygon" and p.is_planar][0]
    document = json.loads(write_map(ConstraintModel((polygon,), 0.01, 0.1), tmp_path / "p.geojson").read_text())
    ring = document["features"][0]["geometry"]["coordinates"][0]
    assert document["features"][0]["geometry"]["type"] == "Polygon" and ring[0] == ring[-1]
    assert np.allclose(np.asarray(ring[:-1]), polygon.vertices)  # x, y and z = theta / 2
    assert document["dimension"] == 3


def test_evaluate_reports_what_identify_reported(tmp_path, capsys):
    path = tmp_path / "m.geojson"
    assert main(["identify", "nmah", "--points", "400", "--alpha", "0.01", "--contact-model", "exact", "--json",
                 "--map-out", str(path)]) == 0
    identified = json.loads(capsys.readouterr().out)
    assert main(["evaluate", "nmah", str(path), "--json"]) == 0
    evaluated = json.loads(capsys.readouterr().out)
    for key in ("primitives", "primitives_by_type", "coverage_percent", "precision_percent", "false_joins",
                "map_bytes", "map_bytes_ours", "map_bytes_compact", "f_err", "samples", "single_points"):
        assert evaluated[key] == identified[key], key


def test_continue_equals_the_uninterrupted_run(tmp_path, capsys):
    stream = tmp_path / "s.csv"
    assert main(["simulate", "aaai1994", "--points", "700", "--seed", "4", "--out", str(stream)]) == 0
    capsys.readouterr()
    whole, first, rest = (tmp_path / f"{n}.geojson" for n in ("whole", "first", "rest"))
    common = ["--replay", str(stream), "--alpha", "0.01", "--json"]
    assert main(["identify", "aaai1994", *common, "--map-out", str(whole)]) == 0
    assert main(["identify", "aaai1994", *common, "--points", "300", "--map-out", str(first), "--with-points"]) == 0
    assert main(["identify", "aaai1994", *common, "--continue", str(first), "--map-out", str(rest)]) == 0
    outputs = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [o["points"] for o in outputs] == [700, 300, 700]  # --replay: the whole stream unless --points
    a, b = (json.loads(p.read_text()) for p in (whole, rest))
    parameters = [[f["properties"]["parameters"] for f in d["features"]] for d in (a, b)]
    assert parameters[0] == parameters[1]
    assert a["f_err"] == b["f_err"] and outputs[0]["coverage_percent"] == outputs[2]["coverage_percent"]


def test_continue_needs_the_points_and_the_same_alpha(tmp_path, capsys):
    stream = tmp_path / "s.csv"
    assert main(["simulate", "aaai1994", "--points", "100", "--out", str(stream)]) == 0
    bare, full = tmp_path / "bare.geojson", tmp_path / "full.geojson"
    assert main(["identify", "aaai1994", "--replay", str(stream), "--points", "50", "--map-out", str(bare)]) == 0
    assert main(["identify", "aaai1994", "--replay", str(stream), "--points", "50", "--map-out", str(full),
                 "--with-points"]) == 0
    capsys.readouterr()
    assert main(["identify", "aaai1994", "--replay", str(stream), "--continue", str(bare)]) == 2
    assert "--with-points" in capsys.readouterr().err
    assert main(["identify", "aaai1994", "--replay", str(stream), "--continue", str(full), "--alpha", "0.01"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(full) in err and "alpha" in err


def test_compact_decoding_is_within_a_quarter_of_eps_and_keeps_the_coverage():
    eps = 0.01
    for environment, points in (("aaai1994", 1500), ("nmah", 1500)):
        settings = RunSettings(environment, points=points, alpha=eps, contact_model="exact")
        rows, identifier, _ = run_identification(settings)
        model = identifier.model_
        data = encode(model, eps / 4)
        decoded = decode(data)
        assert len(data) == compact_bytes(model, eps) == rows[-1]["map_bytes_compact"]
        assert len(data) <= rows[-1]["map_bytes"] / 4  # the goal: a quarter of the paper's accounting
        assert [p.kind for p in decoded.primitives] == [p.kind for p in model.primitives]
        for original, copy in zip(model.primitives, decoded.primitives):  # each within eps / 4 of the other
            assert shapely.hausdorff_distance(_curve(original), _curve(copy)) <= eps / 4
        samples = constraint_samples(settings.space().constraints, settings.sample_spacing)
        before, after = model.distance(samples), decoded.distance(samples)
        flipped = (before < eps) != (after < eps)
        # the coverage changes only where a sample lies within the quantisation of eps
        assert np.all(np.abs(before[flipped] - eps) <= eps / 4)
        assert abs(coverage_percent(model, samples, eps) - coverage_percent(decoded, samples, eps)) \
            <= 100.0 * flipped.sum() / len(samples) + 1e-9


def test_compact_bad_bytes_are_input_errors():
    with pytest.raises(InputError, match="magic"):
        decode(b"NOPE" + bytes(40))
    model = ConstraintModel((PRIMITIVE_TYPES["line"].from_points([[0, 0], [1, 0]]),), 0.01, 0.1)
    data = encode(model, 0.0025)
    with pytest.raises(InputError, match="body"):
        decode(data[:-3])


def test_the_exported_grid_of_a_square_room_loads_back_as_its_free_region(tmp_path, capsys):
    corners = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.5), (0.0, 1.5), (0.0, 0.0)]
    walls = []
    for (x0, y0), (x1, y1) in zip(corners[:-1], corners[1:]):
        points = np.c_[np.linspace(x0, x1, 30), np.linspace(y0, y1, 30)]
        outward = np.array([y1 - y0, x0 - x1]) / np.hypot(x1 - x0, y1 - y0)  # (counter-clockwise: right is out)
        walls.append(PRIMITIVE_TYPES["line"].from_points(points, np.tile(outward, (30, 1))))
    path = write_map(ConstraintModel(tuple(walls), 0.01, 0.1), tmp_path / "room.geojson", eps=0.01)
    resolution = 0.05
    assert main(["export", str(path), "--map-server", str(tmp_path / "ros.yaml"),
                 "--resolution", str(resolution)]) == 0
    assert "zero inflation" in (tmp_path / "ros.yaml").read_text()
    world = load_world(str(tmp_path / "ros.yaml"))
    square = shapely.box(0, 0, 2, 1.5)
    # the free cells are those inside the walls, less the walls' own cells: within one cell of the square
    free = world.boundary
    assert free.within(square) and square.buffer(-resolution).within(free.buffer(1e-9))
    assert (tmp_path / "ros.pgm").read_bytes().startswith(b"P5")


@pytest.mark.parametrize("content, field", [
    (b"\x89PNG\r\n\x1a\n\x00\x00", "file"),
    ("not json at all", "file"),
    ('{"type": "FeatureCollection", "features": []}', "format"),
    ('{"type": "FeatureCollection", "format": "cmaplib-map", "format_version": 99, "features": []}',
     "format_version"),
    ('{"type": "Feature"}', "type"),
])
def test_bad_map_files_exit_2_with_one_line(tmp_path, capsys, content, field):
    path = tmp_path / "bad.geojson"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    assert main(["evaluate", "nmah", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"cmap: error: {path}: {field}")


@pytest.mark.parametrize("edit, field", [
    (lambda f: f["properties"].update(kind="spline"), "features[0].properties.kind"),
    (lambda f: f["properties"]["parameters"].pop("normal"), "features[0].properties.parameters.normal"),
    (lambda f: f["properties"]["parameters"].update(start=[1.0]), "features[0].properties.parameters.start"),
    (lambda f: f["properties"]["parameters"].update(n_points="many"), "features[0].properties.parameters.n_points"),
])
def test_bad_features_name_the_feature_and_field(tmp_path, capsys, edit, field):
    model = ConstraintModel((PRIMITIVE_TYPES["line"].from_points([[0, 0], [1, 0]]),), 0.01, 0.1)
    path = write_map(model, tmp_path / "m.geojson", eps=0.01, robot_radius=0.5)
    document = json.loads(path.read_text())
    edit(document["features"][0])
    path.write_text(json.dumps(document))
    assert main(["export", str(path), "--map-server", str(tmp_path / "x.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"cmap: error: {path}: {field}")


def test_a_polygon_without_a_plane_has_no_corners_and_a_planar_one_needs_three(tmp_path, rng):
    flat, planar = _primitives(rng)[-1], _primitives(rng)[-3]
    assert (flat.is_planar, flat.state()["corners"].shape, planar.is_planar) == (False, (0, 2), True)
    path = write_map(ConstraintModel((planar, flat), 0.01, 0.1), tmp_path / "m.geojson", eps=0.01)
    assert read_map(path).model.primitives[1].state()["corners"].shape == (0, 2)
    document = json.loads(path.read_text())
    document["features"][0]["properties"]["parameters"]["corners"] = []
    path.write_text(json.dumps(document))
    with pytest.raises(InputError, match=r"features\[0\]\.properties\.parameters\.corners = 0: a planar polygon needs"):
        read_map(path)
