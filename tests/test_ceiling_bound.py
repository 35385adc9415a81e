"""The coverage ceiling bounds what a model of the same points covers (evaluation.ceiling, ground_truth3d).

Hand cases computed with shapely, then random streams: the greedy, refined and
ground-truth models never cover more than the ceiling, and the shares of a
difference to the paper's coverage add up to it with the ceiling's two
non-negative.
"""

import numpy as np
import pytest
import shapely
import shapely.ops
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cmaplib.evaluation.ceiling import coverage_ceiling_percent
from cmaplib.evaluation.ground_truth3d import one_piece_ceiling
from cmaplib.evaluation.pieces import JUNCTION_RADII, assign_points, constraint_pieces
from cmaplib.evaluation.quality import constraint_samples, coverage_percent
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import LineSegment
from cmaplib.paper import paper_map
from cmaplib.replication.experiment import RunSettings, run_identification
from cmaplib.sim import configuration_space
from cmaplib.sim.world import World

EPS, ALPHA, BETA = 0.01, 0.002, 0.1


def _space(boundary, obstacles=None, start=(1.0, 1.0), radius=0.5):
    obstacles = shapely.GeometryCollection() if obstacles is None else obstacles
    return configuration_space(World("hand", boundary, obstacles, shapely.Point(start)), radius)


def _covered(geometry, samples) -> float:
    """Eq. (9)-(10) against one shapely geometry, the oracle: samples strictly within eps of it [%]."""
    return 100.0 * float(np.mean(shapely.distance(geometry, shapely.points(samples)) < EPS))


def test_the_ceiling_of_points_on_one_straight_wall_by_hand():
    """A 4 m room: the constraint is the square 0.5 .. 3.5; points on its bottom piece only."""
    space = _space(shapely.box(0, 0, 4, 4))
    samples = constraint_samples(space.constraints)
    points = np.array([[1.3, 0.5], [2.1, 0.503], [2.2, 0.5]])  # (one 3 mm inside, as a stepping contact)
    # the neighbours (3 m, no points) cut the ring: the piece from the first point's place to the last's, grown by eps
    stretch = shapely.LineString([(1.3 - EPS, 0.5), (2.2 + EPS, 0.5)])
    assert coverage_ceiling_percent(space, points, EPS, samples) == pytest.approx(_covered(stretch, samples), abs=1e-12)
    # 24 samples, at x = 1.25, 1.75, 2.25, ... on the bottom: 1.75 only (1.25 and 2.25 lie 0.04 and 0.04 beyond)
    assert _covered(stretch, samples) == pytest.approx(100 / 24)
    # a sample 9 mm beyond the last point is within the growth, one 11 mm beyond is not
    near = np.array([[2.209 + EPS, 0.5], [2.211 + EPS, 0.5]])
    assert coverage_ceiling_percent(space, points, EPS, near) == pytest.approx(50.0)


def test_a_primitive_across_a_corner_stays_within_the_ceiling():
    """The cause the old ceiling missed: a line holding points of two neighbouring pieces covers their corner."""
    space = _space(shapely.box(0, 0, 4, 4))
    samples = constraint_samples(space.constraints)
    bottom = np.c_[np.linspace(1.0, 3.2, 12), np.full(12, 0.5)]
    points = np.vstack([bottom, [[3.5, 0.51]]])  # one point on the right piece, 1 cm up from the corner
    across = LineSegment.from_points(points)  # its end is the corner point's projection: past x = 3.25
    model = ConstraintModel((across,), ALPHA, BETA)
    ceiling = coverage_ceiling_percent(space, points, EPS, samples)
    assert coverage_percent(model, samples, EPS) <= ceiling
    # the ceiling: from (1, 0.5) round the corner to (3.5, 0.51), grown by eps
    run = shapely.LineString([(1.0 - EPS, 0.5), (3.5, 0.5), (3.5, 0.51 + EPS)])
    assert ceiling == pytest.approx(_covered(run, samples), abs=1e-12)
    # each piece between its own extreme points (the ceiling before) leaves out the sample at x = 3.25 the line covers
    own_pieces = shapely.MultiLineString([[(1.0, 0.5), (3.2, 0.5)], [(3.5, 0.51), (3.5, 0.51)]])
    assert coverage_percent(model, samples, EPS) > _covered(own_pieces, samples)


