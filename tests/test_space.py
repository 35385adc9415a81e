"""The configuration space: constraints against closed forms (Fig. 1)."""

import numpy as np
import pytest
import shapely

from cmaplib.errors import InputError
from cmaplib.sim import World, configuration_space
from cmaplib.sim.space import ARC_TOLERANCE, quad_segments


def _world(boundary, obstacles=None, start=(1.0, 1.0)):
    return World("t", boundary, obstacles if obstacles is not None else shapely.GeometryCollection(),
                 shapely.Point(start))


def test_square_room_constraints_are_the_inward_offset():
    space = configuration_space(_world(shapely.box(0, 0, 4, 3)), 0.5)
    # a convex room eroded by r is the room shrunk by r on every side: 3 m x 2 m, sharp corners
    assert space.constraint_length == pytest.approx(2 * (3 + 2))
    assert space.free.area == pytest.approx(6.0)
    assert space.free.equals(shapely.box(0.5, 0.5, 3.5, 2.5))


def test_box_obstacle_constraint_has_quarter_circle_corners():
    r = 0.5
    space = configuration_space(_world(shapely.box(0, 0, 10, 10), shapely.box(4, 4, 5, 5)), r)
    hole = shapely.LineString(space.free.interiors[0].coords)
    # closed form: the four sides plus a full circle of radius r, drawn as 4q chords
    q = quad_segments(r)
    assert hole.length == pytest.approx(4 * 1.0 + 4 * q * 2 * r * np.sin(np.pi / (4 * q)), rel=1e-12)
    assert hole.length == pytest.approx(4 * 1.0 + 2 * np.pi * r, rel=1e-3)
    # every vertex of a corner arc is at distance r from its box corner; chords deviate < ARC_TOLERANCE
    coords = np.asarray(hole.coords)
    mids = 0.5 * (coords[1:] + coords[:-1])
    box = shapely.box(4, 4, 5, 5)
    assert np.all(shapely.distance(box, shapely.points(coords)) == pytest.approx(r, abs=1e-9))
    assert np.all(shapely.distance(box, shapely.points(mids)) >= r - ARC_TOLERANCE)


def test_quad_segments_meets_its_tolerance():
    for radius in (0.25, 0.5, 2.0):
        q = quad_segments(radius)
        half = (np.pi / 2) / q / 2
        assert radius * (1 - np.cos(half)) <= ARC_TOLERANCE
        half_fewer = (np.pi / 2) / (q - 1) / 2
        assert radius * (1 - np.cos(half_fewer)) > ARC_TOLERANCE


def test_thin_wall_is_a_stadium():
    r = 0.5
    space = configuration_space(_world(shapely.box(0, 0, 10, 10), shapely.LineString([(3, 5), (7, 5)])), r)
    hole = shapely.LineString(space.free.interiors[0].coords)
    q = quad_segments(r)
    assert hole.length == pytest.approx(2 * 4 + 4 * q * 2 * r * np.sin(np.pi / (4 * q)), rel=1e-12)


def test_component_with_the_start_is_kept():
    # a wall with a 0.8 m gap: a robot of 1 m diameter cannot pass, so only the start's half is free
    wall = shapely.MultiLineString([[(5, 0), (5, 4.6)], [(5, 5.4), (5, 10)]])
    space = configuration_space(_world(shapely.box(0, 0, 10, 10), wall, start=(1, 1)), 0.5)
    assert space.free.bounds[2] < 5


def test_ray_exit_by_hand():
    space = configuration_space(_world(shapely.box(0, 0, 4, 3)), 0.5)
    assert space.ray_exit(np.array([1.0, 1.0]), np.array([1.0, 0.0])) == pytest.approx(2.5)
    d = np.array([1.0, 1.0]) / np.sqrt(2)
    assert space.ray_exit(np.array([1.0, 1.0]), d) == pytest.approx(1.5 * np.sqrt(2))


def test_start_not_free_is_named():
    with pytest.raises(InputError, match=r"start = \[0.2, 1.0\]: not free for a robot of radius 0.5 m"):
        configuration_space(_world(shapely.box(0, 0, 4, 3), start=(0.2, 1.0)), 0.5)


