"""The simulated laser range finder on the wandering robot (Section 2: "a range sensor could be used").

A planar laser at the robot's centre, facing its heading, casts ``beams``
rays spread evenly over ``fov`` against the world's walls (the boundary's
rings and every obstacle's edges; the robot's radius plays no part in what
the laser sees) and reports one :class:`~cmaplib.formats.scans.Scan` per
pose: the distance to the first wall along each ray, or ``max_range`` (no
return) when there is none nearer. Noise, when asked for, is Gaussian on
the range of each return. :func:`scan` takes one scan at a given pose;
:func:`scans_along_path` drives a controller of the simulator (the random
one by default, Figs. 3 and 4) and takes a scan every ``every`` metres or
steps along its path. docs/sensor-model.md describes the model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from ..errors import InputError
from ..formats.scans import Scan
from ..paper import DEFAULTS
from ..parameters import Interval
from .controllers import make_controller
from .space import ConfigurationSpace, configuration_space
from .world import World

__all__ = ["Walls", "beam_angles", "cast_rays", "scan", "scans_along_path", "DEFAULT_BEAMS", "DEFAULT_FOV",
           "DEFAULT_MAX_RANGE", "EVERY_UNITS"]

#: 180 beams over 180 degrees: one a degree, as the issue asks (and as SICK LMS lasers of the logs give).
DEFAULT_BEAMS = 180
#: The laser's field of view [rad]: the half-plane ahead of the robot.
DEFAULT_FOV = np.pi
#: The laser's maximum [m]: a SICK LMS 200's 8 m (millimetre) mode, the size of a room of the paper's worlds.
DEFAULT_MAX_RANGE = 8.0
#: What ``every`` of :func:`scans_along_path` counts.
EVERY_UNITS = ("metres", "steps")

_POSITIVE = Interval(0.0, low_open=True)
_NON_NEGATIVE = Interval(0.0)


def _checked(name: str, value, constraint: Interval = _POSITIVE) -> float:
    if not constraint.admits(value):
        raise InputError("parameters", name, value, f"must be {constraint.describe()}")
    return float(value)


@dataclass(frozen=True, eq=False)
class Walls:
    """A world's walls as segments ``start + s * edge``, 0 <= s <= 1 [m]: what the laser's rays meet.

    Attributes
    ----------
    starts, edges : ndarray, shape (m, 2)
        Each segment's first vertex and its vector to the second [m].
    """

    starts: np.ndarray
    edges: np.ndarray

    @classmethod
    def of(cls, world_or_space) -> Walls:
        """The walls of a :class:`World`, of a configuration space's world, or ``Walls`` themselves."""
        if isinstance(world_or_space, Walls):
            return world_or_space
        world = getattr(world_or_space, "world", world_or_space)
        if not isinstance(world, World):
            raise InputError("parameters", "world_or_space", type(world_or_space).__name__,
                             "must be a World, a configuration space or Walls")
        lines = [shapely.boundary(world.boundary)]
        for part in shapely.get_parts(world.obstacles):
            lines.append(shapely.boundary(part) if part.geom_type == "Polygon" else part)
        starts, edges = [], []
        for line in lines:
            for piece in shapely.get_parts(line):
                coords = shapely.get_coordinates(piece)
                starts.append(coords[:-1])
                edges.append(coords[1:] - coords[:-1])
        starts, edges = np.vstack(starts), np.vstack(edges)
        keep = np.any(edges != 0.0, axis=1)  # (a repeated vertex is no wall)
        return cls(np.ascontiguousarray(starts[keep]), np.ascontiguousarray(edges[keep]))


def beam_angles(beams: int = DEFAULT_BEAMS, fov: float = DEFAULT_FOV) -> np.ndarray:
    """The beams' directions in the laser's frame [rad]: ``-fov / 2 + (i + 1/2) fov / beams``.

    Evenly spaced by ``fov / beams`` and symmetric about the heading (180
    beams over pi: -89.5 to 89.5 degrees, one a degree); a full circle
    (``fov = 2 pi``) repeats no direction.
    """
    if not (isinstance(beams, (int, np.integer)) and beams > 0):
        raise InputError("parameters", "beams", beams, "must be a whole number > 0")
    fov = _checked("fov", fov, Interval(0.0, 2.0 * np.pi, low_open=True))
    return -0.5 * fov + (np.arange(beams) + 0.5) * (fov / beams)


