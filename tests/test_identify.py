"""The identifier (Eq. 6-7) against its literal reference, and its behaviour by hand."""

import numpy as np
import pytest
import shapely

from cmaplib import ConstraintIdentifier, f_err, reference_identifier
from cmaplib.sim.synthetic import points_on_curves


@pytest.mark.slow
@pytest.mark.parametrize("operations", list("ABCDE"))
@pytest.mark.parametrize("primitives", ["lines", "lines+arcs", "lines+arcs+cubics"])
def test_fast_path_makes_the_reference_choice_at_every_step(pillar_stream, operations, primitives):
    points, paths = pillar_stream
    assert len(points) >= 500
    kwargs = dict(primitives=primitives, operations=operations, record=True)
    fast = ConstraintIdentifier(**kwargs).fit(points, paths=paths)
    reference = reference_identifier(**kwargs).fit(points, paths=paths)
    assert [s.operation for s in fast.history_] == [s.operation for s in reference.history_]
    assert [s.forced_splits for s in fast.history_] == [s.forced_splits for s in reference.history_]
    assert [s.m for s in fast.history_] == [s.m for s in reference.history_]
    np.testing.assert_allclose([s.f_err for s in fast.history_], [s.f_err for s in reference.history_],
                               rtol=1e-12)
    # the stream exercises more than adding and joining
    chosen = {s.operation.split(":")[0] for s in fast.history_}
    assert {"add", "join_closest"} <= chosen
    if operations in "CDE":
        assert "merge_closest_two" in chosen


def test_f_err_cache_equals_the_literal_eq4(pillar_stream):
    points, paths = pillar_stream
    ident = ConstraintIdentifier().fit(points[:300], paths=paths[:300])
    assert ident.f_err_ == pytest.approx(f_err(ident.primitives_, 0.002, 0.1), rel=1e-12)


def test_every_point_is_assigned_exactly_once(pillar_stream):
    points, paths = pillar_stream
    ident = ConstraintIdentifier(primitives="lines+arcs").fit(points[:300], paths=paths[:300])
    assigned = np.vstack([p.points for p in ident.primitives_])
    assert sorted(map(tuple, assigned)) == sorted(map(tuple, points[:300]))
    assert ident.model_.m <= ident.n_points_ == 300


def test_a_noise_free_square_room_is_four_lines_and_corner_crumbs():
    room = shapely.box(0, 0, 4, 3)
    points, _ = points_on_curves(room, 400, noise=0.0, seed=3)
    ident = ConstraintIdentifier(primitives="lines+arcs+cubics").fit(points)
    assert set(ident.model_.counts_by_kind()) == {"line"}
    walls = [p for p in ident.primitives_ if p.length > 2.5]
    crumbs = [p for p in ident.primitives_ if p.length <= 2.5]
    assert len(walls) == 4
    for wall in walls:
        assert shapely.distance(room.exterior, shapely.points([wall.start, wall.end])).max() < 1e-9
        assert wall.residual < 1e-9
    # two points either side of a corner may make a short segment: that costs
    # beta * L / 2 < alpha, which is cheaper than two single-point primitives
    for crumb in crumbs:
        assert crumb.n_points <= 3 and crumb.length < 0.05


def test_vertical_wall_is_never_a_cubic():
    points = np.c_[np.full(60, 2.0), np.linspace(0, 3, 60)][np.random.default_rng(0).permutation(60)]
    ident = ConstraintIdentifier(primitives="lines+arcs+cubics").fit(points)
    assert "cubic" not in ident.model_.counts_by_kind()


def test_ties_go_to_the_first_listed_operation():
    ident = ConstraintIdentifier(record="candidates").partial_fit([1.0, 1.0])
    (step,) = ident.history_
    # every add variant makes a one-point primitive with err 0: f_err = alpha for all three
    assert step.candidates == {"add:line": 0.002, "add:arc": 0.002, "add:cubic": 0.002}
    assert step.operation == "add:line"


def test_recorded_candidates_hold_the_chosen_minimum(pillar_stream):
    points, _ = pillar_stream
    ident = ConstraintIdentifier(record="candidates").fit(points[:80])
    for step in ident.history_:
        assert step.candidates[step.operation] == pytest.approx(min(step.candidates.values()), abs=1e-9)
        assert step.f_err == pytest.approx(step.candidates[step.operation], abs=1e-12)


def test_forced_split_when_the_robot_drives_through_a_false_join():
    # two wall pieces on y = 0 with a 1 m passage between them, joined by a high alpha
    left = np.c_[np.linspace(0, 1, 11), np.zeros(11)]
    right = np.c_[np.linspace(2, 3, 11), np.zeros(11)]
    points = np.vstack([left, right])[np.random.default_rng(1).permutation(22)]
    ident = ConstraintIdentifier(alpha=0.5, beta=0.1, primitives="lines", operations="E").fit(points)
    assert len(ident.primitives_) == 1 and ident.primitives_[0].length == pytest.approx(3.0)
    # the robot drives from (1.5, 1) through the passage and is stopped at (1.5, -1)
    ident.partial_fit([1.5, -1.0], direction=[0, -1], path=[[1.5, 1.0], [1.5, -1.0]])
    assert ident.n_forced_splits_ == 1
    walls = sorted((p for p in ident.primitives_ if p.n_points > 1), key=lambda p: p.start.min())
    assert [(round(min(p.start[0], p.end[0]), 6), round(max(p.start[0], p.end[0]), 6)) for p in walls] == [
        (0.0, 1.0), (2.0, 3.0)]
    assert ident.model_.distance([[1.5, 0.0]])[0] > 0.4


def test_a_path_ending_at_the_primitive_does_not_force_a_split():
    points = np.c_[np.linspace(0, 3, 31), np.zeros(31)]
    ident = ConstraintIdentifier(primitives="lines").fit(points)
    ident.partial_fit([1.5, 0.004], direction=[0, -1], path=[[1.5, 2.0], [1.5, 0.004]])
    assert ident.n_forced_splits_ == 0


def test_same_stream_same_model(pillar_stream):
    points, paths = pillar_stream
    a = ConstraintIdentifier().fit(points[:200], paths=paths[:200])
    b = ConstraintIdentifier().fit(points[:200], paths=paths[:200])
    assert [p.params.tobytes() for p in a.primitives_] == [p.params.tobytes() for p in b.primitives_]


def test_fit_restarts_from_an_empty_model(pillar_stream):
    points, _ = pillar_stream
    ident = ConstraintIdentifier().fit(points[:50])
    ident.fit(points[:20])
    assert ident.n_points_ == 20 and ident.model_.n == 20


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"alpha": 0.0}, "parameters: alpha = 0.0: must be a finite number > 0"),
        ({"beta": -1.0}, "parameters: beta = -1.0: must be a finite number >= 0"),
        ({"eps": float("nan")}, "parameters: eps = nan: must be a finite number > 0"),
        ({"operations": "Z"}, "parameters: operations = 'Z': unknown operation set"),
        ({"primitives": "splines"}, "parameters: primitives = 'splines': unknown primitive set"),
    ],
)
def test_bad_parameters_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        ConstraintIdentifier(**kwargs).fit([[0.0, 0.0]])


def test_bad_point_is_named():
    with pytest.raises(ValueError, match=r"stream: point = \[inf, 0.0\]: need 2 finite coordinates"):
        ConstraintIdentifier().partial_fit([np.inf, 0.0])
    with pytest.raises(ValueError, match=r"stream: point = \[1.0, 2.0\]: need 3 finite coordinates"):
        ConstraintIdentifier(primitives="polygons", operations="table2").partial_fit([1.0, 2.0])
