"""The ``cmap`` command line: simulate streams and identify maps.

    cmap simulate ENV --points N --seed S [--controller random|wall|explore] [--robot-radius R]
                      [--contact-model M] [--dof 2|3] --out FILE.csv
    cmap identify ENV [--points N] [--seed S] [--controller random|wall|explore] [--replay FILE.csv]
                      [--primitives SET] [--operations A-E|table2] [--alpha A] [--beta B] [--eps E]
                      [--robot-radius R] [--contact-model M] [--dof 2|3] [--periodic] [--refine [K]] [--json]

``--refine`` (beyond the paper) refines the model every K points (500 by
default) and at the end, keeping Eq. (4) (:mod:`cmaplib.refine`).
``--dof 3`` drives the 0.4 m x 0.2 m car-like robot of Section 5 and
identifies planar polygons in (x, y, theta / 2) (defaults: ``polygons``,
operation set ``table2``).

Bad input exits with status 2 and one line naming the file, field and value.
"""

from __future__ import annotations

import argparse
import json
import sys

from .errors import InputError
from .experiment import PAPER_DEFAULTS, RunSettings, run_identification, simulate
from .identify import REFINE_EVERY
from .operations import OPERATION_SETS
from .primitives import PRIMITIVE_SETS
from .sim.controllers import CONTACT_MODELS, CONTROLLERS
from .stream import write_stream

__all__ = ["main", "build_parser"]

#: Keys of ``cmap identify --json`` whose values are timings, not results.
TIMING_KEYS = ("seconds_simulate", "seconds_identify", "points_per_second")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2, no usage dump
        self.exit(2, f"cmap: error: arguments: {message}\n")


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--points = {text!r}: must be a whole number > 0") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"--points = {value}: must be a whole number > 0")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="cmap", description="Geometric constraint identification and mapping.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def world_options(sub, points_default):
        sub.add_argument("environment", metavar="ENV",
                         help="a name in environments/, or a .geojson or map_server .yaml path")
        sub.add_argument("--points", type=_positive_int, default=points_default)
        sub.add_argument("--seed", type=int, default=0)
        sub.add_argument("--controller", choices=sorted(CONTROLLERS), default="random")
        sub.add_argument("--robot-radius", type=float, default=PAPER_DEFAULTS["robot_radius"])
        sub.add_argument("--contact-model", choices=CONTACT_MODELS, default="stepping")
        sub.add_argument("--step", type=float, default=PAPER_DEFAULTS["step"])
        sub.add_argument("--start", type=float, nargs=2, metavar=("X", "Y"), default=None)
        sub.add_argument("--dof", type=int, choices=(2, 3), default=2,
                         help="2: circular robot (x, y); 3: rectangular car-like robot (x, y, theta)")

    sim = commands.add_parser("simulate", help="record a stream of constrained points")
    world_options(sim, None)
    sim.add_argument("--out", required=True, help="CSV file to write")

    ident = commands.add_parser("identify", help="identify a map and report its quality")
    world_options(ident, 1000)
    ident.add_argument("--replay", default=None, help="a recorded stream CSV instead of simulating")
    ident.add_argument("--primitives", choices=sorted(PRIMITIVE_SETS), default=None,
                       help="default: lines+arcs+cubics in 2-D, polygons in 3-D")
    ident.add_argument("--operations", choices=sorted(OPERATION_SETS), default=None,
                       help="default: E in 2-D, table2 in 3-D")
    ident.add_argument("--periodic", action="store_true", help="3-D: treat theta as periodic (no seam)")
    ident.add_argument("--alpha", type=float, default=PAPER_DEFAULTS["alpha"])
    ident.add_argument("--beta", type=float, default=PAPER_DEFAULTS["beta"])
    ident.add_argument("--eps", type=float, default=PAPER_DEFAULTS["eps"])
    ident.add_argument("--refine", type=_positive_int, nargs="?", const=REFINE_EVERY, default=0, metavar="K",
                       help=f"beyond the paper: refine every K points and at the end (K = {REFINE_EVERY})")
    ident.add_argument("--json", action="store_true", help="print one JSON object")
    return parser


