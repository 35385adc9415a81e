"""Three degrees of freedom (Section 5): polygons, the car, its configuration space, the seam."""

import json

import numpy as np
import pytest
import shapely
from shapely import affinity

from cmaplib.cli import main
from cmaplib.evaluation.quality3d import coverage_percent_3d, polygon_samples, surface_distance
from cmaplib.formats.stream import read_stream, write_stream
from cmaplib.method.identify import ConstraintIdentifier, reference_identifier
from cmaplib.method.model import ConstraintModel
from cmaplib.method.operations import OPERATION_SETS, expand
from cmaplib.method.periodic import align, as_period, canonical, image_distance, nearest_image
from cmaplib.method.primitives import BoundedPlanarPolygon, PlanarPolygon
from cmaplib.sim import World, load_world
from cmaplib.sim.car import THETA_PERIOD, CarSpace, RandomCarController, footprint, to_identification
from cmaplib.sim.cspace3d import constraint_surface_samples, free_slice

SQUARE = np.array([[0.0, 0.0, 0.5], [1.0, 0.0, 0.5], [1.0, 1.0, 0.5], [0.0, 1.0, 0.5], [0.5, 0.5, 0.5]])


def _square_room(size=2.0):
    return World("square", shapely.box(0, 0, size, size), shapely.GeometryCollection(),
                 shapely.Point(size / 2, size / 2))


# -- the planar polygon (5.1, Eq. 18) ------------------------------------------------------------


def test_polygon_in_a_horizontal_plane_by_hand():
    polygon = PlanarPolygon.from_points(SQUARE, directions=np.tile([0.0, 0.0, -1.0], (5, 1)))
    assert polygon.is_planar
    np.testing.assert_allclose(polygon.normal, [0.0, 0.0, -1.0], atol=1e-12)  # toward the motion
    corners = {tuple(np.round(v, 12)) for v in polygon.vertices}
    assert corners == {(0.0, 0.0, 0.5), (1.0, 0.0, 0.5), (1.0, 1.0, 0.5), (0.0, 1.0, 0.5)}  # centre is inside
    assert polygon.length == pytest.approx(np.sqrt(2.0))  # length_p: the diagonal
    assert polygon.residual == pytest.approx(0.0, abs=1e-12)
    assert polygon.error(0.1) == pytest.approx(0.1 * np.sqrt(2.0) / 5)  # Eq. (18)
    # Eq. (18) distance is to the (unbounded) plane; the option measures to the polygon
    far = np.array([[0.5, 0.5, 0.8], [2.0, 0.5, 0.5], [2.0, 0.5, 0.9]])
    np.testing.assert_allclose(polygon.distance(far), [0.3, 0.0, 0.4], atol=1e-12)
    np.testing.assert_allclose(polygon.polygon_distance(far), [0.3, 1.0, np.hypot(1.0, 0.4)], atol=1e-12)
    bounded = BoundedPlanarPolygon.from_points(SQUARE)
    np.testing.assert_allclose(bounded.distance(far), [0.3, 1.0, np.hypot(1.0, 0.4)], atol=1e-12)
    assert polygon.bounds == (-np.inf,) * 3 + (np.inf,) * 3
    assert bounded.bounds == (0.0, 0.0, 0.5, 1.0, 1.0, 0.5)


def test_polygon_in_a_tilted_plane_by_hand():
    # z = x + 2 y: normal (1, 2, -1) / sqrt 6; the point (0, 0, 1) is 1 / sqrt 6 from it
    xy = np.array([[0, 0], [1, 0], [0, 1], [1, 1], [0.5, 0.5]], dtype=float)
    points = np.c_[xy, xy[:, 0] + 2 * xy[:, 1]]
    polygon = PlanarPolygon.from_points(points, directions=np.tile([1.0, 2.0, -1.0], (5, 1)))
    np.testing.assert_allclose(polygon.normal, np.array([1, 2, -1]) / np.sqrt(6), atol=1e-12)
    assert polygon.distance([0.0, 0.0, 1.0])[0] == pytest.approx(1 / np.sqrt(6))
    assert len(polygon.vertices) == 4
    # the hull of the projections has the area of the square seen through the tilt, |n_z|^-1 = sqrt 6
    assert polygon.hull2d.area == pytest.approx(np.sqrt(6.0))
    # a saddle of +-1 cm along the normal is orthogonal to every plane: the fit stays, residual 4 cm
    noisy = points + np.outer([0.01, -0.01, -0.01, 0.01, 0.0], polygon.normal)
    assert PlanarPolygon.from_points(noisy).residual == pytest.approx(0.04, abs=1e-9)


