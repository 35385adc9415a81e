"""The exploring controller (issue 8): blind to the world, deterministic, finishes, and its spacing rule."""

import numpy as np
import pandas as pd
import pytest

from cmaplib.errors import InputError
from cmaplib.evaluation.quality import constraint_samples, coverage_percent
from cmaplib.method.identify import ConstraintIdentifier
from cmaplib.replication.summaries import first_reaching
from cmaplib.sim import Explorer, ExploringController, configuration_space, load_world, make_controller
from cmaplib.sim.explore import BOUNDARY_LOSS, SPACING_SAFETY

BUDGET = 3000


@pytest.fixture(scope="module")
def office():
    return configuration_space(load_world("fig1_office"), 0.5)


class _Recorder:
    """Stands between the body and its Explorer and records every call and answer."""

    def __init__(self, explorer):
        self.explorer, self.calls = explorer, []

    def next_move(self):
        move = self.explorer.next_move()
        self.calls.append(("next_move", None, None if move is None else (move[0].copy(), move[1])))
        return move

    def moved(self, position):
        self.calls.append(("moved", (np.copy(position),), None))
        self.explorer.moved(position)

    def contact(self, position, point, direction, path):
        self.calls.append(("contact", (np.copy(position), np.copy(point), np.copy(direction), np.copy(path)), None))
        self.explorer.contact(position, point, direction, path)


@pytest.fixture(scope="module")
def explored(office):
    """One exact-contact exploration of the office, with every call between body and Explorer recorded."""
    controller = ExploringController(office, seed=3, contact_model="exact")
    recorder = _Recorder(controller.explorer)
    controller.explorer = recorder
    stream = controller.run(BUDGET)
    return controller, recorder, stream


def test_the_explorer_decides_from_what_the_robot_observes_only(office, explored):
    # a fresh Explorer built without any world, fed the same observations, makes the same moves
    controller, recorder, _ = explored
    blind = Explorer(office.start, office.robot_radius, ConstraintIdentifier(), seed=3)
    for name, arguments, answer in recorder.calls:
        if name == "next_move":
            move = blind.next_move()
            if answer is None:
                assert move is None
            else:
                np.testing.assert_array_equal(move[0], answer[0])
                assert move[1] == answer[1]
        else:
            getattr(blind, name)(*arguments)
    assert blind.mode == "done"
    # and nothing it holds is the world, its space or their geometry
    held = [type(value).__module__ for value in vars(controller.explorer.explorer).values()]
    assert not any(module.startswith(("shapely", "cmaplib.sim.world", "cmaplib.sim.space")) for module in held)


def test_the_explorer_finishes_when_nothing_is_left_and_maps_the_office(office, explored):
    _, recorder, stream = explored
    assert stream.info["finished"] is True
    assert len(stream) < BUDGET
    assert recorder.explorer.mode == "done"
    model = recorder.explorer.identifier.model_
    coverage = coverage_percent(model, constraint_samples(office.constraints), 0.01)
    assert coverage >= 90.0
    # identifying the stream afresh with the same settings gives the Explorer's own model
    again = ConstraintIdentifier().fit(stream.points, stream.directions, stream.paths)
    assert again.model_.m == model.m
    assert again.f_err_ == pytest.approx(recorder.explorer.identifier.f_err_, abs=1e-12)


def test_the_explorer_is_deterministic_for_a_seed(office, explored):
    _, _, first = explored
    again = make_controller("explore", office, seed=3, contact_model="exact").run(BUDGET)
    np.testing.assert_array_equal(first.points, again.points)
    np.testing.assert_array_equal(first.travelled, again.travelled)
    other = make_controller("explore", office, seed=4, contact_model="exact").run(50)
    assert not np.array_equal(first.points[:50], other.points)


