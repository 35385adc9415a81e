"""The shared geometry (cmaplib.geometry) against shapely and literal formulas: hulls, distances, crossings,
the four segment-cell walks and the samplers."""

import numpy as np
import pytest
import shapely

from cmaplib.geometry.cells import (
    bresenham_start,
    bresenham_step,
    column_rows,
    column_span,
    path_samples,
    polyline_samples,
    segment_samples,
    traversal_count,
    traversal_start,
    traversal_step,
)
from cmaplib.geometry.hull import convex_hull_2d, hull_vertices, lexicographic_order, monotone_chain
from cmaplib.geometry.segments import (
    point_segment_distance,
    segment_crossing,
    segment_distance,
    segment_meets_box,
    segments_meet,
)


def _shapely_hull(points):
    hull = shapely.convex_hull(shapely.multipoints(points))
    corners = np.asarray(hull.exterior.coords)[:-1] if hull.geom_type == "Polygon" else np.asarray(hull.coords)
    first = np.all(points[None, :, :] == corners[:, None, :], axis=-1).argmax(axis=1)
    return np.unique(first)


@pytest.mark.parametrize("case", ["normal", "grid", "duplicates", "collinear", "two"])
def test_hull_vertices_are_shapelys_corners_first_of_coincident_points(rng, case):
    points = {
        "normal": rng.normal(size=(200, 2)),
        "grid": np.array(np.meshgrid(np.arange(9.0), np.arange(7.0))).reshape(2, -1).T,  # collinear edges
        "duplicates": np.repeat(rng.normal(size=(40, 2)), 3, axis=0)[rng.permutation(120)],
        "collinear": np.c_[np.linspace(0, 1, 50), 2 * np.linspace(0, 1, 50)][rng.permutation(50)],
        "two": np.array([[1.0, 2.0], [1.0, 2.0], [3.0, -1.0]]),
    }[case]
    np.testing.assert_array_equal(hull_vertices(points), _shapely_hull(points))


def test_the_one_point_to_segment_distance_is_shapelys(rng):
    from cmaplib.sim.explore import least_segment_distance

    a, b = rng.normal(size=(60, 2)), rng.normal(size=(60, 2))
    b[:5] = a[:5]  # zero-length segments are points
    points = rng.normal(scale=2.0, size=(40, 2))
    segments = shapely.linestrings(np.stack([a, b], axis=1))
    expected = shapely.distance(segments[None, :], shapely.points(points)[:, None])
    for i, p in enumerate(points):
        found = [point_segment_distance(tuple(p), tuple(a[j]), tuple(b[j] - a[j])) for j in range(60)]
        np.testing.assert_allclose(found, expected[i], rtol=0, atol=1e-12)
        assert least_segment_distance(p[0], p[1], a, b) == min(found)
    # 3-D, by hand: (1, 1, 1) to the x axis from 0 to 2 is sqrt(2); beyond its end, to the end
    assert point_segment_distance((1.0, 1.0, 1.0), (0.0, 0.0, 0.0), (2.0, 0.0, 0.0)) == np.sqrt(2.0)
    assert point_segment_distance((3.0, 0.0, 0.0), (0.0, 0.0, 0.0), (2.0, 0.0, 0.0)) == 1.0


def test_segment_samples_are_half_a_cell_apart_with_both_ends_and_only_mark_cells_the_segment_meets():
    rng = np.random.default_rng(2)
    cell = 0.2
    a, b = rng.uniform(-3, 3, (40, 2)), rng.uniform(-3, 3, (40, 2))
    b[:3] = a[:3]  # (zero length: the point, twice)
    samples = segment_samples(a, b, cell)
    at = 0
    for k in range(len(a)):
        n = max(1, int(np.ceil(2.0 * np.hypot(*(b[k] - a[k])) / cell))) + 1
        part = samples[at:at + n]
        at += n
        assert np.array_equal(part[0], a[k]) and np.array_equal(part[-1], a[k] + 1.0 * (b[k] - a[k]))
        assert np.all(np.hypot(*np.diff(part, axis=0).T) <= cell / 2 + 1e-12)
        segment = shapely.LineString([a[k], b[k]]) if k >= 3 else shapely.Point(a[k])
        for i, j in {tuple(c) for c in np.floor(part / cell).astype(int)}:
            square = shapely.box(i * cell, j * cell, (i + 1) * cell, (j + 1) * cell)
            assert square.distance(segment) < 1e-9  # (shapely: the cell meets the segment)
    assert at == len(samples)


def test_a_polyline_is_sampled_segment_by_segment_and_a_single_vertex_is_itself():
    vertices = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.35]])
    samples = polyline_samples(vertices, 0.2)
    assert len(samples) == (10 + 1) + (4 + 1)  # ceil(2 x 1 / 0.2) + 1 and ceil(2 x 0.35 / 0.2) + 1
    assert np.array_equal(polyline_samples(vertices[:1], 0.2), vertices[:1])


