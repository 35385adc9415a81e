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
primitive (it misses the barriers grown by a little more than the
clearance, one prepared shapely geometry) and touches each node's corner
(the reduced visibility graph: only such edges lie on shortest paths); the
start and the goal join the nodes they see, and each other. Dijkstra's search (scipy) finds the
shortest path. Polylines of arcs and cubics are taken within a quarter of
the clearance of the curve, so that the nodes on their bends approximate
the tangent points and the path hugs a curve within that.

What the planner assumes: the map's primitives are all the constraints. A
gap between two primitives (a map below 100% coverage) is free to it
unless ``gap`` closes it: ends of different primitives nearer than ``gap``
count as joined, a barrier between them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from ..errors import InputError

__all__ = ["PlannedPath", "VisibilityPlanner", "barrier_lines", "primitive_polylines", "MARGIN_FACTOR"]

#: The nodes' offset from the primitives over the clearance (and the curves' polyline tolerance).
MARGIN_FACTOR = 1.1
#: The tolerance of the curves' planning polylines, a fraction of the clearance.
CURVE_TOLERANCE = 0.25
#: Bends of a polyline sharper than this get nodes [rad]; straighter ones are never a shortest path's corner.
LEAST_TURN = 1e-6
#: Segments per quarter circle of the grown barriers' round caps (each grown to keep its chords outside).
ZONE_QUAD_SEGMENTS = 4
#: Nodes whose pairs are formed at a time (memory: about PAIR_BLOCK x nodes pairs).
PAIR_BLOCK = 256


def _pairs_from(first: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    """The pairs (i, j), i < j, of ``count`` nodes with i in [first, first + PAIR_BLOCK)."""
    rows = np.arange(first, min(first + PAIR_BLOCK, count))
    a = np.repeat(rows, count - rows - 1)
    b = np.concatenate([np.arange(i + 1, count) for i in rows] or [np.empty(0, dtype=np.int64)])
    return a, b.astype(np.int64)


@dataclass(frozen=True)
class PlannedPath:
    """A path for the robot's centre: its vertices from the start to the goal [m] and its length [m]."""

    points: np.ndarray
    length: float

    @property
    def geometry(self) -> shapely.LineString:
        return shapely.linestrings(self.points)


def primitive_polylines(primitives, tolerance: float) -> list[np.ndarray]:
    """Each primitive's vertices along it: a line's two ends, an arc's or a cubic's polyline within ``tolerance``.

    One row for a single point.
    """
    return [_polyline(primitive, tolerance) for primitive in primitives]


def barrier_lines(polylines, gap: float = 0.0) -> list:
    """The polylines as shapely geometries the path must keep off, and the gaps closed under ``gap``.

    A polyline of one vertex (a single point) is a point; with ``gap`` > 0,
    a segment joins each end of a polyline to every end of another polyline
    nearer than ``gap`` (a gap the planner must not take).
    """
    barriers, ends = [], []
    for vertices in polylines:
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


def _rings(region) -> list[np.ndarray]:
    """The boundary rings of a polygon or a multipolygon, as vertex arrays."""
    rings = []
    for polygon in getattr(region, "geoms", [region]):
        if polygon.is_empty or polygon.geom_type != "Polygon":
            continue
        rings += [np.asarray(polygon.exterior.coords)] + [np.asarray(r.coords) for r in polygon.interiors]
    return rings


def _corner_nodes(vertices: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """Nodes a ``margin`` off the corners of one polyline, and each node's corner with its neighbours.

    Beyond each end, one to each side; at each bend, on the outer side only
    (a shortest path turns around a corner with the constraint inside the
    turn); four around a single point. The second array, shape (k, 3, 2),
    is each node's vertex and the vertices before and after it (the vertex
    itself where there is none): what :func:`_tangent` tests.
    """
    if len(vertices) == 1 or np.all(vertices == vertices[0]):
        diagonal = margin * np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=float)
        return vertices[0] + diagonal, np.repeat(vertices[:1][None], 4, axis=0).repeat(3, axis=1)
    steps = np.diff(vertices, axis=0)
    lengths = np.hypot(*steps.T)
    keep = lengths > 0
    vertices = np.concatenate([vertices[:1], vertices[1:][keep]])
    tangents = steps[keep] / lengths[keep, None]
    normal = lambda t: np.c_[-t[:, 1], t[:, 0]]  # noqa: E731
    nodes, corners = [], []
    for end, outward, inner in ((vertices[0], -tangents[0], vertices[1]), (vertices[-1], tangents[-1], vertices[-2])):
        side = normal(outward[None])[0]
        nodes += [end + margin * (outward + side), end + margin * (outward - side)]
        corners += [(end, inner, end)] * 2
    if len(tangents) > 1:
        before, after = tangents[:-1], tangents[1:]
        turn = np.arccos(np.clip(np.sum(before * after, axis=1), -1.0, 1.0))
        left = before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0] > 0  # (turns left: its outer side is right)
        bent = turn > LEAST_TURN
        bisector = normal(before + after)
        bisector /= np.maximum(np.hypot(*bisector.T), 1e-300)[:, None]
        reach = margin / np.maximum(np.cos(turn / 2), 1.0 / 3.0)
        outer = np.where(left, -1.0, 1.0)
        nodes.extend((vertices[1:-1] + (outer * reach)[:, None] * bisector)[bent])
        corners.extend(np.stack([vertices[1:-1], vertices[:-2], vertices[2:]], axis=1)[bent])
    return np.asarray(nodes, dtype=float).reshape(-1, 2), np.asarray(corners, dtype=float).reshape(-1, 3, 2)


