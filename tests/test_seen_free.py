"""The log's seen-free cells (formats/occupancy.py) and the identifier's refusals beyond the paper (seen_free, max_gap).

Oracles: hand-made log-odds grids and scans, whose free and occupied cells are counted by hand; the literal
reference identifier (Eq. 4 from scratch for every candidate) under the same refusals; and the geometry of two
walls in line with a doorway between them, where a bridging primitive is seen by its extent.
"""

from __future__ import annotations

import numpy as np
import pytest

from cmaplib import ConstraintIdentifier, reference_identifier
from cmaplib.errors import InputError
from cmaplib.formats.occupancy import FREE_THRESH, OCCUPIED_THRESH, SeenFree, logit, occupancy_logodds
from cmaplib.formats.range_streams import scan_stream
from cmaplib.formats.scans import Scan

FREE_LOGODDS, OCCUPIED_LOGODDS = logit(FREE_THRESH) - 0.5, logit(OCCUPIED_THRESH) + 0.5


def test_a_free_cell_beside_an_occupied_one_is_no_evidence():
    logodds = np.full((5, 5), FREE_LOGODDS)
    logodds[2, 2] = OCCUPIED_LOGODDS
    logodds[0, 4] = 0.0  # (unknown)
    seen = SeenFree.from_logodds(logodds, (0.0, 0.0), 1.0)
    expected = np.ones((5, 5), dtype=bool)
    expected[1:4, 1:4] = False  # (the occupied cell and its eight neighbours)
    expected[0, 4] = False
    assert seen.free.tolist() == expected.tolist()
    assert seen.free.sum() == 25 - 9 - 1


def test_holds_reads_cells_with_row_zero_at_the_least_y():
    free = np.zeros((3, 4), dtype=bool)
    free[2, 0] = True  # (x in [10, 10.5), y in [21, 21.5): the top row of the grid, its first column)
    seen = SeenFree(free, (10.0, 20.0), 0.5)
    assert seen.holds([[10.2, 21.2], [10.2, 20.2], [11.9, 21.4], [9.9, 21.2], [10.2, 21.6]]).tolist() == \
        [True, False, False, False, False]


def _doorway_stream():
    """Returns along y = 0: x in [0, 2] and [3, 5] every 5 cm, the two walls alternately (the laser's order
    is not the wall's), each with its beam from (x, -2)."""
    left, right = np.arange(0.0, 2.0001, 0.05), np.arange(3.0, 5.0001, 0.05)
    order = [p for pair in zip(left, right) for p in pair]
    points = np.column_stack([order, np.zeros(len(order))])
    directions = np.tile([0.0, 1.0], (len(points), 1))
    return points, directions


def _spans_doorway(model) -> bool:
    return any(p.n_points >= 2 and p.points[:, 0].min() < 2.5 < p.points[:, 0].max() for p in model.primitives)


def test_without_refusals_the_paper_bridges_the_doorway_and_max_gap_does_not():
    points, directions = _doorway_stream()
    paper = ConstraintIdentifier(alpha=0.05, beta=0.1, eps=0.05, primitives="lines").fit(points, directions)
    assert _spans_doorway(paper.model_)  # (beta length / n_j: 1 m more of line costs 0.1 / 82)
    refusing = ConstraintIdentifier(alpha=0.05, beta=0.1, eps=0.05, primitives="lines", max_gap=0.2)
    refusing.fit(points, directions)
    assert not _spans_doorway(refusing.model_)
    assert len(refusing.primitives_) == 2  # (each wall one line)
    assert sorted(p.n_points for p in refusing.primitives_) == [41, 41]


def _doorway_seen_free():
    free = np.zeros((10, 120), dtype=bool)  # (cells of 5 cm from (-0.5, -0.25))
    free[:, 60:66] = True  # (x in [2.5, 2.8): cells the laser saw through)
    return SeenFree(free, (-0.5, -0.25), 0.05)


def test_seen_free_refuses_a_line_through_the_doorway():
    points, directions = _doorway_stream()
    identifier = ConstraintIdentifier(alpha=0.05, beta=0.1, eps=0.05, primitives="lines",
                                      seen_free=_doorway_seen_free()).fit(points, directions)
    assert not _spans_doorway(identifier.model_)
    assert len(identifier.primitives_) == 2


@pytest.mark.parametrize("options", [{"max_gap": 0.2}, {"seen_free": "doorway"},
                                     {"max_gap": 0.12, "seen_free": "doorway"}])
