"""The grid of bounding boxes against brute force, with shapely as the distance oracle."""

import numpy as np
import pytest
import shapely

from cmaplib.method.grid_index import GridIndex
from cmaplib.method.primitives import LineSegment


def _segments(rng, count, spread=20.0):
    starts = rng.uniform(-spread, spread, (count, 2))
    ends = starts + rng.normal(0.0, 1.5, (count, 2)) * rng.choice([0.1, 1.0, 6.0], (count, 1))
    return [shapely.LineString([a, b]) for a, b in zip(starts, ends)]


@pytest.fixture
def filed():
    rng = np.random.default_rng(7)
    lines = _segments(rng, 300)
    index = GridIndex(cell=1.0)
    keys = list(range(0, 900, 3))  # keys need not be consecutive
    for key, line in zip(keys, lines):
        index.insert(key, line.bounds)
    # take some out again: they must never be answered
    removed = set(keys[::7])
    for key in removed:
        index.remove(key)
    return index, dict(zip(keys, lines)), removed


def test_closest_equals_brute_force_by_distance_then_key(filed):
    index, lines, removed = filed
    live = {k: g for k, g in lines.items() if k not in removed}
    rng = np.random.default_rng(8)
    queries = np.vstack([rng.uniform(-25, 25, (150, 2)), rng.uniform(-200, 200, (20, 2))])
    for point in queries:
        p = shapely.Point(point)
        brute = sorted((float(shapely.distance(g, p)), k) for k, g in live.items())[:3]
        visited = []

        def distance(key, visited=visited, p=p):
            visited.append(key)
            return float(shapely.distance(lines[key], p))

        assert index.closest(point, 3, distance) == brute
        assert not removed & set(visited)
    # among the primitives it visits few of them
    visited = []
    origin = shapely.Point(0.0, 0.0)
    index.closest(np.zeros(2), 3, lambda key: visited.append(key) or float(shapely.distance(lines[key], origin)))
    assert 3 <= len(visited) < len(live) / 5


def test_closest_breaks_a_distance_tie_by_the_lower_key():
    index = GridIndex(cell=1.0)
    for key, x in ((5, 2.0), (2, -2.0), (9, 0.0)):  # three vertical segments; 2 and 5 tie
        index.insert(key, (x, -1.0, x, 1.0))
    distances = {5: 2.0, 2: 2.0, 9: 0.0}
    assert index.closest(np.zeros(2), 2, distances.__getitem__) == [(0.0, 9), (2.0, 2)]


def test_along_holds_every_segment_the_path_crosses(filed):
    index, lines, removed = filed
    rng = np.random.default_rng(9)
    boxes_checked = 0
    for _ in range(60):
        path = np.cumsum(rng.normal(0.0, 4.0, (rng.integers(2, 6), 2)), axis=0)
        path[:, 0] += rng.choice([0.0, 1.0])  # some vertical and horizontal legs, on cell borders
        travelled = shapely.LineString(path)
        crossed = {k for k, g in lines.items() if k not in removed and travelled.intersects(g)}
        found = index.along(path)
        assert crossed <= found
        assert not removed & found
        # and no box that the path's own box misses
        lo, hi = path.min(axis=0), path.max(axis=0)
        assert all(g.bounds[0] <= hi[0] and g.bounds[2] >= lo[0] and g.bounds[1] <= hi[1] and g.bounds[3] >= lo[1]
                   for g in (lines[k] for k in found))
        boxes_checked += len(found)
    assert boxes_checked > 100  # (the box test above ran on something)


def test_along_a_path_on_a_cell_border():
    index = GridIndex(cell=1.0)
    index.insert(1, (0.5, 2.0, 1.0, 2.0))  # in column 0, ending on x = 1
    index.insert(2, (1.0, 0.0, 1.5, 0.5))  # in column 1, starting on x = 1
    index.insert(3, (0.5, 2.5, 0.9, 2.5))  # in a cell the path passes, short of x = 1
    assert index.along(np.array([[1.0, -1.0], [1.0, 3.0]])) == {1, 2}  # x = 1 borders both columns
    assert index.along(np.array([[3.0, 3.0], [4.0, 4.0]])) == set()
    # a diagonal through the cells of box 3 that passes it by 1e-6 m, and one that touches its corner
    assert index.along(np.array([[0.9 + 1e-6, 2.5], [1.9 + 1e-6, 1.5]])) == set()
    assert index.along(np.array([[0.9, 2.5], [1.9, 1.5]])) == {3}


def test_closest_measures_filed_segments_itself_and_asks_once_for_the_others():
    rng = np.random.default_rng(11)
    lines = _segments(rng, 400, spread=15.0)
    index = GridIndex(cell=1.0)
    for key, line in enumerate(lines):
        coords = np.asarray(line.coords)
        # even keys are filed with their segment, odd ones by their box only
        index.insert(key, line.bounds, coords.ravel() if key % 2 == 0 else None)
    asked_in_all = 0
    for point in np.vstack([rng.uniform(-18, 18, (200, 2)), [[1e3, -1e3]]]):
        p = shapely.Point(point)
        asked = []

        def distance(key, asked=asked, p=p):
            asked.append(key)
            return float(shapely.distance(lines[key], p))

        found = index.closest(point, 3, distance)
        brute = sorted((float(shapely.distance(g, p)), k) for k, g in enumerate(lines))[:3]
        assert [k for _, k in found] == [k for _, k in brute]
        np.testing.assert_allclose([d for d, _ in found], [d for d, _ in brute], rtol=1e-12, atol=1e-12)
        assert all(k % 2 == 1 for k in asked) and len(asked) == len(set(asked))
        asked_in_all += len(asked)
    assert asked_in_all > 100  # (the others were asked for: the test above ran on something)


