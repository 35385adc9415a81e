"""One identification run from a world to its quality numbers: what the CLI, notebooks and sweeps call."""

from __future__ import annotations

import time
from dataclasses import KW_ONLY, dataclass

import numpy as np
import shapely

from ..errors import InputError
from ..evaluation.ground_truth import gap_report, single_points
from ..evaluation.ground_truth3d import contact_pieces, gap_report_3d
from ..evaluation.pieces import assign_points, constraint_pieces
from ..evaluation.quality import SAMPLE_SPACING, constraint_samples, quality_report
from ..evaluation.quality3d import quality_report_3d
from ..formats.stream import Stream, StreamWriter, read_stream
from ..method.identify import PROGRESS_EVERY, ConstraintIdentifier
from ..method.primitives import PRIMITIVE_TYPES, primitive_set, primitive_sets_of_dimension
from ..paper import DEFAULTS, DIMENSION_DEFAULTS
from ..parameters import check
from ..sim import CarSpace, ConfigurationSpace, controller_class, load_world, make_controller, robot_space
from ..sim.car import THETA_SCALE
from ..sim.cspace3d import constraint_surface_samples
from ..sim.explore import BOUNDARY_LOSS

__all__ = ["RunSettings", "simulate", "simulate_to", "controller_of", "replayed", "run_identification", "measure_map"]


#: The car's driving, revised when its streams change: 2, theta kept in [0, 2 pi) and the reversal when wedged.
CAR_REVISION = 2
#: The periodic axes of each robot's space (``RunSettings.dof`` -> ``period``), for ``periodic``.
_SPACE_PERIODS = {2: ConfigurationSpace.period, 3: CarSpace.period}


@dataclass(frozen=True)
class RunSettings:
    """Everything one run depends on; the paper's values by default.

    ``dof=3`` runs the rectangular car-like robot of Section 5 (random
    controller only, polygon primitives, points in (x, y, theta / 2));
    ``periodic`` then treats theta as periodic (:mod:`cmaplib.method.periodic`).
    ``refine`` (beyond the paper, :mod:`cmaplib.method.refine`): refine the model
    every ``refine`` points and at the end of the stream, keeping the lower
    f_err of that and of the greedy's model refined at the end (never worse
    than the greedy: ``ConstraintIdentifier.finish``); ``refine`` at or above
    ``points`` refines at the end only; 0, the paper, never.
    ``min_obstacle_area`` [m^2]: a map_server world's specks smaller than it
    are made free (:func:`cmaplib.sim.load_world`); 0 keeps them.
    ``trace_spacing`` [robot radii]: the exploring controller's largest
    spacing of contacts along a trace (:class:`cmaplib.sim.Explorer`); None,
    its default (``SPACING_RADII``, 0.4); below ``alpha / beta`` every contact
    is that far from the last (0.12 on Willow at r = 0.25 m: 0.03 m, for
    coverage at eps = 0.01 m; docs/decisions.md).
    ``boundary_loss``: the exploring controller's largest share of the traced
    length left uncovered at the boundaries between primitives
    (:class:`cmaplib.sim.Explorer`; it binds only where alpha / beta > 2 eps);
    None, its default (``BOUNDARY_LOSS``, 0.03); ``inf``, off (the trace's
    spacing before that cap).
    """

    environment: str
    _: KW_ONLY
    points: int = 1000
    seed: int = 0
    controller: str = "random"
    contact_model: str = "stepping"
    robot_radius: float = DEFAULTS["robot_radius"]
    step: float = DEFAULTS["step"]
    primitives: str = DIMENSION_DEFAULTS[2]["primitives"]
    operations: str = DIMENSION_DEFAULTS[2]["operations"]
    alpha: float = DEFAULTS["alpha"]
    beta: float = DEFAULTS["beta"]
    eps: float = DEFAULTS["eps"]
    start: tuple | None = None
    replay: str | None = None
    sample_spacing: float = SAMPLE_SPACING
    forced_split: bool = True
    checkpoints: tuple = ()
    scale: float = 1.0
    heading: float | None = None
    wall_spacing: float = 0.25
    dof: int = 2
    periodic: bool = False
    refine: int = 0
    min_obstacle_area: float = 0.0
    trace_spacing: float | None = None
    boundary_loss: float | None = None

    def __post_init__(self):
        for name in ("alpha", "beta", "eps", "robot_radius", "step", "min_obstacle_area", "trace_spacing",
                     "boundary_loss"):
            if getattr(self, name) is not None:
                check("parameters", name, getattr(self, name))
        if self.dof not in (2, 3):
            raise InputError("parameters", "dof", self.dof, "must be 2 (circular robot) or 3 (rectangular robot)")
        if any(PRIMITIVE_TYPES[k].dimension != self.dof for k in primitive_set(self.primitives)):
            raise InputError("parameters", "primitives", self.primitives,
                             f"{self.dof} degrees of freedom need {primitive_sets_of_dimension(self.dof)}")
        contact_models = controller_class(self.controller, self.dof).contact_models
        if self.contact_model not in contact_models:
            raise InputError("parameters", "contact_model", self.contact_model,
                             f"the {self.controller} controller of {self.dof} degrees of freedom supports "
                             f"{list(contact_models)}")

    def world(self):
        """The settings' world (scaled when ``scale`` is not 1)."""
        world = load_world(self.environment, start=self.start, min_obstacle_area=self.min_obstacle_area)
        return world if self.scale == 1 else world.scaled(self.scale)

    def space(self):
        """The settings' configuration space (:func:`cmaplib.sim.robot_space`: the car's for ``dof=3``)."""
        return robot_space(self.world(), dof=self.dof, robot_radius=self.robot_radius)

    def identifier_options(self) -> dict:
        """Keyword arguments of the run's :class:`ConstraintIdentifier`."""
        options = {"alpha": self.alpha, "beta": self.beta, "eps": self.eps, "primitives": self.primitives,
                   "operations": self.operations, "forced_split": self.forced_split, "period": self.period}
        if not self.refine:
            return options  # (the paper's: as before)
        return {**options, "refine": "end" if self.points is not None and self.refine >= self.points else self.refine}

    @property
    def period(self):
        """The identifier's period vector: the space's periodic axis (theta / 2) when ``periodic``, else None."""
        return _SPACE_PERIODS[self.dof] if self.periodic else None

    def stream_key(self) -> tuple:
        """What the stream depends on: runs with equal keys see identical points."""
        # the exploring controller maps as it goes, so its points depend on the identifier's settings too
        explorer = () if self.controller != "explore" else (
            *self.identifier_options().values(),
            "boundary_loss", BOUNDARY_LOSS if self.boundary_loss is None else self.boundary_loss)
        return (self.environment, self.points, self.seed, self.controller, self.contact_model,
                self.robot_radius, self.step, self.start, self.replay, self.scale, self.heading,
                self.wall_spacing, self.dof, *explorer,
                *((self.min_obstacle_area,) if self.min_obstacle_area else ()),  # (0: the keys of before)
                *(("trace_spacing", self.trace_spacing) if self.trace_spacing is not None else ()),
                *(("car", CAR_REVISION) if self.dof == 3 else ()))


