"""The trace's spacing rules as pure functions (sim.explore.spacing): Eq. (3) and the boundaries' cap."""

import numpy as np
import pytest

from cmaplib.sim.explore.spacing import (
    BOUNDARY_LOSS,
    SPACING_SAFETY,
    TURN_STEP,
    boundary_spacing,
    caps_boundaries,
    joining_spacing,
    least_spacing,
)


def test_the_least_spacing_is_half_of_two_points_joining_spacing_and_never_above_the_largest():
    # Eq. (3): two points d apart join when beta d / 2 < alpha, d < 2 alpha / beta; half of it
    assert least_spacing(0.002, 0.1, 0.2) == pytest.approx(SPACING_SAFETY * 2 * 0.002 / 0.1) == pytest.approx(0.02)
    assert least_spacing(0.05, 0.1, 0.1) == 0.1  # (1.0 m by Eq. 3, capped at the largest spacing)


def test_the_joining_spacing_grows_with_the_primitive_and_is_clipped_turned_and_capped():
    # n points: beta s / (n (n + 1)) < alpha, so s < alpha n (n + 1) / beta; half of it
    assert joining_spacing(4, 0.002, 0.1, 0.0, 0.02, 1.0) == pytest.approx(0.5 * 0.002 * 20 / 0.1)  # 0.2 m
    assert joining_spacing(1, 0.002, 0.1, 0.0, 0.05, 1.0) == 0.05  # (0.02 below the least: the least)
    assert joining_spacing(40, 0.002, 0.1, 0.0, 0.02, 0.2) == 0.2  # (16.4 m above the largest)
    # where the constraint turns 2 rad / m, at most TURN_STEP of turn per contact: 20 degrees / 2 = 0.1745 m
    assert joining_spacing(40, 0.002, 0.1, 2.0, 0.02, 1.0) == pytest.approx(np.radians(20.0) / 2.0)
    assert TURN_STEP == pytest.approx(np.radians(20.0))
    assert joining_spacing(40, 0.002, 0.1, 0.0, 0.02, 1.0, boundary=0.05) == 0.05  # the cap last, below the least


def test_the_boundaries_cap_binds_only_where_eq_3s_least_spacing_is_above_two_eps():
    assert caps_boundaries(0.01, 0.1, 0.01, BOUNDARY_LOSS)  # alpha / beta = 0.1 > 0.02
    assert not caps_boundaries(0.002, 0.1, 0.01, BOUNDARY_LOSS)  # the paper's: alpha / beta = 0.02 = 2 eps
    assert not caps_boundaries(0.01, 0.1, 0.01, np.inf)  # (off)
    # 2 eps + loss * l, l the traced length over the primitives (at least one)
    assert boundary_spacing(0.01, 0.03, 30.0, 100) == pytest.approx(0.02 + 0.03 * 0.3)
    assert boundary_spacing(0.01, 0.03, 0.0, 0) == pytest.approx(0.02)  # (nothing traced yet)
