"""Laser scans to the constrained points the identifier takes (Section 2: a range sensor with a minimum distance).

Section 2 of the paper: "a range sensor could be used with minimum distance
requirement without changing the results presented here". :func:`scan_stream`
turns :class:`~cmaplib.formats.scans.Scan` records into a
:class:`~cmaplib.formats.stream.Stream` of points, directions and paths with
the meaning the bumper's streams give them, for a robot that keeps
``min_distance`` from what the laser sees.

The construction, one beam at a time
------------------------------------
``min_distance = 0``: each return is a constrained point (the obstacle's
boundary); its direction is the beam's unit vector and its path the beam,
from the laser to the return, which the laser saw free (the path of the
forced split, 4.2.4).

``min_distance = d > 0``: a robot driven along each beam from the laser is
stopped where its disc of radius ``d`` first touches what the laser saw: the
beam's constrained point is that first contact and its direction the beam's
(the motion, as a bumper contact's). Per scan:

1. **Runs.** Consecutive returns are joined when they are closer than the
   breakpoint distance ``gap`` (default: Borges and Aldon's adaptive rule,
   ``min(r_i, r_i+1) sin(dphi) / sin(lambda - dphi)``, lambda = 10 degrees:
   a wall seen at more than 10 degrees from its beams stays one run).
2. **Seen walls.** A chord between joined returns is a seen wall when it is
   straight: one of its two returns lies within ``straightness`` of the
   line through its own two neighbours (by default the scan's own, three
   standard deviations of its noise: a noisy laser's walls stay walls, a
   noise-free one's are straight to the float). A chord that is not (it cuts a
   corner between two beams) is replaced by the two walls that meet there,
   when both neighbouring chords are straight and their lines meet beyond
   both returns, inside the wedge between the two beams (the corner rebuilt:
   a convex corner then gives its arc of radius ``d``, a concave one its two
   parallel lines meeting); otherwise it is no wall but unknown.
3. **What is known free.** The beams, up to their returns (and, with
   ``max_range_policy="path"``, a beam without a return up to the
   maximum); each wedge between two beams whose chord is a seen wall or a
   rebuilt corner; each wedge between two beams without a return (the chord
   of their far ends borders the unknown); and each wedge beside a gap whose
   nearer return ends a straight run, out to the nearer range, less the
   run's straight continuation into the wedge (a wall may end anywhere
   between two beams): that line and the farther beam beyond it border the
   unknown. A beam beside any other wedge (a chord unknown, a beam not
   trusted, a gap beside a lone return) or beside the edge of the field of
   view borders the unknown.
4. **The point is kept** only when its disc of radius ``d`` lies in what is
   known free: at least ``d`` from that border (to ``CERTIFY_TOLERANCE``).
   Then, if the walls are straight between the returns joined and nothing
   that fits between two beams stands there, the point is exactly
   at distance ``d`` from the obstacles, on their free side: a point of the
   very constraint a bumper of radius ``d`` reports (noise-free, to 1e-14 m
   in aaai1994; ``tests/test_range_streams.py`` checks it to 1e-6 against a
   world's configuration space). On nmah's polygonised curves, where several
   vertices lie between two beams, 1 % of the points lie up to 3e-3 m off
   (a curve's deviations pass for the scan's noise; with
   ``straightness=1e-9``, 1 point in 10^5 up to 7e-4 m).
5. **Its path** is the segment from the laser to the point, less the
   stretch next to the laser along which the disc would reach the unknown
   (behind the laser, beyond a gap): from its start on, the disc touches
   nothing the scan did not see and no wall before the point, so the path
   lies in the free configuration space, as the forced split needs (the
   whole segment from the laser leaves it for 0.9 % of the paths in
   aaai1994, beside what lies outside the field of view).

Why this and not the boundary of the scan's buffered polyline sampled at
eps: each point is then a bumper contact in all but the bumper (a motion, a
point where it is stopped, the path it took), one per beam whatever ``d``,
so the options below (decimation, no-return beams, ordering) mean the same
for ``d = 0`` and ``d > 0``, and a scan gives at most a point a beam (the
buffered polyline sampled at eps, hundreds to thousands); the disc's
swept path is free by construction; and a polyline's corners cut between
beams, buffered, lie off the true constraint by up to the cut (centimetres
at a few metres), which the rebuilt corners and step 4 leave out. The
price: a contact whose disc reaches past the field of view or into the
unknown of a gap is left out (on the wandering robot with an 8 m laser,
half of the contacts in aaai1994 and 44 % in nmah, 42 % and 38 % with
``max_range_policy="path"``, most beside the field of view's edges; other
scans see those parts from elsewhere).
The one assumption the simulated worlds break: a wall of no thickness seen
edge-on, from within centimetres of its line, fits between two beams (one
scan in 300 of aaai1994 gave points up to 0.42 m off with ``"path"``;
none in 2000 others).
A wall seen from 2 m gives points on the line parallel to it at ``d``, a
convex corner points on the arc of radius ``d`` about it
(``tests/test_range_streams.py``). docs/sensor-model.md has the options.
"""

