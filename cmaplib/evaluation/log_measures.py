"""Measures of a map identified from a laser log that need no ground truth, and the log's occupancy grid.

A real building has no hand-measured ground truth; a map identified from a
log's scans (with ``min_distance`` 0, so that the map is of the obstacles'
boundary) is judged against the scans themselves, as line maps of real
buildings are judged against the registered scans (issue 43). With ``eps``
the identifier's tolerance [m]:

- **inliers** (:func:`inliers_percent`): the percentage of the log's
  endpoints (the valid returns, in the map frame) within ``eps`` of the map,
  the distance being the least to any primitive. Low when the map leaves
  out what the laser saw.
- **support** (:func:`support_percent`): the percentage of the map's length
  within ``eps`` of an endpoint. Each primitive is sampled every ``eps / 2``
  along its length, each sample standing for its share of the length; a
  sample is supported when an endpoint lies within ``eps``. Low when the map
  draws walls where the laser saw none (joins across doorways and rooms).
- **false walls** (:func:`false_walls_percent`): of a random sample of the
  log's beams with a return, the percentage whose segment from the laser to
  ``2 eps`` short of the return crosses the map at ``min_angle_deg`` (10
  degrees) or more to the piece of map crossed. The laser saw through that
  piece, so it is a wall across free space; a beam glancing along a wall
  (under 10 degrees) is not counted, as noise of a few centimetres would let
  it cross the wall it ends on.
- **the grid** (:func:`occupancy_grid`, :func:`grid_png_bytes`): the log's
  occupancy grid (log-odds ray casting: each beam with a return lowers the
  log-odds of every cell it passes, a Bresenham walk from the laser's cell,
  and raises that of its return's cell; a beam without a return marks
  nothing), in ROS map_server's trinary image (occupied when the probability
  is above 0.65, free when below 0.196, unknown otherwise), and the bytes of
  that image saved as a PNG: the baseline the compact map's bytes are
  compared with.

"Within eps" is a distance of at most ``eps`` (shapely's ``dwithin``).
Distances are to the primitives' geometry (:attr:`geometry`: a line
exactly, an arc or a cubic as its polyline, within 0.1 mm), cut into pieces
at most :data:`SEGMENT_LENGTH` long so that a spatial index prunes well.
"""

from __future__ import annotations

import io
import math

import numpy as np
import shapely
from scipy.spatial import cKDTree

from ..compiled import kernel
from ..formats.map_server import FREE, OCCUPIED, UNKNOWN

__all__ = ["inliers_percent", "support_percent", "false_walls_percent", "occupancy_grid", "grid_png_bytes",
           "log_measures", "log_endpoints", "map_segments",
           "SEGMENT_LENGTH", "P_HIT", "P_MISS", "P_MIN", "P_MAX", "OCCUPIED_THRESH", "FREE_THRESH"]

#: The longest piece [m] the map is cut into for the spatial index (any length gives the same measures).
SEGMENT_LENGTH = 0.25
#: The occupancy probability a return gives its cell, and a beam passing gives each cell (OctoMap's defaults).
P_HIT, P_MISS = 0.7, 0.4
#: The clamping of a cell's probability (OctoMap's defaults): a cell stays able to change.
P_MIN, P_MAX = 0.1192, 0.971
#: ROS map_server's thresholds: a cell is occupied above the first, free below the second.
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196


def _logit(p: float) -> float:
    return math.log(p / (1.0 - p))


# ---------------------------------------------------------------------------------------------- inputs
def log_endpoints(scans) -> np.ndarray:
    """The valid returns of all the scans in the map frame [m], shape (k, 2) (:meth:`Scan.endpoints`)."""
    parts = [scan.endpoints() for scan in scans]
    return np.vstack(parts) if parts else np.empty((0, 2))