def test_the_trace_spacing_follows_eq3():
    # beta s / (n (n + 1)) < alpha: the largest spacing at which the next contact still joins;
    # the trace uses SPACING_SAFETY of it, at least alpha / beta and at most 0.4 robot radii
    identifier = ConstraintIdentifier(alpha=0.002, beta=0.1)
    line = np.column_stack([np.arange(4) * 0.05, np.zeros(4)])
    identifier.fit(line, np.tile([0.0, -1.0], (4, 1)))
    explorer = Explorer([0.0, 1.0], 0.5, identifier, boundary_loss=np.inf)  # (the boundaries' cap off)
    assert explorer.min_spacing == pytest.approx(0.02)
    assert identifier.primitives_[identifier.primitive_of(line[-1])].n_points == 4
    assert explorer.spacing_at(line[-1]) == pytest.approx(SPACING_SAFETY * 0.002 * 4 * 5 / 0.1)  # 0.2 m
    assert explorer.spacing_at(np.array([9.0, 9.0])) == pytest.approx(0.02)  # not in the model: n = 1
    # a large alpha puts Eq. (3)'s least spacing (0.5 m) above 0.4 radii (0.04 m): the radii still cap it
    # (a trace that steps farther steps over doors), and every contact is that far from the last
    large = Explorer([0.0, 1.0], 0.1, ConstraintIdentifier(alpha=0.05, beta=0.1))
    assert large.max_spacing == large.min_spacing == pytest.approx(0.04)


def test_the_boundaries_cap_the_spacing_at_two_eps_plus_the_loss_times_the_mean_primitive_length():
    # (s - 2 eps) / l <= BOUNDARY_LOSS: a boundary's contacts s apart leave s - 2 eps uncovered
    identifier = ConstraintIdentifier(alpha=0.01, beta=0.1, eps=0.01)
    line = np.column_stack([np.arange(4) * 0.1, np.zeros(4)])
    identifier.fit(line, np.tile([0.0, -1.0], (4, 1)))
    assert len(identifier.primitives_) == 1
    explorer = Explorer([0.0, 1.0], 0.25, identifier)
    assert explorer.min_spacing == pytest.approx(0.1) and explorer.max_spacing == pytest.approx(0.1)
    assert explorer.spacing_at(line[-1]) == pytest.approx(0.02)  # nothing traced yet: l = 0, s = 2 eps
    for a, b in zip(line[:-1], line[1:]):
        explorer.traced.add(a, b, 0.0)
    # 0.3 m traced, one primitive: 0.02 + 0.03 * 0.3 = 0.029 m
    assert explorer.spacing_at(line[-1]) == pytest.approx(0.02 + BOUNDARY_LOSS * 0.3)
    explorer.traced.add(line[-1], line[-1] + [10.0, 0.0], 0.3)  # 10.3 m on one primitive: above the cap of 0.1 m
    assert explorer.spacing_at(line[-1]) == pytest.approx(0.1)
    off = Explorer([0.0, 1.0], 0.25, identifier, boundary_loss=np.inf)
    assert off.spacing_at(line[-1]) == pytest.approx(0.1)
    for bad in (0.0, -0.03, np.nan):
        with pytest.raises(InputError, match="boundary_loss"):
            Explorer([0.0, 0.0], 0.25, identifier, boundary_loss=bad)


def test_the_boundaries_cap_binds_only_where_eq3s_least_spacing_is_more_than_two_eps():
    # alpha / beta = 0.02 m = 2 eps at the paper's values: Eq. (3)'s spacing alone, as before the cap
    line = np.column_stack([np.arange(4) * 0.05, np.zeros(4)])
    for alpha, capped in ((0.002, False), (0.0021, True), (0.01, True)):
        identifier = ConstraintIdentifier(alpha=alpha, beta=0.1, eps=0.01)
        identifier.fit(line, np.tile([0.0, -1.0], (4, 1)))
        explorer = Explorer([0.0, 1.0], 0.5, identifier)
        assert explorer.caps_boundaries is capped, alpha
        eq3 = float(np.clip(SPACING_SAFETY * alpha * 4 * 5 / 0.1, explorer.min_spacing, explorer.max_spacing))
        expected = min(eq3, 0.02) if capped else eq3  # (nothing traced: the cap is 2 eps)
        assert explorer.spacing_at(line[-1]) == pytest.approx(expected), alpha
    assert not Explorer([0.0, 1.0], 0.5, ConstraintIdentifier(alpha=0.01), boundary_loss=np.inf).caps_boundaries


def test_a_trace_closer_than_the_least_spacing_of_eq3_still_progresses():
    # at the boundaries' cap a contact 0.02 m on is progress, though alpha / beta is 0.1 m
    explorer = Explorer([0.0, 0.0], 0.25, ConstraintIdentifier(alpha=0.01, beta=0.1, eps=0.01))
    first, direction = np.array([1.0, 0.0]), np.array([1.0, 0.0])
    explorer.contact(first, first, direction, np.array([[0.0, 0.0], first]))
    assert explorer.mode == "trace" and explorer.phase.spacing == pytest.approx(0.02)
    second = first + [0.0, 0.02]  # along the constraint (kept on the right: tangent +y)
    explorer.contact(second, second, direction, np.array([first, second]))
    assert explorer.phase.turns == 0 and len(explorer.phase.contacts) == 2


