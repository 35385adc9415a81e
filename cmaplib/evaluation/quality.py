"""Quality of an identified model (Section 3.4) and map size against grids (Section 1).

- coverage, Eq. (9)-(10): the percentage of samples along the actual
  constraints within eps of some primitive;
- qual_num, Eq. (11): the number of primitives;
- precision (beyond the paper): the percentage of the model's length within
  eps of an actual constraint, which falls when primitives are falsely
  joined across passages (Fig. 2) while coverage does not.
"""

from __future__ import annotations

import numpy as np
import shapely
from scipy.spatial import cKDTree

from ..formats.compact import compact_bytes
from ..method.model import ConstraintModel, map_bytes

__all__ = ["constraint_samples", "coverage_percent", "precision_percent", "false_joins",
           "occupancy_grid_bytes", "occupancy_grid_storage", "passage_reach_percent", "contact_reach_percent",
           "quality_report",
           "SAMPLE_SPACING", "PRECISION_SPACING",
           "FALSE_JOIN_DISTANCE"]

#: Spacing of the coverage samples along the actual constraints [m] (docs/decisions.md).
SAMPLE_SPACING = 0.5
#: Spacing of the samples along the model used for precision [m].
PRECISION_SPACING = 0.01
#: A primitive that strays farther than this many eps from every actual constraint is a false join.
FALSE_JOIN_DISTANCE = 3.0


def constraint_samples(constraints, spacing: float = SAMPLE_SPACING) -> np.ndarray:
    """Points at a uniform spacing along each actual constraint (Section 3.4).

    Each ring of length L gets ``max(1, round(L / spacing))`` samples evenly
    spaced along it, starting half a spacing in.
    """
    samples = []
    for ring in shapely.get_parts(constraints):
        count = max(1, int(round(ring.length / spacing)))
        along = (np.arange(count) + 0.5) * (ring.length / count)
        samples.append(shapely.get_coordinates(shapely.line_interpolate_point(ring, along)))
    return np.vstack(samples)


def coverage_percent(model: ConstraintModel, samples: np.ndarray, eps: float) -> float:
    """Eq. (9)-(10): ``100 * n_cov / n_sample`` with covered meaning ``min_j dist < eps``."""
    if len(samples) == 0:
        raise ValueError("samples: need at least one sample")
    return 100.0 * float(np.mean(model.distance(samples) < eps))


def _distance_to(constraints, points, reach: float) -> np.ndarray:
    """Exact distance from each point to the constraints where it is at most ``reach``, else inf.

    An STRtree of the constraint segments gives the segments within
    ``reach`` of each point (``dwithin``); the distance is the least to
    those. What a threshold at or below ``reach`` needs, at a third of the
    cost of a nearest query (and the same values within reach).
    """
    if len(points) == 0:
        return np.empty(0)
    coords = [shapely.get_coordinates(ring) for ring in shapely.get_parts(constraints)]
    segments = shapely.linestrings(np.concatenate([np.stack([c[:-1], c[1:]], axis=1) for c in coords]))
    point, segment = shapely.STRtree(segments).query(points, predicate="dwithin", distance=reach)
    result = np.full(len(points), np.inf)
    np.minimum.at(result, point, shapely.distance(points[point], segments[segment]))
    return result


def _model_samples(primitives, spacing: float):
    """Samples along every primitive of non-zero length, and which primitive (its position) each belongs to."""
    samples, owner = [], []
    for j, primitive in enumerate(primitives):
        if primitive.length > 0.0:
            geometry = primitive.geometry
            count = max(2, int(np.ceil(geometry.length / spacing)))
            samples.append(shapely.line_interpolate_point(geometry, (np.arange(count) + 0.5) / count,
                                                          normalized=True))
            owner.append(np.full(count, j))
    if not samples:
        return np.empty(0, dtype=object), np.empty(0, dtype=int)
    return np.concatenate(samples), np.concatenate(owner)


