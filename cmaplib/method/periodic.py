"""Periodic axes: the theta seam of Section 5.3 (Fig. 12), an option beyond the paper.

The paper restricts theta to [0, 2 pi) and notes that a primitive lying across
theta = 0 is then split in two (Fig. 12). With a period, the identifier works
on the cylinder instead: a point is compared with each primitive through its
nearest image (the point shifted by a whole number of periods), the points
of merged primitives are brought next to each other first, and every fitted
primitive is moved by whole periods so that the mean of its points lies in
[0, period). A primitive may then extend past the seam on either side.

A period is an array with one entry per coordinate: 0 for an ordinary axis,
the period for a periodic one (pi for theta / 2).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError

__all__ = ["as_period", "image_offsets", "image_distance", "nearest_image", "align_shift", "align", "canonical"]


def as_period(period, dimension: int) -> np.ndarray | None:
    """Check a period vector; None (or all zeros) means no periodic axis.

    Raises
    ------
    InputError
        If it has the wrong length or a negative or non-finite entry.
    """
    if period is None:
        return None
    array = np.asarray(period, dtype=float).reshape(-1)
    if array.shape != (dimension,) or not np.all(np.isfinite(array)) or np.any(array < 0):
        raise InputError("parameters", "period", np.asarray(period).tolist(),
                         f"need {dimension} finite entries >= 0 (0 for an axis that is not periodic)")
    return array if np.any(array > 0) else None


def image_offsets(period: np.ndarray) -> np.ndarray:
    """The shifts 0, -period, +period (in that order, so ties keep the point itself), shape (3, d)."""
    return np.array([0.0, -1.0, 1.0])[:, None] * period[None, :]


def image_distance(distance, points, period) -> np.ndarray:
    """``distance(points)`` through each point's nearest image (plain ``distance`` without a period).

    ``distance`` is a distance function of a primitive, e.g. ``primitive.distance``.
    """
    if period is None:
        return distance(points)
    d = period.shape[0]
    points = np.reshape(points, (-1, d))
    images = (image_offsets(period)[:, None, :] + points[None, :, :]).reshape(-1, d)
    return distance(images).reshape(3, -1).min(axis=0)


def nearest_image(primitive, point, period) -> np.ndarray:
    """The image of one point nearest to ``primitive`` (the first of 0, -1, +1 periods on ties)."""
    if period is None:
        return point
    images = point[None, :] + image_offsets(period)
    return images[int(np.argmin(primitive.distance(images)))]


def _whole_periods(value: np.ndarray, period: np.ndarray) -> np.ndarray:
    safe = np.where(period > 0, period, 1.0)
    return np.where(period > 0, value / safe, 0.0)


def align_shift(mean: np.ndarray, reference_mean: np.ndarray, period: np.ndarray) -> np.ndarray:
    """The whole periods (one per axis) :func:`align` moves points of mean ``mean`` by (the means as numpy's)."""
    return np.round(_whole_periods(reference_mean - mean, period))


def align(points: np.ndarray, reference: np.ndarray, period) -> np.ndarray:
    """``points`` moved by whole periods so that their mean is nearest the mean of ``reference``."""
    if period is None:
        return points
    k = align_shift(points.mean(axis=0), reference.mean(axis=0), period)
    return points + k * period if np.any(k) else points


def canonical(points: np.ndarray, period) -> np.ndarray:
    """``points`` moved by whole periods so that their mean lies in [0, period).

    ``cmaplib.method.scoring.canonical_points`` is its compiled twin (the same arithmetic, tested equal).
    """
    if period is None:
        return points
    k = np.floor(_whole_periods(points.mean(axis=0), period))
    return points - k * period if np.any(k) else points
