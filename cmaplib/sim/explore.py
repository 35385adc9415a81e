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
   half that largest spacing, between ``alpha / beta`` and 0.4 robot radii
   (``SPACING_RADII``; 0.4 radii everywhere when that is less), and at most
   ``2 eps + 0.03 l`` (``BOUNDARY_LOSS``; ``l`` the model's mean primitive
   length) where ``alpha / beta > 2 eps``: a boundary between primitives
   leaves the constraint between its two contacts, less eps at each,
   uncovered, and this keeps that below 3%.
   A trace ends when a contact lands on a constraint already traced in the
   same direction.
3. *Travel*: on a grid of what the traced constraints enclose (each traced
   chord walls off the cells on its obstacle side), go to the nearest
   reachable cell that is at least half as far from everywhere the robot
   has been (its path and the constraints) as the farthest such cell; where
   they do not enclose it yet, such cells lie at the frontier, beyond what
   is known. A contact that is not on a traced constraint starts a new
   trace (an obstacle inside the room).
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
from ..primitives.kernels import point_segment_distance, segment_parameter
from .controllers import Controller

__all__ = ["Explorer", "ExploringController", "SPACING_SAFETY", "BOUNDARY_LOSS", "GRID"]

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
#: Largest cell size of the Explorer's planning grid [m]; CELL_RADII robot radii when that is smaller, so that
#: the narrow doors of real buildings stay open on the grid (on Willow, r = 0.25 m, a quarter of the constraint
#: length lies beyond passages 0.08-0.1 m wide in the configuration space; docs/decisions.md).
GRID = 0.2
CELL_RADII = 0.2
#: Largest spacing of contacts along a trace, in robot radii (wider, a trace steps over such passages' mouths).
SPACING_RADII = 0.4
#: Largest share of the traced length that the boundaries between primitives may leave uncovered. Contacts ``s``
#: apart on either side of a boundary leave ``s - 2 eps`` of the constraint between them farther than eps from both
#: primitives; with primitives ``l`` long on average that is a share ``(s - 2 eps) / l``, so a trace keeps
#: ``s <= 2 eps + BOUNDARY_LOSS * l``, ``l`` the traced length over the model's primitives (docs/decisions.md,
#: "The boundaries' cap": at the finish l is 0.26 m on a window of Willow at alpha = eps = 0.01 m). Only where
#: alpha / beta > 2 eps (``Explorer.caps_boundaries``): at the paper's values Eq. (3)'s spacing does it.
BOUNDARY_LOSS = 0.03
#: The next target: the nearest cell (by path) at least this fraction of the farthest cell's distance from
#: everything known (and a robot radius) away from it.
TARGET_FRACTION = 0.5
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
        Largest spacing of contacts along a trace [m]; ``SPACING_RADII`` robot
        radii by default. Below the minimum spacing (``alpha / beta``, from
        Eq. 3) it is the minimum too: every contact that far from the last,
        closer than Eq. (3) asks for (a trace that steps farther steps over
        doors; where the constraint's pieces are short, as on a SLAM map's
        jagged walls, coverage needs it: docs/decisions.md).
    boundary_loss : float
        Largest share of the traced length that the boundaries between
        primitives may leave uncovered (``BOUNDARY_LOSS``, 0.03): contacts at
        most ``2 eps + boundary_loss * l`` apart, ``l`` the model's mean
        primitive length, where Eq. (3)'s least spacing ``alpha / beta`` is
        more than ``2 eps`` (at the paper's values it is ``2 eps``: no cap);
        ``inf`` turns the cap off (the spacing before it).

    Attributes
    ----------
    mode : {"seek", "trace", "travel", "refine", "done"}
        The current phase's name.
    traces : list of ndarray
        The contacts of each trace, in order.
    """

    def __init__(self, start, robot_radius: float, identifier: ConstraintIdentifier, seed: int = 0,
                 max_spacing: float | None = None, boundary_loss: float = BOUNDARY_LOSS):
        self.position = np.asarray(start, dtype=float).reshape(2).copy()
        self.robot_radius = float(robot_radius)
        self.identifier = identifier
        self.rng = np.random.default_rng(seed)
        self.min_spacing = SPACING_SAFETY * 2.0 * identifier.alpha / identifier.beta
        if max_spacing is None:
            max_spacing = SPACING_RADII * self.robot_radius
        self.max_spacing = float(max_spacing)
        if not (np.isfinite(self.max_spacing) and self.max_spacing > 0.0):
            raise InputError("parameters", "max_spacing", self.max_spacing, "must be a positive length [m]")
        self.min_spacing = min(self.min_spacing, self.max_spacing)
        self.boundary_loss = float(boundary_loss)
        if not self.boundary_loss > 0.0:
            raise InputError("parameters", "boundary_loss", boundary_loss, "must be a positive share (inf: off)")
        # the boundaries' cap binds where Eq. (3)'s least spacing leaves every boundary a gap (alpha / beta > 2 eps);
        # at or below it, Eq. (3)'s spacing is short where the primitives are (docs/decisions.md)
        self.caps_boundaries = bool(np.isfinite(self.boundary_loss)
                                    and identifier.alpha / identifier.beta > 2.0 * identifier.eps)
        self.phase = _Seek()
        self.traced = _TracedConstraints()
        self.known = _KnownMap(self.position, min(GRID, CELL_RADII * self.robot_radius))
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
        return min(float(np.clip(largest, self.min_spacing, self.max_spacing)), self._boundary_spacing())

    def _boundary_spacing(self) -> float:
        """The largest spacing at which boundaries leave at most ``boundary_loss`` of the constraint uncovered [m].

        ``2 eps + boundary_loss * l``, ``l`` the mean length of the model's
        primitives (the traced length over their number); infinite when the
        loss is (off), or when alpha / beta <= 2 eps (``caps_boundaries``).
        """
        if not self.caps_boundaries:
            return np.inf
        mean = self.traced.total / max(1, len(self.identifier.primitives_))
        return 2.0 * self.identifier.eps + self.boundary_loss * mean

    def _replan(self) -> None:
        self.replans += 1
        travel = self.phase if isinstance(self.phase, _Travel) else None
        if travel is not None and self.replans > MAX_REPLANS:
            self.known.given_up.append(travel.waypoints[-1])
        self._plan(keep_target=travel is not None and self.replans <= MAX_REPLANS)

    def _plan(self, keep_target: bool = False) -> None:
        """Choose a target (the nearest enclosed cell at least ``TARGET_FRACTION`` as far from everything known as the
        farthest), and a path to it.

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
        farthest, least = state.targets(self.robot_radius)
        if farthest < self.robot_radius and not state.enclosed:  # nowhere new in reach: look around
            self.phase = _Seek()
            return
        if farthest < self.robot_radius:
            if self.refined:
                self.phase = _Done()
            else:
                self._start_refine()
            return
        path = state.nearest(least)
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
        if advance < 0.5 * min(explorer.min_spacing, self.spacing):  # no progress: a corner ahead, turn along it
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
        self.total = 0.0  # the length of every segment [m]

    def add(self, a, b, along: float) -> float:
        """Add the segment a-b of the current trace, at its length ``along``; return the length after it."""
        self.a = np.vstack([self.a, a])
        self.b = np.vstack([self.b, b])
        self.lo, self.hi = np.minimum(self.lo, np.minimum(a, b)), np.maximum(self.hi, np.maximum(a, b))
        self.trace = np.append(self.trace, len(self.traces))
        self.along = np.append(self.along, along)
        length = float(np.hypot(*(b - a)))
        self.total += length
        return along + length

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
        distance, x, y = _closing_foot(float(point[0]), float(point[1]), float(tangent[0]), float(tangent[1]),
                                       self.a, self.b, self.trace, self.along, len(self.traces), along - RECENT_LENGTH)
        return None if distance > KNOWN_DISTANCE else np.array([x, y])


@kernel
def _closing_foot(px, py, tx, ty, a, b, trace, along, current, before):
    """The least distance from (px, py) to a segment going along (tx, ty), not of trace ``current`` after ``before``.

    Returns the distance and the segment's nearest point (the first such
    segment on ties); infinite when there is none.
    """
    least, fx, fy = np.inf, 0.0, 0.0
    for i in range(a.shape[0]):
        if trace[i] == current and along[i] >= before:
            continue  # (the constraint just traced)
        dx, dy = b[i, 0] - a[i, 0], b[i, 1] - a[i, 1]
        if dx * tx + dy * ty <= 0.0:
            continue  # (traced the other way: the opposite wall of a corridor)
        t = segment_parameter((px, py), (a[i, 0], a[i, 1]), (dx, dy))
        qx, qy = a[i, 0] + t * dx, a[i, 1] + t * dy
        distance = np.hypot(qx - px, qy - py)
        if distance < least:
            least, fx, fy = distance, qx, qy
    return least, fx, fy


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
        self._marks = {layer: _Marks() for layer in ("bumps", "path", "given_up")}
        self._marks["traced"] = _Marks(sided=True)
        self._clearance, self._distance = _Clearance(), _Distance()
        self._read = {}  # for each of them, the grid and the batches of each layer's cells it has read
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
        """The window's cells of the traced constraints and bumps, and of the path; every layer marked up to now.

        (The targets given up are read only as cells, by :class:`_Distance`.)
        """
        grid, marks = self.grid, self._marks
        wall = marks["traced"].of(grid, len(traced.a), lambda k: (traced.a[k:], traced.b[k:]))
        wall = wall | marks["bumps"].of(grid, len(self.bumps), lambda k: _ends(self.bumps[k:]))
        path = marks["path"].of(grid, len(moves) - 1, lambda k: (moves[k:-1], moves[k + 1:]))
        marks["given_up"].of(grid, len(self.given_up), lambda k: (np.array(self.given_up[k:]),) * 2)
        return wall[window.slices], path[window.slices]

    def _fresh(self, reader: str, layers) -> np.ndarray:
        """The cells (k, 2) the ``layers`` marked since ``reader`` last asked (all of them when the grid is new)."""
        key = self.grid.key
        grid, read = self._read.get(reader, (None, {}))
        if grid != key:
            read = {}
        batches = []
        for layer in layers:
            marks = self._marks[layer].batches
            batches += marks[read.get(layer, 0):]
            read[layer] = len(marks)
        self._read[reader] = (key, read)
        return np.concatenate(batches) if batches else np.empty((0, 2), dtype=np.int64)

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
        wall, path = self._walls(window, traced, moves)
        # the walls as the last plan saw them (travelling on, the robot often meets no new ones): its region
        # and costs stand
        walls = (window.key, self._marks["traced"].count, self._marks["bumps"].count)
        last = self._last if self._last is not None and self._last.walls == walls else None
        # the free region is the enclosed part holding most of the path (the robot touches the traced
        # constraints, and chords across a concave corner can put its own cell on their far side)
        robot = window.cell(position)
        region = _majority_region(wall, path, robot, None if last is None else last.region)
        if region is None:
            return None
        here = robot if region[robot] else nearest_cell(region, robot)  # (in the region, the robot's own cell)
        enclosed = not (region[0, :].any() or region[-1, :].any() or region[:, 0].any() or region[:, -1].any())
        cost = self._clearance.update(self.grid, self._fresh("clearance", ("traced", "bumps")))
        # (copied once: every path of this plan reads it)
        cost = np.ascontiguousarray(cost[window.slices]) if last is None else last.cost
        known = None
        if targets:
            known = self._distance.update(self.grid, self._fresh("distance", ("traced", "bumps", "path", "given_up")))
            known = known[window.slices]
        self._last = _PlanState(window, robot, here, wall, region, cost, known, enclosed, walls)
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
        wall, _ = self._walls(window, traced, moves)
        start, goal = window.cell(position), window.cell(target)
        if not window.holds(goal) or wall[goal]:
            return None
        cells = _path_off_walls(wall, last.cost, start, goal)
        return None if cells is None else window.waypoints(cells)


class _Clearance:
    """The planning cost of each cell of the grid, for passing near a wall; updated only where walls were added.

    A cell at distance ``d`` from the nearest wall cell (between cell
    centres) costs ``1 + CLEARANCE_COST * clip(1 - d / CLEARANCE, 0, 1)``:
    the largest cost any one wall cell gives it, so each new wall cell
    raises the cost of the cells within CLEARANCE of it (:func:`_stamp`), and
    the cost equals the one computed from a Euclidean distance transform of
    all the walls (``tests/test_explore.py``).
    """

    def __init__(self):
        self._grid, self.cost = None, None

    def update(self, grid, cells) -> np.ndarray:
        """The cost on the whole ``grid`` once the wall cells ``cells`` (k, 2) are added (all of them on a new grid)."""
        key = grid.key
        if key != self._grid:
            self._grid, self.cost = key, np.ones(grid.shape)
        if len(cells):
            _stamp(self.cost, cells, int(np.ceil(CLEARANCE / grid.size)), grid.size, CLEARANCE, CLEARANCE_COST)
        return self.cost


@kernel
def _stamp(cost, cells, reach, size, clearance, weight):
    """Raise the cost of each cell within ``clearance`` of one of ``cells`` to what that cell alone gives it."""
    height, width = cost.shape
    for k in range(cells.shape[0]):
        ci, cj = cells[k, 0], cells[k, 1]
        for i in range(max(0, ci - reach), min(height, ci + reach + 1)):
            for j in range(max(0, cj - reach), min(width, cj + reach + 1)):
                d = np.sqrt(float((i - ci) * (i - ci) + (j - cj) * (j - cj))) * size
                near = 1.0 - d / clearance
                if near > 0.0:
                    value = 1.0 + weight * min(near, 1.0)
                    if value > cost[i, j]:
                        cost[i, j] = value


class _Distance:
    """Each cell's squared distance [cells^2] to the nearest known cell, updated only where known cells were added.

    Known cells (walls, the path, targets given up) are only ever added
    while the grid stays, so distances only fall: each new known cell
    lowers them around it, as far as it is the nearest (:func:`_brushfire`:
    the nearest known cell is handed from cell to neighbouring cell; Lau,
    Sprunk and Burgard's dynamic brushfire, its lowering wave). Equal to a
    Euclidean distance transform but in rare cells, where it is larger by
    a fraction of a cell (``tests/test_explore.py`` measures it).
    """

    def __init__(self):
        self._grid, self.squared, self._site = None, None, None

    def update(self, grid, cells) -> np.ndarray:
        """The squared distances on the whole ``grid`` once the known cells ``cells`` (k, 2) are added."""
        key = grid.key
        if key != self._grid:
            self._grid = key
            self.squared = np.full(grid.shape, np.iinfo(np.int64).max, dtype=np.int64)
            self._site = np.zeros(grid.shape + (2,), dtype=np.int64)
        if len(cells):
            _brushfire(self.squared, self._site, cells, np.array(_STEPS, dtype=np.int64))
        return self.squared


@kernel
def _brushfire(squared, site, cells, steps):
    """Lower ``squared`` (and the nearest known cell ``site``) from the new known ``cells`` outward."""
    height, width = squared.shape
    heap = [(0, 0, 0)]
    heap.pop()
    for k in range(cells.shape[0]):
        i, j = cells[k, 0], cells[k, 1]
        if squared[i, j] != 0:  # (known already, or listed twice)
            squared[i, j] = 0
            site[i, j, 0], site[i, j, 1] = i, j
            heap.append((0, i, j))
    while len(heap):
        d, i, j = heapq.heappop(heap)
        if d != squared[i, j]:
            continue  # (lowered again since it was queued)
        si, sj = site[i, j, 0], site[i, j, 1]
        for k in range(steps.shape[0]):
            ni, nj = i + steps[k, 0], j + steps[k, 1]
            if not (0 <= ni < height and 0 <= nj < width):
                continue
            nd = (ni - si) * (ni - si) + (nj - sj) * (nj - sj)
            if nd < squared[ni, nj]:
                squared[ni, nj] = nd
                site[ni, nj, 0], site[ni, nj, 1] = si, sj
                heapq.heappush(heap, (nd, ni, nj))


def _majority_region(wall, path, seed, before=None):
    """The component of the cells that are not walls (4-connected) holding most of the ``path`` cells; None if none.

    Filled from ``seed`` first (:func:`_flood`, the robot's cell: its
    component is almost always that one, and a component holding more than
    half the path cells holds the most); all components labelled otherwise.
    ``before``: a component of the same walls (the last plan's region), which
    is the seed's component when it holds the seed (no fill needed then).
    """
    open_cells = ~wall
    if open_cells[seed]:
        region = before if before is not None and before[seed] else _flood(open_cells, seed[0], seed[1])
        if 2 * np.count_nonzero(region & path) > np.count_nonzero(path & open_cells):
            return region
    labels, _ = ndimage.label(open_cells)
    counts = np.bincount(labels[path], minlength=2)  # (a wall cell's label is 0)
    counts[0] = 0
    if counts.max() == 0:
        return None
    return labels == int(np.argmax(counts))


@kernel
def _flood(open_cells, si, sj):
    """The 4-connected component of ``open_cells`` that holds the cell (si, sj)."""
    height, width = open_cells.shape
    region = np.zeros((height, width), dtype=np.bool_)
    stack = np.empty(height * width, dtype=np.int32)
    region[si, sj] = True
    stack[0], top = si * width + sj, 1
    while top:
        top -= 1
        i, j = stack[top] // width, stack[top] % width
        for ni, nj in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= ni < height and 0 <= nj < width and open_cells[ni, nj] and not region[ni, nj]:
                region[ni, nj] = True
                stack[top] = ni * width + nj
                top += 1
    return region


def nearest_cell(mask, cell) -> tuple:
    """The ``mask`` cell nearest to ``cell`` (Euclidean, between centres), searched in boxes that grow around it.

    A cell found at distance ``d`` within a box reaching ``r`` cells each way
    is the nearest of all when ``d <= r``; the box doubles until it is, or
    holds the whole mask. Ties go to the first in row-major order. None when
    ``mask`` is empty.
    """
    height, width = mask.shape
    reach = 4
    while True:
        i0, j0 = max(0, cell[0] - reach), max(0, cell[1] - reach)
        box = mask[i0:cell[0] + reach + 1, j0:cell[1] + reach + 1]
        rows, cols = np.nonzero(box)
        whole = i0 == 0 and j0 == 0 and cell[0] + reach + 1 >= height and cell[1] + reach + 1 >= width
        if len(rows):
            squared = (rows + i0 - cell[0]) ** 2 + (cols + j0 - cell[1]) ** 2
            k = int(np.argmin(squared))
            if squared[k] <= reach * reach or whole:
                return int(rows[k] + i0), int(cols[k] + j0)
        elif whole:
            return None
        reach *= 2


def _path_off_walls(wall, cost, start, goal, targets=None, far=None):
    """:func:`grid_path` through every cell that is not a wall, from ``start`` (which may touch what it traced)."""
    passable = ~wall
    passable[start] = True
    return grid_path(passable, cost, start, goal, targets, far)


class _PlanState:
    """One full plan's view of the grid: the robot's cell, the free region, costs, distances, enclosed or not.

    ``known``: each cell's squared distance to everything known [cells^2]
    (:class:`_Distance`), when the plan looks for a target. ``walls``: what
    the walls were (the window, the segments of each wall layer marked).
    """

    def __init__(self, grid, robot, here, wall, region, cost, known, enclosed, walls=None):
        self.grid, self.robot, self.here, self.wall, self.region = grid, robot, here, wall, region
        self.cost, self.known, self.enclosed, self.walls = cost, known, enclosed, walls

    def targets(self, radius: float):
        """The region's farthest distance from everything known [m], and the least squared distance [cells^2] of a
        target: ``TARGET_FRACTION`` of the farthest, and ``radius``."""
        farthest_sq = _farthest(self.region, self.known)
        farthest = float(np.sqrt(farthest_sq)) * self.grid.size if farthest_sq >= 0 else -1.0
        threshold = max(radius, TARGET_FRACTION * farthest) / self.grid.size
        return farthest, threshold * threshold

    def nearest(self, least: float):
        """Waypoints of the least-cost path from the robot's cell to the nearest region cell at least ``least``
        [cells^2] from everything known, or None."""
        cells = _path_off_walls(self.wall, self.cost, self.robot, None, self.region, (self.known, least))
        return None if cells is None else self.grid.waypoints(cells)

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


@kernel
def _farthest(region, squared):
    """The largest of ``squared`` over the ``region`` cells; -1 when there are none."""
    farthest = -1
    for i in range(region.shape[0]):
        for j in range(region.shape[1]):
            if region[i, j] and squared[i, j] > farthest:
                farthest = squared[i, j]
    return farthest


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
    not marked again. ``batches`` holds the cells each call added, on the
    current grid (what :class:`_Clearance` and :class:`_Distance` update from).
    """

    def __init__(self, sided: bool = False):
        self._grid, self._count, self._mask, self._sided = None, 0, None, sided
        self.batches: list[np.ndarray] = []

    @property
    def count(self) -> int:
        """The number of segments marked on the current grid."""
        return self._count

    def of(self, grid, count: int, ends) -> np.ndarray:
        key = grid.key
        if key != self._grid:
            self._grid, self._count, self._mask, self.batches = key, 0, np.zeros(grid.shape, dtype=bool), []
        if count > self._count:
            cells = grid.cells(*ends(self._count), sided=self._sided)
            self._mask[cells[:, 0], cells[:, 1]] = True
            self.batches.append(cells)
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

    def mark(self, a, b, sided: bool = False) -> np.ndarray:
        """The mask of :meth:`cells`."""
        mask = np.zeros(self.shape, dtype=bool)
        cells = self.cells(a, b, sided)
        mask[cells[:, 0], cells[:, 1]] = True
        return mask

    def cells(self, a, b, sided: bool = False) -> np.ndarray:
        """Cells (k, 2) touched by the segments a-b, sampled every half cell; ``sided``: the cells on their right.

        With ``sided``, the segments are a trace's, the constraint on their
        right (the obstacle beyond it): the cells are those whose centre
        lies on that side, within a cell of the segment and of its ends
        (:func:`_cells_right`). That band of centres blocks a path of cells
        as the touched cells do, and leaves open every cell whose centre is
        on the free side: a passage between two traces stays open on the
        grid while it holds a 4-connected chain of cell centres (wider
        than a cell times ``|cos| + |sin|`` of its direction, at most 1.42
        cells), where the touched cells close passages up to two or three
        cells wide (``tests/test_explore.py``). Cells beyond the grid are
        left out (what lies there is not this grid's). Cells may repeat.
        """
        a, b = np.asarray(a, dtype=np.float64).reshape(-1, 2), np.asarray(b, dtype=np.float64).reshape(-1, 2)
        if not len(a):
            return np.empty((0, 2), dtype=np.int64)
        if sided:
            return _cells_right(np.ascontiguousarray(a), np.ascontiguousarray(b), self.origin.astype(np.float64),
                                self.offset.astype(np.int64), float(self.size), self.shape[0], self.shape[1])
        length = np.hypot(*(b - a).T)
        counts = np.maximum(1, np.ceil(2.0 * length / self.size).astype(int)) + 1
        which = np.repeat(np.arange(len(a)), counts)
        # np.linspace(0, 1, c) for each segment, in one go: k * (1 / (c - 1)), the last exactly 1
        ends = np.cumsum(counts)
        t = (np.arange(ends[-1]) - np.repeat(ends - counts, counts)) * np.repeat(1.0 / (counts - 1), counts)
        t[ends - 1] = 1.0
        xy = a[which] + t[:, None] * (b - a)[which]
        cells = np.floor((xy - self.origin) / self.size).astype(np.int64) - self.offset
        return cells[np.all((cells >= 0) & (cells < np.array(self.shape)), axis=1)]

    def waypoints(self, cells) -> list:
        """Waypoints (cell centres) along a path of cells, keeping only where the direction changes."""
        if len(cells) <= 2:
            return [self.centre(c) for c in cells]
        turn = np.any(np.diff(np.diff(cells, axis=0), axis=0) != 0, axis=1)
        keep = np.concatenate([[True], turn, [True]])
        return [self.centre(c) for c in cells[keep]]


@kernel
def _cells_right(a, b, origin, offset, size, height, width):
    """The cells whose centre lies right of a segment a_k-b_k, within a cell of it, beside it or a cell past an end."""
    found = np.empty((0, 2), dtype=np.int64)
    count = 0
    for k in range(a.shape[0]):
        dx, dy = b[k, 0] - a[k, 0], b[k, 1] - a[k, 1]
        length = np.sqrt(dx * dx + dy * dy)
        if length > 0.0:
            tx, ty = dx / length, dy / length
        else:
            tx, ty = 1.0, 0.0
        nx, ny = ty, -tx  # (the right-hand normal: toward the constraint)
        lo_x, hi_x = min(a[k, 0], b[k, 0]) - 2.0 * size, max(a[k, 0], b[k, 0]) + 2.0 * size
        lo_y, hi_y = min(a[k, 1], b[k, 1]) - 2.0 * size, max(a[k, 1], b[k, 1]) + 2.0 * size
        i0 = max(0, int(np.floor((lo_x - origin[0]) / size)) - offset[0])
        i1 = min(height - 1, int(np.floor((hi_x - origin[0]) / size)) - offset[0])
        j0 = max(0, int(np.floor((lo_y - origin[1]) / size)) - offset[1])
        j1 = min(width - 1, int(np.floor((hi_y - origin[1]) / size)) - offset[1])
        if i1 < i0 or j1 < j0:
            continue
        if count + (i1 - i0 + 1) * (j1 - j0 + 1) > found.shape[0]:
            grown = np.empty((2 * (count + (i1 - i0 + 1) * (j1 - j0 + 1)), 2), dtype=np.int64)
            grown[:count] = found[:count]
            found = grown
        for i in range(i0, i1 + 1):
            cx = origin[0] + (i + offset[0] + 0.5) * size - a[k, 0]
            for j in range(j0, j1 + 1):
                cy = origin[1] + (j + offset[1] + 0.5) * size - a[k, 1]
                across = cx * nx + cy * ny
                along = cx * tx + cy * ty
                if 0.0 <= across <= size and -size <= along <= length + size:
                    found[count, 0], found[count, 1] = i, j
                    count += 1
    return found[:count].copy()

#: The 8 steps from a cell to its neighbours, and each step's length in cells (``np.hypot`` of it).
_STEPS = ((0, 1), (1, -1), (1, 0), (1, 1), (0, -1), (-1, 1), (-1, 0), (-1, -1))
_STEP_LENGTH = np.array([np.hypot(di, dj) for di, dj in _STEPS])


def grid_path(passable, cost, source, goal, targets=None, far=None):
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

    With ``targets`` (a mask) and ``goal`` None: the least-cost path to the
    nearest of the target cells (Dijkstra's search, stopped at the first
    target it settles). ``far``, ``(values, least)``: only the target cells
    whose value is at least ``least`` (the same as the mask
    ``targets & (values >= least)``, without a pass over the grid to make it).
    """
    values, least = (np.zeros((0, 0), dtype=np.int64), 0) if far is None else far
    if goal is None:
        goal, heuristic = (-1, -1), False
        targets = np.ascontiguousarray(targets, dtype=np.bool_)
    else:
        heuristic, targets = True, np.zeros((0, 0), dtype=np.bool_)
    passable = np.ascontiguousarray(passable, dtype=np.bool_)
    best, parent, seen, done, search = _SEARCH.take(passable.size)
    cells = _grid_path(passable, np.ascontiguousarray(cost, dtype=np.float64),
                       int(source[0]), int(source[1]), int(goal[0]), int(goal[1]), targets, values, float(least),
                       heuristic, np.array(_STEPS, dtype=np.int64), _STEP_LENGTH, best, parent, seen, done, search)
    return None if len(cells) == 0 else cells


class _SearchSpace:
    """The per-cell arrays of :func:`grid_path`'s search, kept from one search to the next.

    Filling arrays the size of the grid would cost each search as much as
    a search over the whole grid; instead each search has a number, and a
    cell's entries belong to the search whose number its stamps (``seen``:
    a cost found, ``done``: settled) hold.
    """

    def __init__(self):
        self.search = 0
        self.best, self.parent = np.empty(0), np.empty(0, dtype=np.int64)
        self.seen, self.done = np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)

    def take(self, size: int):
        """Arrays of at least ``size`` cells, and the new search's number."""
        if size > len(self.best):
            self.best, self.parent = np.empty(size), np.empty(size, dtype=np.int64)
            self.seen, self.done = np.zeros(size, dtype=np.int64), np.zeros(size, dtype=np.int64)
        self.search += 1
        return self.best, self.parent, self.seen, self.done, self.search


_SEARCH = _SearchSpace()


@kernel
def _grid_path(passable, cost, si, sj, gi, gj, targets, values, least, heuristic, steps, lengths, best, parent, seen,
               done, search):
    height, width = passable.shape
    if not (0 <= si < height and 0 <= sj < width):
        return np.empty((0, 2), dtype=np.int64)
    if heuristic and not (0 <= gi < height and 0 <= gj < width and passable[gi, gj]):
        return np.empty((0, 2), dtype=np.int64)
    source, goal = si * width + sj, gi * width + gj
    best[source], parent[source], seen[source] = 0.0, -1, search
    heap = [(_octile(si, sj, gi, gj) if heuristic else 0.0, 0.0, source)]
    reached = -1
    while len(heap):
        _, g, node = heapq.heappop(heap)
        if done[node] == search:
            continue
        done[node] = search
        i, j = node // width, node % width
        if node == goal or (not heuristic and targets[i, j] and (values.shape[0] == 0 or values[i, j] >= least)):
            reached = node
            break
        for k in range(steps.shape[0]):
            ni, nj = i + steps[k, 0], j + steps[k, 1]
            if not (0 <= ni < height and 0 <= nj < width) or not passable[ni, nj]:
                continue
            if ni != i and nj != j and not (passable[ni, j] and passable[i, nj]):
                continue  # (no corner cut: a diagonal step needs both cells beside it)
            other = ni * width + nj
            if done[other] == search:
                continue
            through = g + lengths[k] * 0.5 * (cost[i, j] + cost[ni, nj])
            if seen[other] != search or through < best[other]:
                best[other], seen[other] = through, search
                parent[other] = node
                heapq.heappush(heap, (through + (_octile(ni, nj, gi, gj) if heuristic else 0.0), through, other))
    if reached < 0:
        return np.empty((0, 2), dtype=np.int64)
    count, node = 1, reached
    while node != source:
        node = parent[node]
        count += 1
    cells = np.empty((count, 2), dtype=np.int64)
    node = reached
    for k in range(count - 1, -1, -1):
        cells[k, 0], cells[k, 1] = node // width, node % width
        node = parent[node]
    return cells


@kernel
def _octile(i, j, gi, gj):
    """The octile distance between two cells: a lower bound of the path cost, every cell costing >= 1."""
    di, dj = abs(gi - i), abs(gj - j)
    return float(max(di, dj) - min(di, dj)) + np.sqrt(2.0) * min(di, dj)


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
    max_spacing, boundary_loss : float, optional
        See :class:`Explorer`.
    """

    name = "explore"

    def __init__(self, space, seed=0, step=0.01, contact_model="stepping", start=None,
                 stepping="raycast", identifier=None, max_spacing=None, boundary_loss=BOUNDARY_LOSS):
        super().__init__(space, seed, step, contact_model, start, stepping)
        self.explorer = Explorer(self.position.copy(), space.robot_radius,
                                 ConstraintIdentifier(**(identifier or {})), seed, max_spacing, boundary_loss)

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
