"""The identifier's parts: neighbour indexes agree, scorers agree, the model state keeps in step."""

import numpy as np
import pytest
import shapely

from cmaplib import ConstraintIdentifier
from cmaplib.errors import InputError
from cmaplib.method.model import ModelState, f_err
from cmaplib.method.neighbours import BruteNeighbours, GridNeighbours, ScanNeighbours
from cmaplib.method.operations import Change, expand
from cmaplib.method.primitives import ArcSegment, LineSegment
from cmaplib.method.scoring import BuildingScorer, CompiledScorer, LiteralScorer


def _state(index, rng, count=40):
    state = ModelState(0.1, index)
    for _ in range(count):
        start = rng.uniform(-5, 5, size=2)
        points = start + np.outer(np.linspace(0, 1, 5), rng.normal(size=2)) + rng.normal(scale=0.01, size=(5, 2))
        kind = LineSegment if rng.random() < 0.6 else ArcSegment
        state.apply(Change((), (kind.from_points(points, np.ones_like(points)),)))
    # a merge and a removal, so that positions and keys part
    state.apply(Change((3, 7), (LineSegment.from_points(np.concatenate([state.primitives[3].points,
                                                                           state.primitives[7].points])),)))
    state.apply(Change((0,), ()))
    return state


def test_the_three_neighbour_indexes_find_the_same_closest_primitives(rng):
    seed = int(rng.integers(1 << 30))
    states = [_state(index(), np.random.default_rng(seed)) for index in (GridNeighbours, ScanNeighbours,
                                                                         BruteNeighbours)]
    assert len({len(s.primitives) for s in states}) == 1
    for point in rng.uniform(-7, 7, size=(300, 2)):
        found = [s.neighbours.closest(s, point) for s in states]
        assert found[0] == found[1] == found[2]
        # and they are the three closest by shapely's distances (an arc's geometry is within 1e-4 of it)
        distances = shapely.distance([p.geometry for p in states[2].primitives], shapely.Point(point))
        np.testing.assert_allclose(np.sort(distances[found[0]]), np.sort(distances)[:3], atol=2e-4)


def test_the_model_state_keeps_errors_and_keys_in_step(rng):
    state = _state(BruteNeighbours(), rng)
    assert state.errors == [p.error(0.1) for p in state.primitives]
    assert state.keys == sorted(state.keys) and len(set(state.keys)) == len(state.keys)
    assert all(state.position(key) == i for i, key in enumerate(state.keys))
    assert state.f_err(0.002) == pytest.approx(f_err(state.primitives, 0.002, 0.1), abs=1e-12)


def test_every_scorer_ranks_the_candidates_alike(rng):
    state = _state(BruteNeighbours(), rng)
    operations = expand("E", "lines+arcs+cubics")
    point, direction = np.array([0.3, -0.2]), np.array([0.0, 1.0])
    neighbours = state.neighbours.closest(state, point)
    results = {}
    for scorer in (CompiledScorer(operations, 0.002, 0.1), BuildingScorer(operations, 0.002, 0.1),
                   LiteralScorer(operations, 0.002, 0.1)):
        candidates, scores = scorer.candidates(state, neighbours, point, direction, every=True)
        results[scorer.name] = {op.name: s + scorer.offset(state) for (op, _), s in zip(candidates, scores)}
    assert results["compiled"] == results["building"]  # the same sums, to the bit
    assert results["literal"].keys() == results["building"].keys()
    for name, value in results["literal"].items():  # Eq. (4) from scratch, fsum against plain sums
        assert value == pytest.approx(results["building"][name], abs=1e-9)


@pytest.mark.parametrize("parameters", [dict(scoring="fast"), dict(neighbours="kd"),
                                        dict(neighbours="grid", primitives="polygons"),
                                        dict(neighbours="grid", period=(0.0, np.pi))])
def test_a_part_that_does_not_exist_or_apply_is_an_input_error(parameters):
    with pytest.raises(InputError, match="scoring|neighbours"):
        ConstraintIdentifier(**parameters).partial_fit(np.zeros(3 if "polygons" in parameters.values() else 2))
