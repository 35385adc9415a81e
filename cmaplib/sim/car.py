"""The rectangular car-like robot of Section 5: footprint, kinematics and a random controller.

The robot is a 0.4 m x 0.2 m rectangle (Section 5.3) whose reference point is
its centre, driven as a bicycle: wheelbase ``WHEELBASE``, steering limited to
``MAX_STEERING`` (our choices; docs/decisions.md). Its configuration is
(x, y, theta) with theta in [0, 2 pi); the identifier works on
(x, y, theta / 2), the paper's scaling (``to_identification``).
"""

from __future__ import annotations

from collections import deque

import numpy as np
import shapely

from ..compiled import kernel
from ..errors import InputError
from ..geometry.segments import point_segment_distance
from ..paper import DEFAULTS
from .controllers import Controller
from .space import BORDER, _inside, ring_segments
from .world import World

__all__ = ["ROBOT_LENGTH", "ROBOT_WIDTH", "WHEELBASE", "MAX_STEERING", "footprint", "CarSpace",
           "RandomCarController", "to_identification", "THETA_SCALE", "THETA_PERIOD", "CAR_CONTACT_MODELS"]

ROBOT_LENGTH = 0.4  # [m] (Section 5.3)
ROBOT_WIDTH = 0.2  # [m] (Section 5.3)
WHEELBASE = 0.3  # [m], our choice: three quarters of the length
MAX_STEERING = np.deg2rad(30.0)  # [rad], our choice: minimum turning radius WHEELBASE / tan 30 deg = 0.52 m
#: theta is scaled by this for identification (Section 5.3: "theta / 2 was used for the third axis").
THETA_SCALE = 0.5
#: Periods of (x, y, theta / 2) for the periodic-theta option (cmaplib.method.periodic): only theta is periodic.
THETA_PERIOD = (0.0, 0.0, 2 * np.pi * THETA_SCALE)
#: A full turn [rad]: theta is kept in [0, TWO_PI).
TWO_PI = 2 * np.pi
#: Contact models of the car (see RandomCarController).
CAR_CONTACT_MODELS = ("stepping", "exact")


def footprint(x: float, y: float, theta: float, length: float = ROBOT_LENGTH, width: float = ROBOT_WIDTH):
    """The robot's rectangle at (x, y, theta): centred, long side along theta."""
    return shapely.Polygon(_corners(x, y, theta, length, width))


def _corners(x, y, theta, length, width) -> np.ndarray:
    """The footprint's corners, counter-clockwise from front left, shape (4, 2)."""
    c, s = np.cos(theta), np.sin(theta)
    half = np.array([[length, width], [-length, width], [-length, -width], [length, -width]]) / 2.0
    return half @ np.array([[c, s], [-s, c]]) + [x, y]


@kernel
def _drive(x, y, theta, ds, turn, steps, segments, length, width, border):
    """Up to ``steps`` steps of ``ds`` turning by ``turn``, while each next pose is free (the car's hot loop).

    The poses as :meth:`RandomCarController._next` computes them; each is
    decided by :func:`_covered` of its corners (as :func:`_corners` places
    them). Returns the free poses taken, shape (k, 3), and what stopped it:
    0 after ``steps`` free steps, 1 when the next pose is blocked, -1 when
    :func:`_covered` cannot decide it (left to shapely).
    """
    poses = np.empty((steps, 3))
    half = np.array([[length, width], [-length, width], [-length, -width], [length, -width]]) / 2.0
    corners = np.empty((4, 2))
    for k in range(steps):
        nx, ny, nt = x + ds * np.cos(theta), y + ds * np.sin(theta), (theta + turn) % TWO_PI
        c, s = np.cos(nt), np.sin(nt)
        for j in range(4):
            corners[j, 0] = half[j, 0] * c + half[j, 1] * -s + nx
            corners[j, 1] = half[j, 0] * s + half[j, 1] * c + ny
        covered = _covered(segments, corners, border)
        if covered != 1:
            return poses[:k], 1 if covered == 0 else -1
        x, y, theta = nx, ny, nt
        poses[k, 0], poses[k, 1], poses[k, 2] = x, y, theta
    return poses, 0


