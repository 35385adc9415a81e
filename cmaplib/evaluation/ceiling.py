"""The coverage ceiling: the coverage (Eq. 9-10) that the constrained points themselves allow.

The coverage of the constraint between the points, where one primitive could
follow it: along each ring, the runs of pieces that points reached (a piece
no point reached cuts a run unless it is a short junction), each from its
first point to its last, and along a line or circle that several pieces
share (a join across a passage, Fig. 2), each grown by eps. It bounds the
coverage of every model whose primitives follow the constraint between their
own extreme points; no bound holds for every model (see
:func:`coverage_ceiling_percent`). docs/decisions.md ("Why the numbers
differ, measured") gives the reasons.
"""

from __future__ import annotations

import numpy as np
import shapely
import shapely.ops
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from .pieces import CIRCLE_TOLERANCE, JUNCTION_RADII, ConstraintPiece, _fit_circle, _groups, _pieces_of, assign_points
from .quality import constraint_samples

__all__ = ["ceiling_stretches", "coverage_ceiling_percent"]


def _substring(coords: np.ndarray, along: np.ndarray, start: float, stop: float) -> shapely.Geometry:
    """The polyline ``coords`` (cumulative lengths ``along``) from length ``start`` to ``stop`` (a Point if equal)."""
    def at(distance):
        i = min(max(int(np.searchsorted(along, distance, side="right")) - 1, 0), len(along) - 2)
        span = along[i + 1] - along[i]
        fraction = 0.0 if span == 0.0 else (distance - along[i]) / span
        return coords[i] + fraction * (coords[i + 1] - coords[i])

    if stop <= start:
        return shapely.Point(at(start))
    inner = coords[(along > start) & (along < stop)]
    return shapely.LineString(np.vstack([at(start), inner, at(stop)]))


def _cumulative(coords: np.ndarray) -> np.ndarray:
    return np.r_[0.0, np.cumsum(np.hypot(*np.diff(coords, axis=0).T))]


def _positions(piece: ConstraintPiece, points: np.ndarray) -> tuple[float, float, float, float]:
    """Along ``piece``: its extreme points' places; a closed piece's largest gap, where it starts and its length [m].

    A point's place is its nearest place on the piece (``line_locate_point``).
    The gap of a closed piece runs over its seam when that is the largest; an
    open piece's gap is nan (the ring's runs need only its extremes).
    """
    positions = np.sort(shapely.line_locate_point(piece.line, shapely.points(points)))
    if not piece.closed:
        return float(positions[0]), float(positions[-1]), np.nan, np.nan
    gaps = np.diff(np.r_[positions, positions[0] + _closed_coords(piece)[1][-1]])
    widest = int(np.argmax(gaps))
    return float(positions[0]), float(positions[-1]), float(positions[widest]), float(gaps[widest])


def _closed_coords(piece: ConstraintPiece) -> tuple[np.ndarray, np.ndarray]:
    """A closed piece's whole ring (its line stops at the vertex before its first) and the lengths along it [m]."""
    coords = np.asarray(piece.line.coords)
    coords = np.vstack([coords, coords[:1]])
    return coords, _cumulative(coords)


def _ring_coords(pieces, ring) -> np.ndarray:
    """The ring of ``pieces[ring]`` as one closed polyline, from the start of its first piece."""
    if len(ring) == 1 and pieces[ring[0]].closed:
        return _closed_coords(pieces[ring[0]])[0]
    return np.vstack([np.asarray(pieces[ring[0]].line.coords)]
                     + [np.asarray(pieces[j].line.coords)[1:] for j in ring[1:]])


def _ring_stretches(pieces, ring, found: dict, junction: float, allowance: float) -> list:
    """The stretches of one ring that the ceiling covers (see :func:`coverage_ceiling_percent`).

    ``found`` holds :func:`_positions` of each piece with points; ``junction``
    is the length below which a piece without points does not cut a run
    [m]; ``allowance`` grows each stretch at both ends, along the ring [m].
    """
    if not any(j in found for j in ring):
        return []
    coords = _ring_coords(pieces, ring)
    along = _cumulative(coords)
    total = float(along[-1])
    twice = np.vstack([coords, coords[1:]])  # so that a stretch may run over the ring's seam
    twice_along = _cumulative(twice)

    def stretch(start, stop):
        stop = min(stop, start + total)  # (the allowance never makes more than the ring)
        shift = np.floor(start / total) * total
        return _substring(twice, twice_along, start - shift, stop - shift)

    if len(ring) == 1 and pieces[ring[0]].closed:
        _, _, gap_start, gap = found[ring[0]]
        if gap <= total / 2:  # every gap is spanned by a primitive whose largest gap lies elsewhere
            return [shapely.LineString(coords)]
        return [stretch(gap_start + gap - allowance, gap_start + total + allowance)]
    lengths = np.array([pieces[j].line.length for j in ring])
    offsets = np.r_[0.0, np.cumsum(lengths)[:-1]]
    cuts = [j not in found and length >= junction for j, length in zip(ring, lengths)]
    if not any(cuts):
        return [shapely.LineString(coords)]
    first_cut, k = cuts.index(True), len(ring)
    stretches, run = [], []
    for step in range(1, k + 1):  # once round the ring from the piece after the first cut
        i = (first_cut + step) % k
        if not cuts[i]:
            unrolled = offsets[i] + (total if i <= first_cut else 0.0)
            if ring[i] in found:
                run.append(unrolled + np.array(found[ring[i]][:2]))
            continue
        if run:
            stretches.append(stretch(run[0][0] - allowance, run[-1][1] + allowance))
        run = []
    return stretches


