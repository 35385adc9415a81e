"""Segments onto a grid of cells: the one rasteriser (a map's map_server grid, the explorer's planning grid).

A segment is sampled at most half a cell apart, both ends included, and each
sample marks the cell that holds it; every cell the segment passes through
by more than a sliver is marked (a cell-walk's corners aside), as a grid a
planner reads must have it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["segment_samples", "polyline_samples"]


def segment_samples(a: np.ndarray, b: np.ndarray, cell: float) -> np.ndarray:
    """Points along each segment a_k-b_k (arrays (k, 2)), both ends included, at most ``cell / 2`` apart.

    Segment k gives ``c = max(1, ceil(2 |b - a| / cell)) + 1`` points at
    ``a + t (b - a)``, ``t = 0, 1 / (c - 1), ..., 1`` (the last exactly 1),
    in order, segment after segment: ``np.linspace(0, 1, c)`` for each, in one go.
    """
    length = np.hypot(*(b - a).T)
    counts = np.maximum(1, np.ceil(2.0 * length / cell).astype(int)) + 1
    which = np.repeat(np.arange(len(a)), counts)
    ends = np.cumsum(counts)
    t = (np.arange(ends[-1]) - np.repeat(ends - counts, counts)) * np.repeat(1.0 / (counts - 1), counts)
    t[ends - 1] = 1.0
    return a[which] + t[:, None] * (b - a)[which]


def polyline_samples(vertices: np.ndarray, cell: float) -> np.ndarray:
    """:func:`segment_samples` of a polyline's segments (a single vertex: itself)."""
    vertices = np.asarray(vertices, dtype=float).reshape(-1, 2)
    if len(vertices) < 2:
        return vertices
    return segment_samples(vertices[:-1], vertices[1:], cell)