def map_segments(model, length: float = SEGMENT_LENGTH) -> np.ndarray:
    """The map as short segments: ``(k, 4)`` rows ``(ax, ay, bx, by)`` [m], each at most ``length`` long.

    Each primitive of non-zero length contributes its geometry's polyline
    (exact for a line, within 0.1 mm for an arc or a cubic), each of its
    edges cut into equal pieces no longer than ``length``. A primitive of
    zero length (a single point) draws nothing and contributes nothing.
    """
    rows = []
    for primitive in model.primitives:
        if not primitive.length > 0.0:
            continue
        coords = shapely.get_coordinates(primitive.geometry)
        if len(coords) < 2:
            continue
        a, b = coords[:-1], coords[1:]
        pieces = np.maximum(1, np.ceil(np.hypot(*(b - a).T) / length).astype(int))
        which = np.repeat(np.arange(len(a)), pieces)
        start = np.repeat(np.cumsum(pieces) - pieces, pieces)
        k = np.arange(len(which)) - start
        t0, t1 = k / pieces[which], (k + 1) / pieces[which]
        d = (b - a)[which]
        rows.append(np.hstack([a[which] + t0[:, None] * d, a[which] + t1[:, None] * d]))
    return np.vstack(rows) if rows else np.empty((0, 4))


def _lines(segments: np.ndarray):
    return shapely.linestrings(segments.reshape(-1, 2, 2))


# ---------------------------------------------------------------------------------------------- the measures
def inliers_percent(model, endpoints, eps: float) -> float:
    """The percentage of ``endpoints`` within ``eps`` of the map (the least distance to any primitive).

    Parameters
    ----------
    model : ConstraintModel
        The map (its ``primitives``).
    endpoints : array_like, shape (k, 2)
        The log's returns in the map frame [m] (:func:`log_endpoints`).
    eps : float
        The tolerance [m].

    Returns
    -------
    float
        In [0, 100] [%]; NaN for no endpoint.
    """
    points = np.reshape(np.asarray(endpoints, dtype=float), (-1, 2))
    if len(points) == 0:
        return float("nan")
    segments = map_segments(model)
    if len(segments) == 0:
        return 0.0
    which, _ = shapely.STRtree(_lines(segments)).query(shapely.points(points), predicate="dwithin",
                                                       distance=eps)
    return 100.0 * len(np.unique(which)) / len(points)


def support_percent(model, endpoints, eps: float) -> float:
    """The percentage of the map's length within ``eps`` of an endpoint.

    Each primitive of length L is sampled at ``c = ceil(L / (eps / 2))``
    points, at ``(i + 1/2) L / c`` along it (``i = 0 .. c-1``), each standing
    for ``L / c`` of the length; a sample is supported when an endpoint lies
    within ``eps`` of it.

    Parameters
    ----------
    model : ConstraintModel
        The map.
    endpoints : array_like, shape (k, 2)
        The log's returns in the map frame [m].
    eps : float
        The tolerance [m].

    Returns
    -------
    float
        In [0, 100] [%]; NaN for a map of no length.
    """
    points = np.reshape(np.asarray(endpoints, dtype=float), (-1, 2))
    samples, weights = [], []
    for primitive in model.primitives:
        length = float(primitive.length)
        if not length > 0.0:
            continue
        geometry = primitive.geometry
        count = max(1, int(math.ceil(length / (eps / 2.0))))
        along = (np.arange(count) + 0.5) / count
        samples.append(shapely.get_coordinates(shapely.line_interpolate_point(geometry, along, normalized=True)))
        weights.append(np.full(count, length / count))
    if not samples:
        return float("nan")
    samples, weights = np.vstack(samples), np.concatenate(weights)
    if len(points) == 0:
        return 0.0
    distance, _ = cKDTree(points).query(samples, distance_upper_bound=eps * (1.0 + 1e-12))
    return 100.0 * float(weights[distance <= eps].sum() / weights.sum())