def test_degenerate_polygons_are_segments():
    one = PlanarPolygon.from_points([[1.0, 2.0, 3.0]])
    assert one.length == 0.0 and not one.is_planar
    assert one.distance([[1.0, 2.0, 4.0]])[0] == pytest.approx(1.0)
    line = PlanarPolygon.from_points([[0, 0, 0], [1, 0, 0], [2, 0, 0]])
    assert not line.is_planar and line.length == pytest.approx(2.0)
    np.testing.assert_allclose(line.distance([[1, 1, 0], [3, 0, 0]]), [1.0, 1.0])
    assert np.isfinite(line.error(0.1))


def test_table2_is_the_eight_operations():
    assert OPERATION_SETS["table2"] == ("add", "join_closest", "join_second_closest", "join_third_closest",
                                        "merge_closest_two", "merge_second_third", "merge_closest_three",
                                        "join_and_split")
    assert len(expand("table2", "polygons")) == 8  # one variant per primitive kind, one kind


def test_identifier_refuses_mixed_dimensions():
    with pytest.raises(ValueError, match="mixes primitives of different dimensions"):
        ConstraintIdentifier(primitives=["line", "polygon"]).fit([[0.0, 0.0]])


# -- the car and its configuration space ---------------------------------------------------------


def test_footprint_is_the_rotated_rectangle(rng):
    for x, y, theta in rng.uniform([0, 0, 0], [3, 2, 2 * np.pi], (20, 3)):
        expected = affinity.rotate(shapely.box(x - 0.2, y - 0.1, x + 0.2, y + 0.1), theta, origin=(x, y),
                                   use_radians=True)
        assert shapely.symmetric_difference(footprint(x, y, theta), expected).area < 1e-12


def test_collision_test_agrees_with_shapely(rng):
    world = load_world("room3dof")
    space = CarSpace(world)
    configurations = rng.uniform([0, 0, 0], [3, 2, 2 * np.pi], (300, 3))
    for x, y, theta in configurations:
        corners = np.array([[0.2, 0.1], [-0.2, 0.1], [-0.2, -0.1], [0.2, -0.1]])
        c, s = np.cos(theta), np.sin(theta)
        rectangle = shapely.Polygon(corners @ np.array([[c, s], [-s, c]]) + [x, y])
        assert space.is_free_pose(x, y, theta) == world.boundary.covers(rectangle)
    # by hand, against the west wall of the 2 m square: half length 0.2 at theta 0, half width 0.1 at pi / 2
    assert space.is_free_pose(0.2 + 1e-9, 1.0, 0.0) and not space.is_free_pose(0.2 - 1e-6, 1.0, 0.0)
    assert space.is_free_pose(0.1 + 1e-9, 1.0, np.pi / 2) and not space.is_free_pose(0.1 - 1e-6, 1.0, np.pi / 2)


