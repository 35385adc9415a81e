"""Coverage (Eq. 9-10), precision and map size against hand-made models."""

import numpy as np
import pytest
import shapely

from cmaplib.evaluation.quality import constraint_samples, coverage_percent, occupancy_grid_bytes, precision_percent
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import LineSegment
from cmaplib.sim import World, configuration_space


@pytest.fixture
def room_space():
    world = World("room", shapely.box(0, 0, 4, 3), shapely.GeometryCollection(), shapely.Point(1, 1))
    return configuration_space(world, 0.5)  # constraints: the rectangle 0.5..3.5 x 0.5..2.5


def _lines_on(ring_coords):
    return tuple(LineSegment.from_points([a, b]) for a, b in zip(ring_coords[:-1], ring_coords[1:]))


def test_samples_are_uniform_along_each_ring(room_space):
    samples = constraint_samples(room_space.constraints, spacing=0.5)
    assert len(samples) == 20  # perimeter 10 m
    ring = room_space.free.exterior
    along = np.sort(shapely.line_locate_point(ring, shapely.points(samples)))
    np.testing.assert_allclose(np.diff(along), 0.5, atol=1e-12)


def test_perfect_model_covers_everything_and_empty_model_nothing(room_space):
    samples = constraint_samples(room_space.constraints, spacing=0.1)
    perfect = ConstraintModel(_lines_on(np.asarray(room_space.free.exterior.coords)), 0.002, 0.1)
    assert coverage_percent(perfect, samples, 0.01) == 100.0
    assert precision_percent(perfect, room_space.constraints, 0.01) == 100.0
    assert coverage_percent(ConstraintModel((), 0.002, 0.1), samples, 0.01) == 0.0


def test_perfect_model_of_curved_constraints():
    world = World("pillar", shapely.box(0, 0, 10, 10), shapely.Point(5, 5).buffer(1.0, quad_segs=32),
                  shapely.Point(1, 1))
    space = configuration_space(world, 0.5)
    lines = sum((_lines_on(np.asarray(r.coords)) for r in (space.free.exterior, *space.free.interiors)), ())
    samples = constraint_samples(space.constraints, spacing=0.05)
    assert coverage_percent(ConstraintModel(lines, 0.002, 0.1), samples, 0.01) == 100.0


def test_half_model_covers_its_share(room_space):
    # the two long sides (3 m each) of the 3 m x 2 m constraint rectangle: 6 of 10 m, plus the
    # eps = 1 cm of each short side next to the four corners: (6 + 4 * 0.01) / 10
    model = ConstraintModel((LineSegment.from_points([[0.5, 0.5], [3.5, 0.5]]),
                             LineSegment.from_points([[0.5, 2.5], [3.5, 2.5]])), 0.002, 0.1)
    samples = constraint_samples(room_space.constraints, spacing=0.01)
    assert coverage_percent(model, samples, 0.01) == pytest.approx(60.4, abs=0.15)


def test_precision_falls_for_a_false_join_across_a_passage():
    # two walls on y = 0 with a passage between x = 1 and x = 2; the model joins them across it
    constraints = shapely.MultiLineString([[(0, 0), (1, 0)], [(2, 0), (3, 0)]])
    joined = ConstraintModel((LineSegment.from_points([[0, 0], [3, 0]]),), 0.002, 0.1)
    assert precision_percent(joined, constraints, 0.01) == pytest.approx(100 * 2.02 / 3, abs=0.5)


def test_occupancy_grid_bytes():
    assert occupancy_grid_bytes((0, 0, 32, 23), 0.1) == 320 * 230
    assert occupancy_grid_bytes((0, 0, 32, 23), 0.01) == 3200 * 2300


def test_strtree_distances_equal_shapely_within_reach(room_space):
    from cmaplib.evaluation.quality import _distance_to

    points = shapely.points(np.random.default_rng(3).uniform(-1, 5, (300, 2)))
    exact = shapely.distance(room_space.constraints, points)
    reached = _distance_to(room_space.constraints, points, reach=0.3)
    assert (exact <= 0.3).sum() > 20 and (exact > 0.3).sum() > 20
    np.testing.assert_allclose(reached[exact <= 0.3], exact[exact <= 0.3], atol=1e-12)
    assert np.isinf(reached[exact > 0.3]).all()


def test_quality_report_shares_one_set_of_model_distances(room_space):
    from cmaplib.evaluation.quality import false_joins, quality_report

    rng = np.random.default_rng(5)
    lines = tuple(LineSegment.from_points(rng.uniform(0.4, 3.6, (2, 2))) for _ in range(6))
    model = ConstraintModel(_lines_on(np.asarray(room_space.free.exterior.coords))[:2] + lines, 0.002, 0.1)
    report = quality_report(model, room_space, 0.01)
    assert report["precision_percent"] == precision_percent(model, room_space.constraints, 0.01) < 100.0
    assert report["false_joins"] == false_joins(model, room_space.constraints, 0.01) >= 1