from __future__ import annotations

from functools import reduce

import numpy as np
import shapely

from ..errors import InputError
from ..paper import DEFAULTS
from ..parameters import Interval, check
from .stream import Stream

__all__ = ["scan_stream", "ORDERS", "DECIMATIONS", "MAX_RANGE_POLICIES", "BREAKPOINT_ANGLE", "CERTIFY_TOLERANCE",
           "STRAIGHTNESS_FLOOR", "NOISE_FACTOR"]

#: How the points are ordered: as scanned (scan after scan, beams in angle order), or shuffled with a seed.
ORDERS = ("scan", "shuffled")
#: What is kept: everything; every k-th scan; every k-th beam; the first point in each cell of side eps.
DECIMATIONS = ("none", "scans", "beams", "cell")
#: A beam without a return (range at or beyond the maximum): dropped, or a free-space path only.
MAX_RANGE_POLICIES = ("drop", "path")
#: Borges and Aldon's (2004) adaptive breakpoint angle lambda [rad]: the default ``gap`` rule.
BREAKPOINT_ANGLE = np.radians(10.0)
#: How much nearer than ``d`` to the unknown a kept point's disc may come: rounding only [m].
CERTIFY_TOLERANCE = 1e-9
#: The least ``straightness`` of a scan's own [m]: rounding only (noise-free returns are straight to 1e-14).
STRAIGHTNESS_FLOOR = 1e-9
#: A scan's own ``straightness``: this times the median change of the signed deviation between neighbouring
#: returns, three standard deviations of a deviation: 3 sqrt(1.5 / 5) / 0.674 (``_own_straightness``).
NOISE_FACTOR = 2.44

_NON_NEGATIVE = Interval(0.0)