@kernel
def _covered(segments, corners, border):
    """1 if the region bounded by ``segments`` covers the convex polygon ``corners``, 0 if not,
    -1 if some corner or edge lies within ``border`` of the region's boundary (undecided).

    Away from the boundary the answer is topological: no edge crosses the
    boundary, the first corner is inside (even-odd, :func:`space._inside`)
    and no boundary vertex lies inside the polygon (a hole in it).
    """
    ax, ay, ex, ey = segments[0], segments[1], segments[2], segments[3]
    k = corners.shape[0]
    for i in range(ax.shape[0]):
        for j in range(k):
            px, py = corners[j, 0], corners[j, 1]
            qx, qy = corners[(j + 1) % k, 0] - px, corners[(j + 1) % k, 1] - py
            # the least of the four end-to-segment distances; the edges cross where it is not 0 and
            # each edge's ends lie on either side of the other
            a, e, p, q = (ax[i], ay[i]), (ex[i], ey[i]), (px, py), (qx, qy)
            near = min(point_segment_distance(p, a, e), point_segment_distance((px + qx, py + qy), a, e),
                       point_segment_distance(a, p, q), point_segment_distance((ax[i] + ex[i], ay[i] + ey[i]), p, q))
            if near <= border:
                return -1
            side_p = ex[i] * (py - ay[i]) - ey[i] * (px - ax[i])
            side_q = ex[i] * (py + qy - ay[i]) - ey[i] * (px + qx - ax[i])
            side_a = qx * (ay[i] - py) - qy * (ax[i] - px)
            side_b = qx * (ay[i] + ey[i] - py) - qy * (ax[i] + ex[i] - px)
            if (side_p > 0.0) != (side_q > 0.0) and (side_a > 0.0) != (side_b > 0.0):
                return 0
    if _inside(segments, corners[0, 0], corners[0, 1], border) != 1:
        return 0
    for i in range(ax.shape[0]):  # a boundary vertex inside the (counter-clockwise) polygon
        inside = True
        for j in range(k):
            qx, qy = corners[(j + 1) % k, 0] - corners[j, 0], corners[(j + 1) % k, 1] - corners[j, 1]
            if qx * (ay[i] - corners[j, 1]) - qy * (ax[i] - corners[j, 0]) <= 0.0:
                inside = False
                break
        if inside:
            return 0
    return 1


def _turn(delta: np.ndarray) -> np.ndarray:
    """A difference of configurations with its theta as the turn in (-pi, pi] (across the wrap at 2 pi)."""
    return np.array([delta[0], delta[1], np.mod(delta[2] + np.pi, 2 * np.pi) - np.pi])


def to_identification(configurations) -> np.ndarray:
    """(x, y, theta) -> (x, y, theta / 2), the coordinates the identifier sees."""
    configurations = np.asarray(configurations, dtype=float).reshape(-1, 3)
    return configurations * [1.0, 1.0, THETA_SCALE]


