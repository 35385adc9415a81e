"""Primitives against hand calculations and independent oracles (shapely, numpy.polyfit)."""

import numpy as np
import pytest
import shapely

from cmaplib.method.primitives import (
    PRIMITIVE_TYPES,
    ArcSegment,
    CubicSegment,
    LineSegment,
    Primitive,
    cubic_normal_equations,
    farthest_pair,
    primitive_set,
)

ALL_KINDS = sorted(k for k, cls in PRIMITIVE_TYPES.items() if cls.dimension == 2)  # 3-D: test_polygon.py


@pytest.mark.parametrize("kind", ALL_KINDS)
def test_satisfies_the_protocol(kind):
    assert isinstance(PRIMITIVE_TYPES[kind].from_points([[0.0, 0.0], [1.0, 1.0]]), Primitive)


@pytest.mark.parametrize("kind", ALL_KINDS)
@pytest.mark.parametrize(
    "points",
    [
        [[1.0, 2.0]],  # one point
        [[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]],  # coincident points
        [[0.0, 0.0], [3.0, 4.0]],  # two points
        [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]],  # collinear
        [[2.0, 0.0], [2.0, 1.0], [2.0, 5.0]],  # repeated x (vertical)
    ],
    ids=["one", "coincident", "two", "collinear", "vertical"],
)
def test_degenerate_inputs_are_finite(kind, points):
    prim = PRIMITIVE_TYPES[kind].from_points(points)
    values = [prim.length, prim.residual, prim.error(0.1), *prim.bounds, *prim.params[np.isfinite(prim.params)]]
    assert np.all(np.isfinite(values))
    assert np.all(np.isfinite(prim.distance(np.array([[5.0, -3.0], [0.0, 0.0]]))))
    assert prim.n_points == len(points)


@pytest.mark.parametrize("kind", ALL_KINDS)
def test_one_point_is_a_point(kind):
    prim = PRIMITIVE_TYPES[kind].from_points([[1.0, 2.0]])
    assert prim.length == 0.0
    assert prim.error(0.1) == 0.0
    np.testing.assert_allclose(prim.distance([[4.0, 6.0]]), [5.0])


@pytest.mark.parametrize("kind", sorted(PRIMITIVE_TYPES))
def test_a_pickled_primitive_loads_with_the_same_parameters_to_the_bit(kind, rng):
    import pickle

    cls = PRIMITIVE_TYPES[kind]
    angle = np.linspace(0.2, 1.4, 40)
    points = np.c_[3.0 * np.cos(angle), 3.0 * np.sin(angle), 0.1 * angle][:, :cls.dimension]
    points = points + rng.normal(scale=0.01, size=points.shape)
    prim = cls.from_points(points, rng.normal(size=points.shape))
    loaded = pickle.loads(pickle.dumps(prim))
    assert type(loaded) is cls and loaded is not prim
    assert np.array_equal(loaded.params, prim.params, equal_nan=True)
    assert (loaded.residual, loaded.length, loaded.error(0.1)) == (prim.residual, prim.length, prim.error(0.1))
    assert np.array_equal(loaded.points, prim.points) and np.array_equal(loaded.directions, prim.directions)
    assert not loaded.points.flags.writeable
    query = rng.uniform(-4.0, 4.0, size=(50, cls.dimension))
    assert np.array_equal(loaded.distance(query), prim.distance(query))


