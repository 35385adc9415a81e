"""The compiled arithmetic: hulls against shapely, scoring against the built candidates, the numpy fallback."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely

from cmaplib import ConstraintIdentifier, ReferenceIdentifier
from cmaplib.primitives import kernels

ROOT = Path(__file__).resolve().parents[1]


class ProposingIdentifier(ConstraintIdentifier):
    """The fast identifier scoring every candidate by building it (``propose``), not by the kernel."""

    _compiled_scoring = False


def _shapely_hull(points):
    hull = shapely.convex_hull(shapely.multipoints(points))
    corners = np.asarray(hull.exterior.coords)[:-1] if hull.geom_type == "Polygon" else np.asarray(hull.coords)
    first = np.all(points[None, :, :] == corners[:, None, :], axis=-1).argmax(axis=1)
    return np.unique(first)


@pytest.mark.parametrize("case", ["normal", "grid", "duplicates", "collinear", "two"])
def test_hull_vertices_are_shapelys_corners_first_of_coincident_points(rng, case):
    points = {
        "normal": rng.normal(size=(200, 2)),
        "grid": np.array(np.meshgrid(np.arange(9.0), np.arange(7.0))).reshape(2, -1).T,  # collinear edges
        "duplicates": np.repeat(rng.normal(size=(40, 2)), 3, axis=0)[rng.permutation(120)],
        "collinear": np.c_[np.linspace(0, 1, 50), 2 * np.linspace(0, 1, 50)][rng.permutation(50)],
        "two": np.array([[1.0, 2.0], [1.0, 2.0], [3.0, -1.0]]),
    }[case]
    np.testing.assert_array_equal(kernels.hull_vertices(points), _shapely_hull(points))


def test_compiled_scores_equal_the_built_candidates_bit_for_bit(pillar_stream):
    points, paths = pillar_stream
    for primitives in ("lines", "lines+arcs+cubics"):
        kwargs = dict(primitives=primitives, operations="E", record="candidates")
        compiled = ConstraintIdentifier(**kwargs).fit(points[:300], paths=paths[:300])
        proposed = ProposingIdentifier(**kwargs).fit(points[:300], paths=paths[:300])
        assert compiled._compiled and not proposed._compiled
        assert [s.candidates for s in compiled.history_] == [s.candidates for s in proposed.history_]
        assert compiled.f_err_ == proposed.f_err_
        # the kernel scored joins, merges and splits, not only adds
        assert len(compiled.history_[-1].candidates) == (7 if primitives == "lines" else 15)


def test_pruned_scoring_makes_the_same_choices(pillar_stream):
    points, paths = pillar_stream
    pruned = ConstraintIdentifier(record=True).fit(points[:400], paths=paths[:400])
    proposed = ProposingIdentifier(record=True).fit(points[:400], paths=paths[:400])
    assert [s.operation for s in pruned.history_] == [s.operation for s in proposed.history_]
    assert pruned.f_err_ == proposed.f_err_


def test_error_lower_bound_is_below_every_fit(rng):
    for n in (1, 2, 3, 5, 12, 70):
        for scale in (0.01, 1.0, 30.0):
            for _ in range(20):
                points = rng.normal(size=(n, 2)) * scale * rng.uniform(0.1, 1.0, 2)
                directions = rng.normal(size=(n, 2))
                for code in kernels.KIND_CODES.values():
                    bound = kernels.error_lower_bound(code, points, 0.1)
                    assert bound <= kernels.fit_error(code, points, directions, 0.1)
    # and it is not trivial: two points 1 m apart cost at least beta / 2 * 1 m
    assert kernels.error_lower_bound(0, np.array([[0.0, 0.0], [1.0, 0.0]]), 0.1) == pytest.approx(0.05)


def test_fit_error_is_the_primitives_eq3(rng):
    from cmaplib.primitives import PRIMITIVE_TYPES

    for n in (1, 2, 3, 7, 80):
        points, directions = rng.normal(size=(n, 2)), rng.normal(size=(n, 2))
        for kind, code in kernels.KIND_CODES.items():
            primitive = PRIMITIVE_TYPES[kind].from_points(points, directions)
            assert kernels.fit_error(code, points, directions, 0.1) == primitive.error(0.1)


_FALLBACK = """
import json, sys
import numpy as np
from cmaplib import ConstraintIdentifier
from cmaplib.primitives import kernels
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
    reference = ReferenceIdentifier(record=True).fit(points[:150], paths=list(paths))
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
    assert np.array_equal(kernels.cubic_distance(points, samples), np.sqrt(d2.min(axis=1)))