def _beams(scans):
    """Every beam with a return: ``(origins (n, 2), unit directions (n, 2), ranges (n,))``."""
    origins, directions, ranges = [], [], []
    for scan in scans:
        keep = scan.valid
        x, y, theta = scan.pose
        bearing = theta + scan.angles[keep]
        origins.append(np.tile((x, y), (int(keep.sum()), 1)))
        directions.append(np.column_stack([np.cos(bearing), np.sin(bearing)]))
        ranges.append(scan.ranges[keep])
    if not origins:
        return np.empty((0, 2)), np.empty((0, 2)), np.empty(0)
    return np.vstack(origins), np.vstack(directions), np.concatenate(ranges)


def false_walls_percent(model, scans, eps: float, sample: int = 2000, seed: int = 0,
                        min_angle_deg: float = 10.0) -> float:
    """The percentage of a random sample of the log's beams that cross the map before their return.

    A beam (with a return) is counted when its segment from the laser to
    ``2 eps`` short of its return meets a piece of the map at an angle of
    ``min_angle_deg`` or more (the angle between the beam and the piece,
    in [0, 90] degrees). A beam whose range is at most ``2 eps`` is never
    counted.

    Parameters
    ----------
    model : ConstraintModel
        The map.
    scans : iterable of Scan
        The log's scans.
    eps : float
        The tolerance [m].
    sample : int
        How many beams, drawn without replacement from all the beams with a
        return (all of them when there are fewer).
    seed : int
        The seed of ``np.random.default_rng``: the same seed, the same beams.
    min_angle_deg : float
        The least angle [degrees] at which a crossing counts.

    Returns
    -------
    float
        In [0, 100] [%]; NaN for a log without a return.
    """
    origins, directions, ranges = _beams(scans)
    if len(ranges) == 0:
        return float("nan")
    rng = np.random.default_rng(seed)
    chosen = np.sort(rng.choice(len(ranges), size=min(int(sample), len(ranges)), replace=False))
    origins, directions, ranges = origins[chosen], directions[chosen], ranges[chosen]
    segments = map_segments(model)
    reach = ranges - 2.0 * eps
    long_enough = np.flatnonzero(reach > 0.0)
    if len(segments) == 0 or len(long_enough) == 0:
        return 0.0
    o, u = origins[long_enough], directions[long_enough]
    beams = shapely.linestrings(np.stack([o, o + reach[long_enough, None] * u], axis=1))
    beam, piece = shapely.STRtree(_lines(segments)).query(beams, predicate="intersects")
    v = segments[piece, 2:] - segments[piece, :2]
    sine = np.abs(u[beam, 0] * v[:, 1] - u[beam, 1] * v[:, 0]) / np.hypot(v[:, 0], v[:, 1])
    steep = sine >= math.sin(math.radians(min_angle_deg)) * (1.0 - 1e-12)
    return 100.0 * len(np.unique(beam[steep])) / len(chosen)


# ---------------------------------------------------------------------------------------------- the grid
@kernel
def _cast(cells, hit, miss, low, high, logodds):
    """Bresenham from each beam's first cell to its last: ``miss`` on the cells before, ``hit`` on the last.

    ``cells`` (n, 4) int64: column and row of the laser's cell, then of the
    return's; ``logodds`` (rows, cols) is updated in place, clamped to
    [low, high] after each update.
    """
    for k in range(cells.shape[0]):
        x, y, x1, y1 = cells[k, 0], cells[k, 1], cells[k, 2], cells[k, 3]
        dx, dy = abs(x1 - x), -abs(y1 - y)
        sx = 1 if x < x1 else -1
        sy = 1 if y < y1 else -1
        err = dx + dy
        while x != x1 or y != y1:
            logodds[y, x] = min(high, max(low, logodds[y, x] + miss))
            e2 = 2 * err
            if e2 >= dy:
                err += dy
                x += sx
            if e2 <= dx:
                err += dx
                y += sy
        logodds[y1, x1] = min(high, max(low, logodds[y1, x1] + hit))


