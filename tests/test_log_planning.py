"""Planning on a map from a laser log against the log's own grid: hand-made grids and maps, counted by hand."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from cmaplib.evaluation.log_planning import LogGrid, check_plans, planning_check, pose_pairs
from cmaplib.formats.map_server import FREE, OCCUPIED, UNKNOWN
from cmaplib.formats.scans import Scan
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import LineSegment
from cmaplib.planning import planner_for

LOGS = Path(__file__).resolve().parents[2] / "shared" / "logs"
KEYS = {"pairs", "found_percent", "refused_percent", "valid_percent", "valid_of_all_percent",
        "invalid_near_occupied_percent", "valid_where_seen_percent", "length_ratio_median"}
#: planning_check's keys: check_plans' and the planner's margin beyond the robot's radius.
CHECK_KEYS = KEYS | {"margin"}
RESOLUTION, RADIUS = 0.05, 0.12


def _wall(a, b, n=20):
    points = np.linspace(a, b, n)
    return LineSegment.from_points(points, np.tile((0.0, 1.0), (n, 1)))


def _room_image(door=True):
    """A 2 m square room of 40 x 40 cells (origin (0, 0)), walled by its outer cells, split by column 20.

    The interior wall fills x in [1.0, 1.05]; the door, image rows 16-23, is y in [0.8, 1.2].
    """
    image = np.full((40, 40), FREE, dtype=np.uint8)
    image[0, :] = image[-1, :] = image[:, 0] = image[:, -1] = OCCUPIED
    image[:, 20] = OCCUPIED
    if door:
        image[16:24, 20] = FREE
    return image


def _room_grid(door=True):
    return LogGrid(_room_image(door), (0.0, 0.0), RESOLUTION, RADIUS)


def _room_model(interior=True):
    """The room's occupied cells' faces as lines (the map of the obstacles' boundary)."""
    lo, hi = 0.05, 1.95
    walls = [_wall((lo, lo), (hi, lo)), _wall((hi, lo), (hi, hi)), _wall((hi, hi), (lo, hi)), _wall((lo, hi), (lo, lo))]
    if interior:
        for y0, y1, jamb in ((lo, 0.8, 0.8), (1.2, hi, 1.2)):
            walls += [_wall((1.0, y0), (1.0, y1)), _wall((1.05, y0), (1.05, y1)), _wall((1.0, jamb), (1.05, jamb))]
    return ConstraintModel(tuple(walls), 0.002, 0.1)


def _at(*positions):
    """Scans at these positions (only their poses matter here)."""
    return [Scan((x, y, 0.0), angles=[0.0], ranges=[1.0], max_range=5.0) for x, y in positions]


# the straight column from (0.51, 0.31) to (0.51, 1.61) in the left room: cells (6, 10) to (32, 10), the path
# through the centres (0.525, 0.375) ... (0.525, 1.575) of the 25 cells between them
COLUMN = ((0.51, 0.31), (0.51, 1.61))
COLUMN_GRID_LENGTH = math.hypot(0.015, 0.065) + 1.2 + math.hypot(0.015, 0.035)
ACROSS = ((0.51, 0.41), (1.51, 0.41))  # (left room to right room: through the door, or straight through the wall)


# ---------------------------------------------------------------------------------------------- the grid
def test_passable_cells_are_the_free_cells_farther_than_the_radius_from_every_occupied_cell():
    image = np.full((7, 7), FREE, dtype=np.uint8)
    image[3, 3] = OCCUPIED
    count = lambda radius: int(LogGrid(image, (0.0, 0.0), RESOLUTION, radius).passable.sum())  # noqa: E731
    assert count(0.0) == 48  # (only the occupied cell)
    assert count(0.06) == 44  # 1.2 cells: the 4 side neighbours (1 cell) too
    assert count(0.09) == 40  # 1.8 cells: the 4 diagonal ones (1.41 cells) too
    assert count(0.11) == 36  # 2.2 cells: the 4 cells 2 cells away too, not those sqrt(5) = 2.24 away
    assert count(0.1) == 36 and count(0.0999) == 40  # (farther than the radius: 2 cells = 0.1 m is not)
    image[0, 0] = UNKNOWN  # (the image's top-left corner: the grid's row 6, column 0)
    grid = LogGrid(image, (0.0, 0.0), RESOLUTION, 0.11)
    assert int(grid.passable.sum()) == 35 and not grid.passable[6, 0]
    assert grid.passable[6, 1] and grid.passable[5, 0]  # (unknown does not grow)


def test_the_grid_is_the_image_flipped_row_0_at_the_least_y():
    image = np.full((4, 3), FREE, dtype=np.uint8)
    image[0, :] = OCCUPIED  # (the top row of the image: the largest y)
    grid = LogGrid(image, (10.0, -2.0), RESOLUTION, 0.0)
    assert grid.passable[:3].all() and not grid.passable[3].any()
    cells = grid.cells([(10.07, -1.81), (10.07, -1.99), (9.99, -1.9), (10.07, -1.79)])
    assert cells.tolist() == [[3, 1], [0, 1], [-1, -1], [-1, -1]]  # (y 0.19 and 0.01 above the origin; off the grid)
    assert grid.is_valid([(10.07, -1.99), (10.12, -1.86)]) and not grid.is_valid([(10.07, -1.99), (10.07, -1.81)])


def test_the_room_grid_agrees_with_a_brute_force_distance_to_the_occupied_centres():
    image = _room_image()
    grid = _room_grid()
    cells = image[::-1]
    centres = np.argwhere(np.ones_like(cells, dtype=bool))
    occupied = np.argwhere(cells == OCCUPIED)
    nearest = np.min(np.hypot(*(centres[:, None, :] - occupied[None, :, :]).transpose(2, 0, 1)), axis=1)
    expected = (cells.ravel() == FREE) & (nearest * RESOLUTION > RADIUS)
    assert np.array_equal(grid.passable.ravel(), expected)
    # through the door (grid rows 16-23), the rows at least 3 cells (0.15 > 0.12 m) from both jambs, 15 and 24
    assert np.flatnonzero(grid.passable[:, 20]).tolist() == [18, 19, 20, 21]
    # 3+ cells off every wall: 15 x 34 cells of the left room (columns 3-17), 14 x 34 of the right (23-36); by the
    # door, rows 18-21 of columns 19 and 21 (hypot(3, 1) > 2.4 > hypot(2, 1) cells from a jamb), 17-22 of 18 and 22
    assert int(grid.passable.sum()) == 15 * 34 + 14 * 34 + 4 + 2 * 4 + 2 * 6


def test_a_path_is_valid_through_the_door_and_not_through_the_wall():
    grid = _room_grid()
    assert grid.is_valid([(0.5, 1.0), (1.5, 1.0)])  # (through the door's middle)
    assert grid.is_valid([(0.5, 0.4), (0.5, 1.0), (1.5, 1.0), (1.5, 0.4)])
    assert not grid.is_valid([(0.5, 0.5), (1.5, 0.5)])  # (both ends passable, the edge through the wall)
    assert not grid.is_valid([(0.5, 0.86), (1.5, 0.86)])  # (through the door, 0.06 m off the jamb at y = 0.8)
    assert not grid.is_valid([(0.5, 1.0), (2.5, 1.0)])  # (off the grid)
    assert grid.is_valid([(0.5, 1.0)]) and not grid.is_valid([(1.02, 0.5)])  # (a single point: its cell)


def test_the_grid_length_of_a_straight_column_is_that_of_the_path_through_its_centres():
    grid = _room_grid()
    length = grid.grid_length(*COLUMN)
    assert length == pytest.approx(COLUMN_GRID_LENGTH, abs=1e-12)
    assert abs(length - 1.3) < RESOLUTION  # (the straight line's, within a cell)
    through_door = grid.grid_length(*ACROSS)
    assert through_door > math.hypot(1.0 - 0.51, 0.9 - 0.41) + math.hypot(1.51 - 1.05, 0.9 - 0.41)  # (via the door)
    assert grid.grid_length((0.51, 0.41), (1.02, 0.41)) is None  # (the goal in the wall)
    assert _room_grid(door=False).grid_length(*ACROSS) is None  # (no door: two rooms)


# ---------------------------------------------------------------------------------------------- the pairs
def test_pairs_are_passable_positions_a_metre_apart_and_connected():
    left, far_left, right = (0.5, 0.5), (0.5, 1.6), (1.5, 0.5)
    near_left, in_wall, near_wall = (0.5, 0.9), (1.02, 1.0), (0.9, 0.5)  # (0.4 m from left; not passable; 0.1 m)
    scans = _at(left, far_left, right, near_left, in_wall, near_wall)
    pairs = pose_pairs(scans, _room_grid(door=False), 6, seed=3)
    assert pairs.shape == (6, 2, 2)
    assert all({tuple(a), tuple(b)} == {left, far_left} for a, b in pairs)  # (the only pair: right is cut off)
    assert np.array_equal(pairs, pose_pairs(scans, _room_grid(door=False), 6, seed=3))
    with_door = _room_grid()
    pairs = pose_pairs(scans, with_door, 20, seed=3)
    assert len(pairs) == 20 and any(right in map(tuple, pair) for pair in pairs)
    assert all(math.dist(a, b) >= 1.0 and with_door.grid_length(a, b) is not None for a, b in pairs)
    assert not any({in_wall, near_wall} & set(map(tuple, pair)) for pair in pairs)
    assert all({tuple(a), tuple(b)} != {left, near_left} for a, b in pairs)


def test_no_pair_when_every_position_is_within_a_metre():
    pairs = pose_pairs(_at((0.5, 0.5), (0.5, 1.2), (0.9, 0.9)), _room_grid(), 5)
    assert pairs.shape == (0, 2, 2)
    assert check_plans(_room_model(), _room_grid(), pairs)["pairs"] == 0


# ---------------------------------------------------------------------------------------------- the check
def test_the_rooms_own_map_plans_valid_paths_and_one_without_its_wall_does_not():
    grid = _room_grid()
    own = check_plans(_room_model(), grid, [COLUMN, ACROSS])
    assert set(own) == KEYS and own["pairs"] == 2
    assert own["found_percent"] == 100.0 and own["valid_percent"] == 100.0 and own["valid_of_all_percent"] == 100.0
    assert own["refused_percent"] == 0.0
    # the column's map path is the straight line, 1.3 m; the door's goes round the jambs, 0.12 m off (a path at
    # least 0.707 + 0.05 + 0.687 m long, through (1.0, 0.92) and (1.05, 0.92))
    door = planner_for(_room_model(), clearance=RADIUS, implied=False).plan(*ACROSS)
    assert door.length > math.hypot(0.49, 0.51) + 0.05 + math.hypot(0.46, 0.51)
    door_ratio = door.length / grid.grid_length(*ACROSS)
    assert own["length_ratio_median"] == pytest.approx((1.3 / COLUMN_GRID_LENGTH + door_ratio) / 2)  # (of two)
    no_wall = check_plans(_room_model(interior=False), grid, [COLUMN, ACROSS])
    assert no_wall["found_percent"] == 100.0  # (both straight: the wall is not on the map)
    assert no_wall["valid_percent"] == 50.0 and no_wall["valid_of_all_percent"] == 50.0
    assert own["invalid_near_occupied_percent"] != own["invalid_near_occupied_percent"]  # (NaN: none invalid)
    assert no_wall["invalid_near_occupied_percent"] == 100.0  # (the straight path goes through the wall's cells)
    assert no_wall["valid_where_seen_percent"] == 50.0 and own["valid_where_seen_percent"] == 100.0
    assert no_wall["length_ratio_median"] == pytest.approx(1.3 / COLUMN_GRID_LENGTH)  # (the column's alone)


def test_a_pair_with_an_end_within_the_clearance_of_the_map_is_refused():
    grid = _room_grid()
    result = check_plans(_room_model(), grid, [COLUMN, ((0.51, 0.31), (0.93, 1.5))])  # (0.07 m off x = 1.0)
    assert result["refused_percent"] == 50.0 and result["found_percent"] == 50.0
    assert result["valid_percent"] == 100.0 and result["valid_of_all_percent"] == 50.0


def _square_room_scans(positions, side=4.0, beams=720):
    """Scans from inside the square [0, side]^2, each beam's range to the wall it meets (exact)."""
    angles = np.linspace(-np.pi, np.pi, beams, endpoint=False)
    scans = []
    for x, y in positions:
        c, s = np.cos(angles), np.sin(angles)
        with np.errstate(divide="ignore"):
            tx = np.where(c > 0, (side - x) / c, np.where(c < 0, -x / c, np.inf))
            ty = np.where(s > 0, (side - y) / s, np.where(s < 0, -y / s, np.inf))
        scans.append(Scan((x, y, 0.0), angles=angles, ranges=np.minimum(tx, ty), max_range=10.0))
    return scans


def test_planning_check_in_an_empty_room_plans_straight_valid_paths():
    scans = _square_room_scans([(1.0, 1.0), (3.0, 1.2), (2.0, 2.0), (1.1, 3.0), (2.9, 2.8)])
    room = ConstraintModel((_wall((0, 0), (4, 0)), _wall((4, 0), (4, 4)), _wall((4, 4), (0, 4)),
                            _wall((0, 4), (0, 0))), 0.002, 0.1)
    result = planning_check(room, scans, robot_radius=0.2, n=8, seed=1)
    assert set(result) == CHECK_KEYS and result["pairs"] == 8
    assert result["margin"] == pytest.approx(math.sqrt(2.0) * 0.05)  # (the grid's rounding, a cell's diagonal)
    assert result["found_percent"] == 100.0 and result["valid_percent"] == 100.0
    # straight segments between the ends: no longer than the grid's path between the same ends
    assert 0.9 < result["length_ratio_median"] <= 1.0
    again = planning_check(room, scans, robot_radius=0.2, n=8, seed=1)  # (NaN != NaN: compared as text)
    assert repr(sorted(again.items())) == repr(sorted(result.items()))


@pytest.mark.skipif(not (LOGS / "orebro-corrected.log.gz").exists(), reason=f"the shared logs are absent ({LOGS})")
def test_planning_on_a_map_of_a_shared_log_gives_percentages():
    from cmaplib.formats.range_streams import scan_stream
    from cmaplib.formats.scans import read_scans
    from cmaplib.method.identify import ConstraintIdentifier

    scans = list(itertools.islice(read_scans(LOGS / "orebro-corrected.log.gz"), 60))
    stream = scan_stream(scans, eps=0.05, decimation="cell")
    identifier = ConstraintIdentifier(alpha=0.05, beta=0.1, eps=0.05, primitives="lines")
    identifier.fit(stream.points, stream.directions, stream.paths)
    result = planning_check(identifier.model_, scans, robot_radius=0.2, n=10)
    assert set(result) == CHECK_KEYS and result["pairs"] == 10
    for key in KEYS - {"pairs", "length_ratio_median", "invalid_near_occupied_percent"}:  # (NaN: none invalid)
        assert 0.0 <= result[key] <= 100.0, key
    assert result["valid_of_all_percent"] <= result["found_percent"]
