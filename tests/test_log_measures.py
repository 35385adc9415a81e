"""The measures of a map from a laser log that need no ground truth, by hand and against shapely."""

from __future__ import annotations

import io
import itertools
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image

from cmaplib.evaluation.log_measures import (
    false_walls_percent,
    grid_png_bytes,
    inliers_percent,
    log_measures,
    map_segments,
    occupancy_grid,
    support_percent,
)
from cmaplib.formats.map_server import FREE, OCCUPIED, UNKNOWN
from cmaplib.formats.scans import Scan
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import ArcSegment, LineSegment

LOGS = Path(__file__).resolve().parents[2] / "shared" / "logs"


def _wall(a, b, n=20):
    points = np.linspace(a, b, n)
    return LineSegment.from_points(points, np.tile((0.0, 1.0), (n, 1)))


def _model(*walls):
    return ConstraintModel(tuple(walls), 0.002, 0.1)


def _scan(angles, ranges, pose=(0.0, 0.0, 0.0), max_range=50.0):
    return Scan(pose, angles=angles, ranges=ranges, max_range=max_range)


def test_inliers_two_of_three_endpoints_within_eps_of_a_wall():
    model = _model(_wall((0.0, 0.0), (10.0, 0.0)))
    endpoints = [(2.0, 0.02), (5.0, -0.04), (8.0, 0.2)]  # (0.02 and 0.04 within 0.05; 0.2 not)
    assert inliers_percent(model, endpoints, 0.05) == pytest.approx(200.0 / 3.0)
    beyond_the_end = [(10.03, 0.0), (10.0, 0.06)]  # (past its end: 0.03 within, 0.06 not)
    assert inliers_percent(model, beyond_the_end, 0.05) == pytest.approx(50.0)


def test_a_primitive_of_one_point_is_a_part_of_the_map_for_the_inliers():
    dot = LineSegment.from_points([[3.0, 3.0]])
    model = _model(_wall((0.0, 0.0), (10.0, 0.0)), dot)
    endpoints = [(2.0, 0.02), (3.03, 3.03), (3.0, 3.06), (8.0, 0.2)]  # (0.042 from the dot: within; 0.06: not)
    assert inliers_percent(model, endpoints, 0.05) == pytest.approx(50.0)
    assert inliers_percent(_model(dot), [(3.03, 3.03), (3.0, 3.06)], 0.05) == pytest.approx(50.0)


def test_inliers_agree_with_shapely_on_an_arc_and_lines():
    rng = np.random.default_rng(1)
    angles = np.linspace(0.0, np.pi, 50)
    ring = np.c_[np.cos(angles), np.sin(angles)]
    model = _model(_wall((-2.0, -1.0), (2.0, -1.0)), _wall((2.0, -1.0), (2.0, 2.0)),
                   ArcSegment.from_points(ring, -ring))
    points = rng.uniform(-2.5, 2.5, (3000, 2))
    exact = np.min([p.distance(points) for p in model.primitives], axis=0)
    eps = 0.1
    sure = np.abs(exact - eps) > 1e-3  # (the arc's polyline is within 0.1 mm of it)
    assert inliers_percent(model, points[sure], eps) == pytest.approx(100.0 * np.mean(exact[sure] <= eps))
    union = shapely.union_all([p.geometry for p in model.primitives])
    oracle = shapely.distance(shapely.points(points[sure]), union) <= eps
    assert inliers_percent(model, points[sure], eps) == pytest.approx(100.0 * np.mean(oracle))


def test_map_segments_are_short_and_cover_the_map():
    model = _model(_wall((0.0, 0.0), (1.0, 0.0)), _wall((0.0, 0.0), (0.0, 0.3)))
    segments = map_segments(model, 0.25)
    lengths = np.hypot(segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1])
    assert len(segments) == 4 + 2 and np.all(lengths <= 0.25 + 1e-12)
    assert lengths.sum() == pytest.approx(1.3)


def test_support_of_a_wall_half_covered_by_endpoints_is_half():
    model = _model(_wall((0.0, 0.0), (10.0, 0.0)))
    eps = 0.1  # samples every 0.05 at 0.025, 0.075, ...: those up to 4.975 within 0.1 of an endpoint at x <= 4.9
    endpoints = np.c_[np.linspace(0.0, 4.9, 491), np.zeros(491)]
    assert support_percent(model, endpoints, eps) == pytest.approx(50.0)
    assert support_percent(model, np.empty((0, 2)), eps) == 0.0
    two = _model(_wall((0.0, 0.0), (10.0, 0.0)), _wall((0.0, 5.0), (30.0, 5.0)))  # (weighted by length)
    assert support_percent(two, endpoints, eps) == pytest.approx(100.0 * 5.0 / 40.0)


