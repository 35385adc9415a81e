"""Planning on the constraint map: hand cases with paths computed by hand, validity with shapely, bad input."""

import json

import numpy as np
import pytest
import shapely

from cmaplib import ConstraintIdentifier
from cmaplib.errors import InputError
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import ArcSegment, LineSegment
from cmaplib.planning import VisibilityPlanner, plan


def _wall(a, b, toward=(0.0, 1.0), n=20):
    """A line from a to b whose constrained side is ``toward`` (the robot's motion into it)."""
    points = np.linspace(a, b, n)
    return LineSegment.from_points(points, np.tile(toward, (n, 1)))


def _keeps_off(path, primitives, clearance):
    return all(path.geometry.distance(p.geometry) >= clearance - 1e-9 for p in primitives)


def test_a_gap_in_a_wall_is_taken_unless_it_is_closed():
    walls = [_wall((-5.0, 0.0), (-0.5, 0.0)), _wall((0.5, 0.0), (5.0, 0.0))]
    through = VisibilityPlanner(walls, clearance=0.01).plan((0.0, -2.0), (0.0, 2.0))
    assert through.length == pytest.approx(4.0) and len(through.points) == 2  # straight through the gap
    around = VisibilityPlanner(walls, clearance=0.01, gap=1.5).plan((0.0, -2.0), (0.0, 2.0))
    by_hand = 2 * np.hypot(5.0, 2.0)  # around one end of the wall, (5, 0) or (-5, 0)
    assert around.length == pytest.approx(by_hand, rel=0.01) and around.length > by_hand
    assert _keeps_off(around, walls, 0.01)
    assert not around.geometry.intersects(shapely.LineString([(-0.5, 0.0), (0.5, 0.0)]))


def test_a_corridor_with_a_baffle():
    walls = [_wall((0.0, -1.0), (10.0, -1.0)), _wall((0.0, 1.0), (10.0, 1.0)), _wall((5.0, -1.0), (5.0, 0.5))]
    path = plan(ConstraintModel(tuple(walls), 0.002, 0.1), (1.0, 0.0), (9.0, 0.0), clearance=0.01)
    by_hand = 2 * np.hypot(4.0, 0.5)  # over the baffle's end at (5, 0.5)
    assert path.length == pytest.approx(by_hand, rel=0.005) and path.length > by_hand
    assert _keeps_off(path, walls, 0.01) and len(path.points) == 3


def test_around_a_round_pillar_the_path_hugs_the_arc():
    angles = np.linspace(0.05, 2 * np.pi - 0.05, 200) + np.pi / 2  # (the missing section at the top)
    ring = np.c_[np.cos(angles), np.sin(angles)]
    pillar = ArcSegment.from_points(ring, -ring)  # (the robot moved toward the centre: outside the circle)
    clearance = 0.01
    path = plan(ConstraintModel((pillar,), 0.002, 0.1), (-3.0, -0.2), (3.0, -0.2), clearance=clearance)
    d, r = np.hypot(3.0, 0.2), 1.0 + clearance
    # tangent from each end, then along the circle between the tangent points (by hand)
    below = np.arctan2(0.2, 3.0)  # (the ends lie 0.2 below the centre: the shorter way is under the pillar)
    wrapped = np.pi - 2 * below - 2 * np.arccos(r / d)  # (the angle between the tangent points)
    by_hand = 2 * np.sqrt(d * d - r * r) + r * wrapped
    assert path.length == pytest.approx(by_hand, rel=0.002)
    assert _keeps_off(path, [pillar], clearance) and len(path.points) > 4


