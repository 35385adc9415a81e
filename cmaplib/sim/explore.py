"""A controller that explores with the map it is building (beyond the paper: 4.2.8, 5.3, 6).

The paper's random controller finds constraints by chance; it says a
controller that uses the identified constraints and goes where the map is
unknown "should be able to develop an accurate map many times faster". This
module splits such a controller in two:

- :class:`Explorer`, the decisions. It is built from what the robot knows of
  itself (start, radius, the identifier's settings) and told only what the
  robot observes: its position after each move and each constrained point.
  It never sees the world.
- :class:`ExploringController`, the body: the shared stepping and contact
  models of :class:`~cmaplib.sim.controllers.Controller` executing the
  Explorer's moves in the simulated world.

The Explorer's strategy (docs/decisions.md, "The exploring controller"):

1. *Seek*: drive straight in a random direction until constrained.
2. *Trace*: follow the constraint, keeping it on the right, one contact per
   step: back off at 45 degrees, approach at 45 degrees, turning further
   toward the constraint while it is not met (it curves away). The spacing
   of contacts comes from the model: a point joins a primitive of ``n``
   points spaced ``s`` apart when the length term of Eq. (3) grows by less
   than alpha, ``beta s / (n (n + 1)) < alpha``; the next contact is placed at
   half that largest spacing, between ``alpha / beta`` and the robot's radius.
   A trace ends when a contact lands on a constraint already traced in the
   same direction.
3. *Travel*: on a grid of what the traced constraints enclose, go to the
   reachable cell farthest from everywhere the robot has been (its path and
   the constraints); where they do not enclose it yet, the same cell lies at
   the frontier, beyond what is known. A contact that is not on a traced constraint starts
   a new trace (an obstacle inside the room).
4. *Refine*, when no enclosed cell is a robot radius from everywhere it has
   been (an unseen obstacle would hold a disc of that radius in the
   configuration space, which the path cannot have entered): probe the gaps
   between consecutive contacts of a trace held by different primitives, by
   bisection (the line-to-arc transitions and corners the spacing skipped).
5. *Done* when every gap is probed.
"""

from __future__ import annotations

import heapq

import numpy as np
from scipy import ndimage

from ..compiled import kernel
from ..errors import InputError
from ..identify import ConstraintIdentifier
from ..primitives.kernels import point_segment_distance
from .controllers import Controller

__all__ = ["Explorer", "ExploringController", "SPACING_SAFETY", "GRID"]

#: Fraction of the largest spacing at which a contact still joins its primitive (Eq. 3) that the trace uses.
SPACING_SAFETY = 0.5
#: Largest turn of the constraint between two contacts of a trace [rad]: caps the spacing where it curves.
TURN_STEP = np.radians(20.0)
#: A gap between primitives along a trace is probed while longer than this many minimum spacings.
GAP_SPACINGS = 2.0
#: Probes of one gap (bisection steps) before it is left.
MAX_PROBES = 12
#: A probe starts this far off the traced constraint [m] and moves toward it.
PROBE_OFFSET = 0.15
#: A gap this close [m] is reached by straight moves; farther ones by the planner.
LOCAL_REACH = 1.0
#: Half the width of the constraint a contact reveals across the robot's motion [m] (planning).
BUMP_HALF_WIDTH = 0.1
#: Contacts in a row, each after less than STUCK_DISTANCE [m] of motion, or all within a planning cell of
#: their mean (a pocket narrower than the grid sees, bumped back and forth), before the robot seeks afresh.
STUCK_CONTACTS = 8
STUCK_DISTANCE = 0.02
#: Largest cell size of the Explorer's planning grid [m]; half the robot radius when that is smaller, so
#: that a door whose gap in the configuration space is a robot radius stays open on the grid.
GRID = 0.2
#: Slack around what is known when the planning grid has to grow [m, and a fraction of the known extent]:
#: it grows rarely, and the marks of what is known are kept between plans while it does not.
GROW_SLACK = 2.0
GROW_FRACTION = 0.25
#: A path planned at a contact starts by backing off this many planning cells the way the robot came.
BACK_OFF_CELLS = 1.5
#: A contact this close to a traced constraint [m] lies on it.
KNOWN_DISTANCE = 0.1
#: Trace length [m] behind the current contact that cannot close the trace (it is the constraint just traced).
RECENT_LENGTH = 2.0
#: Approach legs, each turned a further 45 degrees toward the constraint, before a trace gives up.
APPROACH_LEGS = 7
#: Turns of 45 degrees in a row without progress (once all the way round) before a trace is left.
STALL_TURNS = 8
#: Replans toward one target before it is given up as unreachable.
MAX_REPLANS = 4
#: Extra cost per cell of passing within CLEARANCE of a traced constraint (planning).
CLEARANCE = 0.3
CLEARANCE_COST = 4.0


def _unit(vector) -> np.ndarray:
    vector = np.asarray(vector, dtype=float)
    return vector / np.hypot(vector[0], vector[1])


def _rotate(vector, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]])


def _right(tangent) -> np.ndarray:
    """The normal toward the constraint for a trace that keeps it on the right."""
    return np.array([tangent[1], -tangent[0]])


