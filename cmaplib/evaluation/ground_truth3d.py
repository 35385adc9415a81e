"""The car's constraint surface in pieces, a known model of its points, and a coverage ceiling (beyond Section 5.3).

The rectangle touches a wall in one of two ways, and each way, held over a
range of orientations, sweeps one smooth piece of the constraint surface in
(x, y, theta / 2):

- a *corner piece* ``("corner", i, e)``: robot corner i on wall edge e. With
  c_i(theta) the corner's offset from the centre and n, d the edge's line
  ``n . p = d``, the centre lies on ``n . x = d - n . c_i(theta)``: ruled along
  the edge, a sinusoid of amplitude |c_i| = 0.224 m in theta;
- a *side piece* ``("side", j, v)``: robot side j on world vertex v, the
  centre on ``n_j(theta) . (v - x) = w_j`` (w_j half the robot's width or
  length): a sinusoid of amplitude 1 along the side's normal.

The piece of a configuration is its nearest contact: the (corner, edge) or
(side, vertex) pair at the least distance, the simulator's geometry at the
point's own pose (:func:`contact_pieces`). Pieces meet where a corner
touches a vertex; there either pair is right. Edges are the world's rings
with consecutive collinear segments taken as one edge.

On these pieces, for a stream and its identification's alpha, beta and eps:

- the *ground-truth assignment model* (:func:`ground_truth_model_3d`): each
  piece's points, ordered by theta, cut into the fewest strips whose points
  one plane (the polygon's own total-least-squares fit) fits within eps,
  cut greedily (each strip the longest that fits from where the last ended:
  the fewest if every sub-strip of a fitting strip fitted; the least-squares
  plane is not quite so, and on sinusoidal pieces the greedy cut has one strip
  more than the fewest in 2 of 20 random cases, tests/test_ground_truth3d.py);
  each strip one polygon of
  the run's primitive or its points left single, whichever Eq. (18) prices
  lower. A model of the library's primitives, so its f_err bounds the
  optimum of Eq. (4) on these points from above (with the periodic option too:
  a primitive's periodic distance is at most its plain one);
- the *coverage ceiling* (:func:`one_piece_ceiling`): the coverage (Eq. 9-10
  on the surface samples) of the convex hulls of each piece's points, grown
  by 2 eps: it bounds every model whose polygons each hold points of one
  piece, each point within eps of its polygon (the ground-truth model's
  strips are such). A polygon holding points of two pieces (a false join)
  spans the free space between them and may cover more: the paper's
  polygons do.

docs/decisions.md ("The car's constraint pieces (issue 32)") gives the reasons.
"""

from __future__ import annotations

from math import fsum

import numpy as np
import shapely
from scipy.spatial import ConvexHull, cKDTree

from ..method.model import ConstraintModel, primitive_errors
from ..method.periodic import image_offsets
from ..method.primitives import PRIMITIVE_TYPES, primitive_set
from ..sim.car import ROBOT_LENGTH, ROBOT_WIDTH, THETA_PERIOD
from .quality3d import covered_samples_3d

__all__ = ["wall_features", "contact_pieces", "piece_name", "theta_strips", "ground_truth_model_3d",
           "one_piece_ceiling", "gap_report_3d", "false_joins", "GAP_KEYS_3D", "COLLINEAR"]

#: Consecutive wall segments whose directions differ by less than this are one edge [rad].
COLLINEAR = 1e-9
#: Configurations measured at once (memory: rows x 4 x features doubles).
_CHUNK = 4096
#: The keys :func:`gap_report_3d` adds to a 3-D run's numbers.
GAP_KEYS_3D = ("f_err", "single_points", "constraint_pieces", "truth_primitives", "truth_f_err",
               "truth_coverage_percent", "truth_map_bytes", "truth_single_points", "pieces_reached",
               "coverage_ceiling_percent", "false_joins")


def wall_features(world) -> tuple[np.ndarray, np.ndarray]:
    """The world's edges (consecutive collinear segments merged) and vertices.

    Returns
    -------
    edges : ndarray, shape (E, 4)
        Rows (ax, ay, bx, by), the edges of the rings of the free region.
    vertices : ndarray, shape (V, 2)
        The rings' vertices where two edges meet at an angle.
    """
    region = world.boundary if world.obstacles.is_empty else shapely.difference(world.boundary, world.obstacles)
    edges, vertices = [], []
    for ring in shapely.get_rings(shapely.get_parts(region)):
        coords = np.asarray(ring.coords)[:-1]
        direction = np.roll(coords, -1, axis=0) - coords
        heading = np.arctan2(direction[:, 1], direction[:, 0])
        turn = np.abs(np.mod(heading - np.roll(heading, 1) + np.pi, 2 * np.pi) - np.pi)
        corners = np.flatnonzero(turn > COLLINEAR)  # vertex k starts a new edge
        if len(corners) == 0:
            continue
        vertices.append(coords[corners])
        ends = np.roll(corners, -1)
        edges.append(np.c_[coords[corners], coords[ends]])
    return np.vstack(edges), np.vstack(vertices)