def test_bad_spacing_is_named_and_a_spacing_below_eq3s_least_is_every_spacing():
    for bad in (0.0, -0.1, np.nan, np.inf):
        with pytest.raises(InputError, match="max_spacing"):
            Explorer([0.0, 0.0], 0.5, ConstraintIdentifier(alpha=0.002, beta=0.1), max_spacing=bad)
    # below alpha / beta (0.02 m here) the asked spacing is the least too: every contact 0.01 m from the last
    identifier = ConstraintIdentifier(alpha=0.002, beta=0.1)
    line = np.column_stack([np.arange(4) * 0.01, np.zeros(4)])
    identifier.fit(line, np.tile([0.0, -1.0], (4, 1)))
    explorer = Explorer([0.0, 1.0], 0.5, identifier, max_spacing=0.01)
    assert explorer.min_spacing == explorer.max_spacing == 0.01
    assert explorer.spacing_at(line[-1]) == 0.01 and explorer.spacing_at(np.array([9.0, 9.0])) == 0.01


def test_first_reaching_takes_the_first_row_at_the_goal_or_the_budget():
    table = pd.DataFrame({"controller": ["a"] * 3 + ["b"] * 2, "points": [300, 100, 200, 100, 200],
                          "coverage_percent": [97.0, 50.0, 95.0, 10.0, 20.0], "travelled": [3.0, 1.0, 2.0, 5.0, 9.0]})
    reached = first_reaching(table, "controller", "coverage_percent", 95.0).set_index("controller")
    assert reached.loc["a", "points"] == 200 and reached.loc["a", "travelled"] == 2.0 and reached.loc["a", "reached"]
    assert reached.loc["b", "points"] == 200 and not reached.loc["b", "reached"]


def test_the_exploration_rule_by_hand():
    from cmaplib.replication.summaries import exploration_ratios

    def run(world, controller, seed, points, coverage, travelled):
        return [{"world": world, "controller": controller, "seed": seed, "points": p, "coverage_percent": c,
                 "travelled": t} for p, c, t in zip(points, coverage, travelled)]

    rows = (run("w", "random", 0, [100, 200, 300], [50.0, 90.0, 96.0], [10.0, 20.0, 30.0])
            + run("w", "explore", 0, [50, 100], [80.0, 95.0], [2.0, 5.0])
            + run("w", "random", 1, [100, 200], [60.0, 70.0], [10.0, 20.0])  # never reaches 95: its budget
            + run("w", "explore", 1, [40, 80], [95.0, 99.0], [1.0, 2.0])
            + run("w", "wall", 0, [100], [40.0], [1.0])  # neither random nor explore: not in the ratios
            + run("v", "random", 0, [100], [96.0], [8.0]) + run("v", "explore", 0, [50], [90.0], [4.0]))
    per_seed, per_world = exploration_ratios(pd.DataFrame(rows), 95.0)
    w = per_seed[per_seed["world"] == "w"].set_index("seed")
    assert w.loc[0, "points_ratio"] == 300 / 100 and w.loc[0, "travelled_ratio"] == 30.0 / 5.0
    assert w.loc[1, "points_ratio"] == 200 / 40 and not w.loc[1, "random_reached"]
    assert w.loc[1, "random_final_coverage"] == 70.0 and w.loc[0, "explore_final_coverage"] == 95.0
    by_world = per_world.set_index("world")
    assert by_world.loc["w", "bound"] == ">=" and by_world.loc["w", "points_ratio_min"] == 3.0
    assert by_world.loc["w", "goal_met"]  # 3.0 >= 3 and both distances shorter
    assert by_world.loc["v", "bound"] == "unreached" and not by_world.loc["v", "goal_met"]
    _, strict = exploration_ratios(pd.DataFrame(rows), 95.0, points_ratio=3.5)
    assert not strict.set_index("world").loc["w", "goal_met"]


