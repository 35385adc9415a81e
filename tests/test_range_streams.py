"""The simulated laser (sim/range_sensor.py) and scans to constrained points (formats/range_streams.py), Section 2."""

import numpy as np
import pytest
import shapely

from cmaplib.errors import InputError
from cmaplib.formats.range_streams import scan_stream
from cmaplib.formats.scans import Scan
from cmaplib.method.identify import ConstraintIdentifier
from cmaplib.sim.range_sensor import Walls, beam_angles, scan, scans_along_path
from cmaplib.sim.space import ARC_TOLERANCE, configuration_space
from cmaplib.sim.world import World

EMPTY = shapely.GeometryCollection()
FACING_UP = (0.0, 0.0, np.pi / 2)


def _walls(world) -> shapely.Geometry:
    """Every wall of a world as lines: the oracle's obstacles (shapely's distance to them)."""
    walls = Walls.of(world)
    return shapely.multilinestrings(np.stack([walls.starts, walls.starts + walls.edges], axis=1))


@pytest.fixture(scope="module")
def wall_world():
    """A room 8 m wide whose far wall, y = 2, is 2 m ahead of a laser at the origin facing it."""
    return World("wall", shapely.box(-4, -1, 4, 2), EMPTY, shapely.Point(0, 0))


@pytest.fixture(scope="module")
def corner_world():
    """A diamond whose convex corner (0, 2) points at a laser at the origin; its faces are at 45 degrees."""
    return World("corner", shapely.box(-6, -1, 6, 10), shapely.Polygon([(0, 2), (3, 5), (0, 8), (-3, 5)]),
                 shapely.Point(0, 0))


@pytest.fixture(scope="module")
def room():
    """An 8 m x 6 m room with a 1 m box: straight constraints and, about the box's corners, arcs."""
    return World("room", shapely.box(0, 0, 8, 6), shapely.box(4, 2, 5, 3), shapely.Point(1.5, 1.5))


def test_the_beams_are_one_degree_apart_and_symmetric():
    angles = np.degrees(beam_angles())
    assert len(angles) == 180
    np.testing.assert_allclose(angles, np.arange(-89.5, 90.0, 1.0), atol=1e-12)
    np.testing.assert_allclose(np.degrees(beam_angles(4, 2 * np.pi)), [-135, -45, 45, 135], atol=1e-12)


def test_the_laser_in_a_unit_square_gives_the_ranges_by_hand():
    square = World("unit", shapely.box(0, 0, 1, 1), EMPTY, shapely.Point(0.5, 0.5))
    x, y, theta = 0.25, 0.5, 0.3
    found = scan(square, (x, y, theta))
    bearing = theta + beam_angles()
    cos, sin = np.cos(bearing), np.sin(bearing)
    with np.errstate(divide="ignore"):  # the first wall along each beam: x = 0 or 1, y = 0 or 1
        to_x = np.where(cos > 0, (1 - x) / cos, -x / cos)
        to_y = np.where(sin > 0, (1 - y) / sin, -y / sin)
    np.testing.assert_allclose(found.ranges, np.minimum(to_x, to_y), rtol=0, atol=1e-12)
    assert found.valid.all() and found.pose == (x, y, theta) and found.max_range == 8.0
    short = scan(square, (x, y, theta), max_range=0.6)
    far = np.minimum(to_x, to_y) >= 0.6
    assert far.any() and not far.all()
    np.testing.assert_array_equal(short.ranges[far], 0.6)
    np.testing.assert_array_equal(short.valid, ~far)


def test_noise_needs_a_generator_and_is_gaussian_on_the_returns(wall_world):
    with pytest.raises(InputError, match="rng"):
        scan(wall_world, FACING_UP, noise_std=0.01)
    clean = scan(wall_world, FACING_UP)
    noisy = [scan(wall_world, FACING_UP, noise_std=0.01, rng=np.random.default_rng(k)).ranges for k in range(20)]
    error = np.array(noisy) - clean.ranges
    assert abs(error.std() - 0.01) < 0.001 and abs(error.mean()) < 0.001


