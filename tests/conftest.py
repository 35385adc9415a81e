"""Shared fixtures: known shapes and seeded streams."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import shapely

from cmaplib.sim.synthetic import points_on_curves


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


def write_geojson(path, boundary, obstacles=(), starts=((1.0, 1.0),), name="test world"):
    """Write a world file with the project's schema; returns its path."""
    import json

    from shapely.geometry import mapping

    features = [{"type": "Feature", "properties": {"role": "boundary"}, "geometry": mapping(boundary)}]
    features += [{"type": "Feature", "properties": {"role": "obstacle"}, "geometry": mapping(o)} for o in obstacles]
    features += [{"type": "Feature", "properties": {"role": "start"},
                  "geometry": {"type": "Point", "coordinates": list(s)}} for s in starts]
    path.write_text(json.dumps({"type": "FeatureCollection", "name": name, "features": features}))
    return path


@pytest.fixture
def square_room(tmp_path):
    """A 4 m x 3 m room with a 1 m x 1 m box in it, as a GeoJSON file."""
    return write_geojson(tmp_path / "square.geojson", shapely.box(0, 0, 4, 3), [shapely.box(2.5, 1, 3.5, 2)])


@pytest.fixture
def make_world_file():
    """The GeoJSON writer, for tests that build their own worlds."""
    return write_geojson
