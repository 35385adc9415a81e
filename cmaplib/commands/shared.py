"""What the ``cmap`` commands share: the parser's manners, the world's options, the settings of a run, the
progress bar, the memory check, strict JSON, the note on a fragmented map and the ``--plot`` file."""

from __future__ import annotations

import argparse
import json
import math
import sys

from ..atomic import atomic_write_text
from ..errors import InputError
from ..paper import DEFAULTS, DIMENSION_DEFAULTS
from ..replication.experiment import RunSettings
from ..sim.controllers import CONTACT_MODELS, CONTROLLERS

__all__ = ["Parser", "positive_int", "refine_schedule", "world_options", "run_settings", "check_memory",
           "ProgressBar", "strict_json", "json_line", "fragmentation_hint", "check_plot_path", "save_plot",
           "BYTES_PER_POINT"]


class Parser(argparse.ArgumentParser):
    """argparse's parser, whose errors are one line with status 2 (no usage dump)."""

    def error(self, message):  # one line, status 2, no usage dump
        self.exit(2, f"cmap: error: arguments: {message}\n")


def positive_int(text):
    """A whole number > 0 from the command line."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a whole number > 0") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{value}: must be a whole number > 0")
    return value


def refine_schedule(text):
    """``--refine``'s value: K points, or "end" (once, at the end only)."""
    return text if text == "end" else positive_int(text)


def world_options(sub, points_default) -> None:
    """The options of a command run on a world (simulate, identify): the world, the points, the robot."""
    sub.add_argument("environment", metavar="ENV",
                     help="a name in environments/, a .geojson or map_server .yaml path, or (identify) a "
                          "laser log: a CARMEN log or a ROS bag")
    sub.add_argument("--points", type=positive_int, default=points_default)
    sub.add_argument("--seed", type=int, default=0)
    sub.add_argument("--controller", choices=sorted(CONTROLLERS), default="random")
    sub.add_argument("--robot-radius", type=float, default=DEFAULTS["robot_radius"])
    sub.add_argument("--contact-model", choices=CONTACT_MODELS, default="stepping")
    sub.add_argument("--step", type=float, default=DEFAULTS["step"])
    sub.add_argument("--start", type=float, nargs=2, metavar=("X", "Y"), default=None)
    sub.add_argument("--min-obstacle-area", type=float, default=0.0, metavar="A",
                     help="map_server maps: make occupied specks smaller than A m^2 free (default 0: keep them)")
    sub.add_argument("--trace-spacing", type=float, default=None, metavar="R",
                     help="--controller explore: contacts along a trace at most R robot radii apart (default 0.4; "
                          "below alpha / beta, every contact R radii from the last)")
    sub.add_argument("--boundary-loss", type=float, default=None, metavar="F",
                     help="--controller explore: contacts along a trace at most 2 eps + F x the model's mean "
                          "primitive length apart, so that the boundaries between primitives leave at most a "
                          "share F uncovered (default 0.03, where alpha / beta > 2 eps; inf: off)")
    sub.add_argument("--dof", type=int, choices=(2, 3), default=2,
                     help="2: circular robot (x, y); 3: rectangular car-like robot (x, y, theta)")


def run_settings(args) -> RunSettings:
    """The :class:`~cmaplib.replication.experiment.RunSettings` of ``simulate``'s or ``identify``'s options."""
    fields = dict(environment=args.environment, seed=args.seed, controller=args.controller,
                  contact_model=args.contact_model, robot_radius=args.robot_radius, step=args.step,
                  start=tuple(args.start) if args.start else None, dof=args.dof,
                  min_obstacle_area=args.min_obstacle_area, trace_spacing=args.trace_spacing,
                  boundary_loss=args.boundary_loss)
    if args.points is not None:
        fields["points"] = args.points
    defaults = DIMENSION_DEFAULTS[args.dof]
    fields.update(primitives=getattr(args, "primitives", None) or defaults["primitives"],
                  operations=getattr(args, "operations", None) or defaults["operations"])
    if args.command == "identify":
        fields.update(alpha=args.alpha, beta=args.beta, eps=args.eps, replay=args.replay, periodic=args.periodic,
                      refine=args.points if args.refine == "end" else args.refine)  # (K >= points: the end)
    return RunSettings(**fields)