def test_a_wall_gives_its_returns_at_d_0(wall_world):
    laser = scan(wall_world, FACING_UP)
    stream = scan_stream([laser])
    assert stream.points.tobytes() == laser.endpoints().tobytes()  # (the record's own arithmetic)
    bearing = np.pi / 2 + beam_angles()
    ahead = np.abs(2 / np.tan(bearing)) < 4  # the beams that meet the wall y = 2 (by hand: x = 2 cot phi)
    np.testing.assert_allclose(stream.points[ahead], np.c_[2 / np.tan(bearing[ahead]), np.full(ahead.sum(), 2.0)],
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(stream.directions, np.c_[np.cos(bearing), np.sin(bearing)], rtol=0, atol=1e-15)
    for path, point in zip(stream.paths, stream.points):  # the beam, from the laser to its return
        np.testing.assert_array_equal(path, [[0.0, 0.0], point])


@pytest.mark.parametrize("d", [0.25, 0.5])
def test_a_wall_seen_from_2_m_gives_the_parallel_line_at_d(wall_world, d):
    stream = scan_stream([scan(wall_world, FACING_UP)], min_distance=d)
    bearing = np.pi / 2 + beam_angles()
    units = np.c_[np.cos(bearing), np.sin(bearing)]
    beam = [int(np.flatnonzero(np.all(units == u, axis=1))[0]) for u in stream.directions]  # (the beams' own)
    found = dict(zip(beam, stream.points))
    # by hand: the disc driven along beam phi meets the wall's parallel line y = 2 - d at x = (2 - d) cot phi,
    # before the side walls' (x = +-(4 - d)); it is kept when it stays d off the field of view's edges, the
    # first and last beams (0.5 degrees off the x axis)
    across = (2 - d) / np.tan(bearing)
    edge = np.radians(0.5)
    expected = (np.abs(across) < 4 - d - 0.05) & ((2 - d) * np.cos(edge) - np.abs(across) * np.sin(edge) > d + 1e-6)
    assert expected.sum() > 100
    for i in np.flatnonzero(expected):
        np.testing.assert_allclose(found[i], [across[i], 2 - d], rtol=0, atol=1e-9)
    distance = shapely.distance(shapely.points(stream.points), _walls(wall_world))
    np.testing.assert_allclose(distance, d, rtol=0, atol=1e-6)  # every point on the constraint
    assert np.all(stream.directions @ [0.0, 1.0] > 0)  # the motion, toward the constrained side (as a bumper's)
    for path, point, direction in zip(stream.paths, stream.points, stream.directions):
        assert np.array_equal(path[-1], point) and len(path) == 2
        across_beam = direction[0] * path[0][1] - direction[1] * path[0][0]
        assert abs(across_beam) < 1e-12 and path[0] @ direction >= 0  # on the beam, from the laser


@pytest.mark.parametrize("d", [0.0, 0.5])
def test_a_convex_corner_gives_the_arc_of_radius_d_about_it(corner_world, d):
    stream = scan_stream([scan(corner_world, FACING_UP)], min_distance=d)
    corner = np.array([0.0, 2.0])
    distance = shapely.distance(shapely.points(stream.points), _walls(corner_world))
    np.testing.assert_allclose(distance, d, rtol=0, atol=1e-6)
    if d == 0.0:
        return
    offset = stream.points - corner
    on_arc = np.abs(np.hypot(*offset.T) - d) < 1e-6
    assert on_arc.sum() >= 20
    # the arc between the faces' normals, (1, -1) and (-1, -1): below the corner, 45 degrees either side
    angle = np.degrees(np.arctan2(offset[on_arc, 1], offset[on_arc, 0]))
    assert np.all((angle >= -135 - 1e-6) & (angle <= -45 + 1e-6))
    # by hand: |t u - c| = d along the beam u = (cos phi, sin phi): t = 2 sin phi - sqrt(d^2 - 4 cos^2 phi)
    u = stream.directions[on_arc]
    t = 2 * u[:, 1] - np.sqrt(d * d - 4 * u[:, 0] ** 2)
    np.testing.assert_allclose(stream.points[on_arc], t[:, None] * u, rtol=0, atol=1e-9)


def test_a_wall_that_ends_between_two_beams_gives_no_point_off_the_constraint():
    # a thin wall coming toward the laser as the beams sweep, ending at (1, 3) between two beams: beyond the last
    # return it may go on up to the next beam, which the known free region leaves out
    world = World("end", shapely.box(-6, -1, 6, 10), shapely.LineString([(4, 5), (1, 3)]), shapely.Point(0, 0))
    for d in (0.25, 0.5):
        stream = scan_stream([scan(world, FACING_UP, max_range=20.0)], min_distance=d)
        near_the_end = np.hypot(*(stream.points - [1, 3]).T) < 1.5
        assert near_the_end.sum() >= 5
        np.testing.assert_allclose(shapely.distance(shapely.points(stream.points), _walls(world)), d, rtol=0,
                                   atol=1e-6)


def test_the_simulated_sensor_at_the_robot_radius_gives_the_bumpers_constraint(room):
    radius = 0.5
    space = configuration_space(room, radius)
    scans = scans_along_path(space, n_scans=30, every=0.5, seed=5)
    stream = scan_stream(scans, min_distance=radius)
    assert len(stream) > 1000 and stream.info["scans"] == 30
    points = shapely.points(stream.points)
    # exactly at the radius from the walls: the constraint itself
    np.testing.assert_allclose(shapely.distance(points, _walls(room)), radius, rtol=0, atol=1e-6)
    # and on the configuration space's constraints: within 1e-6 on its straight parts, within its arcs'
    # tolerance (buffered as chords) about the box's convex corners
    to_constraint = shapely.distance(points, space.constraints)
    corners = shapely.points(shapely.get_coordinates(room.obstacles))
    near_corner = shapely.distance(points, shapely.multipoints(corners)) < radius + 1e-6
    assert near_corner.sum() > 0
    assert to_constraint[~near_corner].max() < 1e-6
    assert to_constraint[near_corner].max() < ARC_TOLERANCE
    # every path in the free configuration space (the forced split's, 4.2.4)
    free = shapely.buffer(space.free, 1e-9)
    assert all(shapely.covers(free, shapely.LineString(path)) for path in stream.paths)
    # d = 0: the returns lie on the walls
    walls = scan_stream(scans)
    assert shapely.distance(shapely.points(walls.points), _walls(room)).max() < 1e-9


def test_the_same_seed_gives_the_same_scans_and_stream_bit_for_bit(room):
    def run(seed):
        scans = scans_along_path(room, n_scans=12, every=0.3, seed=seed, noise_std=0.01)
        return scans, scan_stream(scans, min_distance=0.5, order="shuffled", seed=seed)

    (first, stream), (again, repeat) = run(3), run(3)
    for a, b in zip(first, again):
        assert a.pose == b.pose and a.ranges.tobytes() == b.ranges.tobytes() and a.time == b.time
    for name in ("points", "directions", "travelled"):
        assert getattr(stream, name).tobytes() == getattr(repeat, name).tobytes()
    assert all(a.tobytes() == b.tobytes() for a, b in zip(stream.paths, repeat.paths))
    other, _ = run(4)
    assert other[1].pose != first[1].pose
    clean = scans_along_path(room, n_scans=12, every=0.3, seed=3)  # (the noise has a stream of its own)
    assert [s.pose for s in clean] == [s.pose for s in first]


def test_scans_are_taken_every_so_many_metres_or_steps(room):
    by_metres = scans_along_path(room, n_scans=40, every=0.3, seed=1)
    np.testing.assert_allclose(np.diff([s.time for s in by_metres]), 0.3, rtol=0, atol=1e-9)
    by_steps = scans_along_path(room, n_scans=40, every=30, every_unit="steps", seed=1, speed=2.0)
    np.testing.assert_allclose(np.diff([s.time for s in by_steps]), 0.15, rtol=0, atol=1e-9)
    # the same path either way (the controller's seed): a scan every 30 steps of 0.01 m is one every 0.3 m
    np.testing.assert_allclose([s.pose for s in by_steps], [s.pose for s in by_metres], rtol=0, atol=1e-9)
    space = configuration_space(room, 0.5)
    assert all(space.is_free(s.pose[:2])[0] for s in by_metres)
    short = scans_along_path(room, distance=2.0, every=0.5, seed=1)
    assert [s.time for s in short] == [0.0, 0.5, 1.0, 1.5, 2.0]


def test_the_travelled_distance_is_the_polyline_through_the_scans_by_default(room):
    scans = scans_along_path(room, n_scans=6, every=0.5, seed=2)
    stream = scan_stream(scans)
    poses = np.array([s.pose[:2] for s in scans])
    expected = np.r_[0.0, np.cumsum(np.hypot(*np.diff(poses, axis=0).T))]
    first_of_scan = np.r_[0, np.flatnonzero(np.diff(stream.travelled)) + 1]
    np.testing.assert_allclose(stream.travelled[first_of_scan], expected, rtol=0, atol=1e-12)
    given = scan_stream(scans, travelled=[s.time for s in scans])
    assert set(given.travelled) == {s.time for s in scans}


def test_decimation_by_scan_beam_and_cell(room):
    scans = scans_along_path(room, n_scans=8, every=0.05, seed=6)  # (scans close together: cells are shared)
    every = scan_stream(scans)
    by_scan = scan_stream(scans, decimation="scans", every=3)
    kept = [scan_stream([s]).points for s in scans[::3]]
    np.testing.assert_array_equal(by_scan.points, np.vstack(kept))
    by_beam = scan_stream(scans, decimation="beams", every=4)
    expected = []
    for laser in scans:  # every 4th beam's return, by the record's own formula
        x, y, theta = laser.pose
        keep = laser.valid & (np.arange(len(laser)) % 4 == 0)
        bearing, r = theta + laser.angles[keep], laser.ranges[keep]
        expected.append(np.c_[x + r * np.cos(bearing), y + r * np.sin(bearing)])
    np.testing.assert_array_equal(by_beam.points, np.vstack(expected))
    by_cell = scan_stream(scans, decimation="cell", eps=0.05)
    cells = np.floor(by_cell.points / 0.05).astype(int)
    assert len(np.unique(cells, axis=0)) == len(by_cell)  # one point a cell ...
    every_cell = np.unique(np.floor(every.points / 0.05).astype(int), axis=0)
    assert len(every_cell) == len(by_cell) < len(every)  # ... in every cell a point fell in
    first = {}
    for point, cell in zip(every.points, map(tuple, np.floor(every.points / 0.05).astype(int))):
        first.setdefault(cell, point)  # the first in scan order
    np.testing.assert_array_equal(by_cell.points, [first[tuple(c)] for c in cells])


def test_beams_without_a_return_are_dropped_or_free_paths(wall_world):
    laser = scan(wall_world, FACING_UP, max_range=3.0)  # the beams beyond 3 m return nothing
    missing = (~laser.valid).sum()
    assert 0 < missing < 180
    dropped = scan_stream([laser])
    assert len(dropped) == 180 - missing and all(len(p) == 2 for p in dropped.paths)
    kept = scan_stream([laser], max_range_policy="path")
    np.testing.assert_array_equal(kept.points, dropped.points)
    assert kept.info["no_return_paths"] == missing and kept.info["lost_paths"] == 0
    # each beam without a return joins the next point's path: laser, the beam's end at 3 m, laser, ..., point
    vertices = np.vstack([p[1:-1:2] for p in kept.paths if len(p) > 2])
    np.testing.assert_allclose(np.hypot(*vertices.T), 3.0, rtol=0, atol=1e-12)
    assert len(vertices) == missing
    assert all(np.all(p[::2][:-1] == 0.0) and np.array_equal(p[-1], q) for p, q in zip(kept.paths, kept.points))
    # d > 0: such beams widen what is known free but join no path
    assert all(len(p) == 2 for p in scan_stream([laser], min_distance=0.5, max_range_policy="path").paths)


def test_the_order_is_the_scans_or_a_seeded_shuffle(room):
    scans = scans_along_path(room, n_scans=4, every=0.5, seed=2)
    ordered = scan_stream(scans)
    shuffled = scan_stream(scans, order="shuffled", seed=9)
    permutation = np.random.default_rng(9).permutation(len(ordered))
    np.testing.assert_array_equal(shuffled.points, ordered.points[permutation])
    np.testing.assert_array_equal(shuffled.directions, ordered.directions[permutation])
    assert all(np.array_equal(shuffled.paths[i], ordered.paths[j]) for i, j in enumerate(permutation))


@pytest.mark.parametrize("options, field", [
    ({"decimation": "half"}, "decimation"),
    ({"order": "random"}, "order"),
    ({"max_range_policy": "keep"}, "max_range_policy"),
    ({"every": 0}, "every"),
    ({"min_distance": -0.1}, "min_distance"),
    ({"eps": 0.0}, "eps"),
    ({"gap": 0.0}, "gap"),
    ({"travelled": [0.0, 1.0]}, "travelled"),
])
def test_bad_options_are_named(wall_world, options, field):
    with pytest.raises(InputError) as caught:
        scan_stream([scan(wall_world, FACING_UP)], **options)
    assert str(caught.value).startswith(f"parameters: {field} = "), str(caught.value)


def test_a_noisy_laser_keeps_its_walls_by_its_own_straightness(wall_world):
    # noise-free, the scan's own straightness is rounding only; with 1 cm of range noise it is about three
    # standard deviations of the returns' deviations, so that the wall stays one wall
    noisy = [scan(wall_world, FACING_UP, noise_std=0.01, rng=np.random.default_rng(k)) for k in range(5)]
    own = scan_stream(noisy, min_distance=0.5)
    every_chord = scan_stream(noisy, min_distance=0.5, straightness=np.inf)
    strict = scan_stream(noisy, min_distance=0.5, straightness=1e-9)
    assert len(strict) == 0 and len(own) > 0.8 * len(every_chord) > 400
    error = np.abs(shapely.distance(shapely.points(own.points), _walls(wall_world)) - 0.5)
    assert np.median(error) < 0.01 and error.max() < 0.05  # (the noise's size)


def test_the_scan_record_is_the_readers(wall_world):
    laser = scan(wall_world, FACING_UP)
    assert isinstance(laser, Scan) and len(laser) == 180
    with pytest.raises(InputError, match="n_scans, distance"):
        scans_along_path(wall_world)


def test_the_identifier_takes_a_range_stream(wall_world):
    stream = scan_stream([scan(wall_world, FACING_UP)], min_distance=0.5)
    ahead = np.abs(stream.points[:, 0]) < 3.0  # the wall's parallel line, y = 1.5
    identifier = ConstraintIdentifier().fit(stream.points[ahead], stream.directions[ahead],
                                            [stream.paths[i] for i in np.flatnonzero(ahead)])
    assert 1 <= len(identifier.primitives_) <= 3
    for primitive in identifier.primitives_:  # on the line y = 1.5, the constraint, to the floats
        np.testing.assert_allclose(shapely.get_coordinates(primitive.geometry)[:, 1], 1.5, rtol=0, atol=1e-6)