def _hull_cases(rng):
    return [rng.normal(size=(200, 2)), np.repeat(rng.normal(size=(40, 2)), 3, axis=0)[rng.permutation(120)],
            np.array(np.meshgrid(np.arange(9.0), np.arange(7.0))).reshape(2, -1).T,
            np.c_[np.linspace(0, 1, 50), 2 * np.linspace(0, 1, 50)][rng.permutation(50)],
            np.round(rng.normal(size=(300, 2)), 1)]  # (many ties in x and in y)


def test_the_polygons_hull_is_the_monotone_chain_of_two_stable_sorts_and_shapelys_ring(rng):
    for points in _hull_cases(rng):
        by_y = np.argsort(points[:, 1], kind="mergesort")
        order = by_y[np.argsort(points[by_y, 0], kind="mergesort")]  # (what convex_hull_2d sorted by before)
        assert np.array_equal(lexicographic_order(points), order)
        hull = convex_hull_2d(points)
        assert np.array_equal(hull, monotone_chain(points, order))
        expected = shapely.convex_hull(shapely.multipoints(points))
        if expected.geom_type == "LineString":  # (collinear: the two extremes, lowest-leftmost first)
            extremes = np.asarray(expected.coords)
            assert np.array_equal(points[hull], extremes[np.lexsort((extremes[:, 1], extremes[:, 0]))])
        else:
            ring = shapely.Polygon(points[hull])
            assert ring.is_valid and shapely.is_ccw(ring.exterior)
            assert abs(ring.area - expected.area) <= 1e-12 * max(expected.area, 1.0)
            assert len(hull) == len(expected.exterior.coords) - 1  # (no collinear vertex, none twice)


def test_the_3d_segment_distance_is_the_polygons_former_formula_to_the_bit(rng):
    points, a, b = rng.normal(size=(300, 3)), rng.normal(size=3), rng.normal(size=3)
    for end in (b, a):  # (a == b: the distance to a point)
        e = end - a
        length2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2]
        expected = []
        for p in points - a:
            t = 0.0 if length2 == 0.0 else min(max((p[0] * e[0] + p[1] * e[1] + p[2] * e[2]) / length2, 0.0), 1.0)
            d = p - t * e
            expected.append(np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))
        assert np.array_equal(segment_distance(points, a, end), np.array(expected))


def test_a_certain_crossing_is_shapelys_and_a_touch_is_not_certain(rng):
    ends = rng.uniform(0, 4, size=(2000, 8))
    decided = 0
    for ax, ay, bx, by, cx, cy, dx, dy in ends:
        status = segment_crossing(ax, ay, bx, by, cx, cy, dx, dy)
        meets = shapely.LineString([(ax, ay), (bx, by)]).intersects(shapely.LineString([(cx, cy), (dx, dy)]))
        if status != -1:
            decided += 1
            assert status == int(meets)
        assert segments_meet(ax, ay, bx, by, cx, cy, dx, dy) == (status != 0)
    assert decided == len(ends)  # (random ends: every sign is certain)
    assert segment_crossing(0.0, 0.0, 2.0, 0.0, 1.0, 0.0, 1.0, 3.0) == -1  # (c on a-b)
    assert segment_crossing(0.0, 0.0, 2.0, 0.0, 0.0, 1.0, 2.0, 1.0) == 0  # (parallel, apart)


def test_a_segment_meets_a_box_as_shapely_says(rng):
    box = np.array([1.0, 1.0, 2.0, 3.0])
    met = 0
    for ax, ay, bx, by in rng.uniform(0, 4, size=(2000, 4)):
        expected = shapely.LineString([(ax, ay), (bx, by)]).intersects(shapely.box(*box))
        assert segment_meets_box(ax, ay, bx, by, box, 0.0) == expected
        met += expected
    assert 0 < met < 2000
    assert segment_meets_box(0.0, 1.5, 0.99, 1.5, box, 0.02) and not segment_meets_box(0.0, 1.5, 0.99, 1.5, box, 0.0)


def _walked_columns(a, b, x0, y0, cell):
    first, last = column_span(a[0], b[0], x0, cell)
    return {(ix, iy) for ix in range(first, last + 1)
            for iy in range(column_rows(a[0], a[1], b[0], b[1], ix, x0, y0, cell)[0],
                            column_rows(a[0], a[1], b[0], b[1], ix, x0, y0, cell)[1] + 1)}


def test_the_column_walk_holds_every_cell_the_segment_touches_and_only_those(rng):
    x0, y0, cell = -0.3, 0.7, 0.25
    ends = rng.uniform(-2, 2, size=(300, 4))
    ends[:20, 2] = ends[:20, 0]  # (vertical)
    ends[20:40, 3] = ends[20:40, 1]  # (horizontal)
    ends[40:50, 0:2] = x0 + cell * np.round((ends[40:50, 0:2] - x0) / cell)  # (an end on a cell's corner)
    for ax, ay, bx, by in ends:
        segment = shapely.LineString([(ax, ay), (bx, by)])
        found = _walked_columns((ax, ay), (bx, by), x0, y0, cell)
        ix0, iy0 = int(np.floor((min(ax, bx) - x0) / cell)) - 2, int(np.floor((min(ay, by) - y0) / cell)) - 2
        ix1, iy1 = int(np.floor((max(ax, bx) - x0) / cell)) + 2, int(np.floor((max(ay, by) - y0) / cell)) + 2
        for ix in range(ix0, ix1 + 1):
            for iy in range(iy0, iy1 + 1):
                square = shapely.box(x0 + ix * cell, y0 + iy * cell, x0 + (ix + 1) * cell, y0 + (iy + 1) * cell)
                gap = square.distance(segment)
                if gap == 0.0:
                    assert (ix, iy) in found  # every cell the segment touches (a border too)
                elif gap > 1e-6:
                    assert (ix, iy) not in found  # nothing beyond the rounding's widening


