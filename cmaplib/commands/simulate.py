"""``cmap simulate ENV --points N --out FILE.csv``: record a stream of constrained points (4.2.5)."""

from __future__ import annotations

from ..errors import InputError
from ..replication.experiment import simulate_to
from .shared import ProgressBar, check_memory, run_settings, world_options

__all__ = ["add_parser", "run"]


def add_parser(commands) -> None:
    """The ``simulate`` command's options."""
    sim = commands.add_parser("simulate", help="record a stream of constrained points")
    world_options(sim, None)
    sim.add_argument("--out", required=True, help="CSV file to write (row by row; it appears when complete)")
    sim.add_argument("--quiet", action="store_true", help="no progress bar on a terminal")



def run(args, done) -> int:
    """``cmap simulate``: the stream, written row by row (it appears when complete)."""
    settings = run_settings(args)
    if settings.points is None or args.points is None:
        raise InputError("arguments", "--points", None, "simulate needs --points N")
    check_memory(1)  # (a stream written as it goes: flat memory)
    with ProgressBar(settings.points, args.quiet, done) as progress:
        count = simulate_to(settings, args.out, progress=progress)
    print(f"wrote {count} constrained points to {args.out}")
    return 0