class Explorer:
    """Where the exploring robot goes next, from what it knows only.

    The Explorer holds what the robot knows (the traced constraints, the
    planning map of where it has been) and its current phase, one small
    object per step of the strategy above that owns its own state: a
    :class:`_Seek`, :class:`_Trace`, :class:`_Travel`, :class:`_Refine` or
    :class:`_Done`. The phases answer ``next_move``, ``moved`` and
    ``contact`` and hand over to one another.

    Parameters
    ----------
    start : array_like, shape (2,)
        The robot's start position [m].
    robot_radius : float
        The robot's radius [m] (it knows its own size).
    identifier : ConstraintIdentifier
        The identifier it builds its map with (its alpha and beta set the
        trace's spacing); it is fed every constrained point.
    seed : int
        Seed of the random directions of the seek phase.
    max_spacing : float, optional
        Largest spacing of contacts along a trace [m]; the robot radius (or the
        minimum spacing, if larger) by default.

    Attributes
    ----------
    mode : {"seek", "trace", "travel", "refine", "done"}
        The current phase's name.
    traces : list of ndarray
        The contacts of each trace, in order.
    """

    def __init__(self, start, robot_radius: float, identifier: ConstraintIdentifier, seed: int = 0,
                 max_spacing: float | None = None):
        self.position = np.asarray(start, dtype=float).reshape(2).copy()
        self.robot_radius = float(robot_radius)
        self.identifier = identifier
        self.rng = np.random.default_rng(seed)
        self.min_spacing = SPACING_SAFETY * 2.0 * identifier.alpha / identifier.beta
        self.max_spacing = max(self.robot_radius, self.min_spacing) if max_spacing is None else float(max_spacing)
        if not self.min_spacing <= self.max_spacing:
            raise InputError("parameters", "max_spacing", self.max_spacing,
                             f"must be at least alpha / beta = {self.min_spacing}")
        self.phase = _Seek()
        self.traced = _TracedConstraints()
        self.known = _KnownMap(self.position, min(GRID, 0.5 * self.robot_radius))
        self.replans = 0  # replans toward the current target
        self.refined = False  # whether the refine phase has begun (it runs once)
        self.approach = np.array([1.0, 0.0])  # the motion into the last contact
        self.at_contact = False  # whether the robot is at a contact (not moved freely since)
        self.stuck = 0  # contacts in a row after less than STUCK_DISTANCE of motion
        self.recent = []  # the robot's positions at its last STUCK_CONTACTS contacts

    @property
    def mode(self) -> str:
        """The current phase's name."""
        return self.phase.name

    @property
    def traces(self) -> list[np.ndarray]:
        """The contacts of each finished trace, in order."""
        return self.traced.traces

    # -- the body asks, the Explorer answers -------------------------------------

    def next_move(self):
        """The next straight move: (unit direction, distance or None for 'until constrained'), or None when done."""
        return self.phase.next_move(self)

    def moved(self, position) -> None:
        """The move ended unconstrained at ``position``."""
        self._record_move(position)
        self.phase.moved(self)

    def contact(self, position, point, direction, path) -> None:
        """The move was constrained: the robot is at ``position`` and reports ``point``.

        ``path`` is the polyline travelled since the previous constrained point
        (the identifier's forced splits use it).
        """
        self._record_move(position, contact=True)
        point = np.asarray(point, dtype=float)
        direction = np.asarray(direction, dtype=float)
        self.identifier.partial_fit(point, direction, path)
        self.approach = direction
        # what blocked the robot is a constraint across its motion: the planner must go around it
        # (a trace records what it follows as traced segments instead)
        if not isinstance(self.phase, _Trace):
            across = BUMP_HALF_WIDTH * np.array([-direction[1], direction[0]])
            self.known.bumps.append((point - across, point + across))
        path = np.asarray(path, dtype=float)
        self.stuck = self.stuck + 1 if np.sum(np.hypot(*np.diff(path, axis=0).T)) < STUCK_DISTANCE else 0
        self.recent = self.recent[1 - STUCK_CONTACTS:] + [self.position]
        pocket = len(self.recent) == STUCK_CONTACTS and np.all(
            np.hypot(*(np.array(self.recent) - np.mean(self.recent, axis=0)).T) <= self.known.cell)
        probing = isinstance(self.phase, (_Trace, _Refine)) or getattr(self.phase, "then", None) is not None
        if (self.stuck >= STUCK_CONTACTS or pocket) and not probing:  # (a trace or a probe stays put on purpose)
            self.stuck, self.recent, self.phase = 0, [], _Seek()
            return
        self.phase.contact(self, point, direction)

    # -- what the phases share -------------------------------------------------------

    def _record_move(self, position, contact: bool = False) -> None:
        self.position = np.asarray(position, dtype=float).copy()
        self.at_contact = contact
        self.known.record(self.position)

    def _toward(self, xy):
        """The straight move to the point ``xy``; where the robot already is, the move after it."""
        offset = xy - self.position
        distance = float(np.hypot(offset[0], offset[1]))
        if distance > 1e-9:
            return offset / distance, distance
        self.moved(self.position)  # already there
        return self.next_move()

    def _explore_contact(self, point, direction) -> None:
        """A contact while exploring: on a traced constraint, plan again; elsewhere, trace what was met."""
        if self.traced.on(point):
            self._replan()
        else:
            trace = _Trace(point, direction)
            trace.spacing = self._model_spacing(point)
            self.phase = trace

    def _model_spacing(self, point, curvature: float = 0.0) -> float:
        """Half the largest spacing at which the next point still joins this point's primitive (Eq. 3)."""
        index = self.identifier.primitive_of(point)
        n = 1 if index is None else self.identifier.primitives_[index].n_points
        largest = SPACING_SAFETY * self.identifier.alpha * n * (n + 1) / self.identifier.beta
        if curvature > 0.0:  # where the constraint turns, at most TURN_STEP per contact
            largest = min(largest, TURN_STEP / curvature)
        return float(np.clip(largest, self.min_spacing, self.max_spacing))

    def _replan(self) -> None:
        self.replans += 1
        travel = self.phase if isinstance(self.phase, _Travel) else None
        if travel is not None and self.replans > MAX_REPLANS:
            self.known.given_up.append(travel.waypoints[-1])
        self._plan(keep_target=travel is not None and self.replans <= MAX_REPLANS)

    def _plan(self, keep_target: bool = False) -> None:
        """Choose the enclosed cell farthest from everywhere the robot has been, and a path to it.

        With ``keep_target`` (bumped on the way), only a new path to the same
        target, on the last plan's costs (:meth:`_KnownMap.detour`); a new
        target when there is none (:meth:`_start`: backing off first when at a contact).
        """
        if not keep_target:
            self.replans = 0
        start, lead = self._start()
        if keep_target and self.phase.waypoints:
            detour = self.known.detour(start, self.phase.waypoints[-1], self.traced)
            if detour is not None:
                self.phase = _Travel(lead + detour)
                return
        state = self.known.state(start, self.traced, targets=True)
        if state is None:  # no path yet
            self.phase = _Seek()
            return
        candidate = np.where(state.region, state.distance_known, -1.0)
        goal = np.unravel_index(int(np.argmax(candidate)), candidate.shape)
        if candidate[goal] < self.robot_radius and not state.enclosed:  # nowhere new in reach: look around
            self.phase = _Seek()
            return
        if candidate[goal] < self.robot_radius:
            if self.refined:
                self.phase = _Done()
            else:
                self._start_refine()
            return
        path = state.path(goal)
        self.phase = _Seek() if path is None else _Travel(lead + path)  # (out of a pocket at random)

    def _start(self):
        """Where a path starts, and the moves before it: at a contact, backing off the way the robot came.

        ``BACK_OFF_CELLS`` planning cells (at most a robot radius), not to its
        own cell's centre, which may lie beyond the constraint it touches.
        """
        if not self.at_contact:
            return self.position, []
        start = self.position - min(self.robot_radius, BACK_OFF_CELLS * self.known.cell) * self.approach
        return start, [start]

    def _travel_to(self, xy, then) -> bool:
        """Plan a path to the point ``xy``, to resume the phase ``then`` there; False if it is not reachable."""
        start, lead = self._start()
        state = self.known.state(start, self.traced)
        if state is None:
            return False
        goal = state.grid.cell(xy)
        if not state.grid.holds(goal) or not state.region[goal]:
            return False
        path = state.path(goal, from_region=True)
        if path is None:
            return False
        target = np.asarray(xy, dtype=float)
        self.phase = _Travel(lead + path + [target], then, target)
        return True

    def _start_refine(self) -> None:
        """List every gap: consecutive contacts of a trace held by different primitives, farther apart than GAP."""
        gap = GAP_SPACINGS * self.min_spacing
        gaps = []
        for trace in self.traced.traces:
            owners = [self.identifier.primitive_of(c) for c in trace]
            for i in range(len(trace) - 1):
                if owners[i] != owners[i + 1] and np.hypot(*(trace[i + 1] - trace[i])) > gap:
                    gaps.append((trace[i], trace[i + 1]))
        self.phase, self.refined = _Refine(gaps), True