@pytest.mark.parametrize("kind", ALL_KINDS)
def test_primitives_are_immutable(kind):
    prim = PRIMITIVE_TYPES[kind].from_points([[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(AttributeError, match="immutable"):
        prim.points = None
    with pytest.raises(ValueError):
        prim.points[0, 0] = 3.0


@pytest.mark.parametrize("kind", ALL_KINDS)
def test_bad_points_are_rejected(kind):
    cls = PRIMITIVE_TYPES[kind]
    with pytest.raises(ValueError, match="points: need an array of shape"):
        cls.from_points(np.empty((0, 2)))
    with pytest.raises(ValueError, match="finite"):
        cls.from_points([[0.0, np.nan]])


# -- line segment (4.1.1) -------------------------------------------------------------


def test_line_error_by_hand():
    # TLS line through these is y = 0 (scatter 2 along x, 0.18 along y)
    line = LineSegment.from_points([[0, 0], [2, 0], [1, 0.3], [1, -0.3]])
    np.testing.assert_allclose(np.abs(line.direction), [1, 0], atol=1e-15)
    np.testing.assert_allclose(sorted([line.start[0], line.end[0]]), [0, 2], atol=1e-15)
    assert line.length == pytest.approx(2.0)
    assert line.residual == pytest.approx(0.6)
    # Eq. (13): 0.6 + 0.1 * 2 / 4
    assert line.error(0.1) == pytest.approx(0.65)


def test_line_distance_and_length_match_shapely(rng):
    points = np.c_[np.linspace(0, 5, 30), 0.5 * np.linspace(0, 5, 30) + 1] + rng.normal(0, 0.01, (30, 2))
    line = LineSegment.from_points(points)
    segment = shapely.LineString([line.start, line.end])
    queries = rng.uniform(-3, 8, (200, 2))
    np.testing.assert_allclose(line.distance(queries), shapely.distance(segment, shapely.points(queries)),
                               atol=1e-12)
    assert line.length == pytest.approx(segment.length, abs=1e-12)


def test_line_end_points_are_extreme_projections(rng):
    points = rng.uniform(0, 1, (50, 2)) * [10, 0.05]
    line = LineSegment.from_points(points)
    t = line.parameter(points)
    assert t.min() == pytest.approx(0.0, abs=1e-12)
    assert t.max() == pytest.approx(line.length)


def test_line_normal_points_to_the_constrained_side():
    points = [[0, 0], [1, 0], [2, 0]]
    up = LineSegment.from_points(points, [[0, 1]] * 3)  # robot moving +y hit the wall
    down = LineSegment.from_points(points, [[0.2, -1]] * 3)
    np.testing.assert_allclose(up.normal, [0, 1], atol=1e-15)
    np.testing.assert_allclose(down.normal, [0, -1], atol=1e-15)


def test_line_single_point_lies_across_the_motion():
    line = LineSegment.from_points([[1, 1]], [[0, 1]])
    np.testing.assert_allclose(np.abs(line.direction), [1, 0], atol=1e-15)
    np.testing.assert_allclose(line.normal, [0, 1], atol=1e-15)


# -- arc segment (4.1.2) --------------------------------------------------------------


def test_arc_recovers_a_known_circle(known_arc):
    arc = ArcSegment.from_points(known_arc["points"])
    np.testing.assert_allclose(arc.center, known_arc["center"], atol=1e-12)
    assert arc.radius == pytest.approx(known_arc["radius"], abs=1e-12)
    assert arc.start_angle == pytest.approx(known_arc["start"], abs=1e-12)
    assert arc.sweep == pytest.approx(known_arc["sweep"], abs=1e-12)
    assert arc.length == pytest.approx(3.0 * 1.8, abs=1e-11)
    assert arc.residual == pytest.approx(0.0, abs=1e-12)


def test_arc_distance_radial_inside_extents_end_point_beyond(known_arc):
    arc = ArcSegment.from_points(known_arc["points"])
    c = known_arc["center"]
    inside = c + 4.0 * np.array([np.cos(1.0), np.sin(1.0)])  # radial 1 m out, at 1 rad
    near_centre = c + 0.5 * np.array([np.cos(1.5), np.sin(1.5)])  # 2.5 m inward
    beyond = c + 3.0 * np.array([np.cos(-1.0), np.sin(-1.0)])  # on the circle, outside the extents
    end0 = c + 3.0 * np.array([np.cos(0.2), np.sin(0.2)])
    expected = [1.0, 2.5, np.hypot(*(beyond - end0))]
    np.testing.assert_allclose(arc.distance([inside, near_centre, beyond]), expected, atol=1e-12)


def test_arc_geometry_matches_the_distance_function(known_arc, rng):
    arc = ArcSegment.from_points(known_arc["points"])
    queries = rng.uniform(-4, 6, (300, 2))
    oracle = shapely.distance(arc.geometry, shapely.points(queries))
    np.testing.assert_allclose(arc.distance(queries), oracle, atol=2e-4)
    assert arc.geometry.length == pytest.approx(arc.length, abs=1e-4)


def test_arc_construction_uses_farthest_pair_and_farthest_from_chord():
    # farthest pair (0,0)-(4,0); farthest from the chord: (2, 2) -> circle centre (2, 0), r 2
    points = [[0, 0], [4, 0], [2, 2], [2 - np.sqrt(2), np.sqrt(2)]]
    arc = ArcSegment.from_points(points)
    np.testing.assert_allclose(arc.center, [2, 0], atol=1e-12)
    assert arc.radius == pytest.approx(2.0)
    assert arc.sweep == pytest.approx(np.pi)


def test_arc_largest_gap_is_the_missing_section():
    # points every 20 degrees from 10 to 330: the 40-degree gap across 0 is the missing piece
    angles = np.deg2rad(np.arange(10, 331, 20))
    arc = ArcSegment.from_points(np.c_[np.cos(angles), np.sin(angles)])
    assert np.rad2deg(arc.start_angle) == pytest.approx(10.0)
    assert np.rad2deg(arc.sweep) == pytest.approx(320.0)
    assert arc.distance([[1.0, 0.0]])[0] == pytest.approx(2 * np.sin(np.deg2rad(5)))


def test_arc_inside_flag_from_motion(known_arc):
    c = known_arc["center"]
    outward = (known_arc["points"] - c) / known_arc["radius"]
    assert ArcSegment.from_points(known_arc["points"], outward).inside
    assert not ArcSegment.from_points(known_arc["points"], -outward).inside


def test_collinear_arc_is_the_straight_chord(rng):
    points = np.c_[np.linspace(0, 3, 10), np.linspace(0, 3, 10)]
    arc = ArcSegment.from_points(points)
    assert arc.is_straight
    queries = rng.uniform(-2, 5, (100, 2))
    chord = shapely.LineString([[0, 0], [3, 3]])
    np.testing.assert_allclose(arc.distance(queries), shapely.distance(chord, shapely.points(queries)),
                               atol=1e-12)
    assert arc.length == pytest.approx(chord.length)


# -- cubic segment (4.1.3) ------------------------------------------------------------


def test_eq16_normal_equations_match_polyfit(rng):
    x = rng.uniform(-2, 2, 40)
    y = 0.3 * x**3 - x**2 + 2 * x + 1 + rng.normal(0, 0.05, 40)
    matrix, rhs = cubic_normal_equations(x, y)
    assert matrix[0].tolist() == pytest.approx([np.sum(x**3), np.sum(x**2), np.sum(x), 40])
    np.testing.assert_allclose(np.linalg.solve(matrix, rhs), np.polyfit(x, y, 3), rtol=1e-9)


def test_cubic_fit_matches_polyfit_far_from_origin(rng):
    x = rng.uniform(25, 27, 40)  # an AAAI-sized world: raw Eq. (16) is ill-conditioned here
    y = 0.3 * (x - 26) ** 3 - (x - 26) ** 2 + 5 + rng.normal(0, 0.01, 40)
    cubic = CubicSegment.from_points(np.c_[x, y])
    np.testing.assert_allclose(cubic.evaluate(x), np.polyval(np.polyfit(x, y, 3), x), atol=1e-9)
    np.testing.assert_allclose(cubic.coefficients, np.polyfit(x, y, 3), rtol=1e-5)


def test_cubic_distance_is_min_over_100_samples_and_length_20_chords(rng):
    x = np.linspace(0, 2, 15)
    points = np.c_[x, x**3 - x]
    cubic = CubicSegment.from_points(points)
    f = lambda t: t**3 - t  # noqa: E731 - the exact cubic
    # extents: x of the farthest pair, found by brute force (not x = 0: the dip is farther)
    d = np.linalg.norm(points[:, None] - points[None], axis=-1)
    i, j = np.unravel_index(np.argmax(d), d.shape)
    lo, hi = sorted((x[i], x[j]))
    assert (cubic.x_min, cubic.x_max) == (lo, hi) and lo > 0
    samples = np.c_[np.linspace(lo, hi, 100), f(np.linspace(lo, hi, 100))]
    queries = rng.uniform(-1, 3, (50, 2))
    brute = [min(np.hypot(*(q - s)) for s in samples) for q in queries]
    np.testing.assert_allclose(cubic.distance(queries), brute, atol=1e-9)
    chords = np.c_[np.linspace(lo, hi, 21), f(np.linspace(lo, hi, 21))]
    assert cubic.length == pytest.approx(np.sum(np.hypot(*np.diff(chords, axis=0).T)), rel=1e-9)


def test_cubic_extents_from_farthest_pair():
    points = [[0, 0], [1, 3], [2, 0], [0.5, 1]]
    i, j = farthest_pair(np.array(points, dtype=float))
    cubic = CubicSegment.from_points(points)
    assert (cubic.x_min, cubic.x_max) == tuple(sorted((points[i][0], points[j][0])))


def test_cubic_cannot_model_a_vertical_wall():
    points = np.c_[np.full(20, 3.0), np.linspace(0, 4, 20)]
    cubic = CubicSegment.from_points(points)
    line = LineSegment.from_points(points)
    assert cubic.length == 0.0  # a point at (3, mean y)
    np.testing.assert_allclose(cubic.distance([[3.0, 2.0]]), [0.0], atol=1e-12)
    assert line.error(0.1) == pytest.approx(0.1 * 4 / 20)
    assert cubic.error(0.1) > 10 * line.error(0.1)


def test_cubic_with_x_distinct_only_by_rounding_is_finite():
    x = 3.0 + np.array([0.0, 4e-16, 8e-16, 1.2e-15, 1.6e-15])
    cubic = CubicSegment.from_points(np.c_[x, np.linspace(0, 1, 5)])
    assert np.all(np.isfinite(cubic.params)) and np.isfinite(cubic.error(0.1))


def test_cubic_with_two_distinct_x_is_a_line():
    cubic = CubicSegment.from_points([[0, 1], [0, 1], [2, 5]])
    np.testing.assert_allclose(cubic.coefficients_u[:2], [0, 0], atol=1e-12)
    np.testing.assert_allclose(cubic.evaluate([0.0, 1.0, 2.0]), [1, 3, 5], atol=1e-12)


# -- shared helpers -------------------------------------------------------------------


def test_farthest_pair_against_brute_force(rng):
    for n in (2, 5, 64, 65, 300):
        points = rng.normal(size=(n, 2))
        i, j = farthest_pair(points)
        d = np.linalg.norm(points[:, None] - points[None], axis=-1)
        assert d[i, j] == pytest.approx(d.max())
    collinear = np.c_[np.linspace(0, 1, 100), np.linspace(0, 1, 100)]
    assert farthest_pair(collinear) == (0, 99)


def test_primitive_sets():
    assert primitive_set("lines+arcs") == ("line", "arc")
    with pytest.raises(ValueError, match="parameters: primitives = 'splines': unknown primitive set"):
        primitive_set("splines")
    with pytest.raises(ValueError, match=r"primitives = \['spline'\]: unknown primitive name"):
        primitive_set(["line", "spline"])
