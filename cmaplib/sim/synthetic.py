"""Synthetic streams of constrained points on known curves, for tests and benchmarks.

The simulator (``cmaplib.sim``) produces the paper's streams; these are the
simplest streams with a known answer: points drawn uniformly along given
curves and moved off them by a seeded uniform offset.
"""

from __future__ import annotations

import numpy as np
import shapely

__all__ = ["points_on_curves"]


def points_on_curves(curves, n: int, noise: float = 0.0, seed: int = 0):
    """Draw ``n`` points uniformly by length along ``curves``.

    Parameters
    ----------
    curves : shapely geometry
        Lines or polygon boundaries the points lie on [m].
    n : int
        Number of points.
    noise : float
        Each point is moved by a uniform offset in [0, noise] along a random
        unit vector [m].
    seed : int
        Seed of the ``np.random.Generator``.

    Returns
    -------
    points : ndarray, shape (n, 2)
    paths : list of ndarray
        The straight path from each point's predecessor (a path of one vertex
        for the first point), as a robot moving between them would report.
    """
    rng = np.random.default_rng(seed)
    lines = shapely.get_parts(shapely.line_merge(shapely.boundary(curves)
                                                 if curves.geom_type.endswith("Polygon") else curves))
    lengths = shapely.length(lines)
    which = rng.choice(len(lines), size=n, p=lengths / lengths.sum())
    along = rng.uniform(0.0, 1.0, n) * lengths[which]
    points = shapely.get_coordinates(shapely.line_interpolate_point(lines[which], along))
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    points = points + rng.uniform(0.0, noise, n)[:, None] * np.c_[np.cos(angle), np.sin(angle)]
    paths = [points[:1]] + [points[i - 1: i + 1] for i in range(1, n)]
    return points, paths
