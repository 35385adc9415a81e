"""The compiled arithmetic: scoring against the built candidates, the numpy fallback."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cmaplib import ConstraintIdentifier, reference_identifier
from cmaplib.geometry.segments import segment_distance
from cmaplib.method import scoring
from cmaplib.method.primitives import PRIMITIVE_TYPES, cubic_kernels, kernels, split_kernels

ROOT = Path(__file__).resolve().parents[1]


def proposing_identifier(**parameters):
    """The fast identifier scoring every candidate by building it (``propose``), not by the kernel."""
    return ConstraintIdentifier(**parameters, scoring="building")


def test_compiled_scores_equal_the_built_candidates_bit_for_bit(pillar_stream):
    points, paths = pillar_stream
    for primitives in ("lines", "lines+arcs+cubics"):
        kwargs = dict(primitives=primitives, operations="E", record="candidates")
        compiled = ConstraintIdentifier(**kwargs).fit(points[:300], paths=paths[:300])
        proposed = proposing_identifier(**kwargs).fit(points[:300], paths=paths[:300])
        assert (compiled.scoring_, proposed.scoring_) == ("compiled", "building")
        assert [s.candidates for s in compiled.history_] == [s.candidates for s in proposed.history_]
        assert compiled.f_err_ == proposed.f_err_
        # the kernel scored joins, merges and splits, not only adds
        assert len(compiled.history_[-1].candidates) == (7 if primitives == "lines" else 15)


def test_pruned_scoring_makes_the_same_choices(pillar_stream):
    points, paths = pillar_stream
    pruned = ConstraintIdentifier(record=True).fit(points[:400], paths=paths[:400])
    proposed = proposing_identifier(record=True).fit(points[:400], paths=paths[:400])
    assert [s.operation for s in pruned.history_] == [s.operation for s in proposed.history_]
    assert pruned.f_err_ == proposed.f_err_


def test_a_fit_within_a_budget_is_the_fit_or_abandoned_only_above_it(rng):
    abandoned = 0
    for n in (1, 3, 12, 70, 400):
        for _ in range(15):
            arc = rng.uniform(0.5, 5.0) * np.c_[np.cos(t := rng.uniform(0, rng.uniform(0.5, 6.0), n)), np.sin(t)]
            for points in (rng.normal(size=(n, 2)), arc + rng.normal(scale=0.02, size=(n, 2))):
                directions = rng.normal(size=(n, 2))
                for kind, code in scoring.KIND_CODES.items():
                    if PRIMITIVE_TYPES[kind].dimension != 2:
                        continue
                    whole = scoring.fit_error(code, points, directions, 0.1)
                    for budget in (0.0, 0.3 * whole, 0.999 * whole, whole, 2.0 * whole, np.inf):
                        within = scoring.fit_error_within(code, points, directions, 0.1, budget)
                        assert within == whole or (within == np.inf and whole > budget), (kind, n, budget)
                        abandoned += int(within == np.inf)
    assert abandoned > 100  # (it does abandon fits)


def test_pruned_scoring_makes_the_same_choices_on_long_curved_walls():
    # the round hall's arcs hold hundreds of points: most merges and splits are abandoned part-way
    from cmaplib.replication.experiment import RunSettings, simulate

    stream = simulate(RunSettings("round_hall", points=700, seed=0, contact_model="exact"))
    pruned = ConstraintIdentifier(record=True).fit(stream.points, stream.directions, stream.paths)
    proposed = proposing_identifier(record=True).fit(stream.points, stream.directions, stream.paths)
    assert [s.operation for s in pruned.history_] == [s.operation for s in proposed.history_]
    assert pruned.f_err_ == proposed.f_err_ and max(p.n_points for p in pruned.primitives_) > 150


def test_error_lower_bound_is_below_every_fit(rng):
    for n in (1, 2, 3, 5, 12, 70):
        for scale in (0.01, 1.0, 30.0):
            for _ in range(20):
                for kind, code in scoring.KIND_CODES.items():
                    d = PRIMITIVE_TYPES[kind].dimension
                    points = rng.normal(size=(n, d)) * scale * rng.uniform(0.1, 1.0, d)
                    directions = rng.normal(size=(n, d))
                    bound = scoring.error_lower_bound(code, points, 0.1)
                    assert bound <= scoring.fit_error(code, points, directions, 0.1)
    # and it is not trivial: two points 1 m apart cost at least beta / 2 * 1 m
    assert scoring.error_lower_bound(0, np.array([[0.0, 0.0], [1.0, 0.0]]), 0.1) == pytest.approx(0.05)


def test_fit_error_is_the_primitives_eq3(rng):
    for n in (1, 2, 3, 7, 80):
        for kind, code in scoring.KIND_CODES.items():  # (the polygons' too, in 3-D)
            d = PRIMITIVE_TYPES[kind].dimension
            points, directions = rng.normal(size=(n, d)), rng.normal(size=(n, d))
            primitive = PRIMITIVE_TYPES[kind].from_points(points, directions)
            assert scoring.fit_error(code, points, directions, 0.1) == primitive.error(0.1)


_FALLBACK = """
import json, sys
import numpy as np
from cmaplib import ConstraintIdentifier
from cmaplib.method.primitives import kernels
data = np.load(sys.argv[1])
ident = ConstraintIdentifier(record=True).fit(data["points"], paths=list(data["paths"]))
print(json.dumps({"compiled": kernels.COMPILED, "operations": [s.operation for s in ident.history_],
                  "f_err": ident.f_err_, "forced_splits": ident.n_forced_splits_}))