def _tangent(nodes: np.ndarray, corners: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Whether each segment from a node to its target leaves the node's corner on one side (a tangent there).

    The reduced visibility graph: a shortest path bends at a corner only
    along a line that touches it, with the corner's vertex and its two
    neighbours all on one side (or on the line); other edges are never on it.
    """
    direction = targets - nodes
    relative = corners - nodes[:, None, :]
    cross = direction[:, None, 0] * relative[:, :, 1] - direction[:, None, 1] * relative[:, :, 0]
    scale = 1e-12 * np.maximum(np.abs(direction).sum(axis=1), 1.0)[:, None]
    return np.all(cross >= -scale, axis=1) | np.all(cross <= scale, axis=1)


class VisibilityPlanner:
    """Shortest paths for the robot's centre that keep ``clearance`` off every primitive of a map.

    Parameters
    ----------
    primitives : sequence of Primitive or of ndarray
        The map's 2-D primitives (a model's ``primitives``), or polylines
        (arrays (k, 2) of vertices: the true constraints, for the optimum).
    clearance : float
        The least distance from a path to a primitive [m] (> 0): eps, the
        identification's tolerance, by default in :func:`cmaplib.planning.plan`.
    gap : float
        Ends of different primitives nearer than this count as joined (0: none).
    blocked : shapely geometry, optional
        Regions no path may enter, kept the clearance off too (the bands of
        :func:`cmaplib.planning.implied.implied_obstacles`; the true obstacles
        for the optimum); their corners get nodes as well.

    Attributes
    ----------
    nodes : ndarray, shape (k, 2)
        The graph's nodes (a margin off the corners, each at least the clearance off every primitive).
    edges : ndarray, shape (e, 2) of int32
        The node pairs that see each other and touch both corners (i < j).
    nbytes : int
        The planner's structure in memory: nodes, edges and their lengths.
    """

    def __init__(self, primitives, clearance: float, gap: float = 0.0, blocked=None):
        if not (np.isfinite(clearance) and clearance > 0):
            raise InputError("parameters", "clearance", clearance, "must be a finite number > 0 [m]")
        if not (np.isfinite(gap) and gap >= 0):
            raise InputError("parameters", "gap", gap, "must be a finite number >= 0 [m]")
        self.clearance, self.gap = float(clearance), float(gap)
        tolerance = CURVE_TOLERANCE * self.clearance
        margin = MARGIN_FACTOR * self.clearance + tolerance
        polylines = [np.asarray(p, dtype=float).reshape(-1, 2) if isinstance(p, np.ndarray) else _polyline(p, tolerance)
                     for p in primitives]
        self._barriers = barrier_lines(polylines, self.gap)
        # where a path may not go: the barriers grown by the clearance, as polygons whose every chord lies
        # outside the true round caps (so a path that avoids them keeps the clearance), prepared for the tests
        grown = self.clearance / np.cos(np.pi / (4 * ZONE_QUAD_SEGMENTS))
        zones = list(shapely.buffer(self._barriers, grown, quad_segs=ZONE_QUAD_SEGMENTS))
        if blocked is not None and not blocked.is_empty:
            zones.append(shapely.buffer(blocked, grown, quad_segs=ZONE_QUAD_SEGMENTS))
            polylines = polylines + _rings(blocked)
        self._zone = shapely.union_all(zones) if zones else shapely.Polygon()
        shapely.prepare(self._zone)
        corners = [_corner_nodes(vertices, margin) for vertices in polylines]
        nodes = np.concatenate([c[0] for c in corners] or [np.empty((0, 2))])
        anchors = np.concatenate([c[1] for c in corners] or [np.empty((0, 3, 2))])
        clear = self._clear_points(nodes)
        self.nodes, self._corners = nodes[clear], anchors[clear]
        self.edges, self._lengths = self._visible_pairs()

    @property
    def nbytes(self) -> int:
        return int(self.nodes.nbytes + self.edges.nbytes + self._lengths.nbytes)

    def _clear_points(self, points: np.ndarray) -> np.ndarray:
        """Which points lie farther than the clearance from every primitive."""
        if not len(points) or self._zone.is_empty:
            return np.ones(len(points), dtype=bool)
        return ~shapely.intersects(self._zone, shapely.points(points))

    def _clear_segments(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Which segments keep farther than the clearance from every primitive."""
        if not len(starts) or self._zone.is_empty:
            return np.ones(len(starts), dtype=bool)
        return ~shapely.intersects(self._zone, shapely.linestrings(np.stack([starts, ends], axis=1)))

    def _visible_pairs(self):
        """The node pairs tangent at both ends (:func:`_tangent`) that keep the clearance, and their lengths."""
        nodes, corners, found = self.nodes, self._corners, []
        for first in range(0, len(nodes), PAIR_BLOCK):
            a, b = _pairs_from(first, len(nodes))
            if not len(a):
                continue
            tangent = _tangent(nodes[a], corners[a], nodes[b]) & _tangent(nodes[b], corners[b], nodes[a])
            a, b = a[tangent], b[tangent]
            clear = self._clear_segments(nodes[a], nodes[b])
            found.append(np.c_[a[clear], b[clear]])
        # (stored small: node indices as int32, lengths as float32 for the search; a path's length is
        # measured again from its vertices in float64)
        pairs = np.concatenate(found or [np.empty((0, 2), dtype=np.int64)]).astype(np.int32)
        return pairs, np.hypot(*(nodes[pairs[:, 1]] - nodes[pairs[:, 0]]).T).astype(np.float32)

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
        rows, cols, weights = [self.edges[:, 0]], [self.edges[:, 1]], [self._lengths.astype(float)]
        for index, point in enumerate(ends):  # the start is node k, the goal node k + 1
            tangent = np.flatnonzero(_tangent(self.nodes, self._corners, np.repeat(point[None], k, axis=0)))
            seen = tangent[self._clear_segments(np.repeat(point[None], len(tangent), axis=0), self.nodes[tangent])]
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
        points = np.concatenate([self.nodes, ends])[order[::-1]]
        return PlannedPath(points, float(np.sum(np.hypot(*np.diff(points, axis=0).T))))