def test_the_planning_marks_of_growing_segments_equal_a_marking_from_nothing():
    # the Explorer marks only the segments added since its last plan, while the grid keeps its origin and shape
    from cmaplib.sim.explore.planning_grid import PlanningGrid, SegmentMarks
    from cmaplib.sim.explore.planning_map import GRID

    rng = np.random.default_rng(3)
    ends = rng.uniform(0.0, 6.0, size=(60, 2))
    marks = SegmentMarks()
    for count in (1, 2, 2, 10, 25, 40, 59):  # a grid that grows with the points, then stays (from 25 on)
        grid = PlanningGrid(ends if count >= 25 else ends[:count + 1], GRID)
        mask = marks.marked(grid, count, lambda k, n=count: (ends[k:n], ends[k + 1:n + 1]))
        expected = grid.mark(ends[:count], ends[1:count + 1])
        assert mask.shape == expected.shape and np.array_equal(mask, expected)
        assert mask.sum() > 0


def test_the_planner_finds_the_least_cost_path_dijkstra_finds_on_the_literal_graph():
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    from cmaplib.sim.explore import grid_path

    rng = np.random.default_rng(5)
    checked = 0
    for shape in ((1, 1), (1, 7), (6, 1), (23, 31), (40, 40)):
        for _ in range(4):
            region = rng.random(shape) < 0.7
            cost = 1.0 + 4.0 * rng.random(shape)
            # the literal graph: every cell a with each 8-neighbour b, weighted |a - b| x mean cost, a diagonal
            # edge only where both cells beside it are in the region
            index = -np.ones(shape, dtype=int)
            index[region] = np.arange(region.sum())
            rows, cols, weights = [], [], []
            for i, j in np.argwhere(region):
                for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
                    if 0 <= i + di < shape[0] and 0 <= j + dj < shape[1] and region[i + di, j + dj] and (
                            di == 0 or dj == 0 or (region[i + di, j] and region[i, j + dj])):  # (no corner cut)
                        rows.append(index[i, j])
                        cols.append(index[i + di, j + dj])
                        weights.append(np.hypot(di, dj) * 0.5 * (cost[i, j] + cost[i + di, j + dj]))
            n = int(region.sum())
            if n < 2:
                continue
            graph = coo_matrix((np.array(weights, dtype=float), (np.array(rows, dtype=int), np.array(cols, dtype=int))),
                               shape=(n, n)).tocsr()
            cells = np.argwhere(region)
            source, goal = (tuple(cells[k]) for k in rng.choice(n, size=2, replace=False))
            distances = dijkstra(graph, directed=False, indices=index[source])
            least = distances[index[goal]]
            path = grid_path(region, cost, source, goal)
            # the nearest target: of the cells of a mask whose value reaches a bound (one search over the grid)
            targets, values = rng.random(shape) < 0.1, rng.integers(0, 10, shape)
            wanted = targets & (values >= 6) & region
            costs = distances[index[wanted]]
            nearest = grid_path(region, cost, source, None, targets, far=(values, 6))
            if not np.isfinite(costs).any():
                assert nearest is None
            else:
                assert tuple(nearest[0]) == source and wanted[tuple(nearest[-1])]
                ends = (tuple(nearest[:-1].T), tuple(nearest[1:].T))
                along = np.sum(np.hypot(*np.diff(nearest, axis=0).T) * 0.5 * (cost[ends[0]] + cost[ends[1]]))
                assert along == pytest.approx(costs.min(), rel=1e-12)
            if not np.isfinite(least):
                assert path is None
                continue
            assert tuple(path[0]) == source and tuple(path[-1]) == goal and region[tuple(path.T)].all()
            steps = np.diff(path, axis=0)
            assert np.abs(steps).max() == 1  # (8-connected, one cell a step)
            along = np.sum(np.hypot(*steps.T) * 0.5 * (cost[tuple(path[:-1].T)] + cost[tuple(path[1:].T)]))
            assert along == pytest.approx(least, rel=1e-12)
            checked += 1
    assert checked > 10


def test_a_trace_that_turns_all_the_way_round_in_place_is_left():
    # (seen on Willow at alpha = eps = 0.05: a trace in a pocket turned in place for 2000 contacts)
    from cmaplib.sim.explore.phases import STALL_TURNS

    explorer = Explorer([0.0, 0.0], 0.25, ConstraintIdentifier(alpha=0.05, beta=0.1))
    point, direction = np.array([1.0, 0.0]), np.array([1.0, 0.0])
    explorer.contact(point, point, direction, np.array([[0.0, 0.0], point]))
    assert explorer.mode == "trace"
    for turn in range(STALL_TURNS):
        assert explorer.mode == "trace", turn
        explorer.contact(point, point, direction, np.array([point, point]))  # no progress: it turns 45 degrees
    assert explorer.mode == "seek" and len(explorer.traces) == 1