def _chamfered_room(chamfer: float):
    """A 4 m room with its top right corner cut by a 45-degree wall ``chamfer`` [m] along each side."""
    return _space(shapely.Polygon([(0, 0), (4, 0), (4, 4 - chamfer), (4 - chamfer, 4), (0, 4)]))


def _diagonal(piece) -> bool:
    dx, dy = np.abs(np.subtract(piece.line.coords[-1], piece.line.coords[0]))
    return dx > 0 and abs(dx - dy) < 1e-9


@pytest.mark.parametrize("chamfer, bridged", [(0.6, True), (1.2, False)])
def test_a_piece_without_points_cuts_a_run_unless_shorter_than_the_radius(chamfer, bridged):
    space = _chamfered_room(chamfer)
    pieces = constraint_pieces(space)
    # the chamfer's piece: 0.6 m gives 0.6 sqrt(2) - 2 r tan(22.5 deg) = 0.43 m (< r), 1.2 m gives 1.28 m
    (middle,) = [p for p in pieces if p.kind == "line" and _diagonal(p)]
    assert (middle.line.length < JUNCTION_RADII * space.robot_radius) == bridged
    ring = shapely.get_parts(space.constraints)[0]
    right = np.c_[np.full(6, 3.5), np.linspace(1.0, 2.4, 6)]  # on the right piece, below the chamfer
    top = np.c_[np.linspace(2.4, 1.0, 6), np.full(6, 3.5)]  # on the top piece, left of it
    points = np.vstack([right, top])
    samples = constraint_samples(space.constraints)
    where = shapely.line_locate_point(ring, shapely.points(points))
    if bridged:  # one run along the ring from the right's lowest point to the top's leftmost, across the chamfer
        expected = shapely.ops.substring(ring, where.min() - EPS, where.max() + EPS)
    else:  # two runs, each piece's own
        expected = shapely.MultiLineString([shapely.ops.substring(ring, where[:6].min() - EPS, where[:6].max() + EPS),
                                            shapely.ops.substring(ring, where[6:].min() - EPS, where[6:].max() + EPS)])
    assert coverage_ceiling_percent(space, points, EPS, samples) == pytest.approx(_covered(expected, samples),
                                                                               abs=1e-12)


def test_a_join_along_one_line_across_a_passage_stays_within_the_ceiling(monkeypatch):
    """Two collinear walls with a door between (Fig. 2): a line joining their points is their family's."""
    wall = shapely.union(shapely.box(0, 2.9, 4.2, 3.1), shapely.box(5.8, 2.9, 10, 3.1))  # a door 1.6 m wide at x = 5
    space = _space(shapely.difference(shapely.box(0, 0, 10, 6), wall))
    samples = constraint_samples(space.constraints)
    points = np.c_[np.r_[np.linspace(1.0, 3.6, 8), np.linspace(6.4, 9.0, 8)], np.full(16, 2.4)]  # y = 2.9 - r
    join = coverage_percent(ConstraintModel((LineSegment.from_points(points),), ALPHA, BETA), samples, EPS)
    ceiling = coverage_ceiling_percent(space, points, EPS, samples)
    # the family's stretch: the line y = 2.4 from x = 1 - eps to 9 + eps, beside the two runs
    runs = shapely.MultiLineString([[(1.0 - EPS, 2.4), (3.6 + EPS, 2.4)], [(6.4 - EPS, 2.4), (9.0 + EPS, 2.4)]])
    family = shapely.LineString([(1.0 - EPS, 2.4), (9.0 + EPS, 2.4)])
    assert join <= ceiling == pytest.approx(_covered(shapely.union(runs, family), samples), abs=1e-12)
    # without the families the join (across x = 3.6 .. 6.4, where no point lies) would exceed the ceiling
    monkeypatch.setattr("cmaplib.evaluation.ceiling._families_of", lambda space, eps: [])
    assert coverage_ceiling_percent(space, points, EPS, samples) == pytest.approx(_covered(runs, samples), abs=1e-12)
    assert join > coverage_ceiling_percent(space, points, EPS, samples)


