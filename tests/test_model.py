"""The model G(n), Eq. (4) and (5), and the map-size accounting."""

import numpy as np
import pytest

from cmaplib.method.model import ConstraintModel, f_err, map_bytes, n_combinations
from cmaplib.method.primitives import ArcSegment, CubicSegment, LineSegment


def test_eq5_for_twenty_points_is_the_papers_number():
    n = n_combinations(20)
    assert f"{n:.2e}" == "3.23e+11"
    assert n_combinations(3) == 1 + 2 + 1  # 1^2 + 2^1 + 3^0


def test_f_err_by_hand():
    line = LineSegment.from_points([[0, 0], [2, 0], [1, 0.3], [1, -0.3]])  # err 0.65 at beta 0.1
    point = LineSegment.from_points([[5, 5]])  # err 0
    assert f_err([line, point], alpha=0.002, beta=0.1) == pytest.approx(0.65 + 2 * 0.002)
    model = ConstraintModel((line, point), alpha=0.002, beta=0.1)
    assert model.m == 2 and model.n == 5
    assert model.f_err == pytest.approx(0.654)


def test_map_bytes_paper_and_ours():
    prims = [
        LineSegment.from_points([[0, 0], [1, 0]]),
        LineSegment.from_points([[0, 1], [1, 1]]),
        ArcSegment.from_points([[1, 0], [0, 1], [-1, 0]]),
        CubicSegment.from_points([[0, 0], [1, 1], [2, 0], [3, 2]]),
    ]
    assert map_bytes(prims) == {"paper": 48 * 2 + 56 + 72, "ours": 48 * 2 + 48 + 64}


def test_model_distance_is_the_minimum_over_primitives():
    model = ConstraintModel(
        (LineSegment.from_points([[0, 0], [1, 0]]), LineSegment.from_points([[0, 2], [1, 2]])), 0.002, 0.1)
    np.testing.assert_allclose(model.distance([[0.5, 0.5], [0.5, 1.9], [3, 0]]), [0.5, 0.1, 2.0])
    assert np.isinf(ConstraintModel((), 0.002, 0.1).distance([[0, 0]])).all()