def test_compiled_collision_test_is_shapely_covers_near_walls_and_around_small_obstacles(rng):
    from cmaplib.sim.car import BORDER, _corners, _covered

    # a room with a pillar, and a speck of 4 cm that fits inside the 0.4 x 0.2 m footprint
    obstacles = shapely.union(shapely.box(1.0, 0.8, 1.4, 1.2), shapely.box(2.2, 0.5, 2.24, 0.54))
    world = World("pillars", shapely.box(0, 0, 3, 2), obstacles, shapely.Point(0.5, 0.5))
    space = CarSpace(world)
    configurations = list(rng.uniform([0, 0, 0], [3, 2, 2 * np.pi], (3000, 3)))
    near = rng.uniform([-0.05, -0.02, 0], [0.05, 0.02, 7], (300, 3))
    configurations += [(2.22 + dx, 0.52 + dy, t) for dx, dy, t in near]
    controller = RandomCarController(space, seed=4, contact_model="exact")
    for _ in range(40):  # contacts: within 2^-30 of a step of touching, and around them
        point, _, _ = controller.next_contact()
        configurations += [point + rng.normal(0, scale, 3) for scale in (0.0, 1e-12, 1e-9, 1e-6, 1e-3)]
    answers = set()
    for x, y, theta in configurations:
        corners = _corners(x, y, theta, space.length, space.width)
        answers.add(int(_covered(space._segments, corners, BORDER)))
        assert space.is_free_pose(x, y, theta) == space.region.covers(footprint(x, y, theta)), (x, y, theta)
    assert answers == {-1, 0, 1}  # every branch was taken: covered, not covered, left to shapely
    # the speck inside the footprint: every corner free, no edge crossed, yet not covered
    assert not space.is_free_pose(2.22, 0.52, 0.0)
    assert space.is_free_pose(2.22, 0.3, 0.0)


def test_free_slice_of_a_square_room_is_the_room_shrunk_by_half_the_sides():
    square = _square_room()
    assert shapely.symmetric_difference(free_slice(square, 0.0), shapely.box(0.2, 0.1, 1.8, 1.9)).area < 1e-12
    assert shapely.symmetric_difference(free_slice(square, np.pi / 2), shapely.box(0.1, 0.2, 1.9, 1.8)).area < 1e-12
    # at 45 degrees the half extent is (0.4 + 0.2) / (2 sqrt 2) on both axes
    h = 0.3 / np.sqrt(2)
    assert shapely.symmetric_difference(free_slice(square, np.pi / 4), shapely.box(h, h, 2 - h, 2 - h)).area < 1e-12


def test_free_slice_of_room3dof_at_theta_zero():
    expected = shapely.union(shapely.box(0.2, 0.1, 1.8, 1.9), shapely.box(0.2, 0.6, 2.8, 1.4))
    assert shapely.symmetric_difference(free_slice(load_world("room3dof"), 0.0), expected).area < 1e-12


def test_surface_samples_lie_on_the_slices():
    samples = constraint_surface_samples(_square_room(), slices=4, spacing=0.1)
    assert set(np.round(samples[:, 2], 12)) == {0.0, round(np.pi / 4, 12), round(np.pi / 2, 12),
                                               round(3 * np.pi / 4, 12)}
    at_zero = samples[samples[:, 2] == 0.0]
    ring = shapely.box(0.2, 0.1, 1.8, 1.9).exterior
    assert np.max(shapely.distance(ring, shapely.points(at_zero[:, :2]))) < 1e-12
    assert len(at_zero) == round(ring.length / 0.1)


#: One 0.01 m step moves the rectangle at most 0.01 m plus its turn (0.01 tan 30 deg / 0.3 rad) times its corner radius.
STEP_REACH = 0.01 + 0.01 * np.tan(np.deg2rad(30.0)) / 0.3 * np.hypot(0.2, 0.1)


@pytest.mark.parametrize("contact_model, tolerance", [("exact", 1e-6), ("stepping", STEP_REACH)])
def test_car_points_are_on_the_constraint_surface(contact_model, tolerance):
    world = load_world("room3dof")
    stream = RandomCarController(CarSpace(world), seed=3, contact_model=contact_model).run(25)
    assert stream.points.shape == (25, 3)
    assert np.all((stream.points[:, 2] >= 0) & (stream.points[:, 2] < 2 * np.pi))
    np.testing.assert_allclose(np.linalg.norm(stream.directions, axis=1), 1.0)
    for x, y, theta in stream.points:
        boundary = shapely.boundary(free_slice(world, theta))
        assert shapely.distance(boundary, shapely.Point(x, y)) <= tolerance


def test_car_stream_is_repeatable_and_survives_csv(tmp_path):
    space = CarSpace(load_world("room3dof"))
    first = RandomCarController(space, seed=5).run(20)
    second = RandomCarController(space, seed=5).run(20)
    np.testing.assert_array_equal(first.points, second.points)
    write_stream(tmp_path / "car.csv", first)
    replayed = read_stream(tmp_path / "car.csv")
    np.testing.assert_array_equal(replayed.points, first.points)
    np.testing.assert_array_equal(replayed.directions, first.directions)
    assert replayed.paths == (None,) * 20