class CarSpace:
    """Where the rectangle may be: inside the boundary and clear of the obstacles (closed sets).

    The car's configuration space, on the protocol of the disc's
    (:class:`~cmaplib.sim.space.ConfigurationSpace`): ``world``, ``start``,
    ``dimension``, ``period``, ``is_free(configurations)`` and
    ``to_identification``.

    Parameters
    ----------
    world : World
    start : (x, y, theta), optional
        Start configuration; the world's start point with theta = 0 by default.
    """

    #: Coordinates of a configuration: (x, y, theta).
    dimension = 3
    #: Periods of the identifier's (x, y, theta / 2) for the periodic-theta option.
    period = THETA_PERIOD
    #: A rectangle, not a disc: no radius.
    robot_radius = None

    def __init__(self, world: World, *, start=None, length=ROBOT_LENGTH, width=ROBOT_WIDTH):
        self.world = world
        self.length, self.width = length, width
        region = world.boundary if world.obstacles.is_empty else shapely.difference(world.boundary, world.obstacles)
        self.region = region
        shapely.prepare(self.region)
        self._segments = ring_segments(region)
        if start is None:
            start = (*world.start.coords[0], 0.0)
        self.start = np.array(start, dtype=float)
        if not self.is_free_pose(*self.start):
            raise InputError(world.source, "start", self.start.tolist(),
                             f"a {length} m x {width} m robot does not fit there")

    def is_free(self, configurations) -> np.ndarray:
        """True for each configuration (x, y, theta) where the rectangle lies in the closed free region."""
        return np.array([self.is_free_pose(*c) for c in np.reshape(configurations, (-1, 3)).tolist()], dtype=bool)

    def to_identification(self, configurations) -> np.ndarray:
        """The coordinates the identifier sees: (x, y, theta / 2) (:func:`to_identification`)."""
        return to_identification(configurations)

    def is_free_pose(self, x, y, theta) -> bool:
        """True when the rectangle at (x, y, theta) lies in the closed free region (the simulator's hot path).

        Decided by :func:`_covered` (crossings of the region's edges); within
        ``BORDER`` of the region's boundary, by shapely's ``covers`` (the definition).
        """
        corners = _corners(x, y, theta, self.length, self.width)
        covered = _covered(self._segments, corners, BORDER)
        return bool(self.region.covers(shapely.Polygon(corners))) if covered < 0 else bool(covered)


