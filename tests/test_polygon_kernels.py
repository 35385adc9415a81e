"""The polygon's compiled arithmetic against independent oracles: numpy's SVD, shapely's hull, scipy's pdist."""

import json

import numpy as np
import pytest
import shapely
from scipy.spatial.distance import pdist

from cmaplib.formats.geojson import read_map, write_map
from cmaplib.geometry.hull import convex_hull_2d
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import BoundedPlanarPolygon, PlanarPolygon
from cmaplib.method.primitives.polygon_kernels import farthest_pair_3d, fit_plane, polygon_distances


def _slab(rng, n, thickness=0.01):
    """Points near a tilted plane, as a wall piece's constrained points lie."""
    flat = np.c_[rng.uniform(-1, 1, (n, 2)), rng.normal(0, thickness, n)]
    rotation = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    return flat @ rotation + rng.uniform(-2, 2, 3)


@pytest.mark.parametrize("seed", range(5))
def test_the_plane_is_the_svds(seed):
    points = _slab(np.random.default_rng(seed), 50)
    centroid, normal, axes, planar = fit_plane(points)
    vt = np.linalg.svd(points - points.mean(axis=0))[2]
    assert planar
    np.testing.assert_allclose(centroid, points.mean(axis=0), rtol=0, atol=1e-14)
    assert abs(abs(normal @ vt[2]) - 1.0) < 1e-12 and abs(abs(axes[0] @ vt[0]) - 1.0) < 1e-12
    assert np.linalg.det(np.vstack([axes, normal])) == pytest.approx(1.0, abs=1e-12)  # right-handed


def test_collinear_points_span_no_plane():
    line = np.outer(np.linspace(0, 1, 7), [1.0, 2.0, 0.5])
    assert not fit_plane(line)[3]
    assert not fit_plane(line[:2])[3]


@pytest.mark.parametrize("seed", range(6))
def test_the_hull_is_shapelys(seed):
    rng = np.random.default_rng(seed)
    flat = rng.uniform(0, 1, (40, 2))
    if seed % 2:  # duplicates and points on the hull's edges, where collinear vertices must go
        flat = np.vstack([flat, flat[:5], [[0, 0], [0.5, 0], [1, 0], [1, 1], [0, 1], [0, 0.5]]])
    hull = flat[convex_hull_2d(flat)]
    expected = np.asarray(shapely.convex_hull(shapely.multipoints(flat)).exterior.coords)[:-1]
    assert sorted(map(tuple, hull)) == sorted(map(tuple, expected))
    assert shapely.Polygon(hull).exterior.is_ccw


@pytest.mark.parametrize("seed", range(6))
def test_the_farthest_pair_is_pdists(seed):
    rng = np.random.default_rng(seed)
    points = _slab(rng, 80) if seed < 3 else np.array(  # a grid: many pairs tie
        [[x, y, 0.0] for x in range(4) for y in range(3)], dtype=float)
    i, j, length = farthest_pair_3d(points)
    distances = pdist(points)
    flat = int(np.argmax(distances))
    pairs = [(a, b) for a in range(len(points)) for b in range(a + 1, len(points))]
    assert (i, j) == pairs[flat]  # the first of the ties in pdist's order
    assert length == distances[flat]  # to the bit


@pytest.mark.parametrize("seed", range(4))
def test_the_polygon_distance_is_shapelys(seed):
    rng = np.random.default_rng(seed)
    polygon = PlanarPolygon.from_points(_slab(rng, 30))
    queries = rng.uniform(-3, 3, (200, 3))
    height = (queries - polygon.centroid) @ polygon.normal
    in_plane = shapely.distance(polygon.hull2d, shapely.points((queries - polygon.centroid) @ polygon.axes.T))
    np.testing.assert_allclose(polygon.polygon_distance(queries), np.hypot(height, in_plane), rtol=1e-12, atol=1e-14)
    corners = np.ascontiguousarray(np.asarray(polygon.hull2d.exterior.coords)[:-1])
    assert polygon_distances(queries, polygon.centroid, polygon.normal, polygon.axes, corners).shape == (200,)


def test_the_normal_points_to_the_constrained_side():
    rng = np.random.default_rng(7)
    points = np.c_[rng.uniform(0, 1, (20, 2)), np.zeros(20)]
    up = PlanarPolygon.from_points(points, np.tile([0.0, 0.0, 1.0], (20, 1)))
    down = PlanarPolygon.from_points(points, np.tile([0.0, 0.0, -1.0], (20, 1)))
    assert up.normal[2] == 1.0 and down.normal[2] == -1.0
    for polygon in (up, down):  # the frame right-handed, the vertices the hull of the points, counter-clockwise
        assert np.linalg.det(np.vstack([polygon.axes, polygon.normal])) == pytest.approx(1.0)
        assert polygon.hull2d.exterior.is_ccw
        assert shapely.Polygon(polygon.vertices[:, :2]).area == pytest.approx(
            shapely.convex_hull(shapely.multipoints(points[:, :2])).area)


def test_a_map_saved_with_the_hull_as_wkb_still_reads(tmp_path):
    rng = np.random.default_rng(8)
    model = ConstraintModel((BoundedPlanarPolygon.from_points(_slab(rng, 25)),), 0.01, 0.1)
    path = tmp_path / "map.geojson"
    write_map(model, path, eps=0.01)
    document = json.loads(path.read_text())
    parameters = document["features"][0]["properties"]["parameters"]
    corners = np.array(parameters.pop("corners"), dtype=float)
    parameters["hull2d"] = {"wkb": shapely.to_wkb(shapely.Polygon(corners), hex=True)}  # as older maps saved it
    path.write_text(json.dumps(document))
    (polygon,) = read_map(path).model.primitives
    queries = rng.uniform(-3, 3, (50, 3))
    np.testing.assert_array_equal(polygon.distance(queries), model.primitives[0].distance(queries))