def _settings(args) -> RunSettings:
    fields = dict(environment=args.environment, seed=args.seed, controller=args.controller,
                  contact_model=args.contact_model, robot_radius=args.robot_radius, step=args.step,
                  start=tuple(args.start) if args.start else None, dof=args.dof)
    if args.points is not None:
        fields["points"] = args.points
    three = args.dof == 3
    fields.update(primitives=getattr(args, "primitives", None) or ("polygons" if three else "lines+arcs+cubics"),
                  operations=getattr(args, "operations", None) or ("table2" if three else "E"))
    if args.command == "identify":
        fields.update(alpha=args.alpha, beta=args.beta, eps=args.eps, replay=args.replay, periodic=args.periodic,
                      refine=args.refine)
    return RunSettings(**fields)


def _summary(result: dict) -> str:
    kinds = ", ".join(f"{n} {k}s" for k, n in sorted(result["primitives_by_type"].items())) or "none"
    if result.get("dof") == 3:
        seam = "periodic theta" if result["periodic"] else "theta in [0, 2 pi)"
        robot, where = f"rectangular robot, {seam}", "on the constraint surface"
        extent, grid = "area", " and 10 degrees"
    else:
        robot = f"contact {result['contact_model']}"
        where = f"(every {result['sample_spacing']} m of {result['constraint_length']:.1f} m of constraints)"
        extent, grid = "length", ""
    paper = ("no size in the paper;" if result["map_bytes"] is None
             else f"{result['map_bytes']} bytes (paper's accounting),")
    return "\n".join([
        f"{result['environment']}: {result['points']} constrained points "
        f"({result['controller']}, seed {result['seed']}, {robot})",
        f"  model      {result['primitives']} primitives ({kinds}); {result['forced_splits']} forced splits",
        f"  coverage   {result['coverage_percent']:.1f}% of {result['samples']} samples {where}",
        f"  precision  {result['precision_percent']:.1f}% of the model's {extent} within eps",
        f"  map        {paper} {result['map_bytes_ours']} bytes ours; "
        f"occupancy grid {result['grid_bytes_10cm']} bytes at 0.1 m{grid}",
        *([] if result.get("truth_f_err") is None else [
            f"  objective  f_err {result['f_err']:.3f} (Eq. 4); the ground-truth model of the same points: "
            f"{result['truth_primitives']} primitives, f_err {result['truth_f_err']:.3f}, "
            f"{result['truth_coverage_percent']:.1f}% coverage; ceiling {result['coverage_ceiling_percent']:.1f}%"]),
        f"  time       simulate {result['seconds_simulate']:.2f} s, identify {result['seconds_identify']:.2f} s "
        f"({result['points_per_second']:.0f} points/s)",
    ])


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        settings = _settings(args)
        if args.command == "simulate":
            if settings.points is None or args.points is None:
                raise InputError("arguments", "--points", None, "simulate needs --points N")
            write_stream(args.out, simulate(settings))
            print(f"wrote {settings.points} constrained points to {args.out}")
            return 0
        rows, _, _ = run_identification(settings)
        result = rows[-1]
    except InputError as error:
        print(f"cmap: error: {error}", file=sys.stderr)
        return 2
    print(json.dumps(result) if args.json else _summary(result))
    hint = fragmentation_hint(result)
    if hint:
        print(hint, file=sys.stderr)
    return 0


def fragmentation_hint(result: dict) -> str:
    """One line for a run whose map is mostly single points, saying what to try ('' otherwise).

    Mostly: more than half of the primitives hold one point (docs/decisions.md, "The hint").
    """
    primitives, single = result["primitives"], result.get("single_points") or 0
    if primitives == 0 or single <= primitives / 2:
        return ""
    return (f"cmap: note: {single} of {primitives} primitives hold a single point ({single} of {result['points']} "
            f"points): alpha {result['alpha']:g} is below what joining these contacts costs (Eq. 3-4); try "
            f"--alpha {result['eps']:g} (alpha = eps, the top of Eq. 8) and see notebooks/gap_anatomy.ipynb")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