class _Phase:
    """A phase of the Explorer's strategy: by default it explores on contact and does nothing on a free move."""

    name = ""

    def next_move(self, explorer):
        return None

    def moved(self, explorer) -> None:
        """(A free move changes nothing.)"""

    def contact(self, explorer, point, direction) -> None:
        explorer._explore_contact(point, direction)


class _Seek(_Phase):
    """Drive straight in a random direction (drawn when first asked) until constrained."""

    name = "seek"

    def __init__(self):
        self.direction = None

    def next_move(self, explorer):
        if self.direction is None:
            angle = explorer.rng.uniform(0.0, 2.0 * np.pi)
            self.direction = np.array([np.cos(angle), np.sin(angle)])
        return self.direction, None


class _Trace(_Phase):
    """Follow a constraint, keeping it on the right: back off at 45 degrees, approach in legs turning toward it.

    Attributes
    ----------
    contacts : list of ndarray
        The trace's contacts so far.
    length : float
        The traced length so far [m].
    tangent : ndarray
        The constraint's direction at the last contact.
    leg : int
        0 while backing off, then the number of the approach leg.
    heading : ndarray or None
        The approach leg's direction (each turned a further 45 degrees toward the constraint).
    spacing : float
        The distance to the next contact (``Explorer._model_spacing``) [m].
    curvature : float
        The turn per metre between the last two contacts [rad / m].
    """

    name = "trace"

    def __init__(self, point, direction):
        self.contacts = [point]
        self.length = 0.0
        # the approach direction is the best guess of the normal; the tangent keeps it on the right
        self.tangent = np.array([-direction[1], direction[0]])
        self.leg = 0
        self.heading = None
        self.curvature = 0.0
        self.spacing = 0.0
        self.turns = 0  # turns in a row without progress

    def next_move(self, explorer):
        normal = _right(self.tangent)
        if self.leg == 0:  # back off at 45 degrees
            return _unit(self.tangent - normal), self.spacing / np.sqrt(2.0)
        return self.heading, (self.spacing if self.leg == 1 else 0.5 * self.spacing)

    def moved(self, explorer) -> None:
        if self.leg == 0:
            self.leg, self.heading = 1, _unit(self.tangent + _right(self.tangent))
        elif self.leg < APPROACH_LEGS:
            self.leg += 1
            self.heading = _rotate(self.heading, -np.pi / 4)
        else:  # lost the constraint: look for it again
            explorer.traced.end(self.contacts)
            explorer.phase = _Seek()

    def contact(self, explorer, point, direction) -> None:
        previous = self.contacts[-1]
        offset = point - previous
        advance = float(np.hypot(offset[0], offset[1]))
        if advance < 0.5 * explorer.min_spacing:  # no progress: a corner ahead, turn along it
            self.tangent = _rotate(self.tangent, np.pi / 4)
            self.turns += 1
            if self.turns >= STALL_TURNS:  # (turned all the way round in place: a pocket, not a corner)
                explorer.traced.end(self.contacts)
                explorer.phase = _Seek()
                return
        else:
            self.turns = 0
            tangent = offset / advance
            turn = abs(float(np.arctan2(self.tangent[0] * tangent[1] - self.tangent[1] * tangent[0],
                                        self.tangent @ tangent)))
            self.curvature = turn / advance
            self.tangent = tangent
            closing = explorer.traced.closing(point, self.tangent, self.length)
            self.length = explorer.traced.add(previous, point, self.length)
            self.contacts.append(point)
            if closing is not None:
                self.length = explorer.traced.add(point, closing, self.length)
                explorer.traced.end(self.contacts)
                explorer._plan()
                return
        self.leg = 0
        self.spacing = explorer._model_spacing(point, self.curvature)