def test_the_clearance_cost_stamped_as_walls_come_equals_the_cost_from_a_distance_transform():
    from scipy import ndimage

    from cmaplib.sim.explore.planning_grid import CLEARANCE, CLEARANCE_COST, ClearanceCost, PlanningGrid

    rng = np.random.default_rng(11)
    grid = PlanningGrid(np.array([[0.0, 0.0], [12.0, 9.0]]), 0.125)
    wall, clearance = np.zeros(grid.shape, dtype=bool), ClearanceCost()
    for _ in range(6):  # walls only added, as the Explorer's are while its grid stays
        a = rng.uniform(0.0, [12.0, 9.0], size=(5, 2))
        cells = grid.cells(a, a + rng.normal(size=(5, 2)))
        wall[cells[:, 0], cells[:, 1]] = True
        cost = clearance.update(grid, cells).copy()
        distance = ndimage.distance_transform_edt(~wall) * grid.size
        assert np.array_equal(cost, 1.0 + CLEARANCE_COST * np.clip(1.0 - distance / CLEARANCE, 0.0, 1.0))
    assert (cost > 1.0).sum() > wall.sum()
    other = PlanningGrid(np.array([[0.0, 0.0], [3.0, 3.0]]), 0.125)  # a new grid starts afresh
    assert np.array_equal(clearance.update(other, np.empty((0, 2), dtype=int)), np.ones(other.shape))


def test_the_distances_lowered_as_cells_become_known_are_a_distance_transform_within_a_tenth_of_a_cell():
    # the dynamic brushfire's known error: rare cells a fraction of a cell too far, never too near
    from scipy import ndimage

    from cmaplib.sim.explore.planning_grid import KnownDistance, PlanningGrid

    rng = np.random.default_rng(1)
    off, counted = 0, 0
    for _ in range(10):
        grid = PlanningGrid(np.array([[0.0, 0.0], [20.0, 15.0]]), 0.1)
        known, distance = np.zeros(grid.shape, dtype=bool), KnownDistance()
        for _ in range(6):
            cells = []
            for _ in range(rng.integers(1, 6)):
                a = rng.uniform(0.0, [20.0, 15.0])
                cells.append(grid.cells(a, a + rng.normal(size=2) * rng.uniform(0.1, 5.0)))
            cells = np.concatenate(cells)
            known[cells[:, 0], cells[:, 1]] = True
            error = np.sqrt(distance.update(grid, cells)) - ndimage.distance_transform_edt(~known)
            assert error.min() >= -1e-12 and error.max() <= 0.1
            off, counted = off + int((error > 1e-12).sum()), counted + error.size
    assert off / counted < 1e-3


def test_the_nearest_cell_is_the_nearest_a_brute_force_finds():
    from cmaplib.sim.explore.planning_map import nearest_cell

    rng = np.random.default_rng(4)
    for density in (0.0005, 0.01, 0.3):
        mask = rng.random((90, 70)) < density
        mask[rng.integers(90), rng.integers(70)] = True
        cells = np.argwhere(mask)
        for cell in rng.integers(0, (90, 70), size=(25, 2)):
            found = nearest_cell(mask, tuple(int(v) for v in cell))
            assert mask[found]
            assert np.sum((np.array(found) - cell) ** 2) == np.min(np.sum((cells - cell) ** 2, axis=1))
    assert nearest_cell(np.zeros((5, 4), dtype=bool), (2, 2)) is None


def _traced(polygon, spacing):
    """The contacts of a trace along a closed polygon's boundary, every ``spacing`` metres, in its order."""
    import shapely

    ring = shapely.LineString(np.vstack([polygon, polygon[:1]]))
    return np.array([ring.interpolate(s).coords[0] for s in np.arange(0.0, ring.length, spacing)])