def simulate(settings: RunSettings, space=None) -> Stream:
    """The stream of constrained points a controller observes in the settings' world."""
    return controller_of(settings, space).run(settings.points)


def simulate_to(settings: RunSettings, path, *, space=None, progress=None) -> int:
    """Simulate the settings' stream into the CSV ``path``, each contact written as it comes; return the count.

    The same stream as :func:`simulate` (the same rows :func:`write_stream`
    writes), in flat memory; the file appears when the stream is complete
    (an interrupted run leaves none). ``progress(done, total)`` every
    ``PROGRESS_EVERY`` contacts.
    """
    controller, count = controller_of(settings, space), 0
    with StreamWriter(path, controller.space.dimension) as write:
        for count, (point, direction, route, travelled) in enumerate(controller.contacts(settings.points), 1):
            write(point, direction, travelled, route)
            if progress is not None and count % PROGRESS_EVERY == 0:
                progress(count, settings.points)
    return count


def controller_of(settings: RunSettings, space=None):
    """The settings' controller in their space (built from the settings when not given), at its start."""
    if space is None:
        space = settings.space()
    options = {} if settings.heading is None else {"heading": settings.heading}
    if settings.controller == "wall":
        options["spacing"] = settings.wall_spacing
    if settings.controller == "explore":  # it maps as it goes, with the settings the stream is identified with
        options["identifier"] = settings.identifier_options()
        if settings.trace_spacing is not None:
            options["max_spacing"] = settings.trace_spacing * settings.robot_radius
        if settings.boundary_loss is not None:
            options["boundary_loss"] = settings.boundary_loss
    # (the start is the space's: the settings' world holds it)
    return make_controller(settings.controller, space, seed=settings.seed, step=settings.step,
                           contact_model=settings.contact_model, **options)