class RandomCarController(Controller):
    """Random driving (Section 5.3): random speed sign and steering, changed at random and on contact.

    The robot moves in steps of ``step`` metres along its heading; the
    steering turns it by ``step * tan(steering) / WHEELBASE`` per step. It
    keeps a speed sign (forward or reverse) and a steering angle for a
    geometric number of steps (mean ``mean_run`` metres), then draws new ones.
    When the next step would make the rectangle touch a wall, the current
    configuration is a constrained point and new controls are drawn until
    the next step is free. theta is kept in [0, 2 pi) at every step.

    When ``REDRAWS`` draws of the controls all leave the next step blocked
    (wedged, every 1 cm move touching a wall: seen after some 25,000 points
    of room3dof), the car reverses along its own track to a pose it has
    held (so free) and draws again there; wedged again soon after, it goes
    back twice as far (docs/decisions.md, "The car that never gets stuck").

    A :class:`~cmaplib.sim.controllers.Controller` of the 3-coordinate
    space: ``make_controller("random", car_space)`` builds it; its
    ``position`` is the configuration (x, y, theta).

    Parameters
    ----------
    space : CarSpace
    seed : int
    step : float [m]
    contact_model : {"stepping", "exact"}
        ``"stepping"`` (the paper's reading, as in 2-D): the constrained point
        is the last free configuration, up to one step from the surface.
        ``"exact"``: the blocked step is bisected (``BISECTIONS`` times) to
        the configuration where the rectangle touches the wall.
    start : (x, y, theta), optional
        The space's start by default.
    mean_run : float [m]
    """

    name = "random"
    dimension = 3
    contact_models = CAR_CONTACT_MODELS
    #: Bisections of the blocked step for the exact contact: 2^-30 of a step.
    BISECTIONS = 30
    #: Draws of the controls at a pose before the car reverses along its track.
    REDRAWS = 1000
    #: Poses of its track the car keeps to reverse along [steps].
    TRACK = 512

    def __init__(self, space: CarSpace, *, seed: int = 0, step: float = DEFAULTS["step"],
                 contact_model: str = "stepping", start=None, mean_run: float = 1.0):
        super().__init__(space, seed=seed, step=step, contact_model=contact_model, start=start)
        self.position[2] = np.mod(self.position[2], 2 * np.pi)
        self.mean_run = float(mean_run)
        self.track = deque([self.position.copy()], maxlen=self.TRACK)  # the poses it held, the newest last
        self.reversals = 0  # times it reversed along its track (wedged)
        self._back, self._wedged_at = 1, -np.inf  # the last reversal's steps, and the distance travelled then
        self._draw_controls()

    def _draw_controls(self):
        self.sign = 1.0 if self.rng.random() < 0.5 else -1.0
        self.steering = self.rng.uniform(-MAX_STEERING, MAX_STEERING)
        self.steps_left = int(self.rng.geometric(self.step / self.mean_run))

    def _controls(self) -> tuple[float, float]:
        """One step under the current controls: its signed length and its turn [m, rad]."""
        ds = self.sign * self.step
        return ds, ds * np.tan(self.steering) / WHEELBASE

    def _next(self, state):
        x, y, theta = state
        ds, turn = self._controls()
        return np.array([x + ds * np.cos(theta), y + ds * np.sin(theta),
                         (theta + turn) % TWO_PI])  # (np.mod's result, quicker)

    def next_contact(self):
        """Drive until the next step would collide; return (configuration, direction, None): no path.

        The path is left out: forced splits use paths in 2-D only (docs/decisions.md).
        """
        space = self.space
        while True:
            poses, stopped = _drive(*self.position.tolist(), *self._controls(), self.steps_left, space._segments,
                                    space.length, space.width, BORDER)
            for pose in poses:  # (each free step as one: the track, the distance summed step by step)
                self.track.append(pose)
                self.travelled += self.step
            if len(poses):
                self.position = poses[-1].copy()
            self.steps_left -= len(poses)
            if stopped != 0:
                candidate = self._next(self.position)
                if stopped == 1 or not space.is_free_pose(*candidate):
                    contact = self._contact(candidate) if self.contact_model == "exact" else self.position
                    point = np.array([*contact[:2], np.mod(contact[2], 2 * np.pi)])
                    motion = to_identification(_turn(candidate - self.position))[0]
                    direction = motion / np.linalg.norm(motion)
                    self._free_controls()
                    return point, direction, None
                self.position = candidate  # (free, shapely says, near the boundary)
                self.track.append(candidate)
                self.travelled += self.step
                self.steps_left -= 1
            if self.steps_left <= 0:
                self._draw_controls()

    def _free_controls(self) -> None:
        """Draw controls until the next step is free; wedged, reverse along the track first.

        The first reversal goes back one step; wedged again within twice that
        distance of travel, the car goes back twice as far (1, 2, 4, ... steps,
        at most the track), so that a pocket it drives back into is left.

        Raises
        ------
        RuntimeError
            When no pose of the track has a free step (its track is its start).
        """
        while True:
            for _ in range(self.REDRAWS):
                self._draw_controls()
                if self.space.is_free_pose(*self._next(self.position)):
                    return
            recent = self.travelled - self._wedged_at <= 2 * self._back * self.step
            self._back = min(2 * self._back, self.TRACK // 2) if recent else 1
            back = min(self._back, len(self.track) - 1)
            if back < 1:
                raise RuntimeError(f"the car is stuck at {self.position.tolist()}: no pose of its last "
                                   f"{len(self.track)} steps has a free step")
            self.reversals += 1
            self.travelled += back * self.step  # (each step of the track is one step long)
            for _ in range(back):
                self.track.pop()
            self.position = self.track[-1].copy()
            self._wedged_at = self.travelled

    def _contact(self, blocked):
        """The last free configuration on the straight blend from the state to ``blocked``."""
        free, hit = 0.0, 1.0
        delta = _turn(blocked - self.position)
        for _ in range(self.BISECTIONS):
            middle = 0.5 * (free + hit)
            if self.space.is_free_pose(*(self.position + middle * delta)):
                free = middle
            else:
                hit = middle
        return self.position + free * delta