def test_traced_walls_on_their_obstacle_side_block_the_planner_and_keep_a_passage_a_cell_wide_open():
    from scipy import ndimage

    from cmaplib.sim.explore.planning_grid import PlanningGrid

    rng = np.random.default_rng(8)
    size = 0.125
    for k in range(12):
        # a star-shaped polygon traced at spacings up to two cells: clockwise, an island (on the right); the
        # other way round, a room's walls; either way the inside and the outside do not meet on the grid
        angles = np.linspace(2.0 * np.pi, 0.0, 9, endpoint=False) + rng.uniform(-0.3, 0.3, 9)
        polygon = np.c_[np.cos(angles), np.sin(angles)] * rng.uniform(1.0, 2.5, (9, 1)) + 5.0
        contacts = _traced(polygon if k % 2 else polygon[::-1], rng.uniform(0.05, 2.0 * size))
        grid = PlanningGrid(np.array([[0.0, 0.0], [10.0, 10.0]]), size)
        wall = grid.mark(contacts, np.roll(contacts, -1, axis=0), sided=True)
        labels, _ = ndimage.label(~wall)  # (4-connected: the planner's 8 steps without corner cuts reach as far)
        inside, outside = labels[grid.cell((5.0, 5.0))], labels[grid.cell((0.5, 0.5))]
        assert inside != 0 and outside != 0 and inside != outside, k
    closed = 0
    for angle in rng.uniform(0.0, np.pi, 20):
        # a straight passage between two traces (each wall on its right), 1.5 cells wide: open on the grid
        along = np.array([np.cos(angle), np.sin(angle)])
        across = np.array([-along[1], along[0]])
        near = 5.0 + np.arange(-3.0, 3.0, 0.2)[:, None] * along + rng.uniform(-0.5, 0.5) * size * across
        far = near + 1.5 * size * across
        middle = near + 0.75 * size * across
        grid = PlanningGrid(np.array([[0.0, 0.0], [10.0, 10.0]]), size)
        for sided in (True, False):
            wall = grid.mark(near[:-1], near[1:], sided=sided) | grid.mark(far[:0:-1], far[-2::-1], sided=sided)
            labels, _ = ndimage.label(~wall)
            ends = labels[grid.cell(middle[2])], labels[grid.cell(middle[-3])]
            is_open = ends[0] != 0 and ends[0] == ends[1]
            if sided:
                assert is_open, angle
            else:
                closed += not is_open
    assert closed >= 15  # (the cells the walls touch close it: 19 of these 20)


def test_the_region_filled_from_the_robot_is_the_component_holding_most_of_the_path():
    from scipy import ndimage

    from cmaplib.sim.explore.planning_map import majority_region

    rng = np.random.default_rng(6)
    filled = 0
    for _ in range(60):
        wall = rng.random((40, 50)) < rng.uniform(0.3, 0.5)
        path = rng.random((40, 50)) < rng.uniform(0.01, 0.3)
        seed = tuple(int(v) for v in rng.integers(0, (40, 50)))
        labels, _ = ndimage.label(~wall)
        counts = np.bincount(labels[path], minlength=2)
        counts[0] = 0
        region = majority_region(wall, path, seed)
        if counts.max() == 0:
            assert region is None
            continue
        assert np.array_equal(region, labels == int(np.argmax(counts)))
        filled += bool(labels[seed] and 2 * counts[labels[seed]] > counts.sum())
        # the last plan's region, of the same walls, read for the seed's component (from a seed in it or not)
        for before in (labels == labels[seed], labels == labels[tuple(np.argwhere(labels > 0)[0])]):
            assert np.array_equal(majority_region(wall, path, seed, before), region)
    assert filled > 5  # (both ways of finding it are exercised)


def test_the_boundary_oracle_adds_the_constraint_point_halfway_between_neighbours_of_different_primitives():
    import importlib.util
    from pathlib import Path

    import shapely

    path = Path(__file__).resolve().parents[1] / "tools" / "boundary_oracle.py"
    spec = importlib.util.spec_from_file_location("boundary_oracle", path)
    oracle = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(oracle)

    class Owners:  # primitive_of by x: the left half of the square's bottom one primitive, the rest another
        def primitive_of(self, point):
            return 0 if point[1] < 0.5 and point[0] < 0.5 else 1

    square = shapely.LinearRing([(0, 0), (1, 0), (1, 1), (0, 1)])
    # along the bottom (the ring's first edge), out of order; 0.4 -> 0.6 changes primitive, 0.6 -> 0.7 does not
    points = np.array([[0.6, 0.0], [0.2, 0.0], [0.4, 0.0], [0.7, 0.0]])
    added = oracle.midpoints([square], points, Owners(), gap=0.02)
    assert len(added) == 1
    np.testing.assert_allclose(added[0][0], [0.5, 0.0], atol=1e-12)
    assert added[0][1] == 0  # (the later of the two along the ring gives the direction)
    # closer than the gap, or farther than FARTHEST: no point
    assert oracle.midpoints([square], points, Owners(), gap=0.25) == []
    far = np.array([[0.1, 0.0], [0.9, 0.0]])
    assert oracle.midpoints([square], far, Owners(), gap=0.02) == []