#: Memory a run needs for each constrained point, measured (docs/decisions.md, "Long runs") [bytes].
BYTES_PER_POINT = 4096


def check_memory(points: int) -> None:
    """Say what a long run needs; refuse one the machine cannot hold (an InputError with the numbers)."""
    need = points * BYTES_PER_POINT
    available = _available_memory()
    if available is not None and need > available:
        raise InputError("arguments", "--points", points,
                         f"needs about {need / 2**30:.1f} GiB ({BYTES_PER_POINT} bytes a point), more than the "
                         f"{available / 2**30:.1f} GiB this machine has available")
    if points >= 1_000_000:
        shown = "" if available is None else f" of the {available / 2**30:.1f} GiB available"
        print(f"cmap: note: {points} points need about {need / 2**30:.1f} GiB{shown}", file=sys.stderr)


def _available_memory() -> int | None:
    """Bytes of memory available to a new process (Linux's MemAvailable), or None where unknown."""
    try:
        for line in open("/proc/meminfo", encoding="ascii"):
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


class ProgressBar:
    """``progress(count, total)`` for a run: it records the count in ``done`` (what Ctrl-C reports) and
    advances a tqdm bar on stderr when that is a terminal (not with --quiet)."""

    def __init__(self, total: int, quiet: bool, done: dict):
        self.bar, self.done = None, done
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit=" points", file=sys.stderr, leave=False, dynamic_ncols=True)

    def __enter__(self):
        return self.update

    def update(self, count: int, total: int) -> None:
        self.done["points"] = count
        if self.bar is not None:
            self.bar.update(count - self.bar.n)

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.close()
        return False


def strict_json(value):
    """``value`` with every non-finite float (NaN, inf) as None: what ``--json`` prints is strict JSON."""
    if isinstance(value, dict):
        return {key: strict_json(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict_json(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def json_line(value) -> str:
    """What ``--json`` prints: ``value`` as one line of strict JSON (:func:`strict_json`)."""
    return json.dumps(strict_json(value), allow_nan=False)


def fragmentation_hint(result: dict) -> str:
    """One line for a run whose map is mostly single points, saying what to try ('' otherwise).

    Mostly: more than half of the primitives hold one point (docs/decisions.md, "The hint").
    """
    primitives, single = result["primitives"], result.get("single_points") or 0
    if primitives == 0 or single <= primitives / 2 or result["alpha"] >= result["eps"]:
        return ""
    return (f"cmap: note: {single} of {primitives} primitives hold a single point ({single} of {result['points']} "
            f"points): alpha {result['alpha']:g} is below what joining these contacts costs (Eq. 3-4); try "
            f"--alpha {result['eps']:g} (alpha = eps, the top of Eq. 8) and see notebooks/gap_anatomy.ipynb")


def check_plot_path(path: str) -> str:
    """The suffix of a ``--plot`` path, which must be .png or .svg."""
    from pathlib import Path

    suffix = Path(path).suffix.lower()
    if suffix not in (".png", ".svg"):
        raise InputError("arguments", "--plot", path, "must end in .png or .svg")
    return suffix


def save_plot(fig, path: str) -> None:
    """Write a figure into ``path`` (.png or .svg) atomically (:func:`~cmaplib.replication.outputs.figure_bytes`)."""
    import matplotlib.pyplot as plt

    from ..replication.outputs import figure_bytes

    rendered = figure_bytes(fig, check_plot_path(path))
    plt.close(fig)
    atomic_write_text(path, rendered)