class _Travel(_Phase):
    """Follow waypoints on the planning grid; at the last, plan again, or resume the phase ``then``.

    Attributes
    ----------
    waypoints : list of ndarray
    then : _Refine or None
        The phase the travel serves (a probe's start), or None (exploring).
    target : ndarray or None
        Where the travel for ``then`` goes.
    """

    name = "travel"

    def __init__(self, waypoints, then=None, target=None):
        self.waypoints, self.then, self.target = waypoints, then, target

    def next_move(self, explorer):
        return explorer._toward(self.waypoints[0])

    def moved(self, explorer) -> None:
        self.waypoints.pop(0)
        if not self.waypoints:
            if self.then is not None:
                explorer.phase = self.then
            else:
                explorer._plan()

    def contact(self, explorer, point, direction) -> None:
        if self.then is None:
            explorer._explore_contact(point, direction)
            return
        # bumped on the way to a gap: plan again, or leave the gap
        explorer.replans += 1
        if explorer.replans > MAX_REPLANS or not explorer._travel_to(self.target, self.then):
            self.then.queue = []
            explorer.phase = self.then
            self.then.stack.pop()


class _Refine(_Phase):
    """Probe the gaps between primitives along the traces by bisection.

    Attributes
    ----------
    gaps : list of (ndarray, ndarray)
        The gaps not yet probed.
    stack : list of (ndarray, ndarray)
        The parts of the current gap still to bisect.
    queue : list of (kind, value, distance)
        The moves of the current probe: ``("point", xy, None)`` to get into
        place, ``("ray", direction, distance)`` the probe itself.
    probes : int
        Probes of the current gap.
    """

    name = "refine"

    def __init__(self, gaps):
        self.gaps, self.stack, self.queue, self.probes = gaps, [], [], 0

    def next_move(self, explorer):
        if not self.queue:
            self._next_probe(explorer)
            return explorer.next_move()
        kind, value, distance = self.queue[0]
        return (value, distance) if kind == "ray" else explorer._toward(value)

    def moved(self, explorer) -> None:
        kind, _, _ = self.queue.pop(0)
        if kind == "ray":  # the probe met nothing: leave this gap
            self.stack.pop()

    def contact(self, explorer, point, direction) -> None:
        if self.queue and self.queue[0][0] != "ray":
            self.queue = self.queue[-1:]  # blocked while getting into place: probe from here
            return
        # bisect the gap: keep the half whose ends are still held by different primitives
        self.queue = []
        p, q = self.stack.pop()
        if np.hypot(*(point - 0.5 * (p + q))) > np.hypot(*(q - p)):  # met something else on the way
            self.stack.append((p, q))
            return
        owner = explorer.identifier.primitive_of(point)
        if owner == explorer.identifier.primitive_of(p):
            self.stack.append((point, q))
        elif owner == explorer.identifier.primitive_of(q):
            self.stack.append((p, point))
        else:
            self.stack += [(point, q), (p, point)]

    def _next_probe(self, explorer) -> None:
        """Queue the moves that probe the middle of the current gap (bisection), or pick the nearest gap."""
        gap = GAP_SPACINGS * explorer.min_spacing
        while True:
            if not self.stack:
                if not self.gaps:
                    explorer.phase = _Done()
                    return
                middles = np.array([0.5 * (p + q) for p, q in self.gaps])
                nearest = int(np.argmin(np.hypot(*(middles - explorer.position).T)))
                self.stack, self.probes = [self.gaps.pop(nearest)], 0
            p, q = self.stack[-1]
            if np.hypot(*(q - p)) > gap and self.probes < MAX_PROBES:
                break
            self.stack.pop()
        self.probes += 1
        middle = 0.5 * (p + q)
        normal = _right(_unit(q - p))
        start = middle - PROBE_OFFSET * normal
        probe = ("ray", normal, 3.0 * PROBE_OFFSET)
        if np.hypot(*(start - explorer.position)) <= LOCAL_REACH:
            # back off the way the robot came to its last contact, then into place
            back = explorer.position - PROBE_OFFSET * explorer.approach
            self.queue = [("point", back, None), ("point", start, None), probe]
        elif explorer._travel_to(start, self):
            explorer.replans, self.queue = 0, [probe]
        else:
            self.stack.pop()