def test_a_closed_piece_with_no_gap_over_half_the_ring_is_covered_whole():
    island = shapely.Point(5, 5).buffer(2.0, quad_segs=32)
    space = _space(shapely.box(0, 0, 10, 10), island)
    samples = constraint_samples(space.constraints)
    on_island = np.abs(np.hypot(*(samples - 5).T) - 2.5) < 0.01
    angles = np.r_[np.linspace(0.2, 2.0, 10), np.linspace(3.2, 5.0, 10)]  # gaps of 1.2 and 1.48 rad: under pi
    points = np.array([5, 5]) + 2.5 * np.c_[np.cos(angles), np.sin(angles)]
    assert coverage_ceiling_percent(space, points, EPS, samples) == pytest.approx(100.0 * on_island.mean())
    # one point: a point's place, grown by eps
    assert coverage_ceiling_percent(space, points[:1], EPS, samples) <= 100.0 / len(samples)


def test_the_ceiling_rises_with_the_points():
    settings_ = RunSettings("nmah", points=600, seed=4, contact_model="stepping")
    rows, _, stream = run_identification(settings_)
    space = settings_.space()
    samples = constraint_samples(space.constraints)
    owner = assign_points(constraint_pieces(space), stream.points)
    memo = {}
    values = [coverage_ceiling_percent(space, stream.points[:n], EPS, samples, owner[:n], memo)
              for n in range(50, 601, 50)]
    assert all(a <= b for a, b in zip(values, values[1:]))
    # the memo changes nothing
    assert values[-1] == coverage_ceiling_percent(space, stream.points, EPS, samples)
    assert values[-1] == rows[-1]["coverage_ceiling_percent"]


def _check_run(settings_):
    """Every checkpoint of a run: greedy (or refined) and ground truth within the ceiling; the shares add up."""
    rows, _, _ = run_identification(settings_)
    paper = paper_map(settings_.environment)["coverage_percent"]
    for row in rows:
        greedy, truth, ceiling = row["coverage_percent"], row["truth_coverage_percent"], row["coverage_ceiling_percent"]
        where = f"{settings_} at {row['points']} points"
        assert greedy <= ceiling, where
        assert truth <= ceiling, where
        # paper - greedy = (paper - ceiling) [density] + (ceiling - truth) [objective] + (truth - greedy) [optimiser]
        density, objective, optimiser = paper - ceiling, ceiling - truth, truth - greedy
        assert density + objective + optimiser == pytest.approx(paper - greedy, abs=1e-9)
        assert objective >= 0.0, where
        # the optimiser's share is negative where the greedy covers more than the ground-truth model; with it
        # taken at the larger of the two every share is non-negative wherever the ceiling is below the paper
        shares = (paper - ceiling, ceiling - max(truth, greedy), max(truth, greedy) - greedy)
        assert sum(shares) == pytest.approx(paper - greedy, abs=1e-9)
        assert min(shares[1:]) >= 0.0 and (shares[0] >= 0.0) == (ceiling <= paper), where


RANDOM_RUNS = settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


@RANDOM_RUNS
@given(environment=st.sampled_from(["aaai1994", "nmah"]), contact_model=st.sampled_from(["stepping", "exact"]),
       alpha=st.sampled_from([0.002, 0.01]), seed=st.integers(0, 2**31 - 1), points=st.integers(100, 400),
       refine=st.sampled_from([0, 100]))