def cast_rays(walls: Walls, origin, bearings) -> np.ndarray:
    """Distance from ``origin`` along each bearing [rad, map frame] to the first wall [m] (inf if none).

    The ray ``p + t u`` meets the segment ``a + s e`` at
    ``t = cross(a - p, e) / cross(u, e)`` and ``s = cross(a - p, u) / cross(u, e)``;
    the least ``t > 0`` with ``0 <= s <= 1`` over all segments (rays
    parallel to a segment never meet it), vectorised over rays x segments.
    """
    p = np.asarray(origin, dtype=float)
    u = np.column_stack([np.cos(bearings), np.sin(bearings)])
    w = walls.starts - p  # a - p, (m, 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        denominator = u[:, :1] * walls.edges[:, 1] - u[:, 1:] * walls.edges[:, 0]  # cross(u, e), (n, m)
        t = (w[:, 0] * walls.edges[:, 1] - w[:, 1] * walls.edges[:, 0]) / denominator
        s = (w[:, 0] * u[:, 1:] - w[:, 1] * u[:, :1]) / denominator
        hit = (denominator != 0.0) & (t > 0.0) & (s >= 0.0) & (s <= 1.0)
    return np.where(hit, t, np.inf).min(axis=1, initial=np.inf)


def scan(world_or_space, pose, *, beams: int = DEFAULT_BEAMS, fov: float = DEFAULT_FOV,
         max_range: float = DEFAULT_MAX_RANGE, noise_std: float = 0.0, rng: np.random.Generator | None = None,
         time: float = 0.0) -> Scan:
    """One scan of the simulated laser at ``pose``.

    Parameters
    ----------
    world_or_space : World, ConfigurationSpace or Walls
        What the laser sees: the world's walls (:class:`Walls` of it, built
        once, for many scans).
    pose : (float, float, float)
        The laser's ``(x, y, theta)`` in the map frame [m, m, rad].
    beams : int
        Number of beams, spread over ``fov`` (:func:`beam_angles`).
    fov : float
        Field of view [rad], in (0, 2 pi].
    max_range : float
        The laser's maximum [m]: a wall at or beyond it is no return (the
        range is reported as ``max_range``).
    noise_std : float
        Standard deviation of Gaussian noise on each return's range [m]; a
        noisy range at or beyond ``max_range`` is no return.
    rng : numpy.random.Generator, optional
        The noise's generator: required when ``noise_std > 0``.
    time : float
        The scan's time [s].

    Returns
    -------
    Scan
        Its angles are :func:`beam_angles` in the laser's frame.
    """
    max_range = _checked("max_range", max_range)
    noise_std = _checked("noise_std", noise_std, _NON_NEGATIVE)
    if noise_std > 0.0 and not isinstance(rng, np.random.Generator):
        raise InputError("parameters", "rng", rng, "noise needs a numpy.random.Generator (randomness is explicit)")
    x, y, theta = (float(v) for v in pose)
    angles = beam_angles(beams, fov)
    ranges = cast_rays(Walls.of(world_or_space), (x, y), theta + angles)
    hit = ranges < max_range
    if noise_std > 0.0:
        ranges = ranges + rng.normal(0.0, noise_std, ranges.shape) * hit
    return Scan(pose=(x, y, theta), angles=angles, ranges=np.where(hit & (ranges < max_range), ranges, max_range),
                max_range=max_range, time=float(time))


