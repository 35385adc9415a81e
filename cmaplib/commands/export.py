"""``cmap export MAP.geojson --map-server OUT.yaml``: a saved map for other tools (a map_server grid)."""

from __future__ import annotations

from ..formats.geojson import read_map
from ..formats.map_server import write_map_server

__all__ = ["add_parser", "run"]


def add_parser(commands) -> None:
    """The ``export`` command's options."""
    export = commands.add_parser("export", help="write a saved map for other tools")
    export.add_argument("map", metavar="MAP.geojson")
    export.add_argument("--map-server", required=True, metavar="OUT.yaml",
                        help="a map_server occupancy grid of the configuration space (PGM beside it)")
    export.add_argument("--resolution", type=float, default=0.05, help="cell size [m] (0.05)")


def run(args, done=None) -> int:
    """``cmap export``: a saved map for other tools (a map_server grid)."""
    saved = read_map(args.map)
    yaml_path, pgm = write_map_server(saved.model, args.map_server, args.resolution, source=args.map)
    print(f"wrote {yaml_path} and {pgm} (configuration space at {args.resolution:g} m: plan with zero inflation)")
    return 0
