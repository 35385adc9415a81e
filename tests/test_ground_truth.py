"""The constraint pieces, the ground-truth assignment model and the coverage ceiling (evaluation.pieces,
evaluation.ground_truth, evaluation.ceiling)."""

import numpy as np
import pytest
import shapely

from cmaplib.evaluation.ceiling import coverage_ceiling_percent
from cmaplib.evaluation.ground_truth import gap_report, ground_truth_model
from cmaplib.evaluation.pieces import assign_points, constraint_pieces
from cmaplib.evaluation.quality import constraint_samples
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import ArcSegment, LineSegment
from cmaplib.replication.experiment import RunSettings, simulate
from cmaplib.sim import configuration_space
from cmaplib.sim.world import World

ALPHA, BETA, EPS = 0.002, 0.1, 0.01


def _space(boundary, obstacles=None, start=(1.0, 1.0), radius=0.5):
    obstacles = shapely.GeometryCollection() if obstacles is None else obstacles
    return configuration_space(World("hand", boundary, obstacles, shapely.Point(start)), radius)


@pytest.fixture(scope="module")
def square():
    """A 4 m square room: for a robot of radius 0.5 m, the constraint is the square 0.5 .. 3.5."""
    return _space(shapely.box(0, 0, 4, 4))


def _wall_points(count, x0=1.0, x1=3.0):
    """``count`` exact contacts on each of the four constraint lines, between x0 and x1 along each."""
    s = np.linspace(x0, x1, count)
    low, high = np.full(count, 0.5), np.full(count, 3.5)
    return np.vstack([np.c_[s, low], np.c_[high, s], np.c_[s, high], np.c_[low, s]])


def test_a_square_room_is_four_line_pieces(square):
    pieces = constraint_pieces(square)
    assert [p.kind for p in pieces] == ["line"] * 4
    assert [p.line.length for p in pieces] == pytest.approx([3.0] * 4, abs=1e-12)
    assert len({p.feature for p in pieces}) == 4


def test_dense_points_on_the_walls_give_four_lines_whose_f_err_is_computed_by_hand(square):
    points = _wall_points(11)
    model = ground_truth_model(square, points, alpha=ALPHA, beta=BETA)
    assert model.m == 4
    assert all(isinstance(p, LineSegment) and p.n_points == 11 for p in model.primitives)
    # each line: points on it exactly (residual 0), length 2 m, 11 points: err = 0.1 * 2 / 11 (Eq. 3)
    assert model.f_err == pytest.approx(4 * (BETA * 2.0 / 11) + 4 * ALPHA, abs=1e-12)
    # the library's primitive: its distance is shapely's
    line = model.primitives[0]
    query = np.array([[2.0, 1.7], [0.0, 0.0], [5.0, 0.4]])
    expected = shapely.distance(line.geometry, shapely.points(query))
    np.testing.assert_allclose(line.distance(query), expected, atol=1e-12)


def test_sparse_points_on_one_wall_stay_single(square):
    points = np.array([[1.0, 0.5], [3.0, 0.5]])
    # one line: err = 0.1 * 2 / 2 = 0.1, plus alpha, against 2 alpha as single points
    model = ground_truth_model(square, points, alpha=ALPHA, beta=BETA)
    assert model.m == 2 and all(p.n_points == 1 for p in model.primitives)
    assert model.f_err == pytest.approx(2 * ALPHA, abs=1e-15)
    report = gap_report(ConstraintModel((), ALPHA, BETA), square, points, None, EPS, "lines")
    assert report["truth_single_points"] == 2 and report["pieces_reached"] == 1


def test_the_coverage_ceiling_of_a_hand_stream(square):
    points = np.array([[1.0, 0.5], [1.7, 0.5], [2.5, 0.5], [3.5, 2.0]])  # three on the bottom wall, one on the right
    samples = constraint_samples(square.constraints)
    # the bottom and right pieces are neighbours, both reached: one run from (1, 0.5) round the corner to (3.5, 2),
    # grown by eps at both ends; the top and left pieces (3 m, no points) cut the ring
    run = shapely.LineString([(1.0 - EPS, 0.5), (3.5, 0.5), (3.5, 2.0 + EPS)])
    expected = 100.0 * np.mean(shapely.distance(run, shapely.points(samples)) < EPS)
    assert coverage_ceiling_percent(square, points, EPS, samples) == pytest.approx(expected, abs=1e-12)
    # 24 samples every 0.5 m of the 12 m ring, 0.25 m in: x = 1.25 .. 3.25 on the bottom, y = 0.75 .. 1.75 on the right
    assert expected == pytest.approx(100 * 8 / 24)


def test_a_box_obstacle_gives_lines_and_quarter_arcs_about_its_corners():
    space = _space(shapely.box(0, 0, 10, 10), shapely.box(4, 4, 6, 6))
    pieces = constraint_pieces(space)
    arcs = [p for p in pieces if p.kind == "arc"]
    assert len(pieces) == 4 + 8 and len(arcs) == 4
    corners = {tuple(c) for c in [(4, 4), (6, 4), (6, 6), (4, 6)]}
    for arc in arcs:
        coords = np.asarray(arc.line.coords)
        centre = min(corners, key=lambda c: np.hypot(*(coords[0] - c)))
        np.testing.assert_allclose(np.hypot(*(coords - centre).T), 0.5, atol=1e-9)
        assert arc.line.length == pytest.approx(np.pi / 4, rel=1e-3)  # a quarter circle of radius 0.5