def test_the_fast_path_refuses_as_the_literal_reference_does(options):
    options = {k: (_doorway_seen_free() if v == "doorway" else v) for k, v in options.items()}
    points, directions = _doorway_stream()
    rng = np.random.default_rng(4)
    points = points + rng.normal(0.0, 0.01, points.shape)  # (noise: merges and splits compete with joins)
    kwargs = dict(alpha=0.05, beta=0.1, eps=0.05, primitives="lines+arcs", record=True, **options)
    fast = ConstraintIdentifier(**kwargs).fit(points, directions)
    reference = reference_identifier(**kwargs).fit(points, directions)
    assert [s.operation for s in fast.history_] == [s.operation for s in reference.history_]
    np.testing.assert_allclose([s.f_err for s in fast.history_], [s.f_err for s in reference.history_],
                               rtol=1e-12)
    assert not _spans_doorway(fast.model_)
    paper = ConstraintIdentifier(**{k: v for k, v in kwargs.items() if k not in options}).fit(points, directions)
    assert [s.operation for s in paper.history_] != [s.operation for s in fast.history_]  # (a refusal changed one)


def test_bad_refusal_options_are_named():
    with pytest.raises(InputError, match="max_gap"):
        ConstraintIdentifier(max_gap=-1.0).fit([[0.0, 0.0]])
    with pytest.raises(InputError, match="seen_free"):
        ConstraintIdentifier(seen_free="cells").fit([[0.0, 0.0]])
    with pytest.raises(InputError, match="refine"):
        ConstraintIdentifier(max_gap=0.2, refine="end").fit([[0.0, 0.0]])
    with pytest.raises(InputError, match="seen_free"):
        scan_stream([], seen_free=True)


def _scan(x, y, theta, bearings_deg, ranges):
    return Scan((x, y, theta), angles=np.radians(bearings_deg), ranges=np.asarray(ranges, dtype=float),
                max_range=20.0)


def test_returns_a_later_beam_passed_through_are_carved_and_the_decimation_keeps_one_a_cell():
    # scan 1 sees someone 1 m ahead (three beams) and a wall 3 m ahead; scan 2, later, sees the wall through them
    bearings = np.arange(-10.0, 10.01, 1.0)
    first = np.where(np.abs(bearings) <= 1.0, 1.0, 3.0) / np.cos(np.radians(bearings))
    second = 3.0 / np.cos(np.radians(bearings))
    scans = [_scan(0.0, 0.0, np.pi / 2, bearings, first)] + [_scan(0.0, 0.0, np.pi / 2, bearings, second)] * 5
    seen = SeenFree.from_logodds(*occupancy_logodds(scans, 0.05), 0.05)
    carved = scan_stream(scans, eps=0.05, seen_free=seen)
    assert carved.info["carved"] == 3
    assert np.all(carved.points[:, 1] > 2.9)  # (only the wall is left)
    kept = scan_stream(scans, eps=0.05)
    assert kept.info["carved"] == 0 and len(kept) == len(carved) + 3
    # one point per 5 cm cell of what is left (a cell is carved whole: the order of the two does not matter)
    decimated = scan_stream(scans, eps=0.05, decimation="cell", seen_free=seen)
    assert len(decimated) == len({tuple(c) for c in np.floor(carved.points / 0.05).astype(int).tolist()})


def test_a_line_is_refused_exactly_when_it_passes_a_free_cell_as_shapely_says():
    import shapely

    from cmaplib.method.primitives import LineSegment

    rng = np.random.default_rng(7)
    free = rng.random((12, 15)) < 0.08
    seen = SeenFree(free, (-1.0, 2.0), 0.25)
    rows, cols = np.nonzero(free)
    boxes = [shapely.box(-1.0 + c * 0.25, 2.0 + r * 0.25, -1.0 + (c + 1) * 0.25, 2.0 + (r + 1) * 0.25)
             for r, c in zip(rows, cols)]
    inner, outer = shapely.union_all(boxes).buffer(-1e-7), shapely.union_all(boxes).buffer(1e-7)
    decided = 0
    for _ in range(3000):
        a, b = rng.uniform([-1.5, 1.5], [3.0, 5.5], (2, 2))
        segment = shapely.LineString([a, b])
        if segment.intersects(inner):
            assert seen.contradicts(LineSegment.from_points([a, b])), (a, b)
            decided += 1
        elif not segment.intersects(outer):
            assert not seen.contradicts(LineSegment.from_points([a, b])), (a, b)
            decided += 1
    assert decided > 2900  # (the rest only touch a free cell's edge, to 1e-7)


def test_a_refusal_is_recorded_and_needs_an_add():
    points, directions = _doorway_stream()
    identifier = ConstraintIdentifier(alpha=0.05, beta=0.1, eps=0.05, primitives="lines", max_gap=0.2,
                                      record=True).fit(points, directions)
    refused = [s for s in identifier.history_ if s.refused]
    assert refused and all(s.operation not in s.refused for s in refused)
    # what is refused is the merge of the two walls across the doorway, the join of each wall taken instead
    assert {name for s in refused for name in s.refused} == {"merge_closest_two:line"}
    assert {s.operation for s in refused} == {"join_closest"}
    with pytest.raises(InputError, match="needs an add"):
        ConstraintIdentifier(max_gap=0.2, operations=["join_closest"]).fit([[0.0, 0.0]])
    with pytest.raises(InputError, match="without a periodic axis"):
        ConstraintIdentifier(max_gap=0.2, primitives="polygons", operations="table2").fit([[0.0, 0.0, 0.0]])