def scan_stream(scans, *, min_distance: float = 0.0, eps: float = DEFAULTS["eps"], decimation: str = "none",
                every: int = 1, order: str = "scan", seed: int = 0, max_range_policy: str = "drop",
                gap: float | None = None, straightness: float | None = None, travelled=None,
                seen_free=None) -> Stream:
    """The stream of constrained points that ``scans`` give a robot keeping ``min_distance`` from obstacles.

    The construction is the module's (one point per beam at most: the return
    for ``d = 0``; for ``d > 0`` where a disc of radius ``d`` driven along the
    beam first touches what the scan saw, kept when the disc lies in what
    the scan knows is free).

    Parameters
    ----------
    scans : iterable of Scan
        In the order taken (a reader's lazy iterator will do).
    min_distance : float
        ``d`` [m]: 0, the obstacle boundary; > 0, the constraint on a robot
        that keeps ``d`` from obstacles (the disc's radius, for the bumper's
        constraint).
    eps : float
        The positioning uncertainty [m] (Eq. 2): the side of a cell for
        ``decimation="cell"``.
    decimation : {"none", "scans", "beams", "cell"}
        Every point; those of every ``every``-th scan (0, k, 2k, ...); of every
        ``every``-th beam of each scan (the scan's walls are still found from
        all its beams); or the first point (in scan order) in each cell of
        side ``eps`` of a grid anchored at the origin, over all scans.
    every : int
        The ``k`` of ``"scans"`` and ``"beams"``.
    order : {"scan", "shuffled"}
        As scanned (scan after scan, beams by angle), or shuffled by
        ``numpy.random.default_rng(seed)`` (uncorrelated, as the random
        controller's contacts).
    seed : int
        The shuffle's seed.
    max_range_policy : {"drop", "path"}
        A beam without a return (range at or beyond ``max_range``; one below
        ``min_range`` or 0 is never trusted): ``"drop"`` ignores it (it may be
        a return the laser missed, so the space along it is not taken as
        free); ``"path"`` takes it as free out to ``max_range``, a path and no
        point: for ``d = 0`` the beam joins the path of the next constrained
        point of the same scan (the last one for the scan's last beams) as
        ``laser, beam's end, laser, ..., point``, so that every path stays on
        the beams; for ``d > 0`` it widens what is known free (step 3) and its
        disc's first contact with a seen wall is a point like any other (its
        stretch alone shares no free point with another beam's path, so it
        joins none).
    gap : float, optional
        The largest distance between consecutive returns that are joined
        [m]; by default :data:`BREAKPOINT_ANGLE`'s adaptive rule.
    straightness : float, optional
        How far from straight [m] a chord's neighbour may lie for the chord
        to be a seen wall. By default each scan's own:
        :data:`NOISE_FACTOR` times the median deviation of its returns from
        their neighbours' chord, at least :data:`STRAIGHTNESS_FLOOR` (1e-9 m
        for a noise-free scan, about 4 cm for a laser of 1 cm noise); ``inf``
        takes every chord of joined returns as a wall (no corner rebuilt).
    travelled : array_like, shape (n_scans,), optional
        The distance travelled to each scan [m]; by default the length of the
        polyline through the scans' positions.
    seen_free : SeenFree, optional
        Beyond the paper: leave out the points that lie in a cell the whole
        log saw free (:class:`cmaplib.formats.occupancy.SeenFree`: what later
        beams passed through), before any cell decimation; counted in
        ``info["carved"]``.

    Returns
    -------
    Stream
        ``points`` and ``directions`` (n, 2); ``paths`` polylines (k, 2)
        from the laser; ``travelled`` the scan's for each point; ``info``
        the settings and counts: ``scans``, ``beams``, ``returns``, ``points``,
        ``uncertain`` (contacts left out by step 4), ``inside`` (scans whose
        laser was nearer than ``d`` to a seen wall: no contact from them),
        ``no_return_paths`` (folded into a path), ``lost_paths`` (no point to join) and
        ``carved`` (left out by ``seen_free``).

    Raises
    ------
    InputError
        For an option that is not one of its values, or a number out of range.
    """
    d = _number("min_distance", min_distance, _NON_NEGATIVE)
    eps = check("parameters", "eps", eps)
    for name, value, allowed in (("decimation", decimation, DECIMATIONS), ("order", order, ORDERS),
                                 ("max_range_policy", max_range_policy, MAX_RANGE_POLICIES)):
        if value not in allowed:
            raise InputError("parameters", name, value, f"must be one of {list(allowed)}")
    if not (isinstance(every, (int, np.integer)) and not isinstance(every, bool) and every > 0):
        raise InputError("parameters", "every", every, "must be a whole number > 0")
    if gap is not None:
        gap = _number("gap", gap, Interval(0.0, low_open=True, off=True))
    if straightness is not None:
        straightness = _number("straightness", straightness, Interval(0.0, off=True))
    if seen_free is not None and not callable(getattr(seen_free, "holds", None)):
        raise InputError("parameters", "seen_free", type(seen_free).__name__, "must be None or a SeenFree")
    scans = list(scans)
    if travelled is None:
        positions = np.array([scan.pose[:2] for scan in scans]).reshape(-1, 2)
        travelled = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(positions, axis=0).T))])[:len(scans)]
    travelled = np.asarray(travelled, dtype=float).reshape(-1)
    if len(travelled) != len(scans):
        raise InputError("parameters", "travelled", len(travelled), f"need one distance per scan ({len(scans)})")
    counts = dict.fromkeys(("scans", "beams", "returns", "uncertain", "inside", "no_return_paths", "lost_paths",
                            "carved"), 0)
    points, directions, paths, at = [], [], [], []
    cells: set = set()
    for index, scan in enumerate(scans):
        if decimation == "scans" and index % every:
            continue
        beams = _Beams(scan, max_range_policy == "path")
        kept = np.ones(len(beams.ranges), dtype=bool)
        if decimation == "beams":
            kept[np.arange(len(kept)) % every != 0] = False
        found, units, routes = _scan_points(beams, kept, d, gap, straightness, eps if decimation == "cell" else None,
                                            cells, max_range_policy == "path", counts, seen_free)
        points.append(found)
        directions.append(units)
        paths += routes
        at.append(np.full(len(found), travelled[index]))
    points = np.vstack(points) if points else np.empty((0, 2))
    directions = np.vstack(directions) if directions else np.empty((0, 2))
    at = np.concatenate(at) if at else np.empty(0)
    if order == "shuffled":
        permutation = np.random.default_rng(seed).permutation(len(points))
        points, directions, at = points[permutation], directions[permutation], at[permutation]
        paths = [paths[i] for i in permutation]
    info = {"source": "range sensor", "min_distance": d, "eps": eps, "decimation": decimation, "every": int(every),
            "order": order, "seed": seed, "max_range_policy": max_range_policy, "gap": gap,
            "straightness": straightness, "seen_free": seen_free is not None, **counts, "points": len(points)}
    return Stream(points, directions, tuple(paths), at, info)