def _point_segment(px, py, ax, ay, bx, by):
    """Distance from points (px, py) to segments a-b, broadcast."""
    ex, ey = bx - ax, by - ay
    t = np.clip(((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
    return np.hypot(px - ax - t * ex, py - ay - t * ey)


def contact_pieces(world, configurations, length: float = ROBOT_LENGTH, width: float = ROBOT_WIDTH) -> np.ndarray:
    """The piece of each configuration (x, y, theta): the index of its nearest (corner, edge) or (side, vertex).

    Index ``i * E + e`` is robot corner i (counter-clockwise from front left)
    on edge e of :func:`wall_features`; ``4 E + j * V + v`` is robot side j
    (from corner j to corner j + 1) on vertex v (:func:`piece_name`).
    """
    configurations = np.reshape(np.asarray(configurations, dtype=float), (-1, 3))
    edges, vertices = wall_features(world)
    half = np.array([[length, width], [-length, width], [-length, -width], [length, -width]]) / 2.0
    pieces = np.empty(len(configurations), dtype=np.int64)
    for start in range(0, len(configurations), _CHUNK):
        x, y, theta = configurations[start:start + _CHUNK].T
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        cx = x[:, None] + half[:, 0] * c - half[:, 1] * s  # (rows, 4) corners
        cy = y[:, None] + half[:, 0] * s + half[:, 1] * c
        corner_edge = _point_segment(cx[:, :, None], cy[:, :, None], *(edges[:, k] for k in range(4)))
        nx, ny = np.roll(cx, -1, axis=1), np.roll(cy, -1, axis=1)
        side_vertex = _point_segment(vertices[:, 0], vertices[:, 1], cx[:, :, None], cy[:, :, None],
                                     nx[:, :, None], ny[:, :, None])
        both = np.concatenate([corner_edge.reshape(len(x), -1), side_vertex.reshape(len(x), -1)], axis=1)
        pieces[start:start + _CHUNK] = np.argmin(both, axis=1)
    return pieces


def piece_name(world, piece: int) -> tuple:
    """``("corner", i, e)`` or ``("side", j, v)`` of a :func:`contact_pieces` index."""
    edges, vertices = wall_features(world)
    if piece < 4 * len(edges):
        return ("corner", int(piece // len(edges)), int(piece % len(edges)))
    rest = piece - 4 * len(edges)
    return ("side", int(rest // len(vertices)), int(rest % len(vertices)))


def _fits(points: np.ndarray, eps: float) -> bool:
    """True when the total-least-squares plane of ``points`` (the polygon's own fit) is within eps of each."""
    if len(points) <= 3:
        return True  # three points span a plane through them (fewer: a segment)
    rel = points - points.mean(axis=0)
    normal = np.linalg.svd(rel, full_matrices=False)[2][2]
    return bool(np.max(np.abs(rel @ normal)) <= eps)


def theta_strips(points: np.ndarray, eps: float) -> list[np.ndarray]:
    """One piece's points cut along theta into strips that one plane fits within eps, greedily.

    Returns the strips as arrays of row indices into ``points``, in theta order:
    each the longest run from where the last ended whose least-squares plane is
    within eps of every point, its length found by doubling and then by
    bisection (each step one plane fit; a strip found always fits).
    """
    order = np.argsort(points[:, 2], kind="stable")
    strips, start, n = [], 0, len(order)
    while start < n:
        good, step = 1, 1
        while start + good < n and _fits(points[order[start:start + min(good + step, n - start)]], eps):
            good = min(good + step, n - start)
            step *= 2
        bad = min(good + step, n - start + 1)  # the least size known not to fit (n - start + 1: none)
        while bad - good > 1:
            middle = (good + bad) // 2
            good, bad = (middle, bad) if _fits(points[order[start:start + middle]], eps) else (good, middle)
        strips.append(order[start:start + good])
        start += good
    return strips


def _strip_primitives(points, directions, owner, eps, kind, memo):
    """Every strip of every piece, fitted as one primitive of ``kind``: (piece, rows, primitive)."""
    cls = PRIMITIVE_TYPES[kind]
    result = []
    for piece in np.unique(owner):
        rows = np.flatnonzero(owner == piece)
        key = (int(piece), len(rows))
        if memo is None or key not in memo:
            fitted = [(rows[strip], cls.from_points(points[rows[strip]], directions[rows[strip]]))
                      for strip in theta_strips(points[rows], eps)]
            if memo is None:
                result.extend((int(piece), r, p) for r, p in fitted)
                continue
            memo[key] = fitted
        result.extend((int(piece), r, p) for r, p in memo[key])
    return result


def ground_truth_model_3d(points, directions, owner, eps: float, alpha: float, beta: float, primitives: str,
                          memo=None):
    """The ground-truth assignment model: its polygons and the rows of the points it leaves single.

    Parameters
    ----------
    points, directions : ndarray, shape (n, 3)
        In identification coordinates (x, y, theta / 2).
    owner : ndarray of int, shape (n,)
        :func:`contact_pieces` of the points' configurations.
    eps : float
        The strips' plane tolerance, Eq. (9)'s eps.
    alpha, beta : float
        Eq. (4) and Eq. (18).
    primitives : str
        The run's primitive set (one polygon kind).
    memo : dict, optional
        Strips already fitted, by (piece, count): kept across a run's checkpoints.

    Returns
    -------
    kept : list of primitives
    single : ndarray of int
        Rows left as one-point primitives (Eq. 18 prices their strip higher as one polygon).
    strips : list of (piece, rows, primitive)
        Every strip, fitted: the coverage ceiling's polygons.
    """
    (kind,) = primitive_set(primitives)
    strips = _strip_primitives(np.asarray(points, float), np.asarray(directions, float), owner, eps, kind, memo)
    kept, single = [], []
    for _, rows, primitive in strips:
        (error,) = primitive_errors([primitive], beta)
        if len(rows) > 1 and error + alpha < alpha * len(rows):
            kept.append(primitive)
        else:
            single.append(rows)
    return kept, np.concatenate(single or [np.empty(0, int)]).astype(int), strips


def _covered_by_points(samples, points, eps) -> np.ndarray:
    """Samples within eps of a point (Eq. 9 for one-point primitives), theta periodic."""
    covered = np.zeros(len(samples), dtype=bool)
    if len(points) == 0:
        return covered
    tree = cKDTree(points)
    for offset in image_offsets(np.asarray(THETA_PERIOD)):
        distance, _ = tree.query(samples + offset, distance_upper_bound=eps)
        covered |= distance < eps
    return covered


def _near_hull(points: np.ndarray, samples: np.ndarray, reach: float) -> np.ndarray:
    """Samples with a theta image nearer than ``reach`` to the convex hull of ``points``, or a few more.

    A sample counts when it lies within ``reach`` of every facet's plane (a
    superset of those within ``reach`` of the hull); with fewer than four
    points, within ``reach`` of the ball about their centroid through the
    farthest. The points are first moved by whole periods so that their
    largest gap in theta lies across the seam: a piece's points across
    theta = 0 make one hull (on room3dof each piece's points leave more than
    half a turn free, so no polygon of one piece spans that gap).
    """
    theta, period = points[:, 2], THETA_PERIOD[2]
    order = np.sort(np.mod(theta, period))
    gaps = np.diff(np.r_[order, order[0] + period])
    cut = order[(int(np.argmax(gaps)) + 1) % len(order)]  # the first theta after the largest gap
    points = points.copy()
    points[:, 2] = cut + np.mod(theta - cut, period)
    near = np.zeros(len(samples), dtype=bool)
    if len(points) >= 4:
        try:
            hull = ConvexHull(points, qhull_options="QJ")  # (joggled: flat sets of points make a thin hull)
        except Exception:  # (qhull refuses, e.g. every point the same)
            hull = None
    else:
        hull = None
    centre = points.mean(axis=0)
    radius = float(np.max(np.linalg.norm(points - centre, axis=1)))
    for offset in image_offsets(np.asarray(THETA_PERIOD)):
        images = samples + offset
        if hull is not None:
            near |= np.max(images @ hull.equations[:, :3].T + hull.equations[:, 3], axis=1) < reach
        else:
            near |= np.linalg.norm(images - centre, axis=1) < radius + reach
    return near


def one_piece_ceiling(points, owner, samples, eps: float, memo=None) -> float:
    """The 3-D coverage ceiling: Eq. (9)-(10) against the hulls of each piece's points, grown by 2 eps [%].

    Why it bounds, and what: a polygon is the convex hull of its points'
    projections on its plane (5.1), so if each of its points lies within eps
    of it, it lies within eps of the convex hull of its points, and a sample
    it covers (within eps, Eq. 9) lies within 2 eps of that hull; if its
    points lie on one piece, that hull is inside the hull of the piece's
    points. So no model whose polygons each hold points of one piece, each
    within eps, covers more (the ground-truth model's strips fit within eps).
    A polygon holding points of two pieces is outside the class: its hull
    spans the free space between them, and with the paper's polygons such
    false joins cover samples of neither piece's hull (docs/decisions.md).

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        Identification coordinates (x, y, theta / 2).
    owner : ndarray of int, shape (n,)
        :func:`contact_pieces` of the points.
    samples : ndarray, shape (s, 3)
        The constraint surface's samples.
    eps : float
    memo : dict, optional
        Kept across a run's checkpoints: each piece's samples by its number of points.
    """
    points = np.reshape(np.asarray(points, float), (-1, 3))
    if len(points) == 0:
        return 0.0
    memo = {} if memo is None else memo
    covered = np.zeros(len(samples), dtype=bool)
    for piece in np.unique(owner):
        rows = np.flatnonzero(owner == piece)
        key = ("hull", int(piece), len(rows))
        if key not in memo:
            memo[key] = _near_hull(points[rows], samples, 2.0 * eps)
        covered |= memo[key]
    return 100.0 * float(np.mean(covered))


def false_joins(model: ConstraintModel, points, owner) -> int:
    """Polygons of ``model`` whose points come from more than one piece (``owner`` of ``points``' rows)."""
    row_of = {row.tobytes(): k for k, row in enumerate(np.ascontiguousarray(points, dtype=float))}
    count = 0
    for primitive in model.primitives:
        pieces = {owner[row_of[p.tobytes()]] for p in np.ascontiguousarray(primitive.points, dtype=float)
                  if p.tobytes() in row_of}
        count += len(pieces) > 1
    return count


def gap_report_3d(model: ConstraintModel, points, directions, owner, samples, sample_pieces, eps: float,
                  primitives: str, memo=None) -> dict:
    """The 3-D numbers that split the gap, with the keys of the 2-D ``gap_report`` and ``false_joins``.

    Parameters
    ----------
    model : ConstraintModel
        The identified model of ``points``.
    points, directions : ndarray, shape (n, 3)
        Identification coordinates.
    owner : ndarray of int
        :func:`contact_pieces` of the points.
    samples : ndarray, shape (s, 3)
        The constraint surface's samples (``cspace3d.constraint_surface_samples``).
    sample_pieces : ndarray of int
        :func:`contact_pieces` of the samples: the pieces the surface has.
    eps : float
    primitives : str
    memo : dict, optional
        See :func:`ground_truth_model_3d`.
    """
    points = np.reshape(np.asarray(points, float), (-1, 3))
    report = {"f_err": model.f_err, "single_points": int(sum(p.n_points == 1 for p in model.primitives)),
              "constraint_pieces": int(len(np.unique(sample_pieces))), "truth_map_bytes": None}
    if len(points) == 0:
        return {**report, "truth_primitives": 0, "truth_f_err": 0.0, "truth_coverage_percent": 0.0,
                "truth_single_points": 0, "pieces_reached": 0, "coverage_ceiling_percent": 0.0, "false_joins": 0}
    kept, single, strips = ground_truth_model_3d(points, directions, owner, eps, model.alpha, model.beta,
                                                 primitives, memo)
    errors = primitive_errors(kept, model.beta) + [0.0] * len(single)
    truth = ConstraintModel(tuple(kept), model.alpha, model.beta)
    truth_cover = _coverage_with_points(truth, samples, points[single], eps)
    return {
        **report,
        "truth_primitives": len(errors),
        "truth_f_err": fsum(errors) + model.alpha * len(errors),
        "truth_coverage_percent": truth_cover,
        "truth_single_points": len(single) - int(np.sum(np.bincount(owner) == 1)),
        "pieces_reached": int(len(np.unique(owner))),
        "coverage_ceiling_percent": one_piece_ceiling(points, owner, samples, eps, memo),
        "false_joins": false_joins(model, points, owner),
    }


def _coverage_with_points(model, samples, single_points, eps) -> float:
    """Eq. (9)-(10) of polygons and one-point primitives together [percent]."""
    covered = covered_samples_3d(model, samples, eps) | _covered_by_points(samples, single_points, eps)
    return 100.0 * float(np.mean(covered))