def test_the_disc_behind_each_constraint_closes_a_thin_walls_unseen_end():
    from cmaplib.planning import planner_for
    from cmaplib.planning.implied import implied_obstacle

    # a thin wall along y = 0 from x = 0 to 6, robot radius 0.5: its constraints are the lines y = +-0.5 (their
    # constrained sides facing the wall) and round caps, here unseen at x = 6: a point robot slips in between
    sides = [_wall((0.0, 0.5), (6.0, 0.5), (0, -1)), _wall((0.0, -0.5), (6.0, -0.5), (0, 1))]
    model = ConstraintModel(tuple(sides), 0.002, 0.1)
    band = implied_obstacle(sides[0], 0.5, 0.01, 0.0025)
    assert band.area == pytest.approx(6.0 * 0.98 + np.pi * 0.49 ** 2, rel=0.02)  # (a stadium of radius 0.49)
    assert band.contains(shapely.Point(6.3, 0.0)) and not band.intersects(shapely.Point(3.0, 0.6))
    start, goal = (7.0, 0.0), (3.0, 0.0)  # (the goal inside the wall: reachable only through the gap)
    assert planner_for(model, clearance=0.01, implied=False).plan(start, goal).length == pytest.approx(4.0)
    with pytest.raises(InputError, match="within the clearance"):
        planner_for(model, clearance=0.01, robot_radius=0.5).plan(start, goal)  # (the bands fill the wall)
    around = planner_for(model, clearance=0.01, robot_radius=0.5).plan((5.0, 1.5), (5.0, -1.5))
    assert around.length > 2 * np.hypot(1.49, 1.5)  # (around the wall's unseen end, the bands' caps: x > 6.49)
    assert np.max(around.points[:, 0]) > 6.49


def test_no_path_is_none_and_bad_points_are_refused():
    box = [_wall((0.0, 0.0), (4.0, 0.0)), _wall((4.0, 0.0), (4.0, 4.0)), _wall((4.0, 4.0), (0.0, 4.0)),
           _wall((0.0, 4.0), (0.0, 0.0))]
    planner = VisibilityPlanner(box, clearance=0.01, gap=0.05)
    assert planner.plan((2.0, 2.0), (6.0, 2.0)) is None  # (the goal is outside a closed room)
    assert planner.plan((1.0, 1.0), (3.0, 3.0)).length == pytest.approx(np.hypot(2.0, 2.0))
    with pytest.raises(InputError, match="within the clearance"):
        planner.plan((2.0, 0.005), (3.0, 3.0))
    with pytest.raises(InputError, match="finite"):
        planner.plan((np.nan, 1.0), (3.0, 3.0))
    with pytest.raises(InputError, match="clearance"):
        VisibilityPlanner(box, clearance=0.0)


def test_a_planned_path_on_an_identified_map_stays_in_the_true_free_space():
    from cmaplib.replication.experiment import RunSettings, simulate

    settings = RunSettings("fig1_office", points=1500, seed=0, contact_model="exact", alpha=0.01)
    space = settings.space()
    stream = simulate(settings, space)
    model = ConstraintIdentifier(alpha=0.01).fit(stream.points, stream.directions, stream.paths).model_
    free = space.free  # (the world grown by the robot radius, its complement: where the centre may be)
    planner = VisibilityPlanner(model.primitives, clearance=0.01, gap=0.3)
    path = planner.plan((1.0, 1.0), (8.5, 5.5))
    assert path is not None
    assert free.buffer(1e-6).contains(path.geometry)
    vertices = json.loads(json.dumps(path.points.tolist()))  # (plain numbers: they go through JSON unchanged)
    assert len(vertices) >= 2 and np.array_equal(np.array(vertices), path.points)


def _box_map(tmp_path):
    from cmaplib.formats.geojson import write_map

    box = [_wall((0.0, 0.0), (4.0, 0.0), (0, -1)), _wall((4.0, 0.0), (4.0, 4.0), (1, 0)),
           _wall((4.0, 4.0), (0.0, 4.0), (0, 1)), _wall((0.0, 4.0), (0.0, 0.0), (-1, 0)),
           _wall((2.0, 0.0), (2.0, 3.0), (1, 0))]  # (the inner wall: its constrained side toward +x)
    path = tmp_path / "box.geojson"
    write_map(ConstraintModel(tuple(box), 0.002, 0.1), path, eps=0.01)  # (no robot radius: no implied bands)
    return path, box