def _number(name: str, value, constraint: Interval) -> float:
    if not constraint.admits(value):
        raise InputError("parameters", name, value, f"must be {constraint.describe()}")
    return float(value)


def _scan_points(beams, kept, d, gap, straightness, cell, cells, take_path, counts, seen_free=None):
    """One scan's constrained points, their directions and their paths (the module's construction).

    ``kept``: the beams that may give a point; ``cell``: the side of the
    decimation's cells (None: no cell decimation), ``cells`` those taken so
    far (updated); ``counts`` the stream's counts (updated); ``seen_free``
    the cells whose points are left out (None: none).
    """
    counts["scans"] += 1
    counts["beams"] += len(beams.ranges)
    counts["returns"] += int(beams.valid.sum())
    if len(beams.ranges) == 0:
        return np.empty((0, 2)), np.empty((0, 2)), []
    if d == 0.0:
        chosen = np.flatnonzero(beams.valid & kept)
        found, starts = beams.ends[chosen], np.repeat(beams.origin[None], len(chosen), axis=0)
        loose = np.flatnonzero(beams.no_return & kept) if take_path else np.empty(0, dtype=int)
    else:  # (a trusted beam without a return gives a contact too, where its disc meets a seen wall)
        walls = _seen(beams, gap, straightness)
        chosen = np.flatnonzero((beams.reach > 0.0) & (beams.valid | beams.no_return) & kept)
        chosen, contact, start, inside, uncertain = _contacts(beams, walls, chosen, d)
        counts["inside"] += inside
        counts["uncertain"] += uncertain
        found = beams.origin + contact[:, None] * beams.units[chosen]
        starts = beams.origin + start[:, None] * beams.units[chosen]
        loose = np.empty(0, dtype=int)
    if seen_free is not None and len(chosen):
        standing = np.flatnonzero(~seen_free.holds(found))
        counts["carved"] += len(chosen) - len(standing)
        chosen, found, starts = chosen[standing], found[standing], starts[standing]
    if cell is not None and len(chosen):
        first = _first_in_new_cells(found, cell, cells)
        chosen, found, starts = chosen[first], found[first], starts[first]
    if len(chosen) == 0:
        counts["lost_paths"] += len(loose)
        return np.empty((0, 2)), np.empty((0, 2)), []
    # d = 0: each beam without a return joins the path of the next point of the scan (laser, its end, laser)
    joined_to = np.minimum(np.searchsorted(chosen, loose), len(chosen) - 1)
    counts["no_return_paths"] += len(loose)
    routes = []
    for k in range(len(chosen)):
        route = [starts[k]]
        for j in loose[joined_to == k]:
            route += [beams.origin + beams.reach[j] * beams.units[j], beams.origin]
        routes.append(np.array(route + [found[k]]))
    return found, beams.units[chosen], routes


