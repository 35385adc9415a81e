"""Split-and-merge lines and their pile (cmaplib.evaluation.line_extraction), on scans solved by hand."""

import itertools
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from cmaplib.evaluation.line_extraction import line_pile, split_and_merge
from cmaplib.formats.compact import compact_bytes
from cmaplib.formats.scans import Scan, read_scans
from cmaplib.method.primitives import LineSegment

LOGS = Path(__file__).resolve().parents[2] / "shared" / "logs"
EPS = 0.05


def _scan_of(points, pose=(0.0, 0.0, 0.0), max_range=10.0) -> Scan:
    """A scan whose returns are ``points`` (map frame [m]) in the order given."""
    x, y, theta = pose
    offset = np.asarray(points, dtype=float) - [x, y]
    return Scan(pose, np.arctan2(offset[:, 1], offset[:, 0]) - theta, np.hypot(*offset.T), max_range)


def _wall_y1(degrees) -> np.ndarray:
    """Where beams at ``degrees`` from the origin meet the wall y = 1 [m]."""
    a = np.radians(degrees)
    return np.column_stack([np.cos(a) / np.sin(a), np.ones_like(a)])


def _ends(segments):
    return [(p0, p1) for p0, p1, _ in segments]


def test_an_l_gives_its_two_walls_ending_at_the_corner_and_the_ends():
    # the laser at the origin, walls x = 2 and y = 2 meeting at (2, 2); beams at 0..90 degrees, 1 degree apart
    a = np.radians(np.arange(91.0))
    r = np.where(a <= np.pi / 4, 2 / np.cos(a), 2 / np.sin(np.maximum(a, 1e-3)))
    segments = split_and_merge(Scan((0.0, 0.0, 0.0), a, r, 10.0), eps=EPS)
    assert [n for _, _, n in segments] == [46, 46]  # beams 0..45 and 45..90: the corner's beam ends both
    (a0, a1), (b0, b1) = _ends(segments)
    for got, want in [(a0, (2, 0)), (a1, (2, 2)), (b0, (2, 2)), (b1, (0, 2))]:
        np.testing.assert_allclose(got, want, atol=1e-9)


def test_a_hole_wider_than_the_fixed_gap_splits_the_wall():
    # wall y = 1 seen at 60..120 degrees; beams 88..90 are no returns: the two returns beside the hole are
    # 4 degrees apart, 7 cm: one run by the adaptive rule (its limit there is 0.72 m), two with gap = 5 cm
    degrees = np.arange(60.0, 121.0)
    points = _wall_y1(degrees)
    ranges = np.hypot(*points.T)
    ranges[(degrees >= 88) & (degrees <= 90)] = 10.0
    scan = Scan((0.0, 0.0, 0.0), np.radians(degrees), ranges, 10.0)
    (whole0, whole1), = _ends(split_and_merge(scan, eps=EPS))
    np.testing.assert_allclose([whole0, whole1], [points[0], points[-1]], atol=1e-9)
    left, right = _ends(split_and_merge(scan, eps=EPS, gap=0.05))
    np.testing.assert_allclose([left[0], left[1], right[0], right[1]],
                               [points[0], points[27], points[31], points[-1]], atol=1e-9)


def test_a_hole_of_lambda_or_more_always_splits():
    degrees = np.concatenate([np.arange(60.0, 81.0), np.arange(100.0, 121.0)])  # 19 degrees between 80 and 100
    segments = split_and_merge(_scan_of(_wall_y1(degrees)), eps=EPS)
    assert [n for _, _, n in segments] == [21, 21]


def test_a_short_run_is_dropped():
    # 4 returns 20 degrees from the rest: a run of their own, under min_points = 5
    degrees = np.concatenate([np.arange(40.0, 44.0), np.arange(64.0, 117.0)])
    points = _wall_y1(degrees)
    assert [n for _, _, n in split_and_merge(_scan_of(points), eps=EPS)] == [53]
    assert [n for _, _, n in split_and_merge(_scan_of(points), eps=EPS, min_points=4)] == [4, 53]
    short = np.hypot(*(points[3] - points[0]))  # the short run's length, 0.10 m
    kept = split_and_merge(_scan_of(points), eps=EPS, min_points=4, min_length=short + 1e-6)
    assert [n for _, _, n in kept] == [53]