def test_the_grid_grows_and_empties():
    index = GridIndex(cell=0.5)
    rng = np.random.default_rng(12)
    boxes = {}
    for key in range(3000):  # past the first table, pool and key arrays many times over
        x, y = rng.uniform(-40, 40, 2)
        boxes[key] = (x, y, x + rng.uniform(0, 3), y + rng.uniform(0, 3))
        index.insert(key, boxes[key])
    assert len(index) == 3000
    assert index.along(np.array([[-50.0, -50.0], [50.0, 50.0]])) == {
        k for k, (x0, y0, x1, y1) in boxes.items() if shapely.box(x0, y0, x1, y1).intersects(
            shapely.LineString([(-50, -50), (50, 50)]))}
    for key in range(0, 3000, 2):
        index.remove(key)
    assert len(index) == 1500
    closest = index.closest(np.zeros(2), 3, lambda k: 0.0)
    assert len(closest) == 3 and all(k % 2 for _, k in closest)
    for key in range(1, 3000, 2):
        index.remove(key)
    assert len(index) == 0 and index.closest(np.zeros(2), 3, lambda k: 0.0) == []
    index.insert(7, (0.0, 0.0, 1.0, 1.0))
    assert index.along(np.array([[0.5, -1.0], [0.5, 2.0]])) == {7}


def test_bad_keys_are_refused():
    index = GridIndex()
    index.insert(3, (0.0, 0.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="key 3 is filed already"):
        index.insert(3, (0.0, 0.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="non-negative"):
        index.insert(-1, (0.0, 0.0, 1.0, 1.0))
    with pytest.raises(KeyError):
        index.remove(4)


def _passes_through(path, line, eps):
    travelled = shapely.LineString(path)
    ends = shapely.points(path[[0, -1]])
    return travelled.intersects(line) and bool(np.all(shapely.distance(line, ends) > eps))


def test_crossings_decide_as_shapely_does_and_leave_only_what_is_too_near_to_call():
    rng = np.random.default_rng(13)
    lines = _segments(rng, 300, spread=10.0)
    # degenerate ones: a zero-length segment, segments on a common line, touching at an end
    lines += [shapely.LineString([(1.0, 1.0), (1.0, 1.0)]), shapely.LineString([(-3.0, 0.0), (3.0, 0.0)]),
              shapely.LineString([(3.0, 0.0), (3.0, 4.0)]), shapely.LineString([(0.1, 0.1), (0.3, 0.3)])]
    index = GridIndex(cell=1.0)
    for key, line in enumerate(lines):
        index.insert(key, line.bounds, np.asarray(line.coords).ravel())
    eps = 0.01
    paths = [np.cumsum(rng.normal(0.0, 3.0, (rng.integers(2, 5), 2)), axis=0) for _ in range(150)]
    paths += [np.array([[-5.0, 0.0], [5.0, 0.0]]),  # along the horizontal segment, through its ends
              np.array([[3.0, -2.0], [3.0, 6.0]]),  # along the vertical one
              np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.5]]),  # through the zero-length one's point, on 0.1-0.3
              np.array([[3.0, 4.0], [4.0, 5.0]])]  # starting on the vertical one's end
    undecided_total = passed_total = 0
    for path in paths:
        passed, undecided = index.crossings(path, eps)
        truth = {k for k, line in enumerate(lines) if _passes_through(path, line, eps)}
        assert set(passed) <= truth <= set(passed) | set(undecided)
        assert passed == sorted(passed) and undecided == sorted(undecided)
        # an undecided key is one the path meets within rounding of a sign, never one far from it
        for key in undecided:
            assert shapely.distance(lines[key], shapely.LineString(path)) < 1e-9
        undecided_total += len(undecided)
        passed_total += len(passed)
    assert passed_total > 1000  # most crossings are decided here (1475 of them)
    assert undecided_total >= 4  # (6) the degenerate paths' keys went to shapely, not to a guess


def test_crossings_leave_keys_filed_without_a_segment_to_the_caller():
    index = GridIndex()
    index.insert(0, (0.0, -1.0, 0.0, 1.0), (0.0, -1.0, 0.0, 1.0))
    index.insert(1, (2.0, -1.0, 2.0, 1.0))
    index.insert(2, (4.0, -1.0, 4.0, 1.0), (4.0, -1.0, 4.0, 1.0))
    path = np.array([[-1.0, 0.0], [4.005, 0.0]])  # ends 0.005 past segment 2: within eps of it
    assert index.crossings(path, 0.01) == ([0], [1])
    assert index.crossings(path, 0.001) == ([0, 2], [1])


def test_closest_distance_of_a_filed_line_is_the_line_primitives_own_to_the_bit():
    rng = np.random.default_rng(14)
    lines = [LineSegment.from_points(rng.uniform(-5, 5, 2) + rng.normal(0, 1, (rng.integers(1, 6), 2)))
             for _ in range(200)]
    index = GridIndex()
    for key, line in enumerate(lines):
        index.insert(key, line.bounds, (*line.start, *line.end))
    for point in rng.uniform(-7, 7, (300, 2)):
        for distance, key in index.closest(point, 3, None):
            assert distance == float(lines[key].distance(point)[0])
