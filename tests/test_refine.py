"""The refinement (beyond the paper): monotone in Eq. (4), exact against a literal evaluation, deterministic."""

import dataclasses

import numpy as np
import pytest

from cmaplib import ConstraintIdentifier, f_err, reference_identifier
from cmaplib.errors import InputError
from cmaplib.method.model import ModelState
from cmaplib.method.pass_through import PathIndex
from cmaplib.method.refine import GAIN_TOLERANCE, _ends, _gains, _neighbours, moves
from cmaplib.method.schedule import RefinementSchedule
from cmaplib.replication.experiment import RunSettings, run_identification, simulate


def _streams(pillar_stream):
    points, paths = pillar_stream
    yield "pillar", points[:400], None, list(paths[:400])
    for environment, contact_model in (("aaai1994", "exact"), ("nmah", "stepping")):
        stream = simulate(RunSettings(environment, points=600, seed=3, contact_model=contact_model))
        yield environment, stream.points, stream.directions, list(stream.paths)


def test_every_refinement_change_lowers_the_literal_f_err_by_its_computed_gain(pillar_stream, monkeypatch):
    steps = []
    apply = ModelState.apply

    def recorded(self, change):
        before = f_err(self.primitives, 0.002, 0.1)
        apply(self, change)
        steps.append((before, f_err(self.primitives, 0.002, 0.1)))

    for name, points, directions, paths in _streams(pillar_stream):
        identifier = ConstraintIdentifier(refine=1000)  # (point by point: fit would refine at the end)
        for i in range(300):
            identifier.partial_fit(points[i], None if directions is None else directions[i], paths[i])
        state = identifier._state
        # (no refinement yet: the first refines the whole model) what refine may apply, move by move: its
        # gain is the literal change of Eq. (4)
        for index in range(len(state.primitives)):
            for gain, removed, parts in moves(state, index, identifier._kinds, 0.002, 0.1):
                if gain < -GAIN_TOLERANCE and index % 7 == 0:  # (a sample: every one is slow literally)
                    from cmaplib.method.operations import Change, apply_change
                    from cmaplib.method.primitives import PRIMITIVE_TYPES

                    added = tuple(PRIMITIVE_TYPES[k].from_arrays(p, d) for k, p, d in parts)
                    literal = f_err(apply_change(state.primitives, Change(removed, added)), 0.002, 0.1)
                    assert literal - f_err(state.primitives, 0.002, 0.1) == pytest.approx(gain, abs=1e-9), name
        steps.clear()
        monkeypatch.setattr(ModelState, "apply", recorded)
        identifier.refine_model()
        monkeypatch.setattr(ModelState, "apply", apply)
        assert steps, name  # it changed something
        assert all(after < before for before, after in steps), name


def test_the_compiled_move_gains_equal_the_literal_moves_to_the_bit(pillar_stream):
    checked = 0
    for name, points, directions, paths in _streams(pillar_stream):
        identifier = ConstraintIdentifier()  # (the greedy's model: plenty of moves that lower f_err)
        identifier.fit(points[:300], None if directions is None else directions[:300], paths[:300])
        state, kinds = identifier._state, identifier._kinds
        for index in range(len(state.primitives)):
            ends = _ends(state.primitives[index])
            others = _neighbours(state, index, ends)
            literal = np.array([gain for gain, _, _ in moves(state, index, kinds, 0.002, 0.1, others)])
            compiled = _gains(state, index, kinds, 0.002, 0.1, others, ends, compiled=True)
            assert compiled.tobytes() == literal.tobytes(), (name, index)
            checked += int(np.sum(literal < -GAIN_TOLERANCE))
    assert checked > 50  # (moves the refinement would apply among them)


def test_refinement_lowers_f_err_and_is_deterministic():
    stream = simulate(RunSettings("aaai1994", points=1500, seed=0, contact_model="exact"))
    greedy = ConstraintIdentifier().fit(stream.points, stream.directions, stream.paths)
    runs = [ConstraintIdentifier(refine=250).fit(stream.points, stream.directions, stream.paths) for _ in range(2)]
    assert runs[0].f_err_ < 0.9 * greedy.f_err_ and len(runs[0].primitives_) < len(greedy.primitives_)
    assert [p.params.tobytes() for p in runs[0].primitives_] == [p.params.tobytes() for p in runs[1].primitives_]
    assert runs[0].f_err_ == pytest.approx(f_err(runs[0].primitives_, 0.002, 0.1), abs=1e-9)
    # refine=False is the paper's identifier, to the bit
    assert [p.params.tobytes() for p in ConstraintIdentifier(refine=False).fit(
        stream.points, stream.directions, stream.paths).primitives_] == [p.params.tobytes() for p in greedy.primitives_]


def test_the_literal_parts_refine_to_the_same_model(pillar_stream):
    points, paths = pillar_stream
    fast = ConstraintIdentifier(refine=50).fit(points[:200], paths=list(paths[:200]))
    literal = reference_identifier(refine=50).fit(points[:200], paths=list(paths[:200]))
    assert fast.n_refined_ == literal.n_refined_ > 0
    assert [p.params.tobytes() for p in fast.primitives_] == [p.params.tobytes() for p in literal.primitives_]