def test_bresenham_walks_8_connected_cells_within_half_a_cell_of_the_line(rng):
    assert [(0, 0), (1, 0), (2, 1), (3, 1)] == _bresenham(0, 0, 3, 1)
    assert [(2, 2), (1, 1), (0, 0)] == _bresenham(2, 2, 0, 0)
    assert [(5, -1)] == _bresenham(5, -1, 5, -1)
    for x, y, x1, y1 in rng.integers(-20, 20, size=(300, 4)):
        cells = np.array(_bresenham(x, y, x1, y1))
        assert tuple(cells[0]) == (x, y) and tuple(cells[-1]) == (x1, y1)
        assert len(cells) == max(abs(x1 - x), abs(y1 - y)) + 1  # one cell a step of the major axis
        assert np.all(np.abs(np.diff(cells, axis=0)) <= 1)
        major = 0 if abs(x1 - x) >= abs(y1 - y) else 1
        if len(cells) > 1:
            start, end = np.array([x, y]), np.array([x1, y1])
            t = (cells[:, major] - start[major]) / (end[major] - start[major])
            exact = start[1 - major] + t * (end[1 - major] - start[1 - major])
            assert np.all(np.abs(cells[:, 1 - major] - exact) <= 0.5 + 1e-12)


def _bresenham(x, y, x1, y1):
    walk = bresenham_start(x, y, x1, y1)
    cells = [(int(walk[0]), int(walk[1]))]
    while (walk[0], walk[1]) != (x1, y1):
        walk = bresenham_step(walk)
        cells.append((int(walk[0]), int(walk[1])))
    return cells


def test_the_traversal_visits_in_order_every_cell_whose_inside_the_segment_enters(rng):
    for ax, ay, bx, by in rng.uniform(-4, 4, size=(300, 4)):
        cells = _traversal(ax, ay, bx, by)
        segment = shapely.LineString([(ax, ay), (bx, by)])
        expected = {(ix, iy) for ix in range(int(np.floor(min(ax, bx))), int(np.floor(max(ax, bx))) + 1)
                    for iy in range(int(np.floor(min(ay, by))), int(np.floor(max(ay, by))) + 1)
                    if segment.intersection(shapely.box(ix, iy, ix + 1, iy + 1)).length > 0.0}
        assert set(cells) == expected and len(cells) == len(expected)
        assert cells[0] == (np.floor(ax), np.floor(ay)) and cells[-1] == (np.floor(bx), np.floor(by))
        assert all(abs(p[0] - q[0]) + abs(p[1] - q[1]) == 1 for p, q in zip(cells, cells[1:]))


def _traversal(ax, ay, bx, by):
    walk, cells = traversal_start(ax, ay, bx, by), []
    for _ in range(traversal_count(ax, ay, bx, by)):
        cells.append(walk[:2])
        walk = traversal_step(walk)
    return cells


def test_through_a_corner_the_traversal_steps_in_y_first_and_along_a_border_it_keeps_its_cells():
    assert _traversal(0.5, 0.5, 2.5, 2.5) == [(0, 0), (0, 1), (1, 1), (1, 2), (2, 2)]  # (corners (1, 1), (2, 2))
    assert _traversal(2.5, 2.5, 0.5, 0.5) == [(2, 2), (2, 1), (1, 1), (1, 0), (0, 0)]
    assert _traversal(0.2, 1.0, 2.7, 1.0) == [(0, 1), (1, 1), (2, 1)]  # (on a row's border: the row above it)
    assert _traversal(1.5, 0.5, 1.5, 0.7) == [(1, 0)]  # (within one cell)


def test_path_samples_are_at_most_a_step_apart_from_the_first_vertex_to_the_last():
    path = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.3], [1.0, 0.3]])
    samples = path_samples(path, 0.25)
    assert len(samples) == 4 + 2 + 1 + 1  # ceil(1 / 0.25), ceil(0.3 / 0.25), a zero-length edge's one, the last
    assert np.array_equal(samples[0], path[0]) and np.array_equal(samples[-1], path[-1])
    assert np.all(np.hypot(*np.diff(samples, axis=0).T) <= 0.25 + 1e-12)
    assert np.allclose(samples[:4, 0], [0.0, 0.25, 0.5, 0.75]) and np.allclose(samples[4:6, 1], [0.0, 0.15])
