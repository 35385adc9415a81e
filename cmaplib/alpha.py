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

__all__ = ["local_residuals", "estimate_alpha"]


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


def estimate_alpha(points, eps: float, neighbours: int = 6, factor: float = 2.0) -> float:
    """alpha = clip(factor * median local residual, 0.1 eps, eps).

    The median residual is what a typical join costs in Eq. (3); twice it
    lets a join win for most points on a constraint (for residuals spread
    uniformly, as with the stepping contact model, twice the median is the
    95th percentile), while the clip keeps alpha inside the paper's range
    0.1 eps <= alpha <= eps (Eq. 8). The median resists the large residuals
    at corners and on curved constraints.
    """
    residual = float(np.median(local_residuals(points, neighbours)))
    return float(np.clip(factor * residual, 0.1 * eps, eps))