def test_refinement_does_not_merge_across_a_path_the_robot_took():
    # the false join of the forced split's test: two walls with a passage, alpha high enough to join them
    left = np.c_[np.linspace(0, 1, 11), np.zeros(11)]
    right = np.c_[np.linspace(2, 3, 11), np.zeros(11)]
    points = np.vstack([left, right])[np.random.default_rng(1).permutation(22)]
    identifier = ConstraintIdentifier(alpha=0.5, primitives="lines", refine=1).fit(points)
    assert len(identifier.primitives_) == 1
    identifier.partial_fit([1.5, -1.0], direction=[0, -1], path=[[1.5, 1.0], [1.5, -1.0]])
    assert identifier.n_forced_splits_ == 1
    identifier.refine_model()
    assert identifier.model_.distance([[1.5, 0.0]])[0] > 0.4  # still split where the robot drove through
    # without the path the refinement would join them again
    again = ConstraintIdentifier(alpha=0.5, primitives="lines", refine=1).fit(points)
    again.partial_fit([1.5, -1.0], direction=[0, -1], path=[[1.5, 1.0], [1.5, -1.0]])
    again.run_.schedule = RefinementSchedule(1)  # (a schedule that never saw the path)
    again.refine_model(whole=True)
    assert again.model_.distance([[1.5, 0.0]])[0] < 0.01


@pytest.mark.parametrize("value", [-1, 2.5, "often"])
def test_a_bad_refine_value_is_an_input_error(value):
    with pytest.raises(InputError, match="refine"):
        ConstraintIdentifier(refine=value).partial_fit([0.0, 0.0])


def test_refinement_with_a_periodic_axis_is_an_input_error():
    with pytest.raises(InputError, match="periodic"):
        ConstraintIdentifier(primitives="polygons", period=(0.0, 0.0, np.pi), refine=True).partial_fit([0, 0, 0])


def test_polygons_refine_too():
    from cmaplib.sim.car import to_identification

    stream = simulate(RunSettings("room3dof", points=150, seed=1, dof=3, primitives="polygons"))
    identifier = ConstraintIdentifier(primitives="polygons", refine=1000)
    for point, direction in zip(to_identification(stream.points), stream.directions):
        identifier.partial_fit(point, direction)
    before = identifier.f_err_
    assert identifier.refine_model() > 0
    assert identifier.f_err_ < before
    assert identifier.f_err_ == pytest.approx(f_err(identifier.primitives_, 0.002, 0.1), abs=1e-9)


def test_the_exploring_controller_refines_as_it_goes():
    # its paths have any number of vertices; the refinement keeps them all (stepping contacts: with exact ones
    # the greedy's model of the office at 300 points, its contacts 0.4 radii apart, is one it does not improve)
    settings = RunSettings("fig1_office", points=300, seed=0, controller="explore", contact_model="stepping",
                           refine=100)
    rows, identifier, stream = run_identification(settings)
    greedy = run_identification(dataclasses.replace(settings, refine=0))[0]
    assert len({len(p) for p in stream.paths}) > 1
    assert rows[-1]["refined"] > 0 and identifier.n_refined_ == rows[-1]["refined"]
    assert rows[-1]["f_err"] == pytest.approx(f_err(identifier.primitives_, 0.002, 0.1), abs=1e-9)
    assert len(greedy) == len(rows)


def test_the_growing_path_index_answers_as_a_scan_of_every_path_with_the_rule():
    # the forced split's rule, literally, for each primitive and path: the path meets it, both ends beyond eps
    import shapely

    from cmaplib.method.primitives import PRIMITIVE_TYPES

    rng = np.random.default_rng(12)
    paths = [np.cumsum(rng.normal(scale=0.6, size=(rng.integers(2, 5), 2)), axis=0) + rng.uniform(0, 8, 2)
             for _ in range(70)]
    index, added = PathIndex(), []
    for batch in (paths[:1], paths[1:4], paths[4:5], paths[5:40], paths[40:]):  # (levels merged and not)
        index.extend(batch + [None, np.zeros((1, 2))])  # (a path of fewer than two vertices is left out)
        added += batch
        assert len(index) == len(added)
        for trial in range(25):
            kind = ("line", "arc", "cubic")[trial % 3]
            points = rng.uniform(0, 8, 2) + np.c_[np.linspace(0, 1.5, 6), 0.2 * rng.normal(size=6)]
            primitive = PRIMITIVE_TYPES[kind].from_points(points, np.ones_like(points))
            eps = float(rng.choice([0.0, 0.05, 0.5]))
            literal = any(shapely.intersects(primitive.geometry, shapely.linestrings(p))
                          and not np.any(primitive.distance(p[[0, -1]]) <= eps) for p in added)
            assert index.passes_any([primitive], eps) == literal
    assert not index.passes_any([PRIMITIVE_TYPES["line"].from_points(np.zeros((1, 2)), np.ones((1, 2)))], 0.0)