# -- the seam (periodic theta) -------------------------------------------------------------------


def test_periodic_helpers_by_hand():
    period = as_period(THETA_PERIOD, 3)
    np.testing.assert_array_equal(period, [0.0, 0.0, np.pi])
    assert as_period((0, 0, 0), 3) is None
    with pytest.raises(ValueError, match="period"):
        as_period((0, np.pi), 3)
    points = np.array([[0.0, 0.0, np.pi - 0.1], [1.0, 0.0, np.pi + 0.3]])
    np.testing.assert_allclose(canonical(points, period), points - [0, 0, np.pi])  # mean pi + 0.1
    np.testing.assert_allclose(align(points, np.array([[0.0, 0.0, 0.05]]), period), points - [0, 0, np.pi])
    wall = PlanarPolygon.from_points([[0, 0.5, 0.0], [1, 0.5, 0.0], [0, 0.5, 0.2], [1, 0.5, 0.2]])  # plane y = 0.5
    near = np.array([0.5, 0.5, np.pi - 0.05])
    np.testing.assert_allclose(nearest_image(wall, near, period), near)  # the plane is unbounded: ties keep it
    bounded = BoundedPlanarPolygon.from_points(wall.points)
    np.testing.assert_allclose(nearest_image(bounded, near, period), near - [0, 0, np.pi])
    assert image_distance(bounded.distance, near, period)[0] == pytest.approx(0.05)
    assert bounded.distance(near)[0] == pytest.approx(np.pi - 0.25)


def _seam_points():
    """The plane y = 0.5 + 0.5 z sampled across theta / 2 = 0 (= pi), wrapped into [0, pi)."""
    x = np.arange(0.0, 0.3, 0.01)
    unwrapped = np.array([-0.02, -0.01, 0.0, 0.01])
    grid = np.array([[xi, 0.5 + 0.5 * zi, np.mod(zi, np.pi)] for xi in x for zi in unwrapped])
    return grid, np.tile([0.0, 1.0, 0.0], (len(grid), 1))


def test_the_seam_splits_a_primitive_unless_theta_is_periodic():
    points, directions = _seam_points()
    kwargs = dict(primitives="bounded_polygons", operations="table2")
    plain = ConstraintIdentifier(**kwargs).fit(points, directions)
    periodic = ConstraintIdentifier(period=THETA_PERIOD, **kwargs).fit(points, directions)
    assert len(plain.primitives_) >= 2
    z_sides = [set(np.sign(p.points[:, 2] - 1.5)) for p in plain.primitives_]
    assert all(len(side) == 1 for side in z_sides)  # no primitive crosses the seam
    assert len(periodic.primitives_) == 1
    (one,) = periodic.primitives_
    assert one.n_points == len(points)
    # unwrapped: its points span 0.03 across the seam (mean pi - 0.005, so it extends past pi)
    assert one.points[:, 2].max() - one.points[:, 2].min() == pytest.approx(0.03)
    assert one.points[:, 2].min() < np.pi < one.points[:, 2].max()
    assert one.residual == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("primitives", ["polygons", "bounded_polygons"])
@pytest.mark.parametrize("period", [None, THETA_PERIOD])
def test_fast_identifier_matches_the_reference_in_3d(primitives, period):
    stream = RandomCarController(CarSpace(load_world("room3dof")), seed=1).run(120)
    points = to_identification(stream.points)
    kwargs = dict(alpha=0.01, primitives=primitives, operations="table2", period=period, record=True)
    fast = ConstraintIdentifier(**kwargs).fit(points, stream.directions)
    reference = reference_identifier(**kwargs).fit(points, stream.directions)
    assert [h.operation for h in fast.history_] == [h.operation for h in reference.history_]
    assert fast.f_err_ == pytest.approx(reference.model_.f_err, rel=1e-12)