class _Done(_Phase):
    """Nothing is left to explore: no more moves."""

    name = "done"


class _TracedConstraints:
    """The constraints the traces followed: a segment between consecutive contacts, and each finished trace.

    Each segment keeps its trace's number and the trace's length at its
    start, so that a trace is not closed by the constraint it has just traced.
    """

    def __init__(self):
        self.a = np.empty((0, 2))
        self.b = np.empty((0, 2))
        self.trace = np.empty(0, dtype=int)
        self.along = np.empty(0)
        self.traces: list[np.ndarray] = []
        self.lo, self.hi = np.full(2, np.inf), np.full(2, -np.inf)  # the box of the segments

    def add(self, a, b, along: float) -> float:
        """Add the segment a-b of the current trace, at its length ``along``; return the length after it."""
        self.a = np.vstack([self.a, a])
        self.b = np.vstack([self.b, b])
        self.lo, self.hi = np.minimum(self.lo, np.minimum(a, b)), np.maximum(self.hi, np.maximum(a, b))
        self.trace = np.append(self.trace, len(self.traces))
        self.along = np.append(self.along, along)
        return along + float(np.hypot(*(b - a)))

    def end(self, contacts) -> None:
        """The current trace is finished with these contacts."""
        self.traces.append(np.array(contacts))

    def on(self, point) -> bool:
        """Whether ``point`` lies on a traced constraint (within ``KNOWN_DISTANCE``)."""
        if not len(self.a):
            return False
        return least_segment_distance(float(point[0]), float(point[1]), self.a, self.b) <= KNOWN_DISTANCE

    def closing(self, point, tangent, along: float):
        """The nearest point of an earlier traced constraint that ``point`` lies on, going the same way, or None."""
        if not len(self.a):
            return None
        current = len(self.traces)
        old = (self.trace != current) | (self.along < along - RECENT_LENGTH)
        old &= np.einsum("ij,j->i", self.b - self.a, tangent) > 0.0
        if not old.any():
            return None
        a, b = self.a[old], self.b[old]
        feet = _feet(point, a, b)
        distance = np.hypot(*(feet - point).T)
        nearest = int(np.argmin(distance))
        return None if distance[nearest] > KNOWN_DISTANCE else feet[nearest]