def replayed(settings: RunSettings, space, recorded: Stream | None = None) -> Stream:
    """The first ``settings.points`` of the recorded stream ``settings.replay`` (read unless ``recorded``), checked.

    Its columns must be the settings' degrees of freedom and its points
    inside the world (within eps of its boundary).
    """
    stream = (read_stream(settings.replay) if recorded is None else recorded).head(settings.points)
    if stream.points.shape[1] != settings.dof:
        names = ["x", "y", "theta"]
        raise InputError(settings.replay, "columns", names[:stream.points.shape[1]],
                         f"a {settings.dof}-degree-of-freedom run needs {', '.join(names[:settings.dof])}"
                         f"{'' if settings.dof == 3 else ' without theta'}")
    _check_inside(stream, space, settings.replay, settings.eps)
    return stream


def _check_inside(stream: Stream, space, source: str, eps: float) -> None:
    """A replayed stream must lie in the world it is replayed in (within eps of its boundary)."""
    region = shapely.buffer(space.world.boundary, eps)
    inside = shapely.contains_xy(region, stream.points[:, 0], stream.points[:, 1])
    if not inside.all():
        first = int(np.flatnonzero(~inside)[0])
        raise InputError(source, f"line {first + 2}, columns x, y", stream.points[first].tolist(),
                         f"outside the boundary of {space.world.name} ({int((~inside).sum())} such points)")


def run_identification(settings: RunSettings, *, stream: Stream | None = None, space=None, resume=None,
                       progress=None):
    """Simulate (or replay), identify and measure.

    Parameters
    ----------
    settings : RunSettings
    stream : Stream, optional
        A stream to identify instead of simulating one.
    space : ConfigurationSpace, optional
        The settings' configuration space, when the caller has built it.
    resume : SavedMap, optional
        A map saved with its points after ``points_seen`` points of this
        stream (:func:`cmaplib.formats.geojson.read_map`): the identification starts
        from it and integrates the rest (``ConstraintIdentifier.start_from``);
        its alpha and beta must be the settings'.
    progress : callable, optional
        ``progress(done, total)`` after every ``PROGRESS_EVERY`` identified
        points and at the end (the command line's progress bar).

    Returns
    -------
    rows : list of dict
        One per checkpoint (``settings.checkpoints``, or only the whole
        stream): the settings, the quality report
        (``cmaplib.evaluation.quality.quality_report``) of the model after that many
        points, its f_err and the ground-truth numbers beside it
        (``cmaplib.evaluation.ground_truth.gap_report``; None in 3-D), forced splits, distance travelled and timings.
    identifier : ConstraintIdentifier
    stream : Stream

    Examples
    --------
    >>> rows, identifier, stream = run_identification(
    ...     RunSettings("fig1_office", points=200, seed=0, contact_model="exact", alpha=0.01))
    >>> len(rows), rows[-1]["points"], rows[-1]["primitives"], round(rows[-1]["coverage_percent"], 1)
    (1, 200, 27, 52.3)
    """
    if space is None:
        space = settings.space()
    started = time.perf_counter()
    if stream is None and settings.replay:
        stream = replayed(settings, space)
    elif stream is None:
        stream = simulate(settings, space)
    seconds_simulate = time.perf_counter() - started
    identifier = ConstraintIdentifier(**settings.identifier_options())
    done = 0
    if resume is not None:
        done = _resume(identifier, resume, settings, len(stream))
    if settings.refine:
        identifier.keep_greedy()  # (a batch run: never worse than the greedy, finish below)
    points = space.to_identification(stream.points)
    measure = _MEASURES[space.dimension](settings, space, stream, points)
    checkpoints = sorted({min(int(c), len(stream)) for c in settings.checkpoints if c > done} | {len(stream)})
    rows, seconds_identify = [], 0.0
    for checkpoint in checkpoints:
        started = time.perf_counter()
        for i in range(done, checkpoint):
            identifier.partial_fit(points[i], stream.directions[i], stream.paths[i])
            if progress is not None and (i + 1) % PROGRESS_EVERY == 0:
                progress(i + 1, len(stream))
        if checkpoint == len(stream):  # (the end of the stream: every earlier checkpoint is the model the
            identifier.finish()          # later steps start from)
        seconds_identify += time.perf_counter() - started
        done = checkpoint
        report = measure.report(identifier.model_, checkpoint)
        rows.append({
            "environment": space.world.name,
            "points": checkpoint,
            "seed": settings.seed,
            "controller": settings.controller if not settings.replay else f"replay:{settings.replay}",
            "contact_model": settings.contact_model,
            "robot_radius": None if space.robot_radius is None else settings.robot_radius,
            "primitive_set": settings.primitives,
            "operation_set": settings.operations,
            "alpha": settings.alpha,
            "beta": settings.beta,
            "eps": settings.eps,
            "forced_split": settings.forced_split,
            **measure.columns,
            **({"refine": settings.refine, "refined": identifier.n_refined_, "schedule": identifier.schedule_}
               if settings.refine else {}),
            **({"boundary_loss": settings.boundary_loss} if settings.boundary_loss is not None else {}),
            **report,
            "sample_spacing": settings.sample_spacing,
            "forced_splits": identifier.n_forced_splits_,
            "travelled": float(stream.travelled[checkpoint - 1]) if checkpoint else 0.0,
            "seconds_simulate": seconds_simulate,
            "seconds_identify": seconds_identify,
            "points_per_second": checkpoint / seconds_identify if seconds_identify > 0 else float("inf"),
        })
    if progress is not None:
        progress(len(stream), len(stream))
    return rows, identifier, stream


