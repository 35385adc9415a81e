"""The car's constraint pieces, the ground-truth model of its points and the coverage ceiling (issue 32)."""

import numpy as np
import pytest
import shapely

from cmaplib.evaluation.ground_truth3d import (
    GAP_KEYS_3D,
    _fits,
    contact_pieces,
    false_joins,
    ground_truth_model_3d,
    piece_name,
    theta_strips,
    wall_features,
)
from cmaplib.method.model import ConstraintModel, f_err
from cmaplib.method.primitives import PlanarPolygon
from cmaplib.replication.experiment import RunSettings, run_identification
from cmaplib.sim import load_world
from cmaplib.sim.car import _corners
from cmaplib.sim.cspace3d import constraint_surface_samples
from cmaplib.sim.world import World


def _room(obstacles=None):
    return World("room", shapely.box(0, 0, 2, 2), obstacles or shapely.Polygon(), shapely.Point(1, 1))


def _feature_distance(world, configuration, name):
    """Distance between the named robot feature and the named wall feature, by shapely (the oracle)."""
    edges, vertices = wall_features(world)
    corners = _corners(*configuration, 0.4, 0.2)
    if name[0] == "corner":
        return shapely.distance(shapely.Point(corners[name[1]]), shapely.LineString(edges[name[2]].reshape(2, 2)))
    side = shapely.LineString([corners[name[1]], corners[(name[1] + 1) % 4]])
    return shapely.distance(side, shapely.Point(vertices[name[2]]))


def test_a_front_corner_on_the_right_wall_by_hand():
    world = _room()
    theta = 0.1  # turned left: the front right corner (index 3) is the rightmost
    x = 2.0 - (0.2 * np.cos(theta) + 0.1 * np.sin(theta))
    (piece,) = contact_pieces(world, [[x, 1.0, theta]])
    kind, corner, edge = piece_name(world, piece)
    edges, _ = wall_features(world)
    assert (kind, corner) == ("corner", 3)
    assert edges[edge, 0] == edges[edge, 2] == 2.0  # the wall x = 2


def test_a_side_on_an_obstacle_vertex_by_hand():
    diamond = shapely.Polygon([(1.0, 0.9), (1.1, 1.0), (1.0, 1.1), (0.9, 1.0)])
    world = _room(diamond)
    (piece,) = contact_pieces(world, [[1.0, 0.8, 0.0]])  # its left side (y = 0.9) on the diamond's lowest vertex
    kind, side, vertex = piece_name(world, piece)
    _, vertices = wall_features(world)
    assert (kind, side) == ("side", 0)
    np.testing.assert_array_equal(vertices[vertex], [1.0, 0.9])


def test_collinear_segments_are_one_edge():
    world = World("room", shapely.Polygon([(0, 0), (1, 0), (2, 0), (2, 2), (0, 2)]), shapely.Polygon(),
                  shapely.Point(1, 1))
    edges, vertices = wall_features(world)
    assert len(edges) == 4 and len(vertices) == 4


def test_every_surface_sample_touches_its_piece():
    world = load_world("room3dof")
    samples = constraint_surface_samples(world, slices=12)
    configurations = samples / [1.0, 1.0, 0.5]
    pieces = contact_pieces(world, configurations)
    distances = [_feature_distance(world, c, piece_name(world, p)) for c, p in zip(configurations[::7], pieces[::7])]
    assert max(distances) < 1e-9


def _sinusoid_piece(n, rng):
    """Points of a corner piece of the wall x = 0: x = |c| cos(theta + phi), in (x, y, theta / 2)."""
    theta = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    y = rng.uniform(0.3, 1.7, n)
    x = np.hypot(0.2, 0.1) * np.cos(theta + np.arctan2(0.1, 0.2))
    return np.c_[x, y, theta / 2]


def _fewest_strips(points, eps):
    """The fewest consecutive (theta-ordered) strips that each fit, by dynamic programming over every cut."""
    order = np.argsort(points[:, 2], kind="stable")
    best = [0] + [np.inf] * len(order)
    for end in range(1, len(order) + 1):
        best[end] = min(best[start] + 1 for start in range(end) if _fits(points[order[start:end]], eps))
    return best[-1]


def test_theta_strips_are_the_fewest_but_for_one():
    """The greedy cut against the fewest (dynamic programming): measured, 18 of 20 equal, the others one more."""
    counts = []
    for seed in range(20):
        points = _sinusoid_piece(60, np.random.default_rng(seed))
        strips = theta_strips(points, 0.01)
        assert sorted(np.concatenate(strips).tolist()) == list(range(60))
        assert all(_fits(points[s], 0.01) for s in strips)
        counts.append((len(strips), _fewest_strips(points, 0.01)))
    extra = [greedy - fewest for greedy, fewest in counts]
    assert min(extra) == 0 and max(extra) <= 1 and extra.count(0) == 18


def test_a_plane_is_one_strip():
    rng = np.random.default_rng(3)
    points = np.c_[rng.uniform(0, 1, 40), rng.uniform(0, 1, 40), np.zeros(40)] @ np.array(
        [[1, 0, 0], [0, 0.6, 0.8], [0, -0.8, 0.6]])
    assert len(theta_strips(points, 1e-9)) == 1


def test_false_joins_by_hand():
    rng = np.random.default_rng(4)
    points = rng.uniform(0, 1, (9, 3))
    owner = np.array([0, 0, 0, 1, 1, 1, 1, 2, 2])
    model = ConstraintModel((PlanarPolygon.from_points(points[:3]), PlanarPolygon.from_points(points[2:6]),
                             PlanarPolygon.from_points(points[7:])), 0.01, 0.1)
    assert false_joins(model, points, owner) == 1  # the second: rows 2-5 are pieces 0 and 1


@pytest.fixture(scope="module")
def car_run():
    settings = RunSettings("room3dof", points=400, dof=3, primitives="polygons", operations="table2", alpha=0.01)
    rows, identifier, stream = run_identification(settings)
    return settings, rows[-1], identifier, stream


def test_a_3d_run_reports_the_ground_truth(car_run):
    _, row, _, _ = car_run
    assert set(GAP_KEYS_3D) <= set(row)
    assert all(row[k] is not None for k in GAP_KEYS_3D if k != "truth_map_bytes")
    assert 0 < row["pieces_reached"] and 0 <= row["false_joins"] <= row["primitives"]


def test_the_ground_truth_f_err_is_its_models_literal_eq4(car_run):
    settings, row, identifier, stream = car_run
    points = settings.space().to_identification(stream.points)
    owner = contact_pieces(settings.world(), stream.points)
    kept, single, _ = ground_truth_model_3d(points, stream.directions, owner, settings.eps, settings.alpha,
                                            settings.beta, settings.primitives)
    model = list(kept) + [PlanarPolygon.from_points(points[i:i + 1]) for i in single]
    assert len(model) == row["truth_primitives"]
    assert row["truth_f_err"] == pytest.approx(f_err(model, settings.alpha, settings.beta), rel=1e-12)
    assert sum(p.n_points for p in model) == len(points)  # every point once
    row_of = {p.tobytes(): k for k, p in enumerate(np.ascontiguousarray(points))}
    for polygon in kept:  # each on one piece, its plane within eps of its points
        assert len({owner[row_of[q.tobytes()]] for q in np.ascontiguousarray(polygon.points)}) == 1
        assert polygon.plane_distance(polygon.points).max() <= settings.eps