"""


@pytest.mark.slow
def test_the_numpy_fallback_makes_the_same_choices(pillar_stream, tmp_path):
    points, paths = pillar_stream
    # every path as two vertices (the first, a single point, repeated: a path of length 0 either way)
    paths = np.array([np.resize(path, (2, 2)) for path in paths[:150]])
    np.savez(tmp_path / "stream.npz", points=points[:150], paths=paths)
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    run = subprocess.run([sys.executable, "-c", _FALLBACK, str(tmp_path / "stream.npz")], env=env, cwd=ROOT,
                         capture_output=True, text=True, check=True)
    fallback = json.loads(run.stdout)
    assert fallback["compiled"] is False
    compiled = ConstraintIdentifier(record=True).fit(points[:150], paths=list(paths))
    reference = reference_identifier(record=True).fit(points[:150], paths=list(paths))
    assert fallback["operations"] == [s.operation for s in compiled.history_] == \
        [s.operation for s in reference.history_]
    assert fallback["f_err"] == pytest.approx(compiled.f_err_, rel=1e-12)
    # the grid's kernels ran as numpy too, forced splits included
    assert fallback["forced_splits"] == compiled.n_forced_splits_ == reference.n_forced_splits_ > 0


@pytest.mark.parametrize("samples_of", ["even", "repeated x", "unordered", "one x"])
def test_cubic_distance_is_the_minimum_over_every_sample_to_the_bit(samples_of):
    rng = np.random.default_rng(21)
    x = {"even": np.linspace(-2.0, 3.0, 100), "repeated x": np.repeat(np.linspace(-2.0, 3.0, 25), 4),
         "unordered": rng.permutation(np.linspace(-2.0, 3.0, 100)), "one x": np.full(100, 0.5)}[samples_of]
    samples = np.c_[x, 0.2 * x ** 3 - x + rng.normal(0.0, 0.01, 100)]
    points = np.vstack([rng.uniform(-4.0, 5.0, (400, 2)), samples[::7], [[-1e3, 2.0], [1e3, -2.0]]])
    # the literal minimum: every squared distance, the least of them, its root
    d2 = (points[:, :1] - samples[None, :, 0]) ** 2 + (points[:, 1:] - samples[None, :, 1]) ** 2
    assert np.array_equal(cubic_kernels.cubic_distance(points, samples), np.sqrt(d2.min(axis=1)))


def _shapes(rng, n):
    """Point sets a primitive meets: a noisy wall, a noisy arc, a whole circle, duplicates, an integer grid."""
    t = rng.uniform(0.0, 5.0, n)
    angle = rng.uniform(0.0, 2.5, n)
    yield "wall", np.c_[t, 0.3 * t] + rng.normal(0.0, 1e-3, (n, 2))
    yield "arc", np.c_[4.0 * np.cos(angle), 4.0 * np.sin(angle)] + rng.normal(0.0, 1e-3, (n, 2))
    circle = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    yield "circle", 2.0 * np.c_[np.cos(circle), np.sin(circle)]
    yield "duplicates", np.repeat(rng.normal(size=(n // 3 + 1, 2)), 3, axis=0)[:n]
    yield "grid", rng.integers(0, 4, (n, 2)).astype(float)


@pytest.mark.parametrize("n", [3, 64, 65, 200, 900])
def test_farthest_pair_is_the_first_farthest_pair_over_all_points(rng, n):
    # the literal rule: every ordered pair in row-major order, the first of the largest squared distance
    for name, points in _shapes(rng, n):
        dx = points[:, None, 0] - points[None, :, 0]
        dy = points[:, None, 1] - points[None, :, 1]
        a, b = divmod(int(np.argmax(dx * dx + dy * dy)), n)
        assert kernels.farthest_pair(points) == (min(a, b), max(a, b)), name


@pytest.mark.parametrize("n", [1, 2, 7, 300])
def test_the_fits_one_pass_distances_are_the_distance_kernels(rng, n):
    # the per-point loops against the array expressions they replace, and each fit's residual against
    # the distance function of the primitive it returns, summed in order as the kernels sum
    def in_order(values):
        return np.cumsum(values)[-1]

    for name, points in _shapes(rng, n):
        directions = rng.normal(size=points.shape)
        start, end = points[0], points[-1] + 0.5
        rel, delta = points - start, end - start
        t = np.clip(np.sum(rel * delta, axis=1) / np.sum(delta * delta), 0.0, 1.0)
        literal = np.sqrt(np.sum((rel - t[:, None] * delta) ** 2, axis=1))
        assert np.array_equal(segment_distance(points, start, end), literal), name
        frame, _, residual = kernels.line_fit(points, directions)
        assert residual == in_order(segment_distance(points, frame[3], frame[4])), name
        center, radius, start_angle, sweep, _, straight, ends, _, residual = kernels.arc_fit(points, directions)
        assert residual == in_order(kernels.arc_distance(points, center, radius, start_angle, sweep, straight, ends))
        if not straight:
            rx, ry = points[:, 0] - center[0], points[:, 1] - center[1]
            within = np.mod(np.arctan2(ry, rx) - start_angle, 2.0 * np.pi) <= sweep
            to_ends = np.minimum(np.hypot(*(points - ends[0]).T), np.hypot(*(points - ends[1]).T))
            literal = np.where(within, np.abs(np.hypot(rx, ry) - radius), to_ends)
            # (numpy's arctan2 and hypot may differ from the compiled ones in the last bit)
            assert np.allclose(kernels.arc_distance(points, center, radius, start_angle, sweep, False, ends),
                               literal, rtol=1e-12, atol=1e-14), name
        cubic = cubic_kernels.cubic_fit(points)
        assert cubic[7] == in_order(cubic_kernels.cubic_distance(points, cubic[5])), name


@pytest.mark.parametrize("kind", ["line", "arc", "cubic"])
def test_split_order_cuts_at_the_farthest_point_of_the_central_half(rng, kind):
    from cmaplib.method.primitives import PRIMITIVE_TYPES

    for name, points in _shapes(rng, 120):
        directions = rng.normal(size=points.shape)
        order, cut = split_kernels.split_order(scoring.KIND_CODES[kind], points, directions)
        primitive = PRIMITIVE_TYPES[kind].from_points(points, directions)
        along = points[:, 0] if kind == "cubic" else primitive.parameter(points)
        assert np.array_equal(order, np.argsort(along, kind="stable")), name
        lo, hi = split_kernels.central_half(len(points))
        deviation = primitive.distance(points[order[lo:hi + 1]])
        assert cut == lo + int(np.argmax(deviation)), name


@pytest.mark.skipif(not kernels.COMPILED, reason="numba compiles nothing")
def test_warm_up_compiles_every_signature_the_runs_use():
    # a signature first met in a notebook's worker is compiled there, once per worker (30 s for an arc
    # fit on a primitive's read-only arrays): warm_up must have met them all
    from cmaplib.geometry import cells, hull, segments
    from cmaplib.method import grid_index, neighbours, refine
    from cmaplib.method.primitives import polygon_kernels
    from cmaplib.replication.experiment import RunSettings, run_identification
    from cmaplib.replication.warmup import warm_up
    from cmaplib.sim import car, space
    from cmaplib.sim.explore import grid_search, planning_grid, planning_map, traced

    def signatures():
        return {(module.__name__, name): set(function.signatures)
                for module in (segments, hull, cells, kernels, cubic_kernels, split_kernels, polygon_kernels, scoring,
                               refine, grid_index, neighbours, space, car, grid_search, planning_grid, planning_map,
                               traced)
                for name, function in vars(module).items()
                if hasattr(function, "signatures")}

    warm_up()
    before = signatures()
    for primitives in ("lines", "lines+arcs", "lines+arcs+cubics"):
        for contact_model in ("exact", "stepping"):
            run_identification(RunSettings("nmah", points=250, seed=1, primitives=primitives,
                                           contact_model=contact_model, checkpoints=(120,)))
    run_identification(RunSettings("aaai1994", points=150, seed=1, controller="explore", contact_model="exact"))
    run_identification(RunSettings("aaai1994", points=40, seed=1, controller="wall", contact_model="exact"))
    run_identification(RunSettings("nmah", points=300, seed=2, contact_model="exact", refine=100))
    for primitives in ("polygons", "bounded_polygons"):  # (the car: each kind, periodic and refined)
        for options in ({}, {"periodic": True}, {"refine": 30}):
            run_identification(RunSettings("room3dof", points=60, seed=1, dof=3, primitives=primitives,
                                           operations="table2", alpha=0.01, **options))
    new = {key: found - before.get(key, set()) for key, found in signatures().items()}
    assert not {key: found for key, found in new.items() if found}