def _families(pieces, eps: float, extent: float) -> list[tuple]:
    """Groups of two or more pieces on one line, or on one circle, within eps of each other.

    Returns ``("line", origin, direction, indices)`` and ``("circle", centre,
    radius, indices)``; two lines are one when their directions differ by less
    than eps over ``extent`` (the world's diagonal [m]) and their offsets by
    less than eps, two circles when their centres and radii differ by less than
    eps in all (L1, a centre's x and y and the radius). Near ones are chained.
    """
    lines, circles = [], []
    for j, piece in enumerate(pieces):
        coords = np.asarray(piece.line.coords)
        if piece.kind == "line":
            direction = coords[-1] - coords[0]
            heading = np.arctan2(direction[1], direction[0]) % np.pi
            if heading > np.pi - eps / extent:
                heading -= np.pi  # (a heading of nearly pi is one of nearly 0)
            normal = np.array([-np.sin(heading), np.cos(heading)])
            lines.append((heading, float(normal @ coords[0]), j))
        elif len(coords) >= 3:
            centre, radius, _ = _fit_circle(coords)
            circles.append((radius, centre, j))
    families = []
    for group in _chained(sorted(lines), lambda a, b: b[0] - a[0] < eps / extent):
        for family in _chained(sorted(group, key=lambda line: line[1]), lambda a, b: b[1] - a[1] < eps):
            if len(family) > 1:
                heading = family[0][0]
                direction = np.array([np.cos(heading), np.sin(heading)])
                normal = np.array([-direction[1], direction[0]])
                families.append(("line", family[0][1] * normal, direction, tuple(j for *_, j in family)))
    if circles:  # circles within eps of each other in (centre, radius), chained
        keys = np.array([[*centre, radius] for radius, centre, _ in circles])
        pairs = cKDTree(keys).query_pairs(eps, p=1, output_type="ndarray")
        graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(keys), len(keys)))
        count, label = connected_components(graph, directed=False)
        for family in np.split(np.argsort(label, kind="stable"), np.cumsum(np.bincount(label, minlength=count))[:-1]):
            if len(family) > 1:
                radius, centre, _ = circles[family[0]]
                families.append(("circle", centre, radius, tuple(circles[i][2] for i in family)))
    return families


#: Families of the spaces seen lately, by (id, eps).
_FAMILIES: dict[tuple, tuple] = {}


def _families_of(space, eps: float) -> list[tuple]:
    kept = _FAMILIES.get((id(space), eps))
    if kept is not None and kept[0] is space:
        return kept[1]
    minx, miny, maxx, maxy = space.constraints.bounds
    families = _families(_pieces_of(space)[0], eps, max(float(np.hypot(maxx - minx, maxy - miny)), eps))
    if len(_FAMILIES) >= 16:
        _FAMILIES.pop(next(iter(_FAMILIES)))
    _FAMILIES[(id(space), eps)] = (space, families)
    return families


def _chained(items: list, near) -> list[list]:
    """``items`` (sorted) cut where ``near(previous, next)`` fails."""
    groups = []
    for item in items:
        if groups and near(groups[-1][-1], item):
            groups[-1].append(item)
        else:
            groups.append([item])
    return groups


def _family_stretch(family: tuple, points: np.ndarray, allowance: float) -> shapely.Geometry:
    """What one primitive following a family's line or circle through ``points`` (theirs) can reach.

    A line: from the least to the greatest projection of the points, grown by
    ``allowance`` at both ends. A circle: the circle less the largest angular
    gap between the points when it is more than half a turn (an arc leaves out
    its own largest gap, 4.1.2), grown by ``allowance`` along it; else the
    whole circle.
    """
    if family[0] == "line":
        _, origin, direction, _ = family
        along = (points - origin) @ direction
        return shapely.LineString([origin + (along.min() - allowance) * direction,
                                   origin + (along.max() + allowance) * direction])
    _, centre, radius, _ = family
    angles = np.sort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
    gaps = np.diff(np.r_[angles, angles[0] + 2 * np.pi])
    widest = int(np.argmax(gaps))
    if gaps[widest] <= np.pi:
        start, sweep = 0.0, 2 * np.pi
    else:
        start = angles[(widest + 1) % len(angles)] - allowance / radius
        sweep = min(2 * np.pi - gaps[widest] + 2 * allowance / radius, 2 * np.pi)
    step = 2.0 * np.sqrt(2.0 * CIRCLE_TOLERANCE / 10.0 / radius)  # (chords within a tenth of CIRCLE_TOLERANCE)
    theta = start + np.linspace(0.0, sweep, max(2, int(np.ceil(sweep / step)) + 1))
    return shapely.LineString(centre + radius * np.c_[np.cos(theta), np.sin(theta)])