def _resume(identifier, saved, settings: RunSettings, length: int) -> int:
    """Start ``identifier`` from the saved map; return how many of the stream's points it holds."""
    source = saved.source
    # (a map written before min_obstacle_area was recorded says None: any world)
    for name, value in (("alpha", saved.model.alpha), ("beta", saved.model.beta),
                        ("min_obstacle_area", saved.min_obstacle_area)):
        if value is not None and value != getattr(settings, name):
            raise InputError(source, name, getattr(settings, name),
                             f"the map was identified with {name} {value!r}: continue it with the same")
    seen = saved.points_seen if saved.points_seen is not None else saved.model.n
    if seen > length:
        raise InputError(source, "points_seen", seen, f"the map holds more points than the stream's {length}")
    identifier.start_from(saved.model, seen)
    return seen


class _DiscMeasures:
    """What a run of the disc measures at a checkpoint: Eq. (9)-(11), bytes, and the ground truth beside them.

    The coverage samples along the constraints and each point's piece of
    constraint are computed once for the run; the memos hold what later
    checkpoints of the stream need again.
    """

    #: Columns of the 2-D runs beyond the shared ones (none).
    columns: dict = {}

    def __init__(self, settings: RunSettings, space, stream: Stream, points: np.ndarray):
        self.settings, self.space, self.stream, self.points = settings, space, stream, points
        self.samples = constraint_samples(space.constraints, settings.sample_spacing)
        self.owner = assign_points(constraint_pieces(space), stream.points) if len(stream) else None
        self.precision_memo, self.truth_memo = {}, {}

    def report(self, model, checkpoint: int) -> dict:
        settings, space = self.settings, self.space
        report = quality_report(model, space, settings.eps, settings.sample_spacing, self.precision_memo,
                                self.samples)
        report.update(gap_report(model, space, self.points[:checkpoint], self.stream.directions[:checkpoint],
                                 settings.eps, settings.primitives, settings.sample_spacing,
                                 None if self.owner is None else self.owner[:checkpoint], self.truth_memo,
                                 self.samples))
        if settings.min_obstacle_area:
            report["specks_removed"] = space.world.specks_removed
        return report


class _CarMeasures:
    """What a run of the car measures at a checkpoint: the 3-D quality report and the ground truth beside it.

    Each point's and each surface sample's contact piece are found once for the
    run (``cmaplib.evaluation.ground_truth3d``); the memo keeps the strips of
    the pieces whose points did not change since an earlier checkpoint.
    """

    def __init__(self, settings: RunSettings, space, stream: Stream, points: np.ndarray):
        self.settings, self.stream, self.points = settings, stream, points
        self.columns = {"dof": 3, "periodic": settings.periodic}
        self.surface = constraint_surface_samples(space.world)
        self.world = space.world
        self.surface_pieces = contact_pieces(space.world, self.surface / [1.0, 1.0, THETA_SCALE])
        self.owner = contact_pieces(space.world, stream.points) if len(stream) else np.empty(0, int)
        self.truth_memo = {}

    def report(self, model, checkpoint: int) -> dict:
        report = quality_report_3d(model, self.world, self.settings.eps, self.surface)
        report.update(gap_report_3d(model, self.points[:checkpoint], self.stream.directions[:checkpoint],
                                    self.owner[:checkpoint], self.surface, self.surface_pieces, self.settings.eps,
                                    self.settings.primitives, self.truth_memo))
        return report


#: What a run measures, by the dimension of its configuration space.
_MEASURES = {2: _DiscMeasures, 3: _CarMeasures}


def measure_map(model, space, eps: float) -> dict:
    """The quality numbers of any model against a space: what a run reports of its model (``cmap evaluate``).

    ``quality_report`` in 2-D (the default sample spacing), ``quality_report_3d``
    on the car's constraint surface in 3-D, with ``single_points``; no ground
    truth (that needs the stream).
    """
    if space.dimension == 3:
        report = quality_report_3d(model, space.world, eps, constraint_surface_samples(space.world))
    else:
        report = quality_report(model, space, eps)
    return {**report, "single_points": single_points(model)}