def scans_along_path(world_or_space, *, n_scans: int | None = None, distance: float | None = None,
                     every: float = 0.25, every_unit: str = "metres", seed: int = 0,
                     controller: str = "random", robot_radius: float = DEFAULTS["robot_radius"],
                     step: float = DEFAULTS["step"], speed: float = 1.0, beams: int = DEFAULT_BEAMS,
                     fov: float = DEFAULT_FOV, max_range: float = DEFAULT_MAX_RANGE,
                     noise_std: float = 0.0) -> list[Scan]:
    """The scans a laser on the robot takes as a controller of the simulator drives it.

    The controller (``"random"``: straight moves in random directions, Figs. 3
    and 4) drives from the world's start; along its path, at every ``every``
    metres travelled (``every_unit="metres"``) or at every ``every``-th step
    of ``step`` metres (``"steps"``), starting where it starts, the laser
    takes a :func:`scan` at the robot's centre facing the direction it is
    moving in. The robot's bumper contacts are not reported: only the scans.

    Parameters
    ----------
    world_or_space : World or ConfigurationSpace
        A world (the disc of ``robot_radius`` drives in its configuration
        space) or the space itself.
    n_scans, distance : int or float
        When to stop: after ``n_scans`` scans, or when ``distance`` metres
        are travelled (exactly one of them).
    every : float
        The spacing of the scans: metres, or a whole number of steps.
    every_unit : {"metres", "steps"}
    seed : int
        The controller's seed; the noise is drawn from
        ``numpy.random.default_rng([seed, 1])``, a stream of its own, so the
        same seed gives the same path with or without noise.
    controller : str
        A registered controller of the disc (:func:`make_controller`).
    robot_radius, step : float
        The disc's radius and the motion step [m] (the paper's 0.5 and 0.01).
    speed : float
        The robot's speed [m/s]: a scan's ``time`` is the distance travelled to it over ``speed``.
    beams, fov, max_range, noise_std
        The laser (:func:`scan`).

    Returns
    -------
    list of Scan
        In the order taken; fewer than ``n_scans`` only if the controller finishes.
    """
    if (n_scans is None) == (distance is None):
        raise InputError("parameters", "n_scans, distance", (n_scans, distance), "give exactly one of them")
    if n_scans is not None and not (isinstance(n_scans, (int, np.integer)) and n_scans > 0):
        raise InputError("parameters", "n_scans", n_scans, "must be a whole number > 0")
    if distance is not None:
        distance = _checked("distance", distance, _NON_NEGATIVE)
    if every_unit not in EVERY_UNITS:
        raise InputError("parameters", "every_unit", every_unit, f"must be one of {list(EVERY_UNITS)}")
    every = _checked("every", every)
    if every_unit == "steps" and every != int(every):
        raise InputError("parameters", "every", every, "a number of steps must be a whole number")
    speed = _checked("speed", speed)
    space = world_or_space if isinstance(world_or_space, ConfigurationSpace) else (
        configuration_space(world_or_space, robot_radius))
    walls = Walls.of(space)
    driver = make_controller(controller, space, seed=seed, step=step)
    noise = np.random.default_rng([seed, 1])
    wanted = np.inf if n_scans is None else n_scans
    limit = np.inf if distance is None else distance
    scans: list[Scan] = []
    travelled, steps_taken, next_scan = 0.0, 0, 0  # next_scan: the scan's index (metres: at next_scan * every)

    def take(position, heading, at):
        scans.append(scan(walls, (position[0], position[1], heading), beams=beams, fov=fov, max_range=max_range,
                          noise_std=noise_std, rng=noise, time=at / speed))

    while len(scans) < wanted and travelled <= limit:
        contact = driver.next_contact()
        if contact is None:
            break
        _, direction, path = contact
        legs = np.asarray(path, dtype=float).reshape(-1, 2)
        for a, b in zip(legs[:-1], legs[1:]):
            length = float(np.hypot(*(b - a)))
            if length == 0.0:
                continue
            unit = direction if len(legs) == 2 else (b - a) / length  # (the controller's own direction)
            heading = float(np.arctan2(unit[1], unit[0]))
            if every_unit == "metres":
                # the scans at whole multiples of ``every`` in [travelled, travelled + length)
                while next_scan * every < travelled + length and len(scans) < wanted and next_scan * every <= limit:
                    take(a + (next_scan * every - travelled) * unit, heading, next_scan * every)
                    next_scan += 1
            else:
                k = int(every)
                n_steps = int(round(length / driver.step))
                first = (-steps_taken) % k  # the leg's first step index that is a multiple of k overall
                for j in range(first, n_steps, k):
                    at = travelled + j * driver.step
                    if len(scans) >= wanted or at > limit:
                        break
                    take(a + (j * driver.step) * unit, heading, at)
                steps_taken += n_steps
            travelled += length
            if len(scans) >= wanted or travelled > limit:
                break
    return scans
