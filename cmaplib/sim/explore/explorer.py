"""The Explorer: where the exploring robot goes next, from what it knows only (the strategy: the package)."""

from __future__ import annotations

import numpy as np

from ...method.identify import ConstraintIdentifier
from ...parameters import check
from .phases import GAP_SPACINGS, MAX_REPLANS, Done, Refine, Seek, Trace, Travel
from .planning_map import GRID, PlanningMap
from .spacing import BOUNDARY_LOSS, SPACING_RADII, boundary_spacing, caps_boundaries, joining_spacing, least_spacing
from .traced import TracedConstraints

__all__ = ["Explorer", "BUMP_HALF_WIDTH", "STUCK_CONTACTS", "STUCK_DISTANCE", "CELL_RADII", "BACK_OFF_CELLS"]

#: Half the width of the constraint a contact reveals across the robot's motion [m] (planning).
BUMP_HALF_WIDTH = 0.1
#: Contacts in a row, each after less than STUCK_DISTANCE [m] of motion, or all within a planning cell of
#: their mean (a pocket narrower than the grid sees, bumped back and forth), before the robot seeks afresh.
STUCK_CONTACTS = 8
STUCK_DISTANCE = 0.02
#: The planning cell in robot radii, where that is less than ``planning_map.GRID`` (narrow doors stay open).
CELL_RADII = 0.2
#: A path planned at a contact starts by backing off this many planning cells the way the robot came.
BACK_OFF_CELLS = 1.5