def _sample_verdicts(model: ConstraintModel, constraints, eps: float, spacing: float, memo=None):
    """Per primitive of the model: the share of its samples within eps of an actual constraint, and
    whether one strays beyond ``FALSE_JOIN_DISTANCE * eps`` (all that precision and false joins ask).

    ``memo`` (a dict kept across the checkpoints of one run, for one
    ``constraints``, ``eps`` and ``spacing``) holds these by primitive, so
    that only the primitives new since the last call are sampled; it keeps
    the current model's only.
    """
    memo = {} if memo is None else memo
    fresh = [p for p in model.primitives if id(p) not in memo]
    samples, owner = _model_samples(fresh, spacing)
    distance = _distance_to(constraints, samples, FALSE_JOIN_DISTANCE * eps)
    count = np.bincount(owner, minlength=len(fresh))
    share = np.bincount(owner, weights=distance <= eps, minlength=len(fresh)) / np.maximum(count, 1)
    strays = np.bincount(owner, weights=distance > FALSE_JOIN_DISTANCE * eps, minlength=len(fresh)) > 0
    memo.update((id(p), (p, float(s), bool(x))) for p, s, x in zip(fresh, share, strays))
    current = {id(p): memo[id(p)] for p in model.primitives}
    memo.clear()
    memo.update(current)
    return (np.array([current[id(p)][1] for p in model.primitives]),
            np.array([current[id(p)][2] for p in model.primitives], dtype=bool))


def _precision(share, model: ConstraintModel) -> float:
    lengths = np.array([p.length for p in model.primitives])
    if not np.any(lengths > 0.0):
        return 100.0
    return 100.0 * float(np.sum(lengths * share) / np.sum(lengths))


def precision_percent(model: ConstraintModel, constraints, eps: float,
                      spacing: float = PRECISION_SPACING) -> float:
    """Percentage of the model's length that lies within eps of an actual constraint.

    Each primitive's geometry is sampled every ``spacing``; samples are
    weighted by the length they stand for. An empty model (or one of
    zero-length primitives only) has no length and a precision of 100.
    """
    return _precision(_sample_verdicts(model, constraints, eps, spacing)[0], model)


def false_joins(model: ConstraintModel, constraints, eps: float, spacing: float = PRECISION_SPACING) -> int:
    """Primitives that stray farther than ``FALSE_JOIN_DISTANCE * eps`` from the actual constraints.

    A primitive joined across a passageway or around a corner (Fig. 2) passes
    through free space somewhere along it; one that only fits noisy points
    stays within a few eps.
    """
    return int(np.sum(_sample_verdicts(model, constraints, eps, spacing)[1]))


def occupancy_grid_bytes(bounds, resolution: float, bytes_per_cell: int = 1) -> int:
    """Bytes of an occupancy grid covering ``bounds`` at ``resolution`` (Section 1)."""
    minx, miny, maxx, maxy = bounds
    cells = int(np.ceil((maxx - minx) / resolution)) * int(np.ceil((maxy - miny) / resolution))
    return cells * bytes_per_cell


def occupancy_grid_storage(world, resolution: float) -> dict[str, int]:
    """What an occupancy grid of the world's bounds at ``resolution`` takes: cells, bytes, bits, its PNG.

    The grid marks a cell free when its centre lies in the world's free
    region (``world.boundary``); ``bytes`` stores a cell in a byte (map_server's
    PGM), ``bits_bytes`` in a bit, ``png_bytes`` is the PNG of the trinary
    image (254 free, 0 not), as map_server maps are often stored, at PIL's
    highest compression.
    """
    import io

    from PIL import Image

    minx, miny, maxx, maxy = world.bounds
    cols, rows = int(np.ceil((maxx - minx) / resolution)), int(np.ceil((maxy - miny) / resolution))
    x = minx + (np.arange(cols) + 0.5) * resolution
    y = maxy - (np.arange(rows) + 0.5) * resolution  # (row 0 at the top, as an image)
    xx, yy = np.meshgrid(x, y)
    free = shapely.contains_xy(world.boundary, xx.ravel(), yy.ravel()).reshape(rows, cols)
    buffer = io.BytesIO()
    Image.fromarray(np.where(free, 254, 0).astype(np.uint8), mode="L").save(buffer, format="PNG", optimize=True)
    return {"cells": rows * cols, "bytes": rows * cols, "bits_bytes": int(np.ceil(rows * cols / 8)),
            "png_bytes": len(buffer.getvalue())}