def occupancy_grid(scans, resolution: float = 0.05):
    """The log's occupancy grid by log-odds ray casting: ``(image, origin)``.

    The grid is aligned on multiples of ``resolution`` and spans the lasers'
    positions and the returns. Scan after scan, beam after beam, each beam
    with a return adds ``logit(P_MISS)`` to the log-odds of each cell of the
    Bresenham walk from the laser's cell to the return's (that cell
    excluded) and ``logit(P_HIT)`` to the return's cell, clamped to
    ``[logit(P_MIN), logit(P_MAX)]`` after each update; untouched cells keep
    0 (probability 1/2).

    Parameters
    ----------
    scans : iterable of Scan
        The log's scans.
    resolution : float
        The side of a cell [m].

    Returns
    -------
    image : ndarray of uint8, shape (rows, cols)
        map_server's trinary image, row 0 the top (largest y): ``OCCUPIED``
        (0) where the probability is above 0.65, ``FREE`` (254) below 0.196,
        ``UNKNOWN`` (205) otherwise.
    origin : tuple of float
        (x, y) of the image's lower-left corner [m].
    """
    if not resolution > 0:
        raise ValueError(f"resolution must be > 0 [m], not {resolution!r}")
    origins, directions, ranges = _beams(scans)
    if len(ranges) == 0:
        return np.full((1, 1), UNKNOWN, dtype=np.uint8), (0.0, 0.0)
    ends = origins + ranges[:, None] * directions
    both = np.vstack([origins, ends])
    low = np.floor(both.min(axis=0) / resolution).astype(np.int64)
    cols, rows = (np.floor(both.max(axis=0) / resolution).astype(np.int64) - low + 1).tolist()
    cells = np.hstack([np.floor(origins / resolution).astype(np.int64) - low,
                       np.floor(ends / resolution).astype(np.int64) - low])
    cells = np.clip(cells, 0, [cols - 1, rows - 1, cols - 1, rows - 1])  # (a rounding at the far edge)
    logodds = np.zeros((rows, cols))
    _cast(np.ascontiguousarray(cells), _logit(P_HIT), _logit(P_MISS), _logit(P_MIN), _logit(P_MAX), logodds)
    image = np.full((rows, cols), UNKNOWN, dtype=np.uint8)
    image[logodds > _logit(OCCUPIED_THRESH)] = OCCUPIED
    image[logodds < _logit(FREE_THRESH)] = FREE
    return image[::-1].copy(), (float(low[0] * resolution), float(low[1] * resolution))


def grid_png_bytes(scans, resolution: float = 0.05) -> int:
    """The bytes of the log's occupancy grid (:func:`occupancy_grid`) saved as a PNG (Pillow, ``optimize``).

    ROS map_server's ``map_saver`` writes the same trinary image (as a PGM;
    a PNG is what a user keeps). The YAML beside it is not counted.
    """
    from PIL import Image

    image, _ = occupancy_grid(scans, resolution)
    buffer = io.BytesIO()
    Image.fromarray(image, mode="L").save(buffer, format="PNG", optimize=True)
    return len(buffer.getvalue())


def log_measures(model, scans, eps: float, *, sample: int = 2000, seed: int = 0, min_angle_deg: float = 10.0,
                 resolution: float = 0.05) -> dict:
    """The three measures of a map identified from ``scans`` and the bytes of the log's grid, in one dict.

    Returns
    -------
    dict
        ``inliers_percent``, ``support_percent``, ``false_walls_percent``
        [%] and ``grid_png_bytes`` (see the module's definitions).
    """
    scans = list(scans)
    endpoints = log_endpoints(scans)
    return {"inliers_percent": inliers_percent(model, endpoints, eps),
            "support_percent": support_percent(model, endpoints, eps),
            "false_walls_percent": false_walls_percent(model, scans, eps, sample=sample, seed=seed,
                                                       min_angle_deg=min_angle_deg),
            "grid_png_bytes": grid_png_bytes(scans, resolution)}