@pytest.mark.parametrize("primitives", ["polygons", "bounded_polygons"])
@pytest.mark.parametrize("period", [None, THETA_PERIOD])
def test_compiled_scores_of_polygons_equal_the_built_candidates_bit_for_bit(primitives, period):
    stream = RandomCarController(CarSpace(load_world("room3dof")), seed=3).run(150)
    points = to_identification(stream.points)
    kwargs = dict(alpha=0.01, primitives=primitives, operations="table2", record="candidates", period=period)
    compiled = ConstraintIdentifier(**kwargs).fit(points, stream.directions)
    built = ConstraintIdentifier(**kwargs, scoring="building").fit(points, stream.directions)
    assert (compiled.scoring_, built.scoring_) == ("compiled", "building")
    assert [s.candidates for s in compiled.history_] == [s.candidates for s in built.history_]
    assert compiled.f_err_ == built.f_err_
    assert len(compiled.history_[-1].candidates) == 8  # joins, merges and the split scored, not only adds


def _two_walls(primitives):
    """Wall B (on x = 4.1) then wall A (y = 0, x in [0, 1]), 100 points each; a point on A's plane 3 m off A."""
    grid = [g.ravel() for g in np.meshgrid(np.linspace(0, 1, 10), np.linspace(0, 0.5, 10))]
    wall_a = np.c_[grid[0], np.zeros(100), grid[1]]
    wall_b = np.c_[np.full(100, 4.1), 0.05 + 0.95 * grid[0], grid[1]]
    directions = np.repeat([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0]], 100, axis=0)
    identifier = ConstraintIdentifier(alpha=0.01, primitives=primitives, record="candidates")
    return identifier.fit(np.vstack([wall_b, wall_a]), directions), np.array([4.0, 0.0, 0.25])


def test_a_far_point_on_a_polygons_plane_joins_it_at_the_price_of_its_length():
    # Eq. (3) of the refitted polygon: the point is inside its new hull (residual 0), so the join costs
    # beta * (4.008 / 101 - 1.118 / 100) only, against alpha for an add: both kinds join wall A across 3 m
    for primitives in ("polygons", "bounded_polygons"):
        identifier, point = _two_walls(primitives)
        assert [p.n_points for p in identifier.primitives_] == [100, 100]
        identifier.partial_fit(point, np.array([0.0, -1.0, 0.0]))
        joined = identifier.primitives_[1]
        assert joined.n_points == 101 and joined.vertices[:, 0].max() == pytest.approx(4.0)  # A spans the gap
        expected = 0.1 * (np.hypot(4.0, 0.25) / 101 - np.hypot(1.0, 0.5) / 100)  # (length_p: the farthest pair)
        assert min(identifier.history_[-1].candidates.values()) - identifier.history_[-2].f_err == \
            pytest.approx(expected, abs=1e-12)


def test_eq18s_plane_distance_ranks_the_far_polygon_first():
    # the unbounded plane: A at 0, B at 0.1; the bounded polygon: B at hypot(0.1, 0.05), A at 3 m. With
    # three primitives nearer than A in the bounded metric, the bounded kind would not try the join at all
    polygons, point = _two_walls("polygons")
    bounded, _ = _two_walls("bounded_polygons")
    assert polygons._closest(point) == [1, 0]
    assert bounded._closest(point) == [0, 1]
    assert polygons.primitives_[1].distance(point)[0] == pytest.approx(0.0, abs=1e-12)
    assert bounded.primitives_[1].distance(point)[0] == pytest.approx(3.0)


def test_no_forced_split_in_3d():
    # a path through wall A's polygon (y from 1 to -1 at x 0.5, theta / 2 = 0.25) splits nothing in 3-D
    identifier, _ = _two_walls("polygons")
    identifier.partial_fit(np.array([0.5, -1.0, 0.25]), np.array([0.0, -1.0, 0.0]),
                           np.array([[0.5, 1.0, 0.25], [0.5, -1.0, 0.25]]))
    assert identifier.n_forced_splits_ == 0
    assert sorted(p.n_points for p in identifier.primitives_)[-2:] == [100, 100]


# -- 3-D quality -------------------------------------------------------------------------------


