"""The grid of bounding boxes against brute force, with shapely as the distance oracle."""

import numpy as np
import pytest
import shapely

from cmaplib.grid_index import GridIndex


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