def test_false_joins_count_primitives_through_free_space():
    from cmaplib.evaluation.quality import false_joins

    constraints = shapely.MultiLineString([[(0, 0), (1, 0)], [(2, 0), (3, 0)]])
    joined = ConstraintModel((LineSegment.from_points([[0, 0], [3, 0]]),
                              LineSegment.from_points([[0, 0], [1, 0]])), 0.002, 0.1)
    assert false_joins(joined, constraints, 0.01) == 1
    assert false_joins(ConstraintModel((), 0.002, 0.1), constraints, 0.01) == 0


def test_a_runs_checkpoints_sharing_a_memo_measure_what_each_would_alone():
    # the memos keep what earlier checkpoints of the same stream measured; the numbers must be those
    # of a report computed from nothing, at every checkpoint (primitives come, change and go between them)
    from cmaplib import ConstraintIdentifier
    from cmaplib.evaluation.ground_truth import gap_report
    from cmaplib.evaluation.quality import quality_report
    from cmaplib.replication.experiment import RunSettings, simulate

    settings = RunSettings("fig2_false_join", points=600, seed=3, contact_model="exact")
    space = settings.space()
    stream = simulate(settings, space)
    identifier = ConstraintIdentifier(**settings.identifier_options())
    precision_memo, truth_memo, done, compared = {}, {}, 0, 0
    for checkpoint in (40, 80, 150, 151, 300, 450, 600):
        for i in range(done, checkpoint):
            identifier.partial_fit(stream.points[i], stream.directions[i], stream.paths[i])
        done = checkpoint
        model, points, directions = identifier.model_, stream.points[:checkpoint], stream.directions[:checkpoint]
        assert quality_report(model, space, 0.01, memo=precision_memo) == quality_report(model, space, 0.01)
        shared = gap_report(model, space, points, directions, 0.01, settings.primitives, memo=truth_memo)
        assert shared == gap_report(model, space, points, directions, 0.01, settings.primitives)
        assert set(precision_memo) == {id(p) for p in model.primitives}  # the memo keeps the current model's only
        compared += 1
    assert compared == 7 and 0 < model.m < 600


def test_the_reach_through_passages_by_hand_two_rooms_and_a_corridor():
    from cmaplib.evaluation.quality import passage_reach_percent
    from cmaplib.sim.world import world_from_grid

    # two 4 m rooms joined by a corridor 0.6 m wide and 1 m long; robot radius 0.1 m. In the configuration
    # space: rooms 3.8 m square, each less the corridor's mouth (0.6 m) plus two quarter circles of 0.1 m at it,
    # and the corridor's two walls, 0.4 m apart, 1 m long: 2 (15.2 - 0.6) + 4 (pi / 20) + 2 = 31.828 m
    free = np.zeros((60, 110), dtype=bool)
    free[10:50, 10:50] = free[10:50, 60:100] = free[27:33, 50:60] = True
    space = configuration_space(world_from_grid(free, 0.1), 0.1)
    assert space.constraints.length == pytest.approx(2 * 14.6 + 4 * np.pi / 20 + 2.0, rel=1e-3)
    for width in (0.0, 0.1, 0.39):  # the corridor passes
        assert passage_reach_percent(space, width) == pytest.approx(100.0, abs=1e-9)
    # wider than 0.4 m: the start's room and its mouth's quarter circles (46.85%), and at most a few cm of the
    # corridor's walls near the mouth (within sqrt(2) half-widths of the eroded room)
    room = 100.0 * (14.6 + 2 * np.pi / 20) / space.constraints.length
    for width in (0.41, 0.5, 1.0):
        assert room - 0.01 <= passage_reach_percent(space, width) <= room + 100.0 * 0.4 / space.constraints.length
    assert passage_reach_percent(space, 4.0) == 0.0  # (nothing of the free region is left)


def test_contact_reach_by_hand():
    from cmaplib.evaluation.quality import contact_reach_percent

    samples = np.column_stack([np.arange(10.0), np.zeros(10)])
    points = np.array([[0.0, 0.5], [5.0, 0.3]])
    # within 0.5 m: (0, 0) at exactly 0.5 and (5, 0) at 0.3; (4, 0) and (6, 0) are sqrt(1.09) = 1.044 m away
    assert contact_reach_percent(samples, points, 0.5) == pytest.approx(20.0)
    assert contact_reach_percent(samples, points, 0.49) == pytest.approx(10.0)
    assert contact_reach_percent(samples, points, 1.05) == pytest.approx(40.0)  # (1, 0): sqrt(1.25) = 1.118 m
    assert contact_reach_percent(samples, points, 1.2) == pytest.approx(50.0)
    assert contact_reach_percent(samples, np.empty((0, 2)), 1.0) == 0.0