def test_coverage_3d_by_hand():
    patch = PlanarPolygon.from_points(SQUARE - [0, 0, 0.5])  # the unit square at z = 0
    model = ConstraintModel((patch,), 0.002, 0.1)
    on = np.array([[0.5, 0.5, 0.0], [0.2, 0.9, 0.005], [0.5, 0.5, np.pi - 0.005]])  # last one: across the seam
    off = np.array([[0.5, 0.5, 0.02], [1.5, 0.5, 0.0], [0.5, 0.5, np.pi / 2]])
    assert coverage_percent_3d(model, on, 0.01) == 100.0
    assert coverage_percent_3d(model, off, 0.01) == 0.0  # the second is on the plane but off the polygon
    assert coverage_percent_3d(model, np.vstack([on, off]), 0.01) == 50.0


def test_polygon_samples_and_surface_distance():
    patch = PlanarPolygon.from_points([[0.2, 0.5, 0.0], [0.2, 1.5, 0.0], [0.2, 0.5, 0.2], [0.2, 1.5, 0.2]])
    samples = polygon_samples(patch, 0.1)  # a 1 x 0.2 rectangle: a 10 x 2 grid of cell centres
    assert len(samples) == 20 and np.allclose(samples[:, 0], 0.2)
    np.testing.assert_allclose(np.unique(np.round(samples[:, 2], 12)), [0.05, 0.15])
    thin = PlanarPolygon.from_points(patch.points * [1, 1, 0.05])  # narrower than the grid: its centroid
    np.testing.assert_allclose(polygon_samples(thin, 0.1), [[0.2, 1.0, 0.005]])
    # in-slice distances in the 2 m square: theta 0 puts the west wall 0.2 m in, theta pi / 2 puts it 0.1 m in
    probes = [[0.2, 1.0, 0.0], [0.5, 1.0, 0.0], [0.1, 1.0, np.pi / 4], [1.0, 1.0, np.pi / 4]]
    np.testing.assert_allclose(surface_distance(_square_room(), probes), [0.0, 0.3, 0.0, 0.8], atol=1e-12)