def test_a_polygonal_circle_is_one_arc_piece_and_its_points_one_arc():
    island = shapely.Point(5, 5).buffer(2.0, quad_segs=32)  # a 128-gon, as the museum's round walls are drawn
    space = _space(shapely.box(0, 0, 10, 10), island)
    pieces = constraint_pieces(space)
    round_pieces = [p for p in pieces if p.kind == "arc"]
    assert len(round_pieces) == 1 and round_pieces[0].closed
    angles = np.linspace(0.3, 2.5, 40)
    points = np.array([5, 5]) + 2.5 * np.c_[np.cos(angles), np.sin(angles)]
    model = ground_truth_model(space, points, alpha=ALPHA, beta=BETA, primitives="lines+arcs")
    assert model.m == 1 and isinstance(model.primitives[0], ArcSegment)
    assert model.primitives[0].radius == pytest.approx(2.5, abs=1e-3)
    # without arcs in the primitive set the piece is priced as a line
    lines = ground_truth_model(space, points, alpha=ALPHA, beta=BETA, primitives="lines")
    assert all(isinstance(p, LineSegment) for p in lines.primitives)


def test_points_go_to_the_piece_of_the_nearest_constraint_segment(square):
    pieces = constraint_pieces(square)
    points = np.array([[2.0, 0.51], [3.49, 2.0], [2.0, 3.4], [0.6, 2.0]])
    owner = assign_points(pieces, points)
    nearest = [int(np.argmin([shapely.distance(p.line, shapely.Point(x)) for p in pieces])) for x in points]
    assert owner.tolist() == nearest and len(set(nearest)) == 4


def test_the_museum_round_walls_are_arc_pieces():
    space = RunSettings("nmah").space()
    pieces = constraint_pieces(space)
    closed = [p for p in pieces if p.closed]
    # the island of radius 2 m about (40, 8): one closed arc at 2.5 m
    island = [p for p in closed if np.allclose(np.asarray(p.line.centroid.coords)[0], (40, 8), atol=1e-2)]
    assert len(island) == 1 and island[0].kind == "arc"
    coords = np.asarray(island[0].line.coords)
    np.testing.assert_allclose(np.hypot(*(coords - (40, 8)).T), 2.5, atol=2e-3)


def test_the_aaai1994_exact_stream_ground_truth_model():
    """The numbers of an independent script over the same stream (the issue that asked for this module)."""
    settings = RunSettings("aaai1994", points=4000, contact_model="exact")
    space = settings.space()
    stream = simulate(settings, space)
    model = ground_truth_model(space, stream.points, stream.directions, ALPHA, BETA)
    assert model.m == 204
    assert model.f_err == pytest.approx(1.305, abs=5e-4)
    assert model.n == 4000


def test_the_truth_coverage_is_eq_9_of_the_truth_model(square):
    from cmaplib.evaluation.quality import coverage_percent

    rng = np.random.default_rng(3)
    points = np.vstack([_wall_points(6), rng.uniform(0.5, 3.5, (5, 2)) * [1, 0] + [0, 0.5]])
    report = gap_report(ConstraintModel((), ALPHA, BETA), square, points, None, EPS, "lines")
    truth = ground_truth_model(square, points, alpha=ALPHA, beta=BETA, primitives="lines")
    assert report["truth_coverage_percent"] == coverage_percent(truth, constraint_samples(square.constraints), EPS)
    assert report["truth_f_err"] == truth.f_err and report["truth_primitives"] == truth.m


@pytest.mark.parametrize("first, last", [(0.3, 2.5), (5.0, 2 * np.pi + 1.0)])  # the second runs over the ring's seam
def test_the_ceiling_of_a_closed_piece_leaves_out_its_largest_gap(first, last):
    # (a gap of more than half the ring: less than half, an arc whose own largest gap lies elsewhere spans it)
    island = shapely.Point(5, 5).buffer(2.0, quad_segs=32)
    space = _space(shapely.box(0, 0, 10, 10), island)
    angles = np.linspace(first, last, 30)
    points = np.array([5, 5]) + 2.5 * np.c_[np.cos(angles), np.sin(angles)]
    samples = constraint_samples(space.constraints)
    on_island = np.abs(np.hypot(*(samples - 5).T) - 2.5) < 0.01
    angle = np.mod(np.arctan2(samples[:, 1] - 5, samples[:, 0] - 5) - first, 2 * np.pi)
    within = on_island & (angle <= last - first)
    percent = coverage_ceiling_percent(space, points, EPS, samples)
    # the samples of the island between the extreme points, give or take the one at each end
    assert abs(percent * len(samples) / 100 - within.sum()) <= 2
    assert within.sum() > 10