class _KnownMap:
    """What the robot knows for planning: where it has moved, what it bumped into, targets it gave up.

    The planning grid (cells of ``cell`` metres) covers all of it with a
    margin, and grows, with slack, only when something known falls outside
    it; while it does not, each layer marks only its segments added since
    the last plan (:class:`_Marks`).
    """

    def __init__(self, start, cell: float = GRID):
        self.cell = float(cell)
        self.moves: list[np.ndarray] = [np.array(start, dtype=float)]
        self._moves_array = np.empty((0, 2))  # the first rows of moves, as one array (see moved)
        self.bumps: list = []
        self.given_up: list[np.ndarray] = []
        self._marks = {layer: _Marks() for layer in ("traced", "bumps", "path", "given_up")}
        self.grid = None
        self._last = None  # the last full plan's state (its costs serve the detours until the next)
        self.lo = self.hi = self.moves[0]  # the box of the moves

    def record(self, position) -> None:
        self.moves.append(position.copy())
        self.lo, self.hi = np.minimum(self.lo, position), np.maximum(self.hi, position)

    def moved(self) -> np.ndarray:
        """Every position the robot has moved to, as one array (extended by the moves since the last call)."""
        if len(self._moves_array) < len(self.moves):
            self._moves_array = np.vstack([self._moves_array, np.array(self.moves[len(self._moves_array):])])
        return self._moves_array

    def _window(self, traced: _TracedConstraints, moves: np.ndarray) -> _Grid:
        """The part of the planning grid a plan sees: what is known (traced, moved) with a margin of 1 m.

        The grid itself (``self.grid``, which the marks are kept on) grows, with
        slack, only when that window would not fit in it.
        """
        lo, hi = self.lo, self.hi
        if len(traced.a):
            lo, hi = np.minimum(lo, traced.lo), np.maximum(hi, traced.hi)
        lo, hi = lo - _Grid.MARGIN, hi + _Grid.MARGIN
        if self.grid is None or not self.grid.covers(lo, hi):
            slack = GROW_SLACK + GROW_FRACTION * (hi - lo) if self.grid is not None else 0.0
            self.grid = _Grid(np.vstack([lo - slack, hi + slack]), self.cell)
        return self.grid.window(lo, hi)

    def _walls(self, window: _Grid, traced: _TracedConstraints, moves: np.ndarray):
        """The window's cells of the traced constraints and bumps, of the path, and of the targets given up."""
        grid, marks = self.grid, self._marks
        wall = marks["traced"].of(grid, len(traced.a), lambda k: (traced.a[k:], traced.b[k:]))
        wall = wall | marks["bumps"].of(grid, len(self.bumps), lambda k: _ends(self.bumps[k:]))
        path = marks["path"].of(grid, len(moves) - 1, lambda k: (moves[k:-1], moves[k + 1:]))
        given_up = marks["given_up"].of(grid, len(self.given_up), lambda k: (np.array(self.given_up[k:]),) * 2)
        return wall[window.slices], path[window.slices], given_up[window.slices]

    def state(self, position, traced: _TracedConstraints, targets: bool = False):
        """The planning state (:class:`_PlanState`) from the robot's position; None before it has moved.

        The free region is the part of the window enclosed by the traced
        constraints that holds most of the path; when they do not enclose it
        yet, it reaches the window's edge (1 m beyond everything known), so
        its farthest cell is a frontier. ``targets`` also computes each
        cell's distance to everywhere the robot has been (what a new target
        needs).
        """
        moves = self.moved()
        window = self._window(traced, moves)
        wall, path, given_up = self._walls(window, traced, moves)
        # the free region is the enclosed part holding most of the path (the robot touches the traced
        # constraints, and chords across a concave corner can put its own cell on their far side)
        labels, _ = ndimage.label(~wall)
        counts = np.bincount(labels[path & ~wall], minlength=2)
        counts[0] = 0
        region = labels == int(np.argmax(counts))
        if not region.any() or counts.max() == 0:
            return None
        robot = window.cell(position)
        here = robot
        if not region[robot]:  # the nearest cell of the region (in it, the robot's own cell is)
            _, (rows, cols) = ndimage.distance_transform_edt(~region, return_indices=True)
            here = (int(rows[robot]), int(cols[robot]))
        enclosed = not (region[0, :].any() or region[-1, :].any() or region[:, 0].any() or region[:, -1].any())
        clearance = ndimage.distance_transform_edt(~wall) * window.size
        cost = 1.0 + CLEARANCE_COST * np.clip(1.0 - clearance / CLEARANCE, 0.0, 1.0)
        distance_known = ndimage.distance_transform_edt(~(wall | path | given_up)) * window.size if targets else None
        self._last = _PlanState(window, robot, here, wall, region, cost, distance_known, enclosed)
        return self._last

    def detour(self, position, target, traced: _TracedConstraints):
        """Waypoints to ``target`` around what is known now, on the last full plan's costs; None if there is none.

        The cells of the constraints traced and bumped into since are closed;
        the costs near them are the last plan's (no full replanning per
        contact). None also when the window has changed since that plan.
        """
        last = self._last
        if last is None:
            return None
        moves = self.moved()
        window = self._window(traced, moves)
        if window.key != last.grid.key:
            return None
        wall, _, _ = self._walls(window, traced, moves)
        start, goal = window.cell(position), window.cell(target)
        if not window.holds(goal) or wall[goal]:
            return None
        cells = _path_off_walls(wall, last.cost, start, goal)
        return None if cells is None else window.waypoints(cells)


def _path_off_walls(wall, cost, start, goal):
    """:func:`grid_path` through every cell that is not a wall, from ``start`` (which may touch what it traced)."""
    passable = ~wall
    passable[start] = True
    return grid_path(passable, cost, start, goal)


class _PlanState:
    """One full plan's view of the grid: the robot's cell, the free region, costs, distances, enclosed or not."""

    def __init__(self, grid, robot, here, wall, region, cost, distance_known, enclosed):
        self.grid, self.robot, self.here, self.wall, self.region = grid, robot, here, wall, region
        self.cost, self.distance_known, self.enclosed = cost, distance_known, enclosed

    def path(self, goal, from_region: bool = False):
        """Waypoints of the least-cost path from the robot's cell to ``goal`` (:func:`grid_path`), or None.

        Through any cell not a wall, from the robot's own cell (which may lie
        outside the region: chords across a concave corner). When there is
        no such path the robot is in a pocket the walls on the grid close: a
        straight move to the region's nearest cell would cross one. Then,
        with ``from_region``, the path from that cell (a probe's approach
        bumps its way there), else None.
        """
        cells = _path_off_walls(self.wall, self.cost, self.robot, goal)
        if cells is None and from_region:
            cells = grid_path(self.region, self.cost, self.here, goal)
        return None if cells is None else self.grid.waypoints(cells)


def _ends(pairs) -> tuple:
    """The segments ``[(a, b), ...]`` as the arrays of their a and of their b."""
    pairs = np.array(pairs)
    return pairs[:, 0], pairs[:, 1]


