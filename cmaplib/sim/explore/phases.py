"""The phases of the Explorer's strategy, each owning its state; they call the Explorer's public methods only.

:class:`Seek`, :class:`Trace`, :class:`Travel`, :class:`Refine` and
:class:`Done` answer ``next_move``, ``moved`` and ``contact`` and hand over
to one another (the strategy: :mod:`cmaplib.sim.explore`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["Phase", "Seek", "Trace", "Travel", "Refine", "Done", "GoTo", "Probe", "MAX_REPLANS", "STALL_TURNS",
           "GAP_SPACINGS"]

#: A gap between primitives along a trace is probed while longer than this many minimum spacings.
GAP_SPACINGS = 2.0
#: Probes of one gap (bisection steps) before it is left.
MAX_PROBES = 12
#: A probe starts this far off the traced constraint [m] and moves toward it.
PROBE_OFFSET = 0.15
#: A gap this close [m] is reached by straight moves; farther ones by the planner.
LOCAL_REACH = 1.0
#: Approach legs, each turned a further 45 degrees toward the constraint, before a trace gives up.
APPROACH_LEGS = 7
#: Turns of 45 degrees in a row without progress (once all the way round) before a trace is left.
STALL_TURNS = 8
#: Replans toward one target before it is given up as unreachable.
MAX_REPLANS = 4


def _unit(vector) -> np.ndarray:
    vector = np.asarray(vector, dtype=float)
    return vector / np.hypot(vector[0], vector[1])


def _rotate(vector, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]])


def _right(tangent) -> np.ndarray:
    """The normal toward the constraint for a trace that keeps it on the right."""
    return np.array([tangent[1], -tangent[0]])


class GoTo(NamedTuple):
    """A move of a probe into place: straight to the point ``xy``."""

    xy: np.ndarray


class Probe(NamedTuple):
    """The probe itself: a move along ``direction`` for at most ``distance`` [m], to meet the constraint."""

    direction: np.ndarray
    distance: float


class Phase:
    """A phase of the Explorer's strategy: by default it explores on contact and does nothing on a free move.

    Attributes
    ----------
    name : str
        The phase's name (``Explorer.mode``).
    marks_bumps : bool
        Whether a contact in this phase is a bump the planner must go around
        (a trace records what it follows as traced segments instead).
    stays_put : bool
        Whether the phase bumps in place on purpose (a trace, a probe), so
        that contacts in a row without motion do not mean the robot is stuck.
    """

    name = ""
    marks_bumps = True
    stays_put = False

    def next_move(self, explorer):
        return None

    def moved(self, explorer) -> None:
        """(A free move changes nothing.)"""

    def contact(self, explorer, point, direction) -> None:
        explorer.explore_contact(point, direction)


class Seek(Phase):
    """Drive straight in a random direction (drawn when first asked) until constrained."""

    name = "seek"

    def __init__(self):
        self.direction = None

    def next_move(self, explorer):
        if self.direction is None:
            angle = explorer.rng.uniform(0.0, 2.0 * np.pi)
            self.direction = np.array([np.cos(angle), np.sin(angle)])
        return self.direction, None


class Trace(Phase):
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
        The distance to the next contact (``Explorer.spacing_at``) [m].
    curvature : float
        The turn per metre between the last two contacts [rad / m].
    """

    name = "trace"
    marks_bumps = False
    stays_put = True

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
            explorer.phase = Seek()

    def contact(self, explorer, point, direction) -> None:
        previous = self.contacts[-1]
        offset = point - previous
        advance = float(np.hypot(offset[0], offset[1]))
        if advance < 0.5 * min(explorer.min_spacing, self.spacing):  # no progress: a corner ahead, turn along it
            self.tangent = _rotate(self.tangent, np.pi / 4)
            self.turns += 1
            if self.turns >= STALL_TURNS:  # (turned all the way round in place: a pocket, not a corner)
                explorer.traced.end(self.contacts)
                explorer.phase = Seek()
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
                explorer.plan()
                return
        self.leg = 0
        self.spacing = explorer.spacing_at(point, self.curvature)


class Travel(Phase):
    """Follow waypoints on the planning grid; at the last, plan again, or resume the phase ``resume``.

    Attributes
    ----------
    waypoints : list of ndarray
    resume : Refine or None
        The phase the travel serves (a probe's start), resumed at the last
        waypoint, or None (exploring).
    target : ndarray or None
        Where the travel for ``resume`` goes.
    """

    name = "travel"

    def __init__(self, waypoints, resume=None, target=None):
        self.waypoints, self.resume, self.target = waypoints, resume, target

    @property
    def stays_put(self) -> bool:
        """A travel to a probe's start bumps on purpose; an exploring one does not."""
        return self.resume is not None

    def next_move(self, explorer):
        return explorer.toward(self.waypoints[0])

    def moved(self, explorer) -> None:
        self.waypoints.pop(0)
        if not self.waypoints:
            if self.resume is not None:
                explorer.phase = self.resume
            else:
                explorer.plan()

    def contact(self, explorer, point, direction) -> None:
        if self.resume is None:
            explorer.explore_contact(point, direction)
            return
        # bumped on the way to a gap: plan again, or leave the gap
        explorer.replans += 1
        if explorer.replans > MAX_REPLANS or not explorer.travel_to(self.target, self.resume):
            self.resume.abandon_gap()
            explorer.phase = self.resume


class Refine(Phase):
    """Probe the gaps between primitives along the traces by bisection.

    Attributes
    ----------
    gaps : list of (ndarray, ndarray)
        The gaps not yet probed.
    stack : list of (ndarray, ndarray)
        The parts of the current gap still to bisect.
    queue : list of GoTo or Probe
        The moves of the current probe: :class:`GoTo` moves to get into
        place, then the :class:`Probe` itself.
    probes : int
        Probes of the current gap.
    """

    name = "refine"
    stays_put = True

    def __init__(self, gaps):
        self.gaps, self.stack, self.queue, self.probes = gaps, [], [], 0

    def next_move(self, explorer):
        if not self.queue:
            self._next_probe(explorer)
            return explorer.next_move()
        move = self.queue[0]
        return (move.direction, move.distance) if isinstance(move, Probe) else explorer.toward(move.xy)

    def moved(self, explorer) -> None:
        if isinstance(self.queue.pop(0), Probe):  # the probe met nothing: leave this gap
            self.stack.pop()

    def contact(self, explorer, point, direction) -> None:
        if self.queue and not isinstance(self.queue[0], Probe):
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

    def abandon_gap(self) -> None:
        """Leave the part of the gap being probed (its start could not be reached)."""
        self.queue = []
        self.stack.pop()

    def _next_probe(self, explorer) -> None:
        """Queue the moves that probe the middle of the current gap (bisection), or pick the nearest gap."""
        gap = GAP_SPACINGS * explorer.min_spacing
        while True:
            if not self.stack:
                if not self.gaps:
                    explorer.phase = Done()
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
        probe = Probe(normal, 3.0 * PROBE_OFFSET)
        if np.hypot(*(start - explorer.position)) <= LOCAL_REACH:
            # back off the way the robot came to its last contact, then into place
            back = explorer.position - PROBE_OFFSET * explorer.approach
            self.queue = [GoTo(back), GoTo(start), probe]
        elif explorer.travel_to(start, self):
            explorer.replans, self.queue = 0, [probe]
        else:
            self.stack.pop()


class Done(Phase):
    """Nothing is left to explore: no more moves."""

    name = "done"