def test_no_model_of_a_random_stream_covers_more_than_the_ceiling(environment, contact_model, alpha, seed, points,
                                                                   refine):
    _check_run(RunSettings(environment, points=points, seed=seed, contact_model=contact_model, alpha=alpha,
                           refine=refine, checkpoints=(points // 3, 2 * points // 3)))


@pytest.mark.slow
@pytest.mark.parametrize("environment", ["aaai1994", "nmah"])
@pytest.mark.parametrize("contact_model", ["stepping", "exact"])
@pytest.mark.parametrize("alpha", [0.002, 0.01])
def test_the_gap_anatomy_runs_stay_within_the_ceiling(environment, contact_model, alpha):
    """The gap anatomy's settings (seed 0): the greedy to 8000 points, and refined to 4000 with exact contacts."""
    counts = (500, 1000, 2000, 4000, 8000)
    _check_run(RunSettings(environment, points=8000, seed=0, contact_model=contact_model, alpha=alpha,
                           checkpoints=counts))
    if contact_model == "exact":
        _check_run(RunSettings(environment, points=4000, seed=0, contact_model=contact_model, alpha=alpha, refine=500,
                               checkpoints=counts[:4]))


def test_the_3d_ceiling_of_points_on_a_cube_by_hand():
    """The hull of eight points, grown by 2 eps: a face's sample 15 mm out counts, 25 mm out does not."""
    cube = np.array([[x, y, z] for x in (1.0, 1.2) for y in (1.0, 1.2) for z in (1.0, 1.2)])
    samples = np.array([[1.1, 1.1, 1.215], [1.1, 1.1, 1.225], [1.1, 1.1, 1.1], [1.1, 1.1, 1.1 + np.pi]])
    owner = np.zeros(len(cube), dtype=int)
    # inside, 15 mm off a face, 25 mm off a face, and the inside point's theta image (theta / 2 + pi)
    covered = one_piece_ceiling(cube, owner, samples, EPS) * len(samples) / 100
    assert covered == pytest.approx(3)


def test_the_3d_ceiling_bounds_the_ground_truth_and_one_piece_polygons():
    from cmaplib.evaluation.ground_truth3d import contact_pieces
    from cmaplib.evaluation.quality3d import coverage_percent_3d
    from cmaplib.sim.cspace3d import constraint_surface_samples

    settings_ = RunSettings("room3dof", points=1500, dof=3, primitives="bounded_polygons", operations="table2",
                            alpha=0.01, checkpoints=(500, 1000))
    rows, identifier, stream = run_identification(settings_)
    for row in rows:
        assert row["truth_coverage_percent"] <= row["coverage_ceiling_percent"]
    space = settings_.space()
    owner = contact_pieces(space.world, stream.points)
    points = space.to_identification(stream.points)
    row_of = {p.tobytes(): i for i, p in enumerate(np.ascontiguousarray(points))}
    one_piece = tuple(p for p in identifier.model_.primitives
                      if len({owner[row_of[q.tobytes()]] for q in np.ascontiguousarray(p.points)}) == 1)
    assert 0 < len(one_piece) < identifier.model_.m  # (some polygons are false joins, outside the class)
    surface = constraint_surface_samples(space.world)
    one_piece_coverage = coverage_percent_3d(ConstraintModel(one_piece, 0.01, 0.1), surface, EPS)
    assert one_piece_coverage <= rows[-1]["coverage_ceiling_percent"]


def test_no_committed_run_covers_more_than_its_ceiling():
    # every run of the committed results (the gap study, Figs. 3-4, the range-sensor study): the greedy's, the
    # refined and the ground-truth coverage at most the ceiling, to rounding
    from pathlib import Path

    import pandas as pd

    tables = Path(__file__).resolve().parents[1] / "results" / "tables"
    checked = 0
    for name in ("gap_anatomy_runs", "fig03_aaai_map_runs", "fig04_museum_map_runs", "range_sensor"):
        runs = pd.read_csv(tables / f"{name}.csv")
        for column in ("coverage_percent", "truth_coverage_percent"):
            over = runs[runs[column] > runs["coverage_ceiling_percent"] + 1e-9]
            assert over.empty, f"{name}: {len(over)} rows with {column} above the ceiling"
        checked += len(runs)
    assert checked >= 168 + 36 + 36 + 24
