"""The one rasteriser (formats.raster): samples half a cell apart, ends included, every marked cell on the segment."""

import numpy as np
import shapely

from cmaplib.formats.raster import polyline_samples, segment_samples


def test_segment_samples_are_half_a_cell_apart_with_both_ends_and_only_mark_cells_the_segment_meets():
    rng = np.random.default_rng(2)
    cell = 0.2
    a, b = rng.uniform(-3, 3, (40, 2)), rng.uniform(-3, 3, (40, 2))
    b[:3] = a[:3]  # (zero length: the point, twice)
    samples = segment_samples(a, b, cell)
    at = 0
    for k in range(len(a)):
        n = max(1, int(np.ceil(2.0 * np.hypot(*(b[k] - a[k])) / cell))) + 1
        part = samples[at:at + n]
        at += n
        assert np.array_equal(part[0], a[k]) and np.array_equal(part[-1], a[k] + 1.0 * (b[k] - a[k]))
        assert np.all(np.hypot(*np.diff(part, axis=0).T) <= cell / 2 + 1e-12)
        segment = shapely.LineString([a[k], b[k]]) if k >= 3 else shapely.Point(a[k])
        for i, j in {tuple(c) for c in np.floor(part / cell).astype(int)}:
            square = shapely.box(i * cell, j * cell, (i + 1) * cell, (j + 1) * cell)
            assert square.distance(segment) < 1e-9  # (shapely: the cell meets the segment)
    assert at == len(samples)


def test_a_polyline_is_sampled_segment_by_segment_and_a_single_vertex_is_itself():
    vertices = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.35]])
    samples = polyline_samples(vertices, 0.2)
    assert len(samples) == (10 + 1) + (4 + 1)  # ceil(2 x 1 / 0.2) + 1 and ceil(2 x 0.35 / 0.2) + 1
    assert np.array_equal(polyline_samples(vertices[:1], 0.2), vertices[:1])
