"""The compiled kernels used once before a run, so that no worker compiles them again (numba's cache).

After an install numba compiles each kernel on its first call and caches it on
disk (:mod:`cmaplib.compiled`); :func:`warm_up` makes those first calls, on
two processes where the cache is empty, for every signature the runs use
(``tests/test_kernels.py`` checks that none is left to compile).
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import time
import warnings

import numpy as np
import shapely

from ..compiled import cached_on_disk
from ..method import refine, scoring
from ..method.grid_index import GridIndex
from ..method.identify import ConstraintIdentifier
from ..method.primitives import PRIMITIVE_TYPES, cubic_kernels, kernels, split_kernels
from ..sim.car import THETA_PERIOD
from ..sim.explore import grid_path, least_segment_distance
from ..sim.explore.traced import TracedConstraints
from ..sim.synthetic import points_on_curves
from .experiment import RunSettings, simulate

__all__ = ["warm_up"]


def _compile_shared(stage=lambda name: None) -> None:
    """Compile, in this process, what the identifier's scoring calls and the fits do not.

    Run by :func:`warm_up`'s second process while the first compiles the
    line's and the arc's fits: the farthest pair (under the arc's and the
    cubic's fits), the cubic's fit, the scoring's gathering of points and
    its lower bound, then the simulators' and the explorer's kernels, the
    car and the polygon, and the refinement's scoring. ``stage(name)`` is told when each of the first
    three is on disk, so that the first process loads them rather than
    compiling them again.
    """
    points = np.random.default_rng(0).normal(size=(80, 2))
    kernels.farthest_pair(points)
    stage("farthest_pair")
    cubic_kernels.cubic_fit(points)
    stage("cubic_fit")
    ranks = np.array([0, -1])
    scoring.gather_points(points, np.array([0, 40, 80]), ranks[ranks >= 0], points[0])
    scoring.error_lower_bound(kernels.CUBIC, points, 0.1)
    stage("gathered")
    _compile_simulation(seed=0)
    _compile_refinement(points)


def _compile_refinement(points) -> None:
    """Compile the refinement's scoring of one primitive's moves (:func:`cmaplib.method.refine.move_gains`)."""
    kinds = np.array([kernels.LINE, kernels.ARC, kernels.CUBIC])
    mover = refine.Mover(kernels.LINE, points[:9], points[:9], 0.0, np.array([0, 8]), np.arange(9), 4)
    near = refine.Neighbourhood(points[9:30], points[9:30], np.array([0, 10, 21]), kinds[:2], np.zeros(2))
    refine.move_gains(mover, near, refine.MoveTerms(kinds, 4, 0.002, 0.1, 1e-12))


def _compile_simulation(seed: int, points: int = 100):
    """Simulate with each controller and the car, and use the explorer's kernels; return a random stream."""
    space = RunSettings("aaai1994").space()
    stream = simulate(RunSettings("aaai1994", points=points, seed=seed), space)
    simulate(RunSettings("aaai1994", points=3, seed=seed, controller="wall"), space)  # (its nearest constraint point)
    grid_path(np.ones((2, 3), dtype=bool), np.ones((2, 3)), (0, 0), (1, 2))  # (the exploring controller's planner)
    least_segment_distance(0.0, 0.0, np.zeros((1, 2)), np.ones((1, 2)))  # (and its test of the traced segments)
    traced = TracedConstraints()  # (and its closing test, on the arrays a trace builds)
    traced.add(np.zeros(2), np.ones(2), 0.0)
    traced.end([np.zeros(2)])
    traced.closing(np.array([0.5, 0.5]), np.array([1.0, 1.0]), 10.0)
    car = simulate(RunSettings("room3dof", points=5, seed=seed, dof=3, primitives="polygons"))
    PRIMITIVE_TYPES["polygon"].from_points(car.points, car.directions).split_order()
    return stream


def _compile_grid() -> None:
    """Compile the neighbour grid's kernels and the line's fit, which the curves' compile does not touch."""
    index = GridIndex()
    index.insert(0, (0.0, 0.0, 1.0, 1.0))
    index.insert(1, (0.0, 0.0, 1.0, 0.0), segment=(0.0, 0.0, 1.0, 0.0))
    index.closest(np.array([0.5, 0.2]), 2, lambda key: 0.0)
    path = np.array([[0.5, -1.0], [0.5, 2.0]])
    index.crossings(path, 0.01)
    index.along(path)
    index.remove(0)
    points = np.random.default_rng(0).normal(size=(80, 2))
    kernels.line_fit(points, np.ones_like(points))


class _Helper:
    """:func:`warm_up`'s second process (:func:`_compile_shared`), which says each stage it has finished."""

    def __init__(self):
        # a fresh interpreter, not a fork or a spawn of this one (which would rerun a caller's script)
        self.process = subprocess.Popen(
            [sys.executable, "-c", "from cmaplib.replication.warmup import _compile_shared; "
             "_compile_shared(lambda name: print(name, flush=True))"], stdout=subprocess.PIPE, text=True)
        self.done = set()

    def reached(self, stage: str) -> None:
        """Wait until the helper has finished ``stage`` (or has ended: then this process compiles it)."""
        while stage not in self.done:
            line = self.process.stdout.readline()
            if not line:
                return
            self.done.add(line.strip())

    def wait(self) -> None:
        """Wait for the helper to end; warn when it failed (this process has compiled what it had not)."""
        self.process.stdout.read()
        if self.process.wait() != 0:
            warnings.warn("warm_up: compiling kernels in a second process failed", stacklevel=3)


def warm_up(points: int = 100, seed: int = 99, processes: int = 2) -> float:
    """Use the compiled kernels once in this process; return the seconds it took.

    Identifies ``points`` points along a square and a circle, simulates
    ``points`` random points of aaai1994 (and a few of the wall follower and
    the car) and identifies them, greedy and refined (the car's with each
    polygon kind, periodic too), and puts each primitive class through its
    fit and queries. After an install numba
    compiles the kernels here and caches them on disk; later processes load
    the cache (:mod:`cmaplib.compiled`). With ``processes`` > 1 and the
    scoring not yet on disk, a second process (:func:`_compile_shared`)
    compiles the cubic's fit, the scoring's helpers and the simulators while
    this one compiles the line's and the arc's fits, the split and the
    scoring, each loading from disk what the other finished (two cores for
    the first compile, about half its time). Run it before starting parallel
    workers, which would otherwise each compile the same kernels.
    """
    started = time.perf_counter()
    helper = _Helper() if processes > 1 and kernels.COMPILED and not cached_on_disk(scoring.candidate_scores) else None
    reached = helper.reached if helper is not None else (lambda stage: None)
    _compile_grid()
    curve = np.random.default_rng(0).normal(size=(80, 2))
    reached("farthest_pair")
    kernels.arc_fit(curve, np.ones_like(curve))
    reached("cubic_fit")
    for kind in (kernels.LINE, kernels.ARC, kernels.CUBIC):
        split_kernels.split_order(kind, curve, np.ones_like(curve))
    reached("gathered")
    # the scoring, on points along a square and a circle, while the helper compiles the simulators
    square_and_circle = shapely.box(0.0, 0.0, 4.0, 4.0).union(shapely.Point(6.0, 2.0).buffer(1.5))
    synthetic, paths = points_on_curves(square_and_circle, points, noise=0.005, seed=seed)
    ConstraintIdentifier().fit(synthetic, np.ones_like(synthetic), paths)
    if helper is not None:
        helper.wait()
    stream = _compile_simulation(seed, points)
    ConstraintIdentifier().fit(stream.points, stream.directions, stream.paths)
    ConstraintIdentifier(refine=len(stream) // 2).fit(stream.points, stream.directions, stream.paths)  # (its fits)
    car = _compile_car(seed)
    # each primitive through its class, whose arrays are read-only (another signature for numba than the
    # scoring's), queried with read-only and writable points: whatever a short stream chose
    for recorded in (stream, car):
        writable = np.array(recorded.points[:12])
        readonly = writable.copy()
        readonly.setflags(write=False)
        for kind in (k for k, cls in PRIMITIVE_TYPES.items() if cls.dimension == writable.shape[1]):
            primitive = PRIMITIVE_TYPES[kind].from_points(writable, recorded.directions[:12])
            for query in (writable, readonly):
                primitive.distance(query)
                primitive.parameter(query)
            primitive.split_order()  # (the built join and split's, from Python)
    return time.perf_counter() - started


def _compile_car(seed: int, points: int = 60):
    """Identify a short stream of the car with each polygon kind, greedy, periodic and refined; return it."""
    settings = RunSettings("room3dof", points=points, seed=seed, dof=3, primitives="polygons", operations="table2")
    space = settings.space()
    car = simulate(settings, space)
    identified = space.to_identification(car.points)
    for primitives in ("polygons", "bounded_polygons"):
        for options in ({}, {"period": THETA_PERIOD}, {"refine": points // 2}):
            ConstraintIdentifier(alpha=0.01, primitives=primitives, operations="table2", **options).fit(
                identified, car.directions)
    return dataclasses.replace(car, points=identified)