def test_collinear_halves_merge():
    # 21 returns on y = 1, x = 1 .. -1 every 0.1 m; the ends 3 cm high and the middle 3 cm low: the chord
    # (y = 1.03) is 6 cm > eps from the middle, so the end-point fit splits there; the union's fit is the
    # horizontal line y = 1 + 0.03/21 (the set is symmetric in x), 3.1 cm from the middle: merged
    x = np.round(np.linspace(1.0, -1.0, 21), 12)
    y = np.ones(21)
    y[[0, -1]] += 0.03
    y[10] -= 0.03
    scan = _scan_of(np.column_stack([x, y]))
    halves = split_and_merge(scan, eps=EPS, merge=False)
    assert [n for _, _, n in halves] == [11, 11]  # x = 1..0 and 0..-1: the middle return ends both
    (p0, p1, n), = split_and_merge(scan, eps=EPS)
    assert n == 21
    np.testing.assert_allclose([p0, p1], [(1.0, 1 + 0.03 / 21), (-1.0, 1 + 0.03 / 21)], atol=1e-9)


def test_the_pile_of_two_scans_of_one_wall_is_two_segments():
    wall = np.column_stack([np.linspace(-1.0, 1.0, 41), np.full(41, 2.0)])
    scans = [_scan_of(wall), _scan_of(wall[5:], pose=(0.5, 0.3, 0.4))]
    pile = line_pile(scans, eps=EPS)
    assert pile.m == 2 and all(isinstance(p, LineSegment) for p in pile.primitives)
    assert [p.n_points for p in pile.primitives] == [41, 36]
    ends = sorted(map(tuple, np.round([[p.start, p.end] for p in pile.primitives], 9).reshape(-1, 2).tolist()))
    assert ends == sorted([(-1.0, 2.0), (1.0, 2.0), (-0.75, 2.0), (1.0, 2.0)])
    for p in pile.primitives:  # the normal away from the laser: into the wall
        np.testing.assert_allclose(p.normal, (0.0, 1.0), atol=1e-9)


def test_eps_must_be_positive():
    with pytest.raises(ValueError, match="eps must be > 0"):
        split_and_merge(_scan_of(_wall_y1(np.arange(60.0, 70.0))), eps=0.0)


def test_the_same_scans_give_the_same_segments_and_bytes():
    rng = np.random.default_rng(7)
    degrees = np.arange(0.0, 180.0, 0.5)
    a = np.radians(degrees)
    ranges = np.where(degrees < 90, 3 / np.maximum(np.cos(a), 0.2), 2 / np.maximum(np.sin(a), 0.2))
    ranges = ranges + rng.normal(0.0, 0.01, len(a))
    scans = [Scan((0.1 * i, 0.0, 0.05 * i), a, ranges, 8.0) for i in range(3)]
    first, again = split_and_merge(scans[0], eps=EPS), split_and_merge(scans[0], eps=EPS)
    assert len(first) == len(again) > 1
    for (a0, a1, an), (b0, b1, bn) in zip(first, again):
        assert an == bn and np.array_equal(a0, b0) and np.array_equal(a1, b1)
    assert compact_bytes(line_pile(scans, eps=EPS), EPS) == compact_bytes(line_pile(scans, eps=EPS), EPS)


def test_a_shared_log_s_segments_lie_on_their_scans():
    log = LOGS / "orebro-corrected.log.gz"
    if not log.exists():
        pytest.skip(f"the shared logs are absent ({LOGS}): the real-log test needs orebro-corrected.log.gz")
    scans = list(itertools.islice(read_scans(log), 20))
    pile = line_pile(scans, eps=EPS)
    counts = [len(split_and_merge(scan, eps=EPS)) for scan in scans]
    assert pile.m == sum(counts) > 20
    primitives = iter(pile.primitives)
    for scan, count in zip(scans, counts):
        tree = cKDTree(scan.endpoints())
        for primitive in itertools.islice(primitives, count):
            gaps, _ = tree.query([primitive.start, primitive.end])
            assert gaps.max() <= 3 * EPS, f"a segment's end {gaps.max():.3f} m from its scan's returns"
            assert primitive.distance(primitive.points).max() <= EPS  # its returns within eps of it
