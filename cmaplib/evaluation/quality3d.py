"""Quality of a three-degree-of-freedom model (beyond Section 5.3, which could not measure it).

With the exact configuration-space slices of :mod:`cmaplib.sim.cspace3d`
the constraint surface of the rectangular robot is known, so the 2-D
measures carry over (docs/decisions.md):

- coverage, Eq. (9)-(10): the percentage of samples on the actual
  constraint surface within eps of some polygon. The distance is to the
  polygon, not to its plane: Eq. (18)'s plane is unbounded and would cover
  samples anywhere along it. theta is periodic here whatever the model did,
  because the configuration is.
- precision: the percentage of the polygons' area within eps of the actual
  surface, measured in the theta slice of each sample (the in-slice distance,
  an upper bound on the 3-D distance).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import shapely
from scipy.spatial import cKDTree

from ..formats.compact import compact_bytes
from ..method.model import ConstraintModel, map_bytes
from ..method.periodic import image_offsets
from ..sim.car import THETA_PERIOD, THETA_SCALE
from ..sim.cspace3d import constraint_surface_samples, free_slice
from ..sim.world import World
from .quality import occupancy_grid_bytes

__all__ = ["coverage_percent_3d", "covered_samples_3d", "precision_percent_3d", "polygon_samples", "surface_distance",
           "quality_report_3d", "PRECISION_GRID", "SLICE_STEP", "GRID_ANGLE_STEP"]

#: Spacing of the samples on each polygon for precision, in identification units.
PRECISION_GRID = 0.02
#: Precision looks up the free slice at theta rounded to this step [rad] (1 degree).
SLICE_STEP = np.deg2rad(1.0)
#: The paper's grid comparison (Section 1): orientation divided into 10 degree steps.
GRID_ANGLE_STEP = 10


def coverage_percent_3d(model: ConstraintModel, samples: np.ndarray, eps: float) -> float:
    """Eq. (9)-(10) on the constraint surface: the percentage of samples within eps of a polygon, periodic in theta.

    See :func:`covered_samples_3d`.
    """
    return 100.0 * float(np.mean(covered_samples_3d(model, samples, eps)))


def covered_samples_3d(model: ConstraintModel, samples: np.ndarray, eps: float) -> np.ndarray:
    """Eq. (9) on the constraint surface: True for each sample within eps of a polygon, periodic in theta.

    A sample is covered when some image of it (theta shifted by 0, -2 pi,
    +2 pi) is within eps of some polygon (``polygon_distance``). Only the
    samples whose image lies within eps of the ball around the polygon's
    bounding box (a k-d tree query) and within eps of its plane (both lower
    bounds of the polygon distance) are measured to that polygon.
    """
    if len(samples) == 0:
        raise ValueError("samples: need at least one sample")
    samples = np.reshape(samples, (-1, 3)).astype(float)
    covered = np.zeros(len(samples), dtype=bool)
    tree = cKDTree(samples)
    for primitive in model.primitives:
        low, high = primitive.vertices.min(axis=0), primitive.vertices.max(axis=0)
        reach = (0.5 * float(np.linalg.norm(high - low)) + eps) * (1.0 + 1e-9) + 1e-12  # (rounding to spare)
        for offset in image_offsets(np.asarray(THETA_PERIOD)):
            rows = np.array(sorted(tree.query_ball_point(0.5 * (low + high) - offset, reach)), dtype=int)
            rows = rows[~covered[rows]] if len(rows) else rows
            images = samples[rows] + offset
            near = np.abs(primitive.plane_distance(images)) < eps * (1.0 + 1e-9)
            if near.any():
                covered[rows[near]] = primitive.polygon_distance(images[near]) < eps
    return covered


def polygon_samples(primitive, spacing: float = PRECISION_GRID) -> np.ndarray:
    """Points of a grid of ``spacing`` on the polygon (its centroid when the grid misses it), (k, 3)."""
    if not primitive.is_planar:
        ends = primitive.vertices[[0, -1]]
        count = max(1, int(np.ceil(primitive.length / spacing)))
        return ends[0] + ((np.arange(count) + 0.5) / count)[:, None] * (ends[1] - ends[0])
    hull = primitive.hull2d
    minx, miny, maxx, maxy = hull.bounds
    u, v = np.meshgrid(np.arange(minx + spacing / 2, maxx, spacing), np.arange(miny + spacing / 2, maxy, spacing))
    flat = np.c_[u.ravel(), v.ravel()]
    inside = flat[shapely.contains_xy(hull, flat[:, 0], flat[:, 1])] if len(flat) else flat
    if len(inside) == 0:
        inside = np.asarray(hull.centroid.coords)
    return primitive.centroid + inside @ primitive.axes


def surface_distance(world, points: np.ndarray) -> np.ndarray:
    """In-slice distance from each (x, y, theta / 2) to the constraint surface [m].

    theta is rounded to ``SLICE_STEP``; each slice's free region is computed once.
    """
    points = np.reshape(points, (-1, 3))
    theta = np.mod(points[:, 2] / THETA_SCALE, 2 * np.pi)
    index = np.round(theta / SLICE_STEP).astype(int) % int(round(2 * np.pi / SLICE_STEP))
    result = np.empty(len(points))
    key = (shapely.to_wkb(world.boundary), shapely.to_wkb(world.obstacles))
    for k in np.unique(index):
        rows = index == k
        result[rows] = shapely.distance(_slice_boundary(key, int(k)), shapely.points(points[rows, :2]))
    return result


@lru_cache(maxsize=4 * 360)
def _slice_boundary(world_key: tuple, k: int):
    """The boundary of the free slice at theta = k * SLICE_STEP of the world given by its WKB."""
    boundary, obstacles = (shapely.from_wkb(w) for w in world_key)
    return shapely.boundary(free_slice(World("slice", boundary, obstacles, None), k * SLICE_STEP))


def precision_percent_3d(model: ConstraintModel, world, eps: float, spacing: float = PRECISION_GRID) -> float:
    """Percentage of the polygons' samples within eps of the constraint surface (100 for an empty model)."""
    if not model.primitives:
        return 100.0
    samples = np.vstack([polygon_samples(p, spacing) for p in model.primitives])
    return 100.0 * float(np.mean(surface_distance(world, samples) <= eps))


def quality_report_3d(model: ConstraintModel, world, eps: float, samples: np.ndarray | None = None) -> dict:
    """The 3-D quality numbers, with the keys of :func:`cmaplib.evaluation.quality.quality_report` where they apply."""
    if samples is None:
        samples = constraint_surface_samples(world)
    sizes = map_bytes(model.primitives)
    slices = 360 // GRID_ANGLE_STEP
    return {
        "primitives": model.m,
        "primitives_by_type": model.counts_by_kind(),
        "coverage_percent": coverage_percent_3d(model, samples, eps),
        "precision_percent": precision_percent_3d(model, world, eps),
        "samples": int(len(samples)),
        "map_bytes": None,  # the paper gives no size for a polygon
        "map_bytes_ours": sizes["ours"],
        "map_bytes_compact": compact_bytes(model, eps),
        "grid_bytes_10cm": occupancy_grid_bytes(world.bounds, 0.1) * slices,
        "grid_bytes_1cm": occupancy_grid_bytes(world.bounds, 0.01) * slices,
    }
