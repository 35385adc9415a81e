"""One identification run from a world to its quality numbers: what the CLI, notebooks and sweeps call."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import shapely

from .errors import InputError
from .identify import ConstraintIdentifier
from .quality import SAMPLE_SPACING, quality_report
from .sim import configuration_space, load_world, make_controller
from .stream import Stream, read_stream

__all__ = ["RunSettings", "simulate", "run_identification", "PAPER_DEFAULTS"]

#: The paper's settings (Section 4.2): alpha, beta, eps, robot radius, step.
PAPER_DEFAULTS = {"alpha": 0.002, "beta": 0.1, "eps": 0.01, "robot_radius": 0.5, "step": 0.01}


@dataclass(frozen=True)
class RunSettings:
    """Everything one run depends on; the paper's values by default."""

    environment: str
    points: int = 1000
    seed: int = 0
    controller: str = "random"
    contact_model: str = "stepping"
    robot_radius: float = PAPER_DEFAULTS["robot_radius"]
    step: float = PAPER_DEFAULTS["step"]
    primitives: str = "lines+arcs+cubics"
    operations: str = "E"
    alpha: float = PAPER_DEFAULTS["alpha"]
    beta: float = PAPER_DEFAULTS["beta"]
    eps: float = PAPER_DEFAULTS["eps"]
    start: tuple | None = None
    replay: str | None = None
    sample_spacing: float = SAMPLE_SPACING
    forced_split: bool = True
    checkpoints: tuple = ()
    scale: float = 1.0
    heading: float | None = None
    wall_spacing: float = 0.25

    def world(self):
        """The settings' world (scaled when ``scale`` is not 1)."""
        world = load_world(self.environment, start=self.start)
        return world if self.scale == 1 else world.scaled(self.scale)

    def space(self):
        """The settings' configuration space."""
        return configuration_space(self.world(), self.robot_radius)

    def stream_key(self) -> tuple:
        """What the stream depends on: runs with equal keys see identical points."""
        return (self.environment, self.points, self.seed, self.controller, self.contact_model,
                self.robot_radius, self.step, self.start, self.replay, self.scale, self.heading,
                self.wall_spacing)


def simulate(settings: RunSettings, space=None) -> Stream:
    """The stream of constrained points a controller observes in the settings' world."""
    if space is None:
        space = settings.space()
    options = {} if settings.heading is None else {"heading": settings.heading}
    if settings.controller == "wall":
        options["spacing"] = settings.wall_spacing
    controller = make_controller(settings.controller, space, seed=settings.seed, step=settings.step,
                                 contact_model=settings.contact_model, start=settings.start, **options)
    return controller.run(settings.points)


def _check_inside(stream: Stream, space, source: str, eps: float) -> None:
    """A replayed stream must lie in the world it is replayed in (within eps of its boundary)."""
    region = shapely.buffer(space.world.boundary, eps)
    inside = shapely.contains_xy(region, stream.points[:, 0], stream.points[:, 1])
    if not inside.all():
        first = int(np.flatnonzero(~inside)[0])
        raise InputError(source, f"line {first + 2}, columns x, y", stream.points[first].tolist(),
                         f"outside the boundary of {space.world.name} ({int((~inside).sum())} such points)")


def run_identification(settings: RunSettings, stream: Stream | None = None, space=None):
    """Simulate (or replay), identify and measure.

    Parameters
    ----------
    settings : RunSettings
    stream : Stream, optional
        A stream to identify instead of simulating one.
    space : ConfigurationSpace, optional
        The settings' configuration space, when the caller has built it.

    Returns
    -------
    rows : list of dict
        One per checkpoint (``settings.checkpoints``, or only the whole
        stream): the settings, the quality report
        (``cmaplib.quality.quality_report``) of the model after that many
        points, forced splits, distance travelled and timings.
    identifier : ConstraintIdentifier
    stream : Stream
    """
    if space is None:
        space = settings.space()
    started = time.perf_counter()
    if stream is None and settings.replay:
        stream = read_stream(settings.replay).head(settings.points)
        _check_inside(stream, space, settings.replay, settings.eps)
    elif stream is None:
        stream = simulate(settings, space)
    seconds_simulate = time.perf_counter() - started
    identifier = ConstraintIdentifier(alpha=settings.alpha, beta=settings.beta, eps=settings.eps,
                                      primitives=settings.primitives, operations=settings.operations,
                                      forced_split=settings.forced_split)
    checkpoints = sorted({min(int(c), len(stream)) for c in settings.checkpoints} | {len(stream)})
    rows, done, seconds_identify = [], 0, 0.0
    for checkpoint in checkpoints:
        started = time.perf_counter()
        for i in range(done, checkpoint):
            identifier.partial_fit(stream.points[i], stream.directions[i], stream.paths[i])
        seconds_identify += time.perf_counter() - started
        done = checkpoint
        report = quality_report(identifier.model_, space, settings.eps, settings.sample_spacing)
        rows.append({
            "environment": space.world.name,
            "points": checkpoint,
            "seed": settings.seed,
            "controller": settings.controller if not settings.replay else f"replay:{settings.replay}",
            "contact_model": settings.contact_model,
            "robot_radius": settings.robot_radius,
            "primitive_set": settings.primitives,
            "operation_set": settings.operations,
            "alpha": settings.alpha,
            "beta": settings.beta,
            "eps": settings.eps,
            "forced_split": settings.forced_split,
            **report,
            "sample_spacing": settings.sample_spacing,
            "forced_splits": identifier.n_forced_splits_,
            "travelled": float(stream.travelled[checkpoint - 1]) if checkpoint else 0.0,
            "seconds_simulate": seconds_simulate,
            "seconds_identify": seconds_identify,
            "points_per_second": checkpoint / seconds_identify if seconds_identify > 0 else float("inf"),
        })
    return rows, identifier, stream
