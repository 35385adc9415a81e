"""The ``cmap`` command line: simulate streams, identify maps, save, evaluate, export and plan on them.

    cmap simulate ENV --points N --seed S [--controller random|wall|explore] [--robot-radius R]
                      [--contact-model M] [--dof 2|3] --out FILE.csv
    cmap identify ENV [--points N] [--seed S] [--controller random|wall|explore] [--replay FILE.csv]
                      [--primitives SET] [--operations A-E|table2] [--alpha A] [--beta B] [--eps E]
                      [--robot-radius R] [--contact-model M] [--dof 2|3] [--periodic] [--refine [K|end]] [--json]
                      [--map-out MAP.geojson [--with-points]] [--continue MAP.geojson] [--plot FILE.png|svg]
    cmap evaluate ENV MAP.geojson [--json] [--plot FILE.png|svg]
    cmap export MAP.geojson --map-server OUT.yaml --resolution R
    cmap plan MAP.geojson --from X Y --to X Y [--clearance C] [--gap D] [--no-discs] [--out PATH.geojson]
              [--plot FILE]

``--refine K`` (beyond the paper) refines the model every K points and at the
end, keeping Eq. (4) (:mod:`cmaplib.method.refine`) and the lower f_err of that
schedule and the greedy refined once: never worse than the greedy. The flag
alone is the studies' schedule, K = ``REFINE_EVERY`` (500); ``--refine end``
refines once, at the end only.
``--dof 3`` drives the 0.4 m x 0.2 m car-like robot of Section 5 and
identifies planar polygons in (x, y, theta / 2) (defaults: ``polygons``,
operation set ``table2``). ``--replay`` identifies the whole recorded stream
unless ``--points N`` asks for its first N.

``--map-out`` saves the identified map as GeoJSON (:mod:`cmaplib.formats.geojson`;
``--with-points`` keeps the constrained points, so that ``--continue`` can
integrate the rest of a replayed stream into it, giving the model the
uninterrupted run gives). ``evaluate`` measures a saved map against a world:
the numbers ``identify`` reported for it. ``export`` writes a map_server
occupancy grid of the configuration space (:mod:`cmaplib.formats.map_server`: plan on
it with zero inflation).

``--json`` prints strict JSON: a number that is not finite (``travelled`` of
a stream recorded without it, say) is null. On a terminal ``identify`` shows
a progress bar on stderr (``--quiet``: none); a run of a million points or
more says first what memory it needs, and one the machine cannot hold is
refused with the numbers. Ctrl-C ends a run with status 130 and one line;
every file is written atomically, so none is left half-written.

Bad input exits with status 2 and one line naming the file, field and value.
"""

from __future__ import annotations

import sys

from .commands import evaluate, export, identify, plan, simulate
from .commands.shared import Parser
from .errors import InputError

__all__ = ["main", "build_parser", "COMMANDS"]

#: The commands, each a module of :mod:`cmaplib.commands` with ``add_parser(commands)`` and ``run(args, done)``.
COMMANDS = {"simulate": simulate, "identify": identify, "evaluate": evaluate, "plan": plan, "export": export}


def build_parser() -> Parser:
    """The ``cmap`` parser: one sub-command a module of :data:`COMMANDS`."""
    parser = Parser(prog="cmap", description="Geometric constraint identification and mapping.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in COMMANDS.values():
        command.add_parser(commands)
    return parser


def main(argv=None) -> int:
    """Run ``cmap`` with ``argv`` (the process's by default); the exit status."""
    args = build_parser().parse_args(argv)
    done = {"points": 0}
    try:
        return _main(args, done)
    except KeyboardInterrupt:  # (every file is written atomically: nothing half-written is left)
        print(f"cmap: interrupted after {done['points']} points; no file written", file=sys.stderr)
        return 130


def _main(args, done) -> int:
    try:
        return COMMANDS[args.command].run(args, done)
    except InputError as error:
        print(f"cmap: error: {error}", file=sys.stderr)
        return 2
    except RuntimeError as error:  # (a simulation that cannot go on: one line, not a traceback)
        print(f"cmap: error: {' '.join(str(error).split())}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