def test_a_beam_crossing_a_wall_squarely_is_a_false_wall_and_one_ending_on_it_is_not():
    model = _model(_wall((1.0, -1.0), (1.0, 1.0)))
    eps = 0.05
    through = _scan([0.0], [3.0])  # (crosses x = 1 at 90 degrees, 1.9 m before its return)
    on_it = _scan([0.3], [1.0 / math.cos(0.3)])  # (its return on the wall)
    assert false_walls_percent(model, [through], eps) == 100.0
    assert false_walls_percent(model, [on_it], eps) == 0.0
    assert false_walls_percent(model, [through, on_it], eps) == 50.0
    no_return = _scan([0.0, 0.3], [50.0, 1.0 / math.cos(0.3)])  # (a beam at the maximum is not sampled)
    assert false_walls_percent(model, [no_return], eps) == 0.0


def test_a_beam_glancing_along_a_wall_is_not_a_false_wall():
    eps = 0.05
    tilt = math.radians(5.0)
    u = np.array([math.cos(tilt), math.sin(tilt)])
    model = _model(_wall((1.0, 0.0) - u, (1.0, 0.0) + u))  # (a wall through (1, 0) at 5 degrees to the beam)
    beam = _scan([0.0], [3.0])
    assert false_walls_percent(model, [beam], eps) == 0.0
    assert false_walls_percent(model, [beam], eps, min_angle_deg=4.0) == 100.0


def test_the_sample_of_beams_is_deterministic():
    rng = np.random.default_rng(3)
    model = _model(_wall((1.0, -5.0), (1.0, 5.0)))
    scans = [_scan(np.linspace(-1.2, 1.2, 50), rng.uniform(0.5, 3.0, 50)) for _ in range(10)]
    first = false_walls_percent(model, scans, 0.05, sample=100, seed=7)
    assert false_walls_percent(model, scans, 0.05, sample=100, seed=7) == first
    assert 0.0 < first < 100.0
    everything = false_walls_percent(model, scans, 0.05, sample=10_000)  # (all 500 beams, by hand below)
    ends = [np.cos(np.linspace(-1.2, 1.2, 50)) * (s.ranges - 0.1) for s in scans]
    assert everything == pytest.approx(100.0 * np.mean(np.concatenate(ends) > 1.0))


def test_the_grid_of_a_tiny_scan_by_hand():
    # the laser at the centre of cell (0, 0); beams along +x to cell (4, 0) and along +y to cell (0, 2)
    scan = _scan([0.0, math.pi / 2], [0.2, 0.1], pose=(0.025, 0.025, 0.0))
    image, origin = occupancy_grid([scan], 0.05)
    assert origin == (0.0, 0.0)
    # one pass: a miss gives 0.4 (not below 0.196: unknown), a return 0.7 (above 0.65: occupied)
    U, F, O = UNKNOWN, FREE, OCCUPIED
    assert image.tolist() == [[O, U, U, U, U],
                              [U, U, U, U, U],
                              [U, U, U, U, O]]
    # four passes: the cells passed reach logit 4 * log(0.4 / 0.6), p = 0.165 < 0.196 (free)
    image, _ = occupancy_grid([scan] * 4, 0.05)
    assert image.tolist() == [[O, U, U, U, U],
                              [F, U, U, U, U],
                              [F, F, F, F, O]]
    png = io.BytesIO()
    Image.fromarray(image, mode="L").save(png, format="PNG", optimize=True)
    assert grid_png_bytes([scan] * 4, 0.05) == len(png.getvalue())


def test_a_diagonal_beam_walks_bresenham_cells():
    scan = _scan([math.atan2(1.0, 3.0)], [math.hypot(0.15, 0.05)], pose=(0.025, 0.025, 0.0))
    image, _ = occupancy_grid([scan] * 4, 0.05)  # (from cell (0, 0) to (3, 1))
    assert image[::-1].tolist() == [[FREE, FREE, UNKNOWN, UNKNOWN], [UNKNOWN, UNKNOWN, FREE, OCCUPIED]]


@pytest.mark.skipif(not (LOGS / "orebro-corrected.log.gz").exists(), reason=f"the shared logs are absent ({LOGS})")
def test_the_measures_of_a_shared_log_are_percentages():
    from cmaplib.formats.range_streams import scan_stream
    from cmaplib.formats.scans import read_scans
    from cmaplib.method.identify import ConstraintIdentifier

    scans = list(itertools.islice(read_scans(LOGS / "orebro-corrected.log.gz"), 30))
    stream = scan_stream(scans, eps=0.05)
    identifier = ConstraintIdentifier(alpha=0.05, eps=0.05)
    identifier.fit(stream.points, stream.directions, stream.paths)
    measures = log_measures(identifier.model_, scans, 0.05)
    for key in ("inliers_percent", "support_percent", "false_walls_percent"):
        assert 0.0 <= measures[key] <= 100.0, key
    assert measures["inliers_percent"] > 50.0 and measures["grid_png_bytes"] > 100
    assert log_measures(identifier.model_, scans, 0.05) == measures