class Explorer:
    """Where the exploring robot goes next, from what it knows only.

    The Explorer holds what the robot knows (the traced constraints, the
    planning map of where it has been) and its current phase, one small
    object per step of the strategy above that owns its own state: a
    :class:`Seek`, :class:`Trace`, :class:`Travel`, :class:`Refine` or
    :class:`Done`. The phases answer ``next_move``, ``moved`` and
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

    def __init__(self, start, robot_radius: float, identifier: ConstraintIdentifier, *, seed: int = 0,
                 max_spacing: float | None = None, boundary_loss: float = BOUNDARY_LOSS):
        self.position = np.asarray(start, dtype=float).reshape(2).copy()
        self.robot_radius = float(robot_radius)
        self.identifier = identifier
        self.rng = np.random.default_rng(seed)
        if max_spacing is None:
            max_spacing = SPACING_RADII * self.robot_radius
        self.max_spacing = check("parameters", "max_spacing", max_spacing)
        self.min_spacing = least_spacing(identifier.alpha, identifier.beta, self.max_spacing)
        self.boundary_loss = check("parameters", "boundary_loss", boundary_loss)
        # the boundaries' cap binds where Eq. (3)'s least spacing leaves every boundary a gap (alpha / beta > 2 eps);
        # at or below it, Eq. (3)'s spacing is short where the primitives are (docs/decisions.md)
        self.caps_boundaries = caps_boundaries(identifier.alpha, identifier.beta, identifier.eps, self.boundary_loss)
        self.phase = Seek()
        self.traced = TracedConstraints()
        self.known = PlanningMap(self.position, min(GRID, CELL_RADII * self.robot_radius))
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
        if self.phase.marks_bumps:
            across = BUMP_HALF_WIDTH * np.array([-direction[1], direction[0]])
            self.known.bumps.append((point - across, point + across))
        path = np.asarray(path, dtype=float)
        self.stuck = self.stuck + 1 if np.sum(np.hypot(*np.diff(path, axis=0).T)) < STUCK_DISTANCE else 0
        self.recent = self.recent[1 - STUCK_CONTACTS:] + [self.position]
        pocket = len(self.recent) == STUCK_CONTACTS and np.all(
            np.hypot(*(np.array(self.recent) - np.mean(self.recent, axis=0)).T) <= self.known.cell)
        if (self.stuck >= STUCK_CONTACTS or pocket) and not self.phase.stays_put:  # (a trace or a probe does)
            self.stuck, self.recent, self.phase = 0, [], Seek()
            return
        self.phase.contact(self, point, direction)

    # -- what the phases share -------------------------------------------------------

    def _record_move(self, position, contact: bool = False) -> None:
        self.position = np.asarray(position, dtype=float).copy()
        self.at_contact = contact
        self.known.record(self.position)

    def toward(self, xy):
        """The straight move to the point ``xy``; where the robot already is, the move after it."""
        offset = xy - self.position
        distance = float(np.hypot(offset[0], offset[1]))
        if distance > 1e-9:
            return offset / distance, distance
        self.moved(self.position)  # already there
        return self.next_move()

    def explore_contact(self, point, direction) -> None:
        """A contact while exploring: on a traced constraint, plan again; elsewhere, trace what was met."""
        if self.traced.on(point):
            self.replan()
        else:
            trace = Trace(point, direction)
            trace.spacing = self.spacing_at(point)
            self.phase = trace

    def spacing_at(self, point, curvature: float = 0.0) -> float:
        """The spacing to the next contact beside this point's primitive (:func:`.spacing.joining_spacing`, Eq. 3).

        Capped at :func:`.spacing.boundary_spacing` where ``caps_boundaries``.
        """
        index = self.identifier.primitive_of(point)
        n = 1 if index is None else self.identifier.primitives_[index].n_points
        boundary = np.inf
        if self.caps_boundaries:
            boundary = boundary_spacing(self.identifier.eps, self.boundary_loss, self.traced.total,
                                        len(self.identifier.primitives_))
        return joining_spacing(n, self.identifier.alpha, self.identifier.beta, curvature, self.min_spacing,
                               self.max_spacing, boundary)

    def replan(self) -> None:
        """Bumped into a traced constraint on the way: plan again, toward the same target while it is not given up."""
        self.replans += 1
        travel = self.phase if isinstance(self.phase, Travel) else None
        if travel is not None and self.replans > MAX_REPLANS:
            self.known.given_up.append(travel.waypoints[-1])
        self.plan(keep_target=travel is not None and self.replans <= MAX_REPLANS)

    def plan(self, keep_target: bool = False) -> None:
        """Choose a target (the nearest enclosed cell at least ``TARGET_FRACTION`` as far from everything known as the
        farthest), and a path to it.

        With ``keep_target`` (bumped on the way), only a new path to the same
        target, on the last plan's costs (:meth:`PlanningMap.detour`); a new
        target when there is none (:meth:`_start`: backing off first when at a contact).
        """
        if not keep_target:
            self.replans = 0
        start, lead = self._start()
        if keep_target and self.phase.waypoints:
            detour = self.known.detour(start, self.phase.waypoints[-1], self.traced)
            if detour is not None:
                self.phase = Travel(lead + detour)
                return
        state = self.known.plan_state(start, self.traced, targets=True)
        if state is None:  # no path yet
            self.phase = Seek()
            return
        farthest, least = state.targets(self.robot_radius)
        if farthest < self.robot_radius and not state.enclosed:  # nowhere new in reach: look around
            self.phase = Seek()
            return
        if farthest < self.robot_radius:
            if self.refined:
                self.phase = Done()
            else:
                self.start_refine()
            return
        path = state.nearest(least)
        self.phase = Seek() if path is None else Travel(lead + path)  # (out of a pocket at random)

    def _start(self):
        """Where a path starts, and the moves before it: at a contact, backing off the way the robot came.

        ``BACK_OFF_CELLS`` planning cells (at most a robot radius), not to its
        own cell's centre, which may lie beyond the constraint it touches.
        """
        if not self.at_contact:
            return self.position, []
        start = self.position - min(self.robot_radius, BACK_OFF_CELLS * self.known.cell) * self.approach
        return start, [start]

    def travel_to(self, xy, resume) -> bool:
        """Plan a path to the point ``xy``, to resume the phase ``resume`` there; False if it is not reachable."""
        start, lead = self._start()
        state = self.known.plan_state(start, self.traced)
        if state is None:
            return False
        goal = state.grid.cell(xy)
        if not state.grid.holds(goal) or not state.region[goal]:
            return False
        path = state.path(goal, from_region=True)
        if path is None:
            return False
        target = np.asarray(xy, dtype=float)
        self.phase = Travel(lead + path + [target], resume, target)
        return True

    def start_refine(self) -> None:
        """List every gap: consecutive contacts of a trace held by different primitives, farther apart than GAP."""
        gap = GAP_SPACINGS * self.min_spacing
        gaps = []
        for trace in self.traced.traces:
            owners = [self.identifier.primitive_of(c) for c in trace]
            for i in range(len(trace) - 1):
                if owners[i] != owners[i + 1] and np.hypot(*(trace[i + 1] - trace[i])) > gap:
                    gaps.append((trace[i], trace[i + 1]))
        self.phase, self.refined = Refine(gaps), True
