"""Controllers that move the robot and report constrained points (4.2, 4.2.8).

Every controller shares one base class and registers itself by name; each
owns its random generator, seeded at construction. A controller moves the
robot in steps of ``step`` metres; when the next step would leave the free
configuration space the robot is constrained and a point is reported
according to the contact model:

- ``stepping``: the last free step, 0 to ``step`` off the constraint (the
  paper's "motion simulated in steps of 0.01 m");
- ``exact``: the point on the constraint where the motion was stopped;
- ``half_step``: half a step beyond the last free step, i.e. the middle of
  the interval in which stepping knows the constraint lies (error within
  +-step/2).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from ..errors import InputError
from ..formats.stream import Stream
from ..paper import DEFAULTS
from ..parameters import check
from .space import ConfigurationSpace

__all__ = ["Controller", "RandomController", "WallFollowingController", "CONTROLLERS", "CONTACT_MODELS",
           "controller_class", "make_controller"]

CONTACT_MODELS = ("stepping", "exact", "half_step")
#: Registry of controllers: name -> {dimension of the configuration space: class}.
CONTROLLERS: dict[str, dict[int, type]] = {}
_MAX_DIRECTION_TRIES = 10_000
_MAX_APPROACH_LEGS = 100


class Controller:
    """Base class: stepping, contact and reporting shared by every controller.

    Parameters
    ----------
    space : ConfigurationSpace or CarSpace
        Anything with ``world``, ``start``, ``dimension``, ``robot_radius``
        and ``is_free(configurations)``: the disc's space or the car's
        (:mod:`cmaplib.sim.car`).
    seed : int
        Seed of the controller's own ``np.random.Generator``.
    step : float
        Motion step [m].
    contact_model : {"stepping", "exact", "half_step"}
        One of the class's ``contact_models``.
    start : array_like, optional
        Start configuration; the space's start by default.
    stepping : {"raycast", "literal"}
        How the free steps of a straight move are found: by ray casting
        (fast) or by testing every step (the reference; same result).
    """

    name: ClassVar[str] = ""
    #: Coordinates of the configuration space the controller drives in.
    dimension: ClassVar[int] = 2
    #: The contact models it supports.
    contact_models: ClassVar[tuple[str, ...]] = CONTACT_MODELS

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if not cls.name:
            raise TypeError(f"{cls.__name__} must set a controller name")
        registered = CONTROLLERS.setdefault(cls.name, {})
        if cls.dimension in registered:
            raise ValueError(f"controller name {cls.name!r} is already registered by "
                             f"{registered[cls.dimension].__name__} in {cls.dimension} dimensions")
        registered[cls.dimension] = cls

    def __init__(self, space: ConfigurationSpace, *, seed: int = 0, step: float = DEFAULTS["step"],
                 contact_model: str = "stepping", start=None, stepping: str = "raycast"):
        if contact_model not in self.contact_models:
            raise InputError("parameters", "contact_model", contact_model,
                             f"must be one of {list(self.contact_models)}")
        check("parameters", "step", step)
        self.space = space
        self.seed = seed
        self.step = float(step)
        self.contact_model = contact_model
        self.rng = np.random.default_rng(seed)
        self.position = np.array(space.start if start is None else start, dtype=float)
        if not space.is_free(self.position)[0]:
            raise InputError("parameters", "start", self.position.tolist(), "not in the free configuration space")
        self._free_steps = self._free_steps_literal if stepping == "literal" else self._free_steps_raycast
        self.travelled = 0.0

    # -- to override ----------------------------------------------------------------

    def next_contact(self):
        """Move until constrained; return (point, direction, path), or None when the controller has finished."""
        raise NotImplementedError

    # -- shared ------------------------------------------------------------------------

    def run(self, n_points: int) -> Stream:
        """Collect ``n_points`` constrained points, or fewer if the controller finishes first.

        ``info["finished"]`` says whether it did (a controller that explores
        until nothing is left, :class:`~cmaplib.sim.explore.ExploringController`).
        """
        points, directions, paths, travelled = [], [], [], []
        for point, direction, path, distance in self.contacts(n_points):
            points.append(point)
            directions.append(direction)
            paths.append(path)
            travelled.append(distance)
        info = {"controller": self.name, "seed": self.seed, "step": self.step,
                "contact_model": self.contact_model, "robot_radius": self.space.robot_radius,
                "environment": self.space.world.name, "finished": self.finished}
        d = self.space.dimension
        return Stream(np.array(points).reshape(-1, d), np.array(directions).reshape(-1, d), tuple(paths),
                      np.array(travelled), info)

    def contacts(self, n_points: int):
        """Yield up to ``n_points`` contacts as ``(point, direction, path, travelled)``, one at a time.

        What :meth:`run` collects; ``cmap simulate --out`` writes each as it
        comes, so that its memory stays flat. ``finished`` tells afterwards
        whether the controller finished before ``n_points``.
        """
        if not (isinstance(n_points, (int, np.integer)) and n_points > 0):
            raise InputError("parameters", "points", n_points, "must be a whole number > 0")
        self.finished = False
        for _ in range(n_points):
            contact = self.next_contact()
            if contact is None:
                self.finished = True
                return
            point, direction, path = contact
            yield point, direction, path, self.travelled

    def _at(self, origin, direction, k):
        return origin + (k * self.step) * direction

    def _free_at(self, origin, direction, k) -> bool:
        """Whether step ``k`` from ``origin`` along ``direction`` is free (same floats as ``_at``)."""
        distance = k * self.step
        return self.space.is_free_xy(origin[0] + distance * direction[0], origin[1] + distance * direction[1])

    def _free_steps_literal(self, origin, direction) -> int:
        """Number of free steps, testing each step in turn (the definition)."""
        k = 0
        while self._free_at(origin, direction, k + 1):
            k += 1
        return k

    def _free_steps_raycast(self, origin, direction) -> int:
        """Number of free steps, by ray casting; equal to ``_free_steps_literal``.

        The ray gives the exit distance; the step count is then checked (and
        corrected) with the same membership test the literal stepping uses,
        and stepping resumes if the next step is still free (a sliver of
        obstacle jumped between two steps, or rounding).
        """
        k = 0
        while True:
            exit_distance = self.space.ray_exit(self._at(origin, direction, k), direction)
            k_new = k + int(exit_distance // self.step)
            while k_new > k and not self._free_at(origin, direction, k_new):
                k_new -= 1
            k = k_new
            if not self._free_at(origin, direction, k + 1):
                return k
            k += 1

    def _move(self, direction, max_steps=None):
        """Move straight; return (steps taken, constrained?)."""
        k = self._free_steps(self.position, direction)
        constrained = max_steps is None or k < max_steps
        k = k if max_steps is None else min(k, max_steps)
        self.position = self._at(self.position, direction, k)
        self.travelled += k * self.step
        return k, constrained

    def _contact_point(self, direction) -> np.ndarray:
        """Where the constrained point is reported, per the contact model."""
        if self.contact_model == "stepping":
            return self.position.copy()
        if self.contact_model == "half_step":
            return self._at(self.position, direction, 0.5)
        return self.position + self.space.ray_exit(self.position, direction) * direction

    def _random_free_direction(self) -> np.ndarray:
        for _ in range(_MAX_DIRECTION_TRIES):
            angle = self.rng.uniform(0.0, 2.0 * np.pi)
            direction = np.array([np.cos(angle), np.sin(angle)])
            if self._free_at(self.position, direction, 1):
                return direction
        raise RuntimeError(f"no free direction from {self.position.tolist()}: the robot is stuck")


class RandomController(Controller):
    """Straight moves in random directions (Figs. 3, 4): uncorrelated constrained points.

    On contact the robot reports the point and leaves in a new uniformly random
    direction whose first step is free.
    """

    name = "random"

    def next_contact(self):
        direction = self._random_free_direction()
        start = self.position.copy()
        self._move(direction)
        return self._contact_point(direction), direction, np.array([start, self.position])


class WallFollowingController(Controller):
    """Follows the constraint it touches, wall on the right (Fig. 10).

    From the start it moves in a random direction until it is constrained.
    Then, repeatedly: it backs off at 45 degrees from the constraint for
    ``spacing / 2`` along it, turns back at 45 degrees toward the nearest
    constraint (sensed again, so that it stays on a constraint that curves
    away), and reports the next contact; points are about ``spacing`` apart
    along the constraint. The approach goes in legs of at most ``spacing``,
    each aimed anew. A contact while backing off is reported too.

    Parameters
    ----------
    spacing : float
        Distance along the constraint between successive contacts [m].
    heading : float, optional
        Direction of the first move [rad]; random (from the seed) by default.
    """

    name = "wall"

    def __init__(self, space, *, seed=0, step=DEFAULTS["step"], contact_model="stepping", start=None,
                 stepping="raycast", spacing=0.25, heading=None):
        super().__init__(space, seed=seed, step=step, contact_model=contact_model, start=start, stepping=stepping)
        self.spacing = float(spacing)
        self.heading = heading
        self._touching = False

    def next_contact(self):
        path = [self.position.copy()]
        if not self._touching:
            if self.heading is None:
                direction = self._random_free_direction()
            else:
                direction = np.array([np.cos(self.heading), np.sin(self.heading)])
            self._move(direction)
            self._touching = True
            path.append(self.position.copy())
            return self._contact_point(direction), direction, np.array(path)
        normal = self._wall_normal()
        away = (np.array([-normal[1], normal[0]]) - normal) / np.sqrt(2.0)
        back_steps = max(1, int(round(0.5 * self.spacing * np.sqrt(2.0) / self.step)))
        if not self._free_at(self.position, away, 1):
            away = -normal  # boxed in: step straight off the constraint
        _, constrained = self._move(away, back_steps)
        path.append(self.position.copy())
        if constrained:
            return self._contact_point(away), away, np.array(path)
        # approach in short legs, sensing the constraint again before each: around a
        # convex corner it turns away from a straight approach
        for _ in range(_MAX_APPROACH_LEGS):
            normal = self._wall_normal()
            toward = (np.array([-normal[1], normal[0]]) + normal) / np.sqrt(2.0)
            _, constrained = self._move(toward, 2 * back_steps)
            path.append(self.position.copy())
            if constrained:
                break
        else:
            self._move(toward)
            path.append(self.position.copy())
        return self._contact_point(toward), toward, np.array(path)

    def _wall_normal(self) -> np.ndarray:
        """Unit vector from the robot to the nearest point of the constraints."""
        offset = self.space.nearest_constraint_point(self.position) - self.position
        norm = np.hypot(*offset)
        if norm == 0.0:  # exactly on the constraint: back off along the last approach
            return np.array([1.0, 0.0])
        return offset / norm


def controller_class(name: str, dimension: int = 2) -> type:
    """The registered controller ``name`` for a configuration space of ``dimension`` coordinates.

    Raises
    ------
    InputError
        For an unknown controller name, or one not written for that dimension.
    """
    if name not in CONTROLLERS:
        raise InputError("parameters", "controller", name, f"must be one of {sorted(CONTROLLERS)}")
    if dimension not in CONTROLLERS[name]:
        offered = sorted(n for n, by_dimension in CONTROLLERS.items() if dimension in by_dimension)
        raise InputError("parameters", "controller", name,
                         f"a {dimension}-coordinate configuration space supports only {offered}")
    return CONTROLLERS[name][dimension]


def make_controller(name: str, space: ConfigurationSpace, **kwargs) -> Controller:
    """Build the registered controller ``name`` for the space's dimension (:func:`controller_class`)."""
    return controller_class(name, space.dimension)(space, **kwargs)