class _Beams:
    """One scan's beams in angle order, in the map frame.

    ``origin`` (2,); ``units`` (n, 2), each beam's direction; ``ranges``;
    ``valid`` (returns), ``no_return`` (at or beyond the maximum); ``ends``
    the returns' points (``Scan.endpoints``' arithmetic, so ``d = 0`` gives
    its very floats); ``reach`` how far each beam is known free (its range,
    ``max_range`` for a trusted no-return, 0 for any other); ``full`` whether
    the beams go round the whole circle (the last wedge closes on the first).
    """

    def __init__(self, scan, trust_no_return: bool):
        x, y, theta = scan.pose
        angles = np.asarray(scan.angles, dtype=float)
        by_angle = np.argsort(angles, kind="stable")
        angles, ranges = angles[by_angle], np.asarray(scan.ranges, dtype=float)[by_angle]
        bearing = theta + angles
        self.origin = np.array([x, y])
        self.units = np.column_stack([np.cos(bearing), np.sin(bearing)])
        self.ranges = ranges
        self.valid = np.asarray(scan.valid)[by_angle]
        self.no_return = ranges >= scan.max_range
        self.ends = np.column_stack([x + ranges * np.cos(bearing), y + ranges * np.sin(bearing)])
        self.reach = np.where(self.valid, ranges, np.where(self.no_return & trust_no_return, scan.max_range, 0.0))
        self.max_range = scan.max_range
        self.angles = angles
        self.full = len(angles) > 2 and angles[-1] - angles[0] + np.median(np.diff(angles)) >= 2.0 * np.pi - 1e-9


class _Walls:
    """What one scan saw: the seen walls and the border of the unknown, each as segments ``a``-``b`` [m]."""

    def __init__(self, seen_a, seen_b, unknown_a, unknown_b):
        self.seen_a, self.seen_b, self.unknown_a, self.unknown_b = seen_a, seen_b, unknown_a, unknown_b
        self.seen = _lines(seen_a, seen_b)
        self.unknown = _lines(unknown_a, unknown_b)


def _lines(a, b):
    return shapely.multilinestrings(np.stack([a, b], axis=1)) if len(a) else None