def ceiling_stretches(space, points, eps: float, assignment=None, memo=None) -> list:
    """The stretches whose Eq. (9) coverage is the ceiling, runs and families (:func:`coverage_ceiling_percent`).

    Parameters
    ----------
    space : ConfigurationSpace
    points : array_like, shape (n, 2)
    eps : float
        Eq. (9) [m]: two pieces within it of one line or circle are one family,
        and each stretch is grown by it at both ends.
    assignment : ndarray, optional
        :func:`assign_points` of these points.
    memo : dict, optional
        See :func:`coverage_ceiling_percent`.

    Returns
    -------
    list of shapely LineString
        The runs ring by ring, then the families' stretches.
    """
    pieces, rings = _pieces_of(space)
    memo = {} if memo is None else memo
    points = np.reshape(np.asarray(points, dtype=float), (-1, 2))
    if len(points) == 0:
        return []
    owner = assign_points(pieces, points) if assignment is None else assignment
    found = {}
    for j, index in _groups(owner):
        kept = memo.get(("positions", j))
        if kept is None or kept[0] != len(index):
            kept = memo[("positions", j)] = (len(index), _positions(pieces[j], points[index]))
        found[j] = kept[1]
    junction = JUNCTION_RADII * space.robot_radius
    stretches = [s for ring in rings for s in _ring_stretches(pieces, ring, found, junction, eps)]
    for family in _families_of(space, eps):
        reached = [j for j in family[-1] if j in found]
        if len(reached) > 1:  # (one reached piece of a family is its own run's)
            stretches.append(_family_stretch(family, points[np.isin(owner, reached)], eps))
    return stretches


def coverage_ceiling_percent(space, points, eps: float, samples=None, assignment=None, memo=None) -> float:
    """The coverage ceiling: Eq. (9)-(10) against the constraint one primitive could follow between the points [%].

    What is covered (:func:`ceiling_stretches`), each stretch grown by eps
    at both ends along the constraint, a sample covered when it lies within
    eps of a stretch (strictly, as Eq. 9):

    - *runs*: on each ring, a piece is reached when a point is assigned to
      it (:func:`assign_points`); a piece no point reached cuts the ring
      unless it is shorter than ``JUNCTION_RADII`` robot radii (the short
      junctions between two wall features: 0.003-0.31 m on nmah, none on
      aaai1994). Each run of pieces between cuts is covered from its first
      point's place (its nearest place on its piece) to its last, across the
      corners between its pieces; a ring with no cut is covered whole, but
      a closed piece (an island's ring) less its largest gap between points
      when that gap is more than half the ring;
    - *families*: on a line or circle that two or more reached pieces share
      (within eps), from the least to the greatest projection of their
      points (a circle: less its largest angular gap when that is more than
      half a turn).

    Why it bounds, and what: a primitive covers a sample only within eps of
    itself, and the library's primitives end where their extreme points
    project (4.1.1-4.1.3). The ceiling bounds every model of these points
    whose primitives each cover only samples within eps of (a) the
    constraint between the places of its own extreme points, across no cut,
    or (b) a line or circle that its points' pieces share, between its
    extreme projections on it;
    its ends may lie up to eps from those places along the constraint (the
    growth: a contact lies within one step, eps in the paper's setting, of
    the constraint). Such a primitive's span lies inside a run or a family's
    stretch: on a closed piece it leaves out its own largest gap, as the arc
    does (4.1.2), and a gap of more than half the ring is the largest of any
    points on both its sides. No smaller set bounds the class (a primitive
    of it holding all of a run's points may cover the run). No bound holds
    for every model of the library's primitives: the circle through three
    points can pass through any sample, and a primitive may span a piece no
    point reached. The greedy, refined and ground-truth models of the gap
    study's streams stay within it (tests/test_ceiling_bound.py).

    Parameters
    ----------
    space : ConfigurationSpace
    points : array_like, shape (n, 2)
    eps : float
        The coverage threshold of Eq. (9) [m].
    samples : ndarray, optional
        The coverage samples (``quality.constraint_samples`` by default).
    assignment : ndarray, optional
        :func:`assign_points` of these points.
    memo : dict, optional
        One per stream, kept across its prefixes: each piece's extreme
        points' places by the number of its points.
    """
    samples = constraint_samples(space.constraints) if samples is None else samples
    stretches = np.array(ceiling_stretches(space, points, eps, assignment, memo), dtype=object)
    if len(stretches) == 0:
        return 0.0
    sample_points = shapely.points(samples)
    # the pairs within eps (dwithin is <= eps), then Eq. (9)'s strict < eps on their distance
    sample, stretch = shapely.STRtree(stretches).query(sample_points, predicate="dwithin", distance=eps)
    covered = np.zeros(len(samples), dtype=bool)
    covered[sample[shapely.distance(sample_points[sample], stretches[stretch]) < eps]] = True
    return 100.0 * float(covered.mean())


