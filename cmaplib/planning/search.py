"""The planner's compiled steps: the reduced visibility graph's edges, and A* from a point to a point through it.

A node sits a margin off a corner of the map (:mod:`cmaplib.planning.visibility`);
a segment from a node is *tangent* there when the corner's vertex and its two
neighbours all lie on one side of it (or on it): only such segments lie on a
shortest path, which bends around a corner with the constraint inside the
turn. The graph keeps the node pairs tangent at both ends whose segment is
clear (:mod:`cmaplib.planning.crossing`); a query joins the start to the
nodes tangent to it (each segment tested when the search comes to it), and
A* (the straight distance to the goal, a consistent heuristic) settles nodes
in order of the shortest path's length through them: the first settled node
whose segment to the goal is tangent there and clear ends the shortest path
(every later one is no shorter).
"""

from __future__ import annotations

import heapq
import math

import numpy as np

from ..compiled import kernel
from .crossing import segment_blocked

__all__ = ["tangent", "visible_edges", "shortest_path"]

#: The relative tolerance of the tangency test's side (a corner within it lies on the segment's line).
TANGENT_TOLERANCE = 1e-12


@kernel
def tangent(nodes, corners, i, tx, ty):
    """Whether the segment from node ``i`` to (tx, ty) leaves the node's corner on one side (a tangent there).

    ``corners[i]`` holds the corner's vertex and the vertices before and after it (the vertex itself where
    there is none).
    """
    dx, dy = tx - nodes[i, 0], ty - nodes[i, 1]
    scale = TANGENT_TOLERANCE * max(abs(dx) + abs(dy), 1.0)
    left = right = True
    for c in range(3):
        cross = dx * (corners[i, c, 1] - nodes[i, 1]) - dy * (corners[i, c, 0] - nodes[i, 0])
        left = left and cross >= -scale
        right = right and cross <= scale
    return left or right


@kernel
def visible_edges(nodes, corners, edges, starts, items, x0, y0, cell, nx, ny):
    """The node pairs (i < j) tangent at both ends whose segment is clear: arrays of i and of j."""
    found = np.empty((max(4 * nodes.shape[0], 16), 2), dtype=np.int64)
    n = 0
    for i in range(nodes.shape[0]):
        for j in range(i + 1, nodes.shape[0]):
            if not (tangent(nodes, corners, i, nodes[j, 0], nodes[j, 1])
                    and tangent(nodes, corners, j, nodes[i, 0], nodes[i, 1])):
                continue
            if segment_blocked(nodes[i, 0], nodes[i, 1], nodes[j, 0], nodes[j, 1], edges, starts, items, x0, y0,
                               cell, nx, ny):
                continue
            if n == found.shape[0]:
                grown = np.empty((2 * n, 2), dtype=np.int64)
                grown[:n] = found
                found = grown
            found[n, 0], found[n, 1] = i, j
            n += 1
    return found[:n, 0].copy(), found[:n, 1].copy()


@kernel
def _candidate_count(nodes, corners, px, py):
    count = 0
    for i in range(nodes.shape[0]):
        if tangent(nodes, corners, i, px, py):
            count += 1
    return count


@kernel
def shortest_path(nodes, corners, indptr, indices, sx, sy, tx, ty, edges, starts, items, x0, y0, cell,
                  nx, ny):
    """The nodes of the shortest path from (sx, sy) to (tx, ty), the start's end first; empty when none.

    A* with the straight distance to (tx, ty): the start's segments to the
    nodes tangent to it enter the queue untested, and each is tested when it
    comes first (a blocked one is dropped: the node may still be reached
    through others); the nodes are settled until one sees (tx, ty), its
    segment tangent at the node and clear. Ties in the queue's order fall
    to the smaller length so far, then the smaller node.
    """
    k = nodes.shape[0]
    best = np.full(k, np.inf)
    parent = np.full(k, -1, dtype=np.int64)
    done = np.zeros(k, dtype=np.bool_)
    heap = [(0.0, 0.0, np.int64(-1), False)]
    heap.pop()
    for i in range(k):  # (each straight from the start, tested when it comes first: lazily)
        if tangent(nodes, corners, i, sx, sy):
            g = math.hypot(nodes[i, 0] - sx, nodes[i, 1] - sy)
            heapq.heappush(heap, (g + math.hypot(nodes[i, 0] - tx, nodes[i, 1] - ty), g, np.int64(i), True))
    reached = -1
    while len(heap):
        _, g, i, straight = heapq.heappop(heap)
        if done[i]:
            continue
        if straight:
            if segment_blocked(sx, sy, nodes[i, 0], nodes[i, 1], edges, starts, items, x0, y0, cell, nx, ny):
                continue
            best[i], parent[i] = g, -1
        done[i] = True
        if tangent(nodes, corners, i, tx, ty) and not segment_blocked(nodes[i, 0], nodes[i, 1], tx, ty, edges, starts,
                                                                       items, x0, y0, cell, nx, ny):
            reached = i
            break
        for e in range(indptr[i], indptr[i + 1]):
            j = indices[e]
            if done[j]:
                continue
            through = g + math.hypot(nodes[j, 0] - nodes[i, 0], nodes[j, 1] - nodes[i, 1])
            if through < best[j]:
                best[j], parent[j] = through, i
                heapq.heappush(heap, (through + math.hypot(nodes[j, 0] - tx, nodes[j, 1] - ty), through, np.int64(j),
                                      False))
    if reached < 0:
        return np.empty(0, dtype=np.int64)
    count, i = 1, reached
    while parent[i] >= 0:
        i = parent[i]
        count += 1
    order = np.empty(count, dtype=np.int64)
    i = reached
    for at in range(count - 1, -1, -1):
        order[at] = i
        i = parent[i]
    return order


def candidate_count(nodes, corners, point) -> int:
    """How many nodes a segment from ``point`` is tangent at (the cost of joining it to the graph)."""
    return int(_candidate_count(nodes, corners, float(point[0]), float(point[1])))
