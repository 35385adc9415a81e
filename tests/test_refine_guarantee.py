"""The refinement's guarantee: in a batch run the refined model's f_err (Eq. 4) is never above the greedy's.

On generated worlds (round halls with random radii, pillars and annexes; buildings of the floor-plan
generator) and random streams, for every schedule a batch run can use (``refine="end"``, every K points),
the refined f_err, evaluated literally from the primitives, is at most the greedy's on the same stream, and
the refined model is the same, bit for bit, when run again.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cmaplib import ConstraintIdentifier, f_err
from cmaplib.errors import InputError
from cmaplib.replication.experiment import RunSettings, run_identification, simulate
from cmaplib.sim.floorplan import generated_building
from cmaplib.sim.halls import CLEARANCE, round_hall
from cmaplib.sim.space import configuration_space
from cmaplib.sim.world import load_world, world_from_grid

#: Derandomized, so that CI runs the same examples every time.
PROPERTY = settings(max_examples=10, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


def _world(kind, seed):
    if kind == "hall":
        return round_hall(seed)
    return world_from_grid(generated_building(seed=seed, rooms=(2, 1), room_cells=30, specks=4), 0.1, name="building")


def _stream(world, seed, points, contact_model):
    run = RunSettings("round_hall", points=points, seed=seed, contact_model=contact_model)
    return simulate(run, configuration_space(world, run.robot_radius))


def _model_bytes(identifier):
    return [(p.kind, p.params.tobytes(), p.points.tobytes()) for p in identifier.primitives_]


@PROPERTY
@given(kind=st.sampled_from(["hall", "hall", "building"]), world_seed=st.integers(1, 50),
       stream_seed=st.integers(0, 1000), points=st.integers(300, 900),
       schedule=st.sampled_from(["end", 100, 250]), alpha=st.sampled_from([0.002, 0.01]),
       contact_model=st.sampled_from(["exact", "stepping"]))
def test_a_refined_batch_run_is_never_worse_than_the_greedy(kind, world_seed, stream_seed, points, schedule, alpha,
                                                          contact_model):
    stream = _stream(_world(kind, world_seed), stream_seed, points, contact_model)
    greedy = ConstraintIdentifier(alpha=alpha).fit(stream.points, stream.directions, stream.paths)
    refined = ConstraintIdentifier(alpha=alpha, refine=schedule).fit(stream.points, stream.directions, stream.paths)
    literal = f_err(refined.primitives_, alpha, 0.1)
    assert literal <= f_err(greedy.primitives_, alpha, 0.1) + 1e-9
    assert literal == pytest.approx(refined.f_err_, abs=1e-9)
    assert sorted(np.concatenate([p.points for p in refined.primitives_]).tolist()) == sorted(
        stream.points.tolist())  # (every point in exactly one primitive)
    again = ConstraintIdentifier(alpha=alpha, refine=schedule).fit(stream.points, stream.directions, stream.paths)
    assert _model_bytes(again) == _model_bytes(refined) and again.schedule_ == refined.schedule_


def _unguarded(alpha, every, stream):
    """The periodic schedule alone: refined every K points and at the end, with no greedy beside it."""
    identifier = ConstraintIdentifier(alpha=alpha, refine=every)
    for point, direction, path in zip(stream.points, stream.directions, stream.paths):
        identifier.partial_fit(point, direction, path)
    return identifier.finish()


def test_the_guard_keeps_the_end_schedule_where_the_periodic_one_ends_above_the_greedy():
    # round_hall, exact contacts, seed 0, 1000 points: refined every 250 points the model ends above the
    # greedy's (the refinements change what the greedy does with the points after them)
    stream = _stream(load_world("round_hall"), 0, 1000, "exact")  # (the committed world, as the study's run)
    greedy = ConstraintIdentifier().fit(stream.points, stream.directions, stream.paths)
    periodic = _unguarded(0.002, 250, stream)
    assert periodic.f_err_ > greedy.f_err_  # (what the guard is for)
    end = ConstraintIdentifier(refine="end").fit(stream.points, stream.directions, stream.paths)
    guarded = ConstraintIdentifier(refine=250).fit(stream.points, stream.directions, stream.paths)
    assert guarded.schedule_ == "end" and end.schedule_ == "end"
    assert _model_bytes(guarded) == _model_bytes(end) and guarded.f_err_ <= greedy.f_err_
    # the same guard in a study's run, and its row says which schedule was kept
    rows, identifier, _ = run_identification(RunSettings("round_hall", points=1000, seed=0, contact_model="exact",
                                                         refine=250))
    assert rows[-1]["schedule"] == "end" and rows[-1]["f_err"] == guarded.model_.f_err
    # the greedy's model and stream kept, the identifier's own schedule goes on: every 250 points
    assert guarded.run_.schedule.every == 250 and guarded.n_points_ == 1000
    more = _stream(load_world("round_hall"), 1, 500, "exact")
    for k in range(250):
        guarded.partial_fit(more.points[k], more.directions[k], more.paths[k])
    assert guarded.n_points_ == 1250 and guarded.run_.schedule.due(1250)  # (a refinement after this point)
    with pytest.raises(InputError, match="before the first point"):
        guarded.keep_greedy()


def test_a_schedule_that_never_fires_before_the_end_is_the_end_schedule():
    stream = _stream(round_hall(3), 2, 400, "exact")
    late = ConstraintIdentifier(refine=1000).fit(stream.points, stream.directions, stream.paths)
    end = ConstraintIdentifier(refine=True).fit(stream.points, stream.directions, stream.paths)
    assert _model_bytes(late) == _model_bytes(end) and late.schedule_ == "every 1000" and end.schedule_ == "end"
    assert RunSettings("round_hall", points=400, refine=400).identifier_options()["refine"] == "end"
    assert RunSettings("round_hall", points=400, refine=399).identifier_options()["refine"] == 399


def test_keep_greedy_is_refused_after_the_first_point():
    from cmaplib.errors import InputError

    identifier = ConstraintIdentifier(refine=100).partial_fit([1.0, 2.0])
    with pytest.raises(InputError, match="before the first point"):
        identifier.keep_greedy()
    ConstraintIdentifier(refine="end").partial_fit([1.0, 2.0]).keep_greedy()  # (nothing to keep: no error)
    with pytest.raises(InputError, match='"end"'):
        ConstraintIdentifier(refine="every").partial_fit([1.0, 2.0])


def test_round_halls_leave_room_for_the_robot_and_seed_0_is_the_committed_world():
    committed, generated = load_world("round_hall"), round_hall(0)  # (the file's coordinates to 1e-6 m)
    assert committed.boundary.symmetric_difference(generated.boundary).area < 1e-4
    assert committed.obstacles.symmetric_difference(generated.obstacles).area < 1e-4
    assert generated.boundary.area == pytest.approx(np.pi * 36 + 4 * 3, rel=2e-3)  # (the annex: 4 m outside)
    for seed in range(1, 30):
        world = round_hall(seed)
        pillars = list(getattr(world.obstacles, "geoms", [world.obstacles]))
        assert world.boundary.contains(world.obstacles)
        for i, a in enumerate(pillars):
            assert a.distance(world.boundary.exterior) > CLEARANCE - 1e-9
            assert all(a.distance(b) > CLEARANCE - 1e-9 for b in pillars[i + 1:])
        space = configuration_space(world, 0.5)
        assert space.is_free_xy(world.start.x, world.start.y)