def test_robot_that_fits_nowhere_is_named():
    with pytest.raises(InputError, match="robot_radius = 2.0: the robot fits nowhere"):
        configuration_space(_world(shapely.box(0, 0, 4, 3)), 2.0)
    with pytest.raises(InputError, match="robot_radius = -1"):
        configuration_space(_world(shapely.box(0, 0, 4, 3)), -1)


@pytest.mark.parametrize("name", ["aaai1994", "nmah"])
def test_is_free_xy_is_shapelys_intersects(name, rng):
    from cmaplib.sim.world import load_world

    space = configuration_space(load_world(name), 0.5)
    lo, hi = np.array(space.free.bounds[:2]) - 1.0, np.array(space.free.bounds[2:]) + 1.0
    uniform = rng.uniform(lo, hi, (3000, 2))
    # on and next to the constraints, and on the horizontals through their vertices
    vertices = shapely.get_coordinates(space.constraints)
    near = vertices[rng.integers(len(vertices), size=1000)] + rng.normal(0, 1e-6, (1000, 2)) * rng.choice(
        [0.0, 1e-6, 1.0], (1000, 1))
    along = np.c_[rng.uniform(lo[0], hi[0], 1000), vertices[rng.integers(len(vertices), size=1000), 1]]
    points = np.vstack([uniform, near, along])
    expected = shapely.intersects_xy(space.free, points[:, 0], points[:, 1])
    assert [space.is_free_xy(x, y) for x, y in points] == expected.tolist()
    assert 0.2 < expected.mean() < 0.9


def test_ray_exit_equals_shapelys_first_crossing(rng):
    from cmaplib.sim.world import load_world

    space = configuration_space(load_world("aaai1994"), 0.5)
    for _ in range(200):
        origin = space.start + rng.uniform(-0.5, 0.5, 2)
        angle = rng.uniform(0, 2 * np.pi)
        direction = np.array([np.cos(angle), np.sin(angle)])
        ray = shapely.linestrings([origin, origin + 100.0 * direction])
        hits = shapely.get_coordinates(shapely.intersection(ray, space.constraints))
        expected = np.min(np.hypot(*(hits - origin).T))
        assert space.ray_exit(origin, direction) == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("name", ["aaai1994", "nmah", "fig1_office"])
def test_nearest_constraint_point_is_shapelys_interpolate_of_project_to_the_bit(name, rng):
    from cmaplib.sim import load_world

    space = configuration_space(load_world(name), 0.5)
    constraints = space.constraints
    coords = shapely.get_coordinates(constraints)
    minx, miny, maxx, maxy = constraints.bounds
    # near vertices (where the nearest point sits at a part's end), on vertices, and anywhere
    starts = np.array([part.coords[0] for part in shapely.get_parts(constraints)])
    points = np.vstack([coords[rng.integers(0, len(coords), 1500)] + rng.normal(scale=0.3, size=(1500, 2)),
                        coords[:40], starts, starts + [0.05, -0.05], starts - 0.05,
                        np.c_[rng.uniform(minx, maxx, 500), rng.uniform(miny, maxy, 500)]])
    for point in points:
        expected = constraints.interpolate(constraints.project(shapely.Point(*point))).coords[0]
        got = space.nearest_constraint_point(point)
        assert (got[0], got[1]) == expected, point
    assert shapely.distance(shapely.Point(*space.nearest_constraint_point(points[0])), constraints) < 1e-12


def test_nearest_constraint_point_at_a_parts_end_is_geos_last_vertex_of_the_part_before():
    # the nearest point of aaai1994's constraints to this point is the first vertex (25.5, 18) of the second
    # part; its length measure equals the end of the first part, and GEOS's interpolate gives that part's last
    # vertex (0.5, 0.5): kept, since the wall follower's streams were made so (docs/decisions.md)
    from cmaplib.sim import load_world

    space = configuration_space(load_world("aaai1994"), 0.5)
    point = (24.05942832190226, 18.08013333219064)
    assert tuple(space.nearest_constraint_point(point)) == (0.5, 0.5)
    assert space.constraints.interpolate(space.constraints.project(shapely.Point(point))).coords[0] == (0.5, 0.5)
