"""Controllers: ray casting equals literal stepping; contact models; determinism; registry."""

import numpy as np
import pytest
import shapely

from cmaplib.errors import InputError
from cmaplib.sim import CONTACT_MODELS, Controller, configuration_space, load_world, make_controller


@pytest.fixture(scope="module")
def aaai_space():
    return configuration_space(load_world("aaai1994"), 0.5)


@pytest.fixture(scope="module")
def nmah_space():
    return configuration_space(load_world("nmah"), 0.5)


@pytest.mark.parametrize("controller", ["random", "wall"])
@pytest.mark.parametrize("contact_model", CONTACT_MODELS)
def test_ray_casting_gives_the_points_of_literal_stepping(aaai_space, controller, contact_model):
    kwargs = dict(seed=11, contact_model=contact_model)
    fast = make_controller(controller, aaai_space, **kwargs).run(150)
    literal = make_controller(controller, aaai_space, stepping="literal", **kwargs).run(150)
    np.testing.assert_array_equal(fast.points, literal.points)
    np.testing.assert_array_equal(fast.travelled, literal.travelled)


def test_stepping_contact_is_the_last_free_step(aaai_space):
    stream = make_controller("random", aaai_space, seed=2).run(300)
    assert aaai_space.is_free(stream.points).all()
    blocked = stream.points + 0.01 * stream.directions
    assert not aaai_space.is_free(blocked).any()
    distance = shapely.distance(aaai_space.constraints, shapely.points(stream.points))
    assert distance.max() <= 0.01 + 1e-12


def test_exact_and_half_step_contact_models(aaai_space):
    exact = make_controller("random", aaai_space, seed=2, contact_model="exact").run(300)
    half = make_controller("random", aaai_space, seed=2, contact_model="half_step").run(300)
    stepping = make_controller("random", aaai_space, seed=2).run(300)
    assert shapely.distance(aaai_space.constraints, shapely.points(exact.points)).max() < 1e-9
    np.testing.assert_allclose(half.points, stepping.points + 0.005 * stepping.directions, atol=1e-12)
    # the robot moves the same whatever is reported
    np.testing.assert_array_equal(exact.travelled, stepping.travelled)


def test_random_paths_join_up_and_add_up(aaai_space):
    stream = make_controller("random", aaai_space, seed=5).run(200)
    for previous, path in zip(stream.paths, stream.paths[1:]):
        np.testing.assert_array_equal(path[0], previous[-1])
    lengths = [shapely.LineString(p).length for p in stream.paths]
    np.testing.assert_allclose(np.cumsum(lengths), stream.travelled, rtol=1e-9)
    np.testing.assert_array_equal(stream.paths[0][0], aaai_space.start)


def test_same_seed_same_stream_other_seed_other_stream(aaai_space):
    a = make_controller("random", aaai_space, seed=9).run(100)
    b = make_controller("random", aaai_space, seed=9).run(100)
    c = make_controller("random", aaai_space, seed=10).run(100)
    assert a.points.tobytes() == b.points.tobytes()
    assert not np.array_equal(a.points, c.points)


def test_wall_follower_stays_on_the_constraint_it_touched(nmah_space):
    start = (36.2, 8.0)  # inside the annular room, near its junction
    stream = make_controller("wall", nmah_space, seed=0, start=start).run(400)
    rings = list(shapely.get_parts(nmah_space.constraints))
    nearest = [int(np.argmin([r.distance(shapely.Point(p)) for r in rings])) for p in stream.points]
    # after the first contact every point lies on one ring: it cannot reach the islands
    assert len(set(nearest[1:])) == 1
    steps = np.hypot(*np.diff(stream.points[1:], axis=0).T)
    assert np.median(steps) == pytest.approx(0.25, abs=0.05)


def test_controller_registry_rejects_duplicates():
    with pytest.raises(ValueError, match="controller name 'random' is already registered"):
        type("Again", (Controller,), {"name": "random"})


def test_unknown_controller_and_bad_parameters(aaai_space):
    with pytest.raises(InputError, match="parameters: controller = 'teleport': must be one of"):
        make_controller("teleport", aaai_space)
    with pytest.raises(InputError, match="contact_model = 'psychic'"):
        make_controller("random", aaai_space, contact_model="psychic")
    with pytest.raises(InputError, match="points = 0: must be a whole number > 0"):
        make_controller("random", aaai_space).run(0)
    with pytest.raises(InputError, match=r"start = \[0.1, 0.1\]: not in the free configuration space"):
        make_controller("random", aaai_space, start=(0.1, 0.1))