def _seen(beams: _Beams, gap: float | None, straightness: float) -> _Walls:
    """Steps 1-3 of the module's construction: the seen walls and the border of what is known free."""
    n = len(beams.ranges)
    p, r, valid = beams.ends, beams.ranges, beams.valid
    wedges = n if beams.full else n - 1  # wedge w lies between beam w and beam nxt[w]
    nxt = (np.arange(wedges) + 1) % n
    step = np.diff(beams.angles, append=beams.angles[0] + 2.0 * np.pi)[:wedges]  # each wedge's angle [rad]
    if gap is None:
        with np.errstate(invalid="ignore", divide="ignore"):
            limit = np.minimum(r[:wedges], r[nxt]) * np.sin(step) / np.sin(BREAKPOINT_ANGLE - step)
        limit = np.where(step < BREAKPOINT_ANGLE, limit, np.inf)
    else:
        limit = np.full(wedges, gap)
    joined = valid[:wedges] & valid[nxt] & (np.hypot(*(p[nxt] - p[:wedges]).T) <= limit)
    # each return's deviation from the line through its two neighbours, where both its chords are joined
    joined_after = np.zeros(n, dtype=bool)
    joined_after[:wedges] = joined
    joined_before = np.zeros(n, dtype=bool)
    joined_before[nxt] = joined
    previous, following = (np.arange(n) - 1) % n, (np.arange(n) + 1) % n
    span = p[following] - p[previous]
    with np.errstate(invalid="ignore", divide="ignore"):  # (signed: to which side of the chord it lies)
        signed = (span[:, 0] * (p[:, 1] - p[previous, 1]) - span[:, 1] * (p[:, 0] - p[previous, 0])) / np.hypot(*span.T)
    deviation = np.abs(signed)
    inner = joined_before & joined_after
    if straightness is None:
        straightness = _own_straightness(signed, inner)
    straight_at = inner & (deviation <= straightness)
    straight = joined & (straight_at[:wedges] | straight_at[nxt])
    free = straight.copy()
    seen_a, seen_b = list(p[:wedges][straight]), list(p[nxt][straight])
    for w in np.flatnonzero(joined & ~straight):
        corner = _corner(beams, w, nxt, straight, wedges)
        if corner is not None:
            free[w] = True
            seen_a += [p[w], corner]
            seen_b += [corner, p[nxt[w]]]
    far = beams.origin + beams.reach[:, None] * beams.units  # each beam's end, as far as it is known free
    # two neighbouring beams without a return (trusted ones): their wedge is free out to the maximum
    open_wedge = ~valid[:wedges] & ~valid[nxt] & (beams.reach[:wedges] > 0.0) & (beams.reach[nxt] > 0.0)
    free |= open_wedge
    unknown_a, unknown_b = list(far[:wedges][open_wedge]), list(far[nxt][open_wedge])  # (beyond the maximum)
    # a gap beside the end of a straight run: free out to the nearer return, less the run's straight
    # continuation into the wedge (a wall may end anywhere between two beams)
    for w in np.flatnonzero(~free & ~joined & (beams.reach[:wedges] > 0.0) & (beams.reach[nxt] > 0.0)):
        cut = _gap_cut(beams, w, nxt, straight, wedges)
        if cut is not None:
            free[w] = True
            near, other = (w, nxt[w]) if beams.reach[w] <= beams.reach[nxt[w]] else (nxt[w], w)
            unknown_a += [p[near], cut]
            unknown_b += [cut, far[other]]
    # and the border of the unknown: each beam, from the laser to as far as it is known free, beside a wedge
    # not known free or beside the edge of the field of view
    free_after = np.zeros(n, dtype=bool)
    free_after[:wedges] = free
    free_before = np.zeros(n, dtype=bool)
    free_before[nxt] = free
    border = np.flatnonzero(~(free_before & free_after) & (beams.reach > 0.0))
    unknown_a += [beams.origin] * len(border)
    unknown_b += list(far[border])
    segments = lambda points: np.array(points, dtype=float).reshape(-1, 2)  # noqa: E731
    return _Walls(segments(seen_a), segments(seen_b), segments(unknown_a), segments(unknown_b))


def _own_straightness(signed: np.ndarray, inner: np.ndarray) -> float:
    """A scan's own ``straightness`` [m]: three standard deviations of its returns' deviations from straight.

    The noise is told from the change of the signed deviation from one
    return to the next (a curved wall's deviations change little; a
    corner's are a few outliers the median ignores): with range noise of
    standard deviation s along a wall, a deviation has variance 1.5 s^2 and
    the change between neighbours 5 s^2, so three standard deviations of a
    deviation are :data:`NOISE_FACTOR` times the median of the changes.
    """
    pair = inner[:-1] & inner[1:]
    if not pair.any():
        return STRAIGHTNESS_FLOOR
    change = np.abs(np.diff(signed)[pair])
    change = change[np.isfinite(change)]
    return max(STRAIGHTNESS_FLOOR, NOISE_FACTOR * float(np.median(change))) if len(change) else STRAIGHTNESS_FLOOR


