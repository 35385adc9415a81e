"""Shortest paths for the robot's centre on a constraint map: a visibility graph of the primitives' corners.

Beyond the paper, which motivates its geometric maps by path planning
(Section 1) without planning on them. A constraint map is in configuration
space (the robot's radius is in it), so the robot is a point there and a
path is valid when it keeps off every primitive: a path that met one would
take the robot where its bumper said it could not go (the forced split's
test, 4.2.4). The planner keeps a *clearance* off every primitive: the
identified primitives lie within eps of their constrained points, so a path
``eps`` off them does not enter the constraint they stand for
(docs/decisions.md, "Planning on the constraint map").

The graph's nodes sit around the primitives' corners, a *margin* (a little
more than the clearance) off them: two beyond each end of a primitive
(outward along it, one to each side), two at each bend of its polyline (one
to each side, on the bisector), four around a single point. An edge joins
two nodes when the segment between them keeps the clearance off every
primitive (shapely's STRtree, ``dwithin``); the start and the goal join the
nodes they see, and each other. Dijkstra's search (scipy) finds the
shortest path. Polylines of arcs and cubics are taken within a quarter of
the clearance of the curve, so that the nodes on their bends approximate
the tangent points and the path hugs a curve within that.

What the planner assumes: the map's primitives are all the constraints. A
gap between two primitives (a map below 100% coverage) is free to it
unless ``gap`` closes it: ends of different primitives nearer than ``gap``
count as joined, a barrier between them.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from ..errors import InputError

__all__ = ["PlannedPath", "VisibilityPlanner", "barrier_lines", "MARGIN_FACTOR"]

#: The nodes' offset from the primitives over the clearance (and the curves' polyline tolerance).
MARGIN_FACTOR = 1.1
#: The tolerance of the curves' planning polylines, a fraction of the clearance.
CURVE_TOLERANCE = 0.25
#: Bends of a polyline sharper than this get nodes [rad]; straighter ones are never a shortest path's corner.
LEAST_TURN = 1e-6


@dataclass(frozen=True)
class PlannedPath:
    """A path for the robot's centre: its vertices from the start to the goal [m] and its length [m]."""

    points: np.ndarray
    length: float

    @property
    def geometry(self) -> shapely.LineString:
        return shapely.linestrings(self.points)


def barrier_lines(primitives, tolerance: float, gap: float = 0.0) -> list:
    """The map's primitives as shapely geometries the path must keep off, and the gaps closed under ``gap``.

    A line is its segment, an arc or a cubic its polyline within
    ``tolerance``, a single point a point; with ``gap`` > 0, a segment joins
    each end of a primitive to the nearest end of every other primitive
    nearer than ``gap`` (a gap the planner must not take).
    """
    barriers, ends = [], []
    for primitive in primitives:
        vertices = _polyline(primitive, tolerance)
        if len(vertices) == 1 or np.all(vertices == vertices[0]):
            barriers.append(shapely.points(vertices[0]))
            ends.append(vertices[:1])
        else:
            barriers.append(shapely.linestrings(vertices))
            ends.append(vertices[[0, -1]])
    if gap > 0 and len(ends) > 1:
        owner = np.concatenate([np.full(len(e), i) for i, e in enumerate(ends)])
        points = np.concatenate(ends)
        tree = shapely.STRtree(shapely.points(points))
        pairs = tree.query(shapely.points(points), predicate="dwithin", distance=gap).T
        for a, b in pairs:
            if a < b and owner[a] != owner[b]:
                barriers.append(shapely.linestrings(points[[a, b]]))
    return barriers


def _polyline(primitive, tolerance: float) -> np.ndarray:
    """The primitive's vertices along it (one row for a single point)."""
    if primitive.length == 0.0:  # (a single point, or points that coincide: its geometry is the point)
        return shapely.get_coordinates(primitive.geometry)[:1]
    if primitive.kind == "line":
        return np.asarray(primitive.polyline(), dtype=float)
    return np.asarray(primitive.polyline(tolerance), dtype=float)


def _corner_nodes(vertices: np.ndarray, margin: float) -> np.ndarray:
    """Nodes a ``margin`` off the corners of one polyline (beyond its ends, on its bends; around a point)."""
    if len(vertices) == 1 or np.all(vertices == vertices[0]):
        diagonal = margin * np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=float)
        return vertices[0] + diagonal
    steps = np.diff(vertices, axis=0)
    lengths = np.hypot(*steps.T)
    keep = lengths > 0
    vertices = np.concatenate([vertices[:1], vertices[1:][keep]])
    tangents = steps[keep] / lengths[keep, None]
    normal = lambda t: np.c_[-t[:, 1], t[:, 0]]  # noqa: E731
    nodes = []
    for end, outward in ((vertices[0], -tangents[0]), (vertices[-1], tangents[-1])):
        side = normal(outward[None])[0]
        nodes += [end + margin * (outward + side), end + margin * (outward - side)]
    if len(tangents) > 1:
        before, after = tangents[:-1], tangents[1:]
        turn = np.arccos(np.clip(np.sum(before * after, axis=1), -1.0, 1.0))
        bent = turn > LEAST_TURN
        bisector = normal(before + after)
        bisector /= np.maximum(np.hypot(*bisector.T), 1e-300)[:, None]
        reach = margin / np.maximum(np.cos(turn / 2), 1.0 / 3.0)
        for side in (1.0, -1.0):
            nodes.extend(vertices[1:-1][bent] + side * (reach[bent, None] * bisector[bent]))
    return np.asarray(nodes, dtype=float).reshape(-1, 2)