def passage_reach_percent(space, width: float) -> float:
    """The percentage of the constraint length reachable through passages at least ``width`` wide (beyond the paper).

    In the configuration space of the circular robot, where it is a point:
    the free region (``space.free``) is eroded by half the width, and of its
    parts the one nearest the start is kept; a passage narrower than
    ``width`` closes on erosion, so what lies only beyond such passages is
    cut off. Reached is the part of the constraints (``space.constraints``)
    within ``sqrt(2)`` half-widths of the kept part (a right-angled corner of
    the free region lies that far from its erosion). It bounds what a
    planner that cannot pass passages narrower than ``width`` (its grid
    cells, its contact spacing) can cover; ``width = 0`` gives 100.

    Parameters
    ----------
    space : ConfigurationSpace
        A circular robot's (``free`` a polygon, ``start`` a point).
    width : float
        Narrowest passage the robot is to pass [m], >= 0.

    Returns
    -------
    float
    """
    total = space.constraints.length
    if width <= 0.0:
        return 100.0
    half = 0.5 * float(width)
    eroded = space.free.buffer(-half)
    parts = list(getattr(eroded, "geoms", [eroded]))
    parts = [part for part in parts if not part.is_empty]
    if not parts or total == 0.0:
        return 0.0
    start = shapely.Point(space.start)
    kept = min(parts, key=start.distance)
    reached = space.constraints.intersection(kept.buffer(np.sqrt(2.0) * half))
    return 100.0 * reached.length / total


def contact_reach_percent(samples, points, distance: float) -> float:
    """The percentage of the coverage samples within ``distance`` of a constrained point (beyond the paper).

    What the robot has *reached* of the constraints, whatever the model
    makes of it: coverage (Eq. 9-10) cannot exceed it at ``distance = eps``
    by much, and where it is high at a few contact spacings while coverage
    is low, the points are there and the model between them is what misses
    (docs/decisions.md, "The exploring controller").

    Parameters
    ----------
    samples : ndarray, shape (k, 2)
        The coverage samples (:func:`constraint_samples`).
    points : array_like, shape (n, 2)
        The constrained points.
    distance : float
        How near a point must be [m] (<=, Euclidean).
    """
    samples = np.reshape(np.asarray(samples, dtype=float), (-1, 2))
    points = np.reshape(np.asarray(points, dtype=float), (-1, 2))
    if len(samples) == 0:
        raise ValueError("samples: need at least one sample")
    if len(points) == 0:
        return 0.0
    nearest, _ = cKDTree(points).query(samples, distance_upper_bound=distance * (1.0 + 1e-12))
    return 100.0 * float(np.mean(nearest <= distance))


def quality_report(model: ConstraintModel, space, eps: float, spacing: float = SAMPLE_SPACING,
                   memo: dict | None = None, samples: np.ndarray | None = None) -> dict:
    """Every quality number of a model in one dictionary.

    ``memo``: a dict kept across the checkpoints of one run (same space and
    eps), so that a primitive is sampled for precision once. ``samples``:
    ``constraint_samples(space.constraints, spacing)``, when the caller has
    them (a run measures them once for all its checkpoints).
    """
    samples = constraint_samples(space.constraints, spacing) if samples is None else samples
    share, strays = _sample_verdicts(model, space.constraints, eps, PRECISION_SPACING, memo)  # (both below)
    sizes = map_bytes(model.primitives)
    bounds = space.world.bounds
    return {
        "primitives": model.m,
        "primitives_by_type": model.counts_by_kind(),
        "coverage_percent": coverage_percent(model, samples, eps),
        "precision_percent": _precision(share, model),
        "false_joins": int(np.sum(strays)),
        "samples": int(len(samples)),
        "constraint_length": space.constraint_length,
        "map_bytes": sizes["paper"],
        "map_bytes_ours": sizes["ours"],
        "map_bytes_compact": compact_bytes(model, eps),
        "grid_bytes_10cm": occupancy_grid_bytes(bounds, 0.1),
        "grid_bytes_1cm": occupancy_grid_bytes(bounds, 0.01),
    }