def test_cli_three_dof_json_and_errors(capsys):
    assert main(["identify", "room3dof", "--dof", "3", "--points", "40", "--seed", "2", "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert main(["identify", "room3dof", "--dof", "3", "--points", "40", "--seed", "2", "--json"]) == 0
    second = json.loads(capsys.readouterr().out)
    for key in ("primitives", "coverage_percent", "precision_percent", "points", "primitives_by_type"):
        assert key in first
    timing = ("seconds_simulate", "seconds_identify", "points_per_second")
    assert {k: v for k, v in first.items() if k not in timing} == {k: v for k, v in second.items() if k not in timing}
    assert first["points"] == 40 and first["dof"] == 3 and 1 <= first["primitives"] <= 40
    assert set(first["primitives_by_type"]) == {"polygon"} and first["grid_bytes_10cm"] == 30 * 20 * 36
    assert main(["identify", "room3dof", "--dof", "3", "--primitives", "lines"]) == 2
    assert "primitives = 'lines': 3 degrees of freedom need" in capsys.readouterr().err


def test_three_dof_bad_input_is_named(tmp_path, capsys):
    from cmaplib.errors import InputError
    from cmaplib.replication.experiment import RunSettings, run_identification

    with pytest.raises(InputError, match="controller = 'wall': a 3-coordinate configuration space supports only"):
        RunSettings("room3dof", dof=3, primitives="polygons", controller="wall")
    with pytest.raises(InputError, match="dof = 4: must be 2"):
        RunSettings("room3dof", dof=4)
    with pytest.raises(InputError, match=r"start = \[0.1, 1.0, 0.0\]: a 0.4 m x 0.2 m robot does not fit there"):
        CarSpace(load_world("room3dof"), start=(0.1, 1.0, 0.0))
    # a 2-D stream replayed in 3-D, and a 3-D stream replayed in 2-D
    assert main(["simulate", "room3dof", "--points", "3", "--out", str(tmp_path / "flat.csv")]) == 0
    assert main(["simulate", "room3dof", "--points", "3", "--dof", "3", "--out", str(tmp_path / "car.csv")]) == 0
    capsys.readouterr()
    assert main(["identify", "room3dof", "--dof", "3", "--replay", str(tmp_path / "flat.csv")]) == 2
    assert "columns = ['x', 'y']: a 3-degree-of-freedom run needs x, y, theta" in capsys.readouterr().err
    assert main(["identify", "room3dof", "--replay", str(tmp_path / "car.csv")]) == 2
    expected = "columns = ['x', 'y', 'theta']: a 2-degree-of-freedom run needs x, y without theta"
    assert expected in capsys.readouterr().err
    with pytest.raises(InputError, match="contact_model = 'half_step'"):
        run_identification(RunSettings("room3dof", dof=3, primitives="polygons", contact_model="half_step", points=2))


def test_3d_coverage_is_the_literal_minimum_over_polygons_and_images(rng):
    # Eq. (9)-(10) literally: a sample is covered when some image of it is within eps of some polygon;
    # the fast path skips samples by two lower bounds (the box's ball, the plane), which must lose none
    polygons = []
    for _ in range(12):
        centre = rng.uniform([0.0, 0.0, 0.0], [3.0, 2.0, np.pi])
        polygons.append(PlanarPolygon.from_points(centre + rng.normal(0.0, 0.2, (6, 3)) * [1.0, 1.0, 0.02]))
    polygons.append(PlanarPolygon.from_points([[1.0, 1.0, 0.05], [1.2, 1.0, 0.05], [1.0, 1.3, 0.05]]))  # at the seam
    model = ConstraintModel(tuple(polygons), 0.002, 0.1)
    samples = np.vstack([p.centroid + rng.normal(0.0, 0.01, (40, 3)) for p in polygons]
                        + [rng.uniform([0.0, 0.0, 0.0], [3.0, 2.0, np.pi], (300, 3)),
                           [[1.05, 1.1, 0.05 + float(THETA_PERIOD[2])]]])  # an image away
    eps = 0.01
    period = np.asarray(THETA_PERIOD)
    literal = np.zeros(len(samples), dtype=bool)
    for p in polygons:
        for offset in (0.0 * period, -period, period):
            literal |= p.polygon_distance(samples + offset) < eps
    assert 0 < literal.sum() < len(samples)
    assert coverage_percent_3d(model, samples, eps) == 100.0 * literal.mean()


def test_the_car_is_on_the_controller_and_space_protocols():
    from cmaplib.sim import Controller, make_controller

    space = CarSpace(load_world("room3dof"))
    controller = make_controller("random", space, seed=5)
    assert isinstance(controller, RandomCarController) and isinstance(controller, Controller)
    configurations = np.array([[1.0, 1.0, 0.0], [0.05, 1.0, 0.0], [1.5, 1.5, 1.0]])
    assert space.is_free(configurations).tolist() == [space.is_free_pose(*c) for c in configurations]
    assert space.is_free(configurations).tolist() == [True, False, True]
    point, direction, path = controller.next_contact()
    assert point.shape == direction.shape == (3,) and path is None
    np.testing.assert_array_equal(space.to_identification(point), to_identification(point))
    stream = make_controller("random", space, seed=5).run(4)
    assert stream.points.shape == (4, 3) and stream.points[0].tolist() == point.tolist()


# -- a car that never gets stuck (issue 32) ------------------------------------------------------


class _Wall:
    """A stand-in space: a pose is free while its x is below 0.015 m (a wall just ahead of the car's track)."""

    dimension, period, robot_radius = 3, THETA_PERIOD, None

    def __init__(self, space):
        self.world, self.start = space.world, space.start

    def is_free_pose(self, x, y, theta):
        return x < 0.015


def test_a_wedged_car_reverses_along_its_track_and_draws_again_there():
    car = RandomCarController(CarSpace(_square_room()), seed=3)
    track = [np.array([x, 1.0, 0.0]) for x in (0.0, 0.01, 0.02, 0.03)]
    car.track.clear()
    car.track.extend(track)
    car.position, car.space, travelled = track[-1].copy(), _Wall(car.space), car.travelled
    car._free_controls()  # at x = 0.03 every step (to 0.02 or 0.04) is blocked; at 0.02, reversing is free
    assert car.reversals == 1 and np.array_equal(car.position, track[2]) and len(car.track) == 3
    assert car.travelled == pytest.approx(travelled + 0.01)
    assert car.space.is_free_pose(*car._next(car.position)) and car.sign == -1.0


def test_a_car_that_cannot_move_at_all_is_one_line_and_exit_status_one(tmp_path, capsys):
    # a slot 5 mm longer and wider than the car: every 1 cm step touches a wall, and its track is its start
    slot = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"role": "boundary"},
         "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [0.405, 0], [0.405, 0.205], [0, 0.205], [0, 0]]]}},
        {"type": "Feature", "properties": {"role": "start"},
         "geometry": {"type": "Point", "coordinates": [0.2025, 0.1025]}}]}
    path = tmp_path / "slot.geojson"
    path.write_text(json.dumps(slot))
    assert main(["simulate", str(path), "--dof", "3", "--points", "5", "--out", str(tmp_path / "s.csv")]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("cmap: error: the car is stuck at [0.2025, 0.1025, 0.0]: no pose of its last 1 steps")
    assert "\n" not in err and not (tmp_path / "s.csv").exists()


def test_the_compiled_drive_is_the_step_by_step_loop_to_the_bit(rng):
    from cmaplib.sim.car import BORDER, WHEELBASE, _drive

    space = CarSpace(load_world("room3dof"))
    car = RandomCarController(space, seed=4)
    stops = set()
    for _ in range(200):
        car._draw_controls()
        car.position = np.array([*rng.uniform([0.2, 0.2], [3.8, 3.8]), rng.uniform(0.0, 2 * np.pi)])
        if not space.is_free_pose(*car.position):
            continue
        ds = car.sign * car.step
        poses, stopped = _drive(*car.position.tolist(), ds, ds * np.tan(car.steering) / WHEELBASE, 300,
                                space._segments, space.length, space.width, BORDER)
        literal, state = [], car.position
        while len(literal) < 300 and space.is_free_pose(*car._next(state)):
            state = car._next(state)
            literal.append(state)
        assert np.array_equal(poses, np.reshape(literal, (-1, 3)))
        assert stopped == (0 if len(literal) == 300 else 1 if not space.is_free_pose(*car._next(state)) else -1)
        stops.add(stopped)
    assert stops >= {0, 1}  # both ends seen


def test_the_car_keeps_theta_in_a_period():
    # (seed 0 in room3dof was wedged at theta -258 rad, never wrapped, after some 25,000 points; tools/car_endurance.py
    # drives seeds 0-9 to 50,000 points in room3dof and a generated building: a minute a run, not a test)
    car = RandomCarController(CarSpace(load_world("room3dof")), seed=0)
    stream = car.run(2000)
    assert 0.0 <= stream.points[:, 2].min() and stream.points[:, 2].max() < 2 * np.pi
    assert 0.0 <= car.position[2] < 2 * np.pi and all(0.0 <= pose[2] < 2 * np.pi for pose in car.track)


def test_a_car_wedged_again_soon_after_goes_back_farther_and_leaves_the_pocket():
    # seed 5 of room3dof drove back into one pocket when it reversed a step only: the same contact 11,818 times in
    # 15,000 points; going back twice as far each time it is wedged again soon after, it leaves
    car = RandomCarController(CarSpace(load_world("room3dof")), seed=5)
    stream = car.run(12000)
    assert 0 < car.reversals < 50
    assert len(np.unique(stream.points, axis=0)) > 0.99 * len(stream)


def test_a_car_s_map_evaluates_in_words_without_false_joins(tmp_path, capsys):
    saved = tmp_path / "car.geojson"
    assert main(["identify", "room3dof", "--dof", "3", "--points", "60", "--alpha", "0.01", "--quiet",
                 "--map-out", str(saved), "--json"]) == 0
    capsys.readouterr()
    assert main(["evaluate", "room3dof", str(saved)]) == 0  # (the words: a 3-D report has no false joins)
    said = capsys.readouterr().out
    assert said.startswith(f"{saved} on room3dof: ") and "false joins" not in said and "compact" in said
