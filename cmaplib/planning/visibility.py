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
primitive (it crosses no edge of the barriers grown by a little more than
the clearance, filed in a grid: :mod:`cmaplib.planning.crossing`) and touches
each node's corner (the reduced visibility graph: only such edges lie on
shortest paths). A query joins one end to the nodes it sees and searches
from it (A*, :mod:`cmaplib.planning.search`, compiled; scipy's Dijkstra is
its oracle in the tests) to the first node the other end sees. Polylines
of arcs and cubics are taken within a quarter of the clearance of the
curve, so that the nodes on their bends approximate the tangent points and
the path hugs a curve within that.

What the planner assumes: the map's primitives are all the constraints. A
gap between two primitives (a map below 100% coverage) is free to it
unless ``gap`` closes it: ends of different primitives nearer than ``gap``
count as joined, a barrier between them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from ..errors import InputError
from .crossing import EdgeGrid, ring_vertices
from .search import candidate_count, shortest_path, visible_edges

__all__ = ["PlannedPath", "VisibilityPlanner", "barrier_lines", "MARGIN_FACTOR"]

#: The nodes' offset from the primitives over the clearance (and the curves' polyline tolerance).
MARGIN_FACTOR = 1.1
#: The tolerance of the curves' planning polylines, a fraction of the clearance.
CURVE_TOLERANCE = 0.25
#: Bends of a polyline sharper than this get nodes [rad]; straighter ones are never a shortest path's corner.
LEAST_TURN = 1e-6
#: Segments per quarter circle of the grown barriers' round caps (each grown to keep its chords outside).
ZONE_QUAD_SEGMENTS = 4


@dataclass(frozen=True)
class PlannedPath:
    """A path for the robot's centre: its vertices from the start to the goal [m] and its length [m]."""

    points: np.ndarray
    length: float

    @property
    def geometry(self) -> shapely.LineString:
        return shapely.linestrings(self.points)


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
        What a query reads, in memory: the nodes and their corners (float64),
        the graph (compressed rows of both directions of each edge, int32) and
        the crossing test's grid of the zone's edges (:class:`cmaplib.planning.crossing.EdgeGrid`).
    """

    def __init__(self, primitives, *, clearance: float, gap: float = 0.0, blocked=None):
        if not (np.isfinite(clearance) and clearance > 0):
            raise InputError("parameters", "clearance", clearance, "must be a finite number > 0 [m]")
        if not (np.isfinite(gap) and gap >= 0):
            raise InputError("parameters", "gap", gap, "must be a finite number >= 0 [m]")
        self.clearance, self.gap = float(clearance), float(gap)
        tolerance = CURVE_TOLERANCE * self.clearance
        margin = MARGIN_FACTOR * self.clearance + tolerance
        polylines = [np.asarray(p, dtype=float).reshape(-1, 2) if isinstance(p, np.ndarray) else _polyline(p, tolerance)
                     for p in primitives]
        barriers = barrier_lines(polylines, self.gap)
        # where a path may not go: the barriers grown by the clearance, as polygons whose every chord lies
        # outside the true round caps (so a path that avoids them keeps the clearance), its edges filed for the tests
        grown = self.clearance / np.cos(np.pi / (4 * ZONE_QUAD_SEGMENTS))
        zones = list(shapely.buffer(barriers, grown, quad_segs=ZONE_QUAD_SEGMENTS))
        if blocked is not None and not blocked.is_empty:
            zones.append(shapely.buffer(blocked, grown, quad_segs=ZONE_QUAD_SEGMENTS))
            polylines = polylines + ring_vertices(blocked)
        self._zone = EdgeGrid(shapely.union_all(zones) if zones else shapely.Polygon())
        corners = [_corner_nodes(vertices, margin) for vertices in polylines]
        nodes = np.concatenate([c[0] for c in corners] or [np.empty((0, 2))])
        anchors = np.concatenate([c[1] for c in corners] or [np.empty((0, 3, 2))])
        clear = self._clear_points(nodes)
        self.nodes, self._corners = np.ascontiguousarray(nodes[clear]), np.ascontiguousarray(anchors[clear])
        self._graph = self._visible_graph()

    @property
    def edges(self) -> np.ndarray:
        indptr, indices = self._graph
        rows = np.repeat(np.arange(len(self.nodes)), np.diff(indptr))
        keep = rows < indices
        return np.c_[rows[keep], indices[keep]].astype(np.int32)

    @property
    def nbytes(self) -> int:
        return int(self.nodes.nbytes + self._corners.nbytes + sum(a.nbytes for a in self._graph) + self._zone.nbytes)

    def _clear_points(self, points: np.ndarray) -> np.ndarray:
        """Which points lie farther than the clearance from every primitive."""
        return ~self._zone.inside(points)

    def _clear_segments(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Which segments keep farther than the clearance from every primitive (both ends outside the zone)."""
        return ~self._zone.blocked(starts, ends)

    def _visible_graph(self) -> tuple[np.ndarray, np.ndarray]:
        """The node pairs tangent at both ends whose segment keeps the clearance, as compressed rows.

        Both directions of each edge (a node's neighbours are ``indices[indptr[i]:indptr[i + 1]]``), int32;
        the search measures each edge's length from its nodes.
        """
        a, b = visible_edges(self.nodes, self._corners, *self._zone.grid())
        rows, cols = np.r_[a, b], np.r_[b, a]
        order = np.lexsort((cols, rows))
        indptr = np.searchsorted(rows[order], np.arange(len(self.nodes) + 1)).astype(np.int32)
        return indptr, cols[order].astype(np.int32)

    def plan(self, start, goal) -> PlannedPath | None:
        """The shortest path from ``start`` to ``goal`` through the graph; None when the graph has none.

        The end with fewer nodes tangent to it joins every one it sees; A* from it
        (:func:`cmaplib.planning.search.shortest_path`) stops at the first node the other end sees.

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
        backward = candidate_count(self.nodes, self._corners, ends[1]) < candidate_count(self.nodes, self._corners,
                                                                                          ends[0])
        source, target = ends[::-1] if backward else ends
        order = shortest_path(self.nodes, self._corners, *self._graph, *source, *target, *self._zone.grid())
        if not len(order):
            return None
        points = np.concatenate([[source], self.nodes[order], [target]])
        points = points[::-1] if backward else points
        return PlannedPath(points, float(np.sum(np.hypot(*np.diff(points, axis=0).T))))