def _gap_cut(beams: _Beams, w: int, nxt: np.ndarray, straight: np.ndarray, wedges: int):
    """Where the known free part of the gap wedge ``w`` ends on its farther beam, or None (all unknown).

    The nearer beam's return must end a straight run (the chord on its other
    side straight): the wedge is then free out to the nearer range but for
    the run's straight continuation beyond the return; if that continuation
    enters the wedge (the wall comes toward the laser), it cuts the farther
    beam nearer than that range, and the free part ends there.
    """
    n = beams.ranges.size
    if beams.reach[w] <= beams.reach[nxt[w]]:
        near, other, side = w, nxt[w], w - 1  # the chord on the nearer beam's other side: wedge w - 1
        if side < 0:
            side = n - 1 if beams.full else None
        neighbour = None if side is None else side
    else:
        near, other, side = nxt[w], w, nxt[w]  # its other side: the wedge after it
        if side >= wedges:
            side = None
        neighbour = None if side is None else nxt[side]
    if side is None or not beams.valid[near] or not straight[side]:
        return None
    origin, p = beams.origin, beams.ends
    u = beams.units[other]
    heading = p[near] - p[neighbour]  # along the run, beyond its end
    back = origin - p[near]
    denominator = heading[0] * u[1] - heading[1] * u[0]
    if denominator != 0.0:  # p + beyond * heading = origin + at * u
        beyond = (back[0] * u[1] - back[1] * u[0]) / denominator
        at = (back[0] * heading[1] - back[1] * heading[0]) / denominator
        if beyond > 0.0 and 0.0 < at < beams.reach[near]:
            return origin + at * u
    return origin + beams.reach[near] * u


def _corner(beams: _Beams, i: int, nxt: np.ndarray, straight: np.ndarray, wedges: int):
    """The corner between returns i and i + 1 (wedge i): where the straight walls on each side meet, or None.

    The lines through the chords before and after (both straight) meet
    beyond each of the two returns, inside the wedge between their beams.
    """
    before, after = (i - 1) % beams.ranges.size, nxt[i]
    if not beams.full and (i == 0 or after >= wedges):
        return None
    if not (straight[before] and straight[after]):
        return None
    p = beams.ends
    a0, a1 = p[before], p[i]  # the wall before: through a0, a1
    b0, b1 = p[nxt[after]], p[after]  # the wall after: through b0, b1 (b1 the return beside the wedge)
    ea, eb = a1 - a0, b1 - b0
    denominator = ea[0] * eb[1] - ea[1] * eb[0]
    if denominator == 0.0:
        return None
    w = b0 - a0
    corner = a0 + ((w[0] * eb[1] - w[1] * eb[0]) / denominator) * ea
    if np.dot(corner - a1, ea) <= 0.0 or np.dot(corner - b1, eb) <= 0.0:
        return None  # not beyond both returns
    u0, u1, c = beams.units[i], beams.units[after], corner - beams.origin
    turn = u0[0] * u1[1] - u0[1] * u1[0]
    if (u0[0] * c[1] - u0[1] * c[0]) * turn <= 0.0 or (c[0] * u1[1] - c[1] * u1[0]) * turn <= 0.0:
        return None  # outside the wedge between the two beams
    return corner