class _Marks:
    """The cells of a growing list of segments on the planning grid, marking only the segments added since.

    ``of(grid, count, ends)`` equals ``grid.mark(*ends(0))`` for the first
    ``count`` segments (``ends(k)``: the a and b arrays of segments k
    onward): a cell is marked by its own segment alone, so the segments
    marked on an earlier call on a grid of the same origin and shape are
    not marked again.
    """

    def __init__(self):
        self._grid, self._count, self._mask = None, 0, None

    def of(self, grid, count: int, ends) -> np.ndarray:
        key = (tuple(grid.origin), grid.shape)
        if key != self._grid:
            self._grid, self._count, self._mask = key, 0, np.zeros(grid.shape, dtype=bool)
        if count > self._count:
            self._mask = self._mask | grid.mark(*ends(self._count))
            self._count = count
        return self._mask


class _Grid:
    """A planning grid over the bounding box of ``points`` with a margin of a robot's reach (1 m).

    A window of it (:meth:`window`) is a grid of its own cells in a box:
    its cells are the grid's, less an ``offset``.
    """

    MARGIN = 1.0

    def __init__(self, points, size: float):
        self.size = size
        self.origin = points.min(axis=0) - self.MARGIN
        self.shape = tuple((np.ceil((points.max(axis=0) + self.MARGIN - self.origin) / size)).astype(int) + 1)
        self.offset = np.zeros(2, dtype=int)
        self.slices = (slice(0, self.shape[0]), slice(0, self.shape[1]))

    @property
    def key(self) -> tuple:
        """What the grid's cells are: equal keys, the same cells."""
        return (tuple(self.origin), tuple(self.offset), self.shape)

    def _span(self, lo, hi):
        """The cells (of the whole grid, first and one past the last) of the box lo-hi."""
        first = np.floor((np.asarray(lo) - self.origin) / self.size).astype(int)
        return first, np.floor((np.asarray(hi) - self.origin) / self.size).astype(int) + 1

    def window(self, lo, hi) -> _Grid:
        """The grid's cells in the box lo-hi (which :meth:`covers` it), as a grid."""
        window = object.__new__(_Grid)
        first, last = self._span(lo, hi)
        window.size, window.origin = self.size, self.origin
        window.offset = self.offset + first
        window.shape = tuple(int(v) for v in last - first + 1)
        window.slices = tuple(slice(int(a), int(a) + n) for a, n in zip(first, window.shape))
        return window

    def cell(self, xy) -> tuple:
        i, j = np.floor((np.asarray(xy) - self.origin) / self.size).astype(int) - self.offset
        return int(i), int(j)

    def holds(self, cell) -> bool:
        return 0 <= cell[0] < self.shape[0] and 0 <= cell[1] < self.shape[1]

    def covers(self, lo, hi) -> bool:
        """Whether the box lo-hi lies inside the grid, a cell to spare."""
        first, last = self._span(lo, hi)
        return bool(np.all(first >= 1) and np.all(last < np.array(self.shape) - 1))

    def centre(self, cell) -> np.ndarray:
        return self.origin + (np.asarray(cell, dtype=float) + self.offset + 0.5) * self.size

    def mark(self, a, b) -> np.ndarray:
        """Cells touched by the segments a-b, sampled every half cell."""
        mask = np.zeros(self.shape, dtype=bool)
        if not len(a):
            return mask
        length = np.hypot(*(b - a).T)
        counts = np.maximum(1, np.ceil(2.0 * length / self.size).astype(int)) + 1
        which = np.repeat(np.arange(len(a)), counts)
        # np.linspace(0, 1, c) for each segment, in one go: k * (1 / (c - 1)), the last exactly 1
        ends = np.cumsum(counts)
        t = (np.arange(ends[-1]) - np.repeat(ends - counts, counts)) * np.repeat(1.0 / (counts - 1), counts)
        t[ends - 1] = 1.0
        xy = a[which] + t[:, None] * (b - a)[which]
        cells = np.floor((xy - self.origin) / self.size).astype(int) - self.offset
        inside = np.all((cells >= 0) & (cells < np.array(self.shape)), axis=1)  # (what lies beyond: not this grid's)
        mask[cells[inside, 0], cells[inside, 1]] = True
        return mask

    def waypoints(self, cells) -> list:
        """Waypoints (cell centres) along a path of cells, keeping only where the direction changes."""
        if len(cells) <= 2:
            return [self.centre(c) for c in cells]
        turn = np.any(np.diff(np.diff(cells, axis=0), axis=0) != 0, axis=1)
        keep = np.concatenate([[True], turn, [True]])
        return [self.centre(c) for c in cells[keep]]


#: The 8 steps from a cell to its neighbours, and each step's length in cells (``np.hypot`` of it).
_STEPS = ((0, 1), (1, -1), (1, 0), (1, 1), (0, -1), (-1, 1), (-1, 0), (-1, -1))
_STEP_LENGTH = np.array([np.hypot(di, dj) for di, dj in _STEPS])