class VisibilityPlanner:
    """Shortest paths for the robot's centre that keep ``clearance`` off every primitive of a map.

    Parameters
    ----------
    primitives : sequence of Primitive
        The map's 2-D primitives (a model's ``primitives``).
    clearance : float
        The least distance from a path to a primitive [m] (> 0): eps, the
        identification's tolerance, by default in :func:`cmaplib.planning.plan`.
    gap : float
        Ends of different primitives nearer than this count as joined (0: none).

    Attributes
    ----------
    nodes : ndarray, shape (k, 2)
        The graph's nodes (a margin off the corners, each at least the clearance off every primitive).
    edges : ndarray, shape (e, 2) of int
        The node pairs that see each other (i < j).
    nbytes : int
        The planner's structure in memory: nodes, edges and their lengths.
    """

    def __init__(self, primitives, clearance: float, gap: float = 0.0):
        if not (np.isfinite(clearance) and clearance > 0):
            raise InputError("parameters", "clearance", clearance, "must be a finite number > 0 [m]")
        if not (np.isfinite(gap) and gap >= 0):
            raise InputError("parameters", "gap", gap, "must be a finite number >= 0 [m]")
        self.clearance, self.gap = float(clearance), float(gap)
        tolerance = CURVE_TOLERANCE * self.clearance
        margin = MARGIN_FACTOR * self.clearance + tolerance
        self._barriers = barrier_lines(primitives, tolerance, self.gap)
        self._tree = shapely.STRtree(self._barriers)
        polylines = [_polyline(p, tolerance) for p in primitives]
        nodes = np.concatenate([_corner_nodes(v, margin) for v in polylines] or [np.empty((0, 2))])
        self.nodes = nodes[self._clear_points(nodes)]
        self.edges, self._lengths = self._visible_pairs(self.nodes)

    @property
    def nbytes(self) -> int:
        return int(self.nodes.nbytes + self.edges.nbytes + self._lengths.nbytes)

    def _clear_points(self, points: np.ndarray) -> np.ndarray:
        """Which points lie farther than the clearance from every primitive."""
        if not len(points) or not self._barriers:
            return np.ones(len(points), dtype=bool)
        near = self._tree.query(shapely.points(points), predicate="dwithin", distance=self.clearance)[0]
        clear = np.ones(len(points), dtype=bool)
        clear[near] = False
        return clear

    def _clear_segments(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Which segments keep farther than the clearance from every primitive."""
        if not len(starts) or not self._barriers:
            return np.ones(len(starts), dtype=bool)
        segments = shapely.linestrings(np.stack([starts, ends], axis=1))
        near = self._tree.query(segments, predicate="dwithin", distance=self.clearance)[0]
        clear = np.ones(len(starts), dtype=bool)
        clear[near] = False
        return clear

    def _visible_pairs(self, nodes: np.ndarray):
        pairs = np.array(list(itertools.combinations(range(len(nodes)), 2)), dtype=np.int64).reshape(-1, 2)
        if not len(pairs):
            return pairs, np.empty(0)
        clear = self._clear_segments(nodes[pairs[:, 0]], nodes[pairs[:, 1]])
        pairs = pairs[clear]
        return pairs, np.hypot(*(nodes[pairs[:, 1]] - nodes[pairs[:, 0]]).T)

    def plan(self, start, goal) -> PlannedPath | None:
        """The shortest path from ``start`` to ``goal`` through the graph; None when the graph has none.

        Raises
        ------
        InputError
            If the start or the goal lies within the clearance of a primitive.
        """
        ends = np.array([start, goal], dtype=float).reshape(2, 2)
        for name, point in zip(("from", "to"), ends):
            if not np.all(np.isfinite(point)):
                raise InputError("arguments", f"--{name}", point.tolist(), "need two finite coordinates [m]")
            if not self._clear_points(point[None])[0]:
                raise InputError("arguments", f"--{name}", point.tolist(),
                                 f"lies within the clearance ({self.clearance:g} m) of a constraint of the map")
        if self._clear_segments(ends[:1], ends[1:])[0]:
            return PlannedPath(ends, float(np.hypot(*(ends[1] - ends[0]))))
        k = len(self.nodes)
        rows, cols, weights = [self.edges[:, 0]], [self.edges[:, 1]], [self._lengths]
        for index, point in enumerate(ends):  # the start is node k, the goal node k + 1
            seen = np.flatnonzero(self._clear_segments(np.repeat(point[None], k, axis=0), self.nodes))
            rows.append(np.full(len(seen), k + index))
            cols.append(seen)
            weights.append(np.hypot(*(self.nodes[seen] - point).T))
        graph = coo_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(k + 2, k + 2)).tocsr()
        distances, predecessors = dijkstra(graph, directed=False, indices=k, return_predecessors=True)
        if not np.isfinite(distances[k + 1]):
            return None
        order, at = [], k + 1
        while at != k:
            order.append(at)
            at = predecessors[at]
        order.append(k)
        everything = np.concatenate([self.nodes, ends])
        return PlannedPath(everything[order[::-1]], float(distances[k + 1]))
