"""Property-based tests (hypothesis): invariances of the primitives and of the identifier."""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from cmaplib import ConstraintIdentifier, f_err
from cmaplib.method.primitives import ArcSegment, CubicSegment, LineSegment

coordinate = st.floats(-50, 50, allow_nan=False, allow_infinity=False)
point_sets = st.lists(st.tuples(coordinate, coordinate), min_size=1, max_size=25).map(np.array)
angles = st.floats(0, 2 * np.pi)
shifts = st.tuples(st.floats(-100, 100), st.floats(-100, 100)).map(np.array)
#: Millimetre coordinates: a shift keeps distinct x distinct and equal x equal (a float shift can
#: round two x a few ulps apart onto one, turning a cubic into the repeated-x fallback).
millimetres = st.integers(-50_000, 50_000).map(lambda v: v / 1000)
grid_point_sets = st.lists(st.tuples(millimetres, millimetres), min_size=1, max_size=25).map(np.array)
grid_shifts = st.tuples(millimetres, millimetres).map(np.array)
#: Derandomized, so that CI runs the same examples every time.
PROPERTY = settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


def _rotate(points, angle, shift):
    c, s = np.cos(angle), np.sin(angle)
    return points @ np.array([[c, s], [-s, c]]) + shift


@PROPERTY
@given(point_sets, point_sets)
def test_distances_are_finite_and_non_negative(points, queries):
    for cls in (LineSegment, ArcSegment, CubicSegment):
        d = cls.from_points(points).distance(queries)
        assert np.all(np.isfinite(d)) and np.all(d >= 0)


@PROPERTY
@given(point_sets, point_sets, angles, shifts)
def test_line_and_arc_are_invariant_under_rigid_motions(points, queries, angle, shift):
    scale = 1.0 + np.abs(points).max() + np.abs(queries).max() + np.abs(shift).max()
    for cls in (LineSegment, ArcSegment):
        before = cls.from_points(points)
        after = cls.from_points(_rotate(points, angle, shift))
        if isinstance(before, ArcSegment) and (before.is_straight != after.is_straight or before.radius > 1e4):
            continue  # on the collinearity threshold, or nearly straight: rounding decides
        np.testing.assert_allclose(after.distance(_rotate(queries, angle, shift)), before.distance(queries),
                                   atol=1e-6 * scale)
        assert after.length == pytest.approx(before.length, abs=1e-6 * scale)


@PROPERTY
@given(grid_point_sets, point_sets, grid_shifts)
def test_cubic_is_invariant_under_translation(points, queries, shift):
    before = CubicSegment.from_points(points)
    after = CubicSegment.from_points(points + shift)
    scale = 1.0 + np.abs(points).max() + np.abs(queries).max() + np.abs(shift).max()
    np.testing.assert_allclose(after.distance(queries + shift), before.distance(queries), atol=1e-6 * scale)


@PROPERTY
@given(st.tuples(coordinate, coordinate), st.floats(0.5, 20), angles, st.integers(2, 30))
def test_line_fitted_to_points_on_it_has_zero_residual(origin, length, angle, n):
    t = np.linspace(0, length, n)
    points = np.array(origin) + t[:, None] * [np.cos(angle), np.sin(angle)]
    line = LineSegment.from_points(points)
    assert line.residual <= 1e-9 * (1 + np.abs(points).max()) * n
    assert line.length == pytest.approx(length, rel=1e-9)


@PROPERTY
@given(st.tuples(coordinate, coordinate), st.floats(0.3, 10), angles, st.floats(0.3, 5.5), st.integers(3, 30))
def test_arc_fitted_to_points_on_it_has_zero_residual(centre, radius, start, sweep, n):
    # the arc's missing section is the largest angular gap between its points (docs/decisions.md):
    # the property holds when that is the section outside the sweep
    assume(2 * np.pi - sweep > 1.01 * sweep / (n - 1))
    a = start + np.linspace(0, sweep, n)
    points = np.array(centre) + radius * np.c_[np.cos(a), np.sin(a)]
    arc = ArcSegment.from_points(points)
    assert arc.residual <= 1e-7 * (1 + np.abs(points).max()) * n
    assert arc.length == pytest.approx(radius * sweep, rel=1e-6)


@PROPERTY
@given(st.lists(st.floats(-2, 2), min_size=4, max_size=4), st.floats(-20, 20), st.integers(4, 30))
def test_cubic_fitted_to_points_on_it_is_within_its_sampling(coefficients, x0, n):
    x = x0 + np.linspace(-1, 1, n)
    y = np.polyval(coefficients, x - x0)
    cubic = CubicSegment.from_points(np.c_[x, y])
    samples = cubic.evaluate_xy(np.linspace(cubic.x_min, cubic.x_max, 100))
    half_gap = 0.5 * np.hypot(*np.diff(samples, axis=0).T).max()
    # the extents come from the farthest pair (4.1.3), which need not be the x extremes
    within = (x >= cubic.x_min) & (x <= cubic.x_max)
    assert within.sum() >= 2
    assert np.all(cubic.distance(np.c_[x, y][within]) <= half_gap + 1e-6)


streams = st.lists(st.tuples(st.floats(0, 10), st.floats(0, 10)), min_size=1, max_size=60).map(np.array)


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(streams, st.sampled_from("ABCDE"), st.sampled_from(["lines", "lines+arcs", "lines+arcs+cubics"]),
       st.sampled_from([0.002, 0.02, 0.2]), st.booleans())
def test_after_any_stream_points_are_assigned_once_and_f_err_is_exact(points, operations, primitives, alpha, paths):
    # paths from each point to the next drive the forced splits too
    path_list = [points[max(i - 1, 0): i + 1] for i in range(len(points))] if paths else None
    ident = ConstraintIdentifier(alpha=alpha, primitives=primitives, operations=operations)
    ident.fit(points, paths=path_list)
    assigned = np.vstack([p.points for p in ident.primitives_])
    assert sorted(map(tuple, assigned)) == sorted(map(tuple, points))
    assert len(ident.primitives_) <= len(points)
    assert ident.f_err_ == pytest.approx(f_err(ident.primitives_, alpha, 0.1), rel=1e-9, abs=1e-12)