def test_cmap_plan_writes_the_path_as_geojson_and_says_when_there_is_none(tmp_path, capsys):
    from cmaplib.cli import main

    path, box = _box_map(tmp_path)
    out, plot = tmp_path / "p.geojson", tmp_path / "p.png"
    assert main(["plan", str(path), "--from", "1", "1", "--to", "3", "1", "--gap", "0.05", "--out", str(out),
                 "--plot", str(plot), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    written = json.loads(out.read_text())["features"][0]
    line = shapely.LineString(written["geometry"]["coordinates"])
    by_hand = 2 * np.hypot(1.0, 2.0)  # over the end of the inner wall at (2, 3)
    assert result["length"] == pytest.approx(by_hand, rel=0.01) == line.length
    assert all(line.distance(p.geometry) >= 0.01 - 1e-9 for p in box) and plot.stat().st_size > 1000
    assert main(["plan", str(path), "--from", "1", "1", "--to", "6", "1", "--gap", "0.05"]) == 1
    assert "no path" in capsys.readouterr().err


@pytest.mark.parametrize("args, expected", [
    (["--from", "1", "1", "--to", "2", "0.001"], "--to = [2.0, 0.001]: lies within the clearance"),
    (["--from", "1", "1", "--to", "3", "1", "--clearance", "-1"], "clearance = -1.0: must be a finite number > 0"),
    (["--from", "1", "1", "--to", "3", "1", "--plot", "p.jpg"], "--plot = 'p.jpg': must end in .png or .svg"),
    (["--from", "1", "--to", "3", "1"], "argument --from: expected 2 arguments"),
])
def test_cmap_plan_bad_input_is_one_line_and_status_2(tmp_path, capsys, args, expected):
    from cmaplib.cli import main

    path, _ = _box_map(tmp_path)
    try:
        code = main(["plan", str(path), *args])
    except SystemExit as stop:
        code = stop.code
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and expected in err, err
    missing = tmp_path / "missing.geojson"
    assert main(["plan", str(missing), "--from", "1", "1", "--to", "3", "1"]) == 2
    assert "missing.geojson" in capsys.readouterr().err


def test_the_baselines_a_grid_and_the_optimum_on_a_room_with_a_baffle():
    from cmaplib.evaluation.planning_baselines import GridPlanner, optimum_planner, path_is_valid
    from cmaplib.sim.space import configuration_space
    from cmaplib.sim.world import World

    # a 10 m x 4 m room, a thin wall from the floor to y = 2.5 at x = 5; robot radius 0.5
    world = World("baffle", shapely.box(0, 0, 10, 4), shapely.LineString([(5, 0), (5, 2.5)]), shapely.Point(1, 1))
    space = configuration_space(world, 0.5)
    start, goal = (1.0, 1.0), (9.0, 1.0)
    # by hand: tangent to the grown wall's end cap, a circle of radius 0.5 about (5, 2.5)
    d, r = np.hypot(4.0, 1.5), 0.5
    over = 2 * np.pi - 2 * np.arctan2(4.0, 1.5)  # (the angle at the cap's centre between start and goal, over it)
    by_hand = 2 * np.sqrt(d * d - r * r) + r * (over - 2 * np.arccos(r / d))
    optimum = optimum_planner(space).plan(start, goal)
    assert optimum.length == pytest.approx(by_hand, rel=1e-3) and path_is_valid(optimum, space)
    for resolution, slack in ((0.1, 1.10), (0.05, 1.10)):
        grid = GridPlanner(space, resolution)
        path = grid.plan(start, goal)
        assert by_hand < path.length < slack * by_hand and path_is_valid(path, space, tolerance=resolution)
        assert grid.nbytes == grid.passable.size
    assert GridPlanner(space, 0.1).plan(start, (5.0, 1.0)) is None  # (inside the grown wall)


def test_the_planning_study_measures_every_planner_against_the_optimum(tmp_path):
    from cmaplib.replication.experiment import RunSettings
    from cmaplib.replication.planning_study import study, summarize

    run = RunSettings("fig1_office", points=800, seed=1, contact_model="exact", alpha=0.01)
    per_pair, built, examples = study([run], 12, 0, tmp_path)
    assert set(per_pair["planner"]) == {"map (gap 0 m)", "map + discs (gap 0 m)", "grid 0.1 m", "grid 0.05 m",
                                        "optimum"}
    assert per_pair["exists"].all()  # (the pairs are drawn in one connected part of the free space)
    valid = per_pair[per_pair["valid"]]
    assert (valid["length"] >= valid["optimum_length"] - 1e-6).all()  # (nothing valid beats the optimum)
    optimum = per_pair[per_pair["planner"] == "optimum"]
    assert optimum["valid"].all() and (optimum["depth"] == 0).all()
    summary = summarize(per_pair, built)
    grid = summary[summary["planner"] == "grid 0.05 m"].iloc[0]
    assert grid["grid5_query_over_this"] == 1.0 and grid["bytes"] == int(np.ceil(9.0 / 0.05) * np.ceil(6.0 / 0.05))
    assert list(examples) == ["fig1_office, random, alpha 0.01"]


def _random_walls(seed, count=40):
    rng = np.random.default_rng(seed)
    walls = []
    for _ in range(count):
        a = rng.uniform(0.0, 20.0, 2)
        b = a + rng.normal(0.0, 2.0, 2)
        walls.append(_wall(a, b, toward=rng.normal(size=2)))
    return walls


@pytest.mark.parametrize("seed", [0, 1])
def test_the_crossing_grid_agrees_with_shapely(seed):
    # the planner's compiled tests against shapely's on the same zone: segments between points outside it,
    # points anywhere (random, so that no segment touches an edge within rounding)
    from cmaplib.planning.crossing import EdgeGrid

    zone = shapely.union_all(shapely.buffer([w.geometry for w in _random_walls(seed)], 0.3, quad_segs=4))
    grid = EdgeGrid(zone)
    rng = np.random.default_rng(seed + 10)
    points = rng.uniform(-2.0, 22.0, (4000, 2))
    assert np.array_equal(grid.inside(points), shapely.intersects_xy(zone, *points.T))
    outside = points[~shapely.intersects_xy(zone, *points.T)]
    a, b = outside[:1000], outside[1000:2000]
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    expected = shapely.intersects(zone, lines)
    assert 0.2 < expected.mean() < 0.999 and np.array_equal(grid.blocked(a, b), expected)


@pytest.mark.parametrize("seed", [0, 1])
def test_the_compiled_search_finds_scipys_shortest_path(seed):
    # the oracle: scipy's Dijkstra on the same graph with both ends joined to every node they see
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    from cmaplib.planning.search import tangent

    planner = VisibilityPlanner(_random_walls(seed, 90), clearance=0.01)
    nodes, edges, k = planner.nodes, planner.edges, len(planner.nodes)
    rng = np.random.default_rng(seed)
    compared = 0
    for _ in range(80):
        ends = rng.uniform(0.0, 20.0, (2, 2))
        if not planner._clear_points(ends).all() or planner._clear_segments(ends[:1], ends[1:])[0]:
            continue
        rows, cols = [edges[:, 0]], [edges[:, 1]]
        for index, point in enumerate(ends):
            near = [i for i in range(k) if tangent(nodes, planner._corners, i, *point)]
            near = np.array(near, dtype=int)[planner._clear_segments(np.tile(point, (len(near), 1)), nodes[near])]
            rows.append(np.full(len(near), k + index))
            cols.append(near)
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        every = np.concatenate([nodes, ends])
        graph = coo_matrix((np.hypot(*(every[rows] - every[cols]).T), (rows, cols)), shape=(k + 2, k + 2))
        expected = dijkstra(graph.tocsr(), directed=False, indices=k)[k + 1]
        path = planner.plan(*ends)
        if not np.isfinite(expected):
            assert path is None
        else:
            assert path.length == pytest.approx(expected, rel=1e-12)
            assert np.array_equal(path.points[0], ends[0]) and np.array_equal(path.points[-1], ends[1])
            compared += 1
    assert compared >= 20
