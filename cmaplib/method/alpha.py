"""Choosing alpha from the data (beyond the paper's Eq. 8).

Eq. (4) joins a point to a primitive when the error it adds is below alpha
(Section 3.3). That error is at least the point's distance to the fitted
primitive, so with alpha below the typical fit residual, even points on the
same wall are kept apart and the model fragments. The rule here measures the
residual the data actually has and sets alpha above it.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["local_residuals", "neighbour_spacing", "estimate_alpha"]


def local_residuals(points, neighbours: int = 6) -> np.ndarray:
    """Each point's distance to the total-least-squares line through it and its nearest neighbours [m]."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    k = min(neighbours + 1, len(points))
    if k < 3:
        return np.zeros(len(points))
    _, index = cKDTree(points).query(points, k=k)
    groups = points[index]  # (n, k, 2), the point itself first
    centred = groups - groups.mean(axis=1, keepdims=True)
    scatter = np.einsum("nki,nkj->nij", centred, centred)
    _, vectors = np.linalg.eigh(scatter)
    normal = vectors[:, :, 0]  # smallest eigenvalue: the line's normal
    return np.abs(np.einsum("ni,ni->n", centred[:, 0, :], normal))


def neighbour_spacing(points) -> np.ndarray:
    """Each point's distance to its nearest other point [m]."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points) < 2:
        return np.zeros(len(points))
    distance, _ = cKDTree(points).query(points, k=2)
    return distance[:, 1]


def estimate_alpha(points, eps: float, *, beta: float = 0.1, neighbours: int = 6, factor: float = 2.0) -> float:
    """alpha = clip(max(factor * median residual, beta * median spacing / 2), 0.1 eps, eps).

    Two costs of Eq. (3)-(4) that alpha must exceed for points on one
    constraint to end up in one primitive:

    - joining a point adds at least its distance to the primitive: the
      median local residual is what a typical join costs, and twice it lets
      a join win for most points (for residuals spread uniformly, as with the
      stepping contact model, twice the median is the 95th percentile);
    - two one-point primitives d apart cost 2 alpha, one line through them
      beta d / 2 + alpha, so they pair only if d < 2 alpha / beta: alpha must
      exceed beta times half the typical spacing of neighbouring points.

    The clip keeps alpha inside the paper's range 0.1 eps <= alpha <= eps
    (Eq. 8). Medians resist the large residuals at corners and on curves.
    """
    residual = float(np.median(local_residuals(points, neighbours)))
    spacing = float(np.median(neighbour_spacing(points)))
    return float(np.clip(max(factor * residual, beta * spacing / 2.0), 0.1 * eps, eps))
