"""Measures of a map identified from a laser log that need no ground truth, and the log's occupancy grid.

A real building has no hand-measured ground truth; a map identified from a
log's scans (with ``min_distance`` 0, so that the map is of the obstacles'
boundary) is judged against the scans themselves, as line maps of real
buildings are judged against the registered scans. With ``eps``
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
  occupancy grid (:mod:`cmaplib.formats.occupancy`'s log-odds ray casting)
  in ROS map_server's trinary image, and the bytes of that image saved as a
  PNG: the baseline the compact map's bytes are compared with.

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

from ..formats.occupancy import occupancy_image, occupancy_logodds, scan_beams

__all__ = ["inliers_percent", "support_percent", "false_walls_percent", "false_wall_crossings", "sampled_beams",
           "occupancy_grid", "grid_png_bytes", "log_measures", "log_endpoints", "map_segments", "SEGMENT_LENGTH"]

#: The longest piece [m] the map is cut into for the spatial index (any length gives the same measures).
SEGMENT_LENGTH = 0.25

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

    A primitive of one point (or of zero length) is that point: an endpoint
    within ``eps`` of it is an inlier too, as it is a part of the map the
    bytes pay for.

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
    dots = [shapely.get_coordinates(p.geometry)[0] for p in model.primitives if not p.length > 0.0]
    near = np.zeros(len(points), dtype=bool)
    if len(segments):
        which, _ = shapely.STRtree(_lines(segments)).query(shapely.points(points), predicate="dwithin",
                                                           distance=eps)
        near[which] = True
    if dots:
        distance, _ = cKDTree(np.asarray(dots)).query(points[~near], distance_upper_bound=eps * (1 + 1e-12))
        near[np.flatnonzero(~near)[distance <= eps]] = True
    return 100.0 * near.sum() / len(points)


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


def sampled_beams(scans, sample: int = 2000, seed: int = 0):
    """A random sample of the log's beams with a return, in the log's order: ``(origins, directions, ranges)``.

    ``sample`` beams drawn without replacement by ``np.random.default_rng(seed)`` (all of them when there are
    fewer): the same seed, the same beams, for the false walls of a map and of the grid alike.
    """
    origins, directions, ranges = scan_beams(scans)
    if len(ranges) == 0:
        return origins, directions, ranges
    chosen = np.sort(np.random.default_rng(seed).choice(len(ranges), size=min(int(sample), len(ranges)),
                                                        replace=False))
    return origins[chosen], directions[chosen], ranges[chosen]


def false_wall_crossings(model, scans, eps: float, sample: int = 2000, seed: int = 0,
                         min_angle_deg: float = 10.0) -> dict:
    """The crossings :func:`false_walls_percent` counts: which sampled beams cross which pieces of the map.

    Returns
    -------
    dict
        ``sampled`` (how many beams were drawn), ``origins``, ``directions`` (n, 2) and ``ranges`` (n,) of the
        beams that cross, one row a crossing (a beam crossing k pieces has k rows), ``beams`` the index of
        each crossing's beam in the sample, and ``pieces`` (n, 4) the piece crossed (``map_segments``' rows).
    """
    origins, directions, ranges = sampled_beams(scans, sample, seed)
    found = {"sampled": len(ranges), "origins": np.empty((0, 2)), "directions": np.empty((0, 2)),
             "ranges": np.empty(0), "beams": np.empty(0, dtype=int), "pieces": np.empty((0, 4))}
    if len(ranges) == 0:
        return found
    segments = map_segments(model)
    reach = ranges - 2.0 * eps
    long_enough = np.flatnonzero(reach > 0.0)
    if len(segments) == 0 or len(long_enough) == 0:
        return found
    o, u = origins[long_enough], directions[long_enough]
    beams = shapely.linestrings(np.stack([o, o + reach[long_enough, None] * u], axis=1))
    beam, piece = shapely.STRtree(_lines(segments)).query(beams, predicate="intersects")
    v = segments[piece, 2:] - segments[piece, :2]
    sine = np.abs(u[beam, 0] * v[:, 1] - u[beam, 1] * v[:, 0]) / np.hypot(v[:, 0], v[:, 1])
    steep = sine >= math.sin(math.radians(min_angle_deg)) * (1.0 - 1e-12)
    beam, piece = beam[steep], piece[steep]
    which = long_enough[beam]
    found.update(origins=origins[which], directions=directions[which], ranges=ranges[which], beams=which,
                 pieces=segments[piece])
    return found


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
    crossings = false_wall_crossings(model, scans, eps, sample, seed, min_angle_deg)
    if crossings["sampled"] == 0:
        return float("nan")
    return 100.0 * len(np.unique(crossings["beams"])) / crossings["sampled"]


# ---------------------------------------------------------------------------------------------- the grid
def occupancy_grid(scans, resolution: float = 0.05):
    """The log's occupancy grid as map_server's image: ``(image, origin)``.

    :func:`cmaplib.formats.occupancy.occupancy_logodds`'s ray casting, in
    :func:`~cmaplib.formats.occupancy.occupancy_image`'s trinary image: row 0
    the top (largest y), ``OCCUPIED`` (0), ``FREE`` (254), ``UNKNOWN`` (205);
    ``origin`` the (x, y) of its lower-left corner [m].
    """
    logodds, origin = occupancy_logodds(scans, resolution)
    return occupancy_image(logodds), origin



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
