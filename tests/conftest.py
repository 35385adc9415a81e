"""Shared fixtures: known shapes and seeded streams."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import shapely

from cmaplib.synthetic import points_on_curves


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture
def known_arc():
    """Points on the circle centre (1, 2), radius 3, from 0.2 to 2.0 rad."""
    angles = np.linspace(0.2, 2.0, 25)
    center, radius = np.array([1.0, 2.0]), 3.0
    points = center + radius * np.c_[np.cos(angles), np.sin(angles)]
    return {"points": points, "center": center, "radius": radius, "start": 0.2, "sweep": 1.8}


@pytest.fixture(scope="session")
def room_with_pillar():
    """A 6 m x 4 m room with a round pillar: straight and curved constraints."""
    return shapely.box(0, 0, 6, 4).difference(shapely.Point(3, 2).buffer(0.8, quad_segs=64))


@pytest.fixture(scope="session")
def pillar_stream(room_with_pillar):
    """600 seeded points, 0-5 mm off the constraints, with straight paths between them."""
    return points_on_curves(room_with_pillar, 600, noise=0.005, seed=7)