def _contacts(beams: _Beams, walls: _Walls, candidates: np.ndarray, d: float):
    """Step 4: each candidate beam's first contact of the disc of radius ``d`` with the seen walls, if kept.

    Returns the beams kept; the distance along each to its contact [m];
    where its path starts [m] (after the last stretch along which the disc
    reaches the unknown: from there on it touches nothing the scan did not
    see); 1 if the laser was already nearer than ``d`` to a seen wall (then
    no contact); and how many contacts were left out (their disc reaches the unknown).
    """
    none = np.empty(0, dtype=int), np.empty(0), np.empty(0)
    if walls.seen is None or len(candidates) == 0:
        return (*none, 0, 0)
    if shapely.distance(shapely.points(beams.origin), walls.seen) < d - CERTIFY_TOLERANCE:
        return (*none, 1, 0)
    units = beams.units[candidates]
    contact = _first_entry(*_capsule_crossings(beams.origin, units, walls.seen_a, walls.seen_b, d))
    reached = contact <= beams.reach[candidates]
    candidates, contact, units = candidates[reached], contact[reached], units[reached]
    if walls.unknown is None or len(candidates) == 0:
        return candidates, contact, np.zeros(len(candidates)), 0, 0
    points = beams.origin + contact[:, None] * units
    clear = shapely.distance(shapely.points(points), walls.unknown) >= d - CERTIFY_TOLERANCE
    candidates, contact, units = candidates[clear], contact[clear], units[clear]
    _, leave = _capsule_crossings(beams.origin, units, walls.unknown_a, walls.unknown_b, d)
    start = np.where(leave <= contact[:, None] + CERTIFY_TOLERANCE, leave, 0.0)
    return candidates, contact, np.clip(np.nanmax(start, axis=1, initial=0.0), 0.0, contact), 0, int((~clear).sum())


def _capsule_crossings(origin, units, a, b, radius):
    """Where each ray's line ``origin + t u`` is within ``radius`` of each segment a-b: ``entry, leave`` [m].

    The line meets a convex capsule in an interval whose ends are the least
    and the greatest of its crossings of the two end circles
    (``|p + t u - c| = radius``: points in the capsule) and of the two sides
    (``n . (p + t u - a) = +-radius`` with the foot between a and b: points
    on its boundary). Arrays (rays, segments), nan where a line misses.
    """
    edge = b - a
    length = np.hypot(*edge.T)
    along = edge / np.where(length > 0.0, length, 1.0)[:, None]
    normal = np.column_stack([-along[:, 1], along[:, 0]])
    crossings = []
    with np.errstate(invalid="ignore", divide="ignore"):
        for centre in (a, b):
            w = origin - centre  # (k, 2)
            half = units @ w.T  # u . (p - c), (n, k)
            discriminant = half * half - (np.einsum("ij,ij->i", w, w) - radius * radius)
            root = np.sqrt(np.where(discriminant >= 0.0, discriminant, np.nan))
            crossings += [-half - root, -half + root]
        w = origin - a
        offset, rate = np.einsum("ij,ij->i", w, normal), units @ normal.T  # n . (p - a) (k,), n . u (n, k)
        foot0, foot_rate = np.einsum("ij,ij->i", w, along), units @ along.T
        for side in (radius, -radius):
            t = (side - offset) / rate
            foot = foot0 + t * foot_rate
            crossings.append(np.where((foot >= 0.0) & (foot <= length), t, np.nan))
    return reduce(np.fmin, crossings), reduce(np.fmax, crossings)


def _first_entry(entry, leave) -> np.ndarray:
    """The least t >= 0 at which each ray enters a capsule ahead of it (inf if none) [m].

    A capsule is entered ahead when its interval starts at t >= 0 (to
    ``CERTIFY_TOLERANCE``) and ends beyond 0: a laser on a capsule's boundary,
    beamed away from it, is not stopped.
    """
    with np.errstate(invalid="ignore"):
        ahead = (entry >= -CERTIFY_TOLERANCE) & (leave > CERTIFY_TOLERANCE)
    return np.where(ahead, np.maximum(entry, 0.0), np.inf).min(axis=1, initial=np.inf)


def _first_in_new_cells(found: np.ndarray, eps: float, cells: set) -> np.ndarray:
    """Indices of the points of ``found`` that are the first in a cell of side ``eps`` not in ``cells``
    (which they join): the grid is anchored at the origin, cell ``floor(x / eps), floor(y / eps)``."""
    keys = np.floor(found / eps).astype(np.int64)
    first = []
    for i, key in enumerate(map(tuple, keys.tolist())):
        if key not in cells:
            cells.add(key)
            first.append(i)
    return np.array(first, dtype=int)