def grid_path(passable, cost, source, goal):
    """The least-cost 8-connected path of cells from ``source`` to ``goal`` through ``passable`` cells (A*).

    A diagonal step needs both cells beside it passable (a wall marked as a
    diagonal chain of cells does not let a path through, nor does a path cut
    an obstacle's corner). An edge between neighbouring cells costs its length (1 or sqrt 2 cells)
    times the mean of its two cells' costs (each >= 1), so the octile
    distance is an admissible, consistent heuristic and the path's cost is
    the least, the cost Dijkstra's algorithm finds on the same graph
    (``tests/test_explore.py``). Returns the cells (k, 2), ``source`` first,
    or None when ``goal`` cannot be reached. The search stops at the goal:
    its cost grows with the area between the two, not with the grid.
    """
    cells = _grid_path(np.ascontiguousarray(passable, dtype=np.bool_), np.ascontiguousarray(cost, dtype=np.float64),
                       int(source[0]), int(source[1]), int(goal[0]), int(goal[1]),
                       np.array(_STEPS, dtype=np.int64), _STEP_LENGTH)
    return None if len(cells) == 0 else cells


@kernel
def _grid_path(passable, cost, si, sj, gi, gj, steps, lengths):
    height, width = passable.shape
    if not (0 <= si < height and 0 <= sj < width and 0 <= gi < height and 0 <= gj < width) or not passable[gi, gj]:
        return np.empty((0, 2), dtype=np.int64)
    size = height * width
    best = np.full(size, np.inf)
    parent = -np.ones(size, dtype=np.int64)
    done = np.zeros(size, dtype=np.bool_)
    source, goal = si * width + sj, gi * width + gj
    best[source] = 0.0
    heap = [(_octile(si, sj, gi, gj), 0.0, source)]
    while len(heap):
        _, g, node = heapq.heappop(heap)
        if done[node]:
            continue
        done[node] = True
        if node == goal:
            break
        i, j = node // width, node % width
        for k in range(steps.shape[0]):
            ni, nj = i + steps[k, 0], j + steps[k, 1]
            if not (0 <= ni < height and 0 <= nj < width) or not passable[ni, nj]:
                continue
            if ni != i and nj != j and not (passable[ni, j] and passable[i, nj]):
                continue  # (no corner cut: a diagonal step needs both cells beside it)
            other = ni * width + nj
            if done[other]:
                continue
            through = g + lengths[k] * 0.5 * (cost[i, j] + cost[ni, nj])
            if through < best[other]:
                best[other] = through
                parent[other] = node
                heapq.heappush(heap, (through + _octile(ni, nj, gi, gj), through, other))
    if not done[goal]:
        return np.empty((0, 2), dtype=np.int64)
    count, node = 1, goal
    while node != source:
        node = parent[node]
        count += 1
    cells = np.empty((count, 2), dtype=np.int64)
    node = goal
    for k in range(count - 1, -1, -1):
        cells[k, 0], cells[k, 1] = node // width, node % width
        node = parent[node]
    return cells


@kernel
def _octile(i, j, gi, gj):
    """The octile distance between two cells: a lower bound of the path cost, every cell costing >= 1."""
    di, dj = abs(gi - i), abs(gj - j)
    return float(max(di, dj) - min(di, dj)) + np.sqrt(2.0) * min(di, dj)


def _feet(point, a, b) -> np.ndarray:
    """The point of each segment a_i-b_i nearest to ``point`` (a zero-length segment is its end)."""
    delta = b - a
    length_sq = np.einsum("ij,ij->i", delta, delta)
    t = np.clip(np.einsum("ij,ij->i", point - a, delta) / np.where(length_sq > 0, length_sq, 1.0), 0.0, 1.0)
    return a + t[:, None] * delta


@kernel
def least_segment_distance(px, py, a, b):
    """The least distance from (px, py) to the segments a_i-b_i (``kernels.point_segment_distance``)."""
    least = np.inf
    for i in range(a.shape[0]):
        least = min(least, point_segment_distance((px, py), (a[i, 0], a[i, 1]), (b[i, 0] - a[i, 0], b[i, 1] - a[i, 1])))
    return least


class ExploringController(Controller):
    """The body that carries out an :class:`Explorer`'s moves (beyond the paper).

    Builds its own :class:`Explorer` from the start, the robot radius, the
    seed and the identifier's settings; the Explorer never receives the
    space. The stream ends early (``info["finished"]``) when the Explorer has
    nothing left to explore.

    Parameters
    ----------
    space, seed, step, contact_model, start, stepping
        As for :class:`~cmaplib.sim.controllers.Controller`.
    identifier : dict, optional
        Keyword arguments of the Explorer's :class:`ConstraintIdentifier`
        (the paper's settings by default); use the settings the stream will
        be identified with.
    max_spacing : float, optional
        See :class:`Explorer`.
    """

    name = "explore"

    def __init__(self, space, seed=0, step=0.01, contact_model="stepping", start=None,
                 stepping="raycast", identifier=None, max_spacing=None):
        super().__init__(space, seed, step, contact_model, start, stepping)
        self.explorer = Explorer(self.position.copy(), space.robot_radius,
                                 ConstraintIdentifier(**(identifier or {})), seed, max_spacing)

    def next_contact(self):
        path = [self.position.copy()]
        while True:
            move = self.explorer.next_move()
            if move is None:
                return None
            direction, distance = move
            max_steps = None if distance is None else max(1, int(round(distance / self.step)))
            _, constrained = self._move(direction, max_steps)
            path.append(self.position.copy())
            if constrained:
                point = self._contact_point(direction)
                path = np.array(path)
                self.explorer.contact(self.position.copy(), point, direction, path)
                return point, direction, path
            self.explorer.moved(self.position.copy())
