"""ROS map_server occupancy grids (YAML + image), read and written; a saved map as such a grid.

:func:`read_grid` reads any map_server map (a building's SLAM map: the
worlds of ``environments/`` and ``cmap identify building.yaml``);
:func:`write_grid` writes one. A saved map is written as a grid of the
configuration space (:func:`write_map_server`):

The grid is of the robot's *centre*: a cell is occupied where a constraint
primitive passes (the primitives are constraints on the centre, not
obstacles), free where the centre may go, unknown elsewhere. A planner that
reads it must therefore run with zero inflation (the robot's radius is
already in the constraints); the YAML says so in a comment.

Free space is what a 4-connected flood from the free side of the primitives
reaches without crossing an occupied cell. The seeds: each constrained point
moved two cells back along the robot's motion when the map holds its points;
otherwise each line's and arc's middle moved two cells to its free side
(its normal, its inside). Where the map has a gap wider than a cell the
flood passes it: the free region is then larger than the world's (coverage
tells how complete the map is).

The image follows map_server's trinary convention: occupied 0 (black), free
254, unknown 205, with ``negate: 0``, ``occupied_thresh: 0.65`` and
``free_thresh: 0.196``.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import yaml
from PIL import Image
from scipy import ndimage

from ..atomic import atomic_write_text
from ..errors import InputError
from ..geometry.cells import polyline_samples
from ..parameters import check

__all__ = ["OCCUPIED", "FREE", "UNKNOWN", "rasterise", "write_map_server", "grid_image", "write_grid", "read_grid"]

#: map_server's trinary grey levels (``mode: trinary``).
OCCUPIED, FREE, UNKNOWN = 0, 254, 205

#: Cells of unknown space kept around the map's bounds.
MARGIN_CELLS = 3


def rasterise(model, resolution: float):
    """The occupancy grid of a 2-D map: ``(image, origin)``.

    ``image`` (rows, cols) of uint8, row 0 the top of the map (image order),
    with ``OCCUPIED``, ``FREE`` and ``UNKNOWN``; ``origin`` (x, y) of its
    bottom-left corner [m].
    """
    if not resolution > 0:
        raise InputError("arguments", "--resolution", resolution, "must be > 0")
    if not model.primitives:
        raise InputError("map", "features", 0, "an empty map has nothing to rasterise")
    if model.primitives[0].dimension != 2:
        raise InputError("map", "dimension", model.primitives[0].dimension,
                         "a map_server grid is of a 2-D map (the car's 3-D polygons have no such grid)")
    lines = [np.asarray(p.polyline(resolution / 4)) for p in model.primitives]
    everything = np.vstack(lines)
    lo = np.floor(everything.min(axis=0) / resolution) * resolution - MARGIN_CELLS * resolution
    hi = everything.max(axis=0) + MARGIN_CELLS * resolution
    cols, rows = (np.ceil((hi - lo) / resolution).astype(int) + 1).tolist()
    if rows * cols > 200_000_000:
        raise InputError("arguments", "--resolution", resolution,
                         f"a grid of {rows} x {cols} cells: choose a coarser resolution")
    occupied = np.zeros((rows, cols), dtype=bool)
    for vertices in lines:
        occupied[_cells(polyline_samples(vertices, resolution), lo, resolution, rows)] = True
    seeds = _seeds(model, resolution)
    row, col = _cells(seeds, lo, resolution, rows)
    inside = (row >= 0) & (row < rows) & (col >= 0) & (col < cols)
    row, col = row[inside], col[inside]
    keep = ~occupied[row, col]
    labels, _ = ndimage.label(~occupied)  # 4-connected components of the cells not occupied
    reached = np.unique(labels[row[keep], col[keep]])
    free = np.isin(labels, reached[reached > 0])
    image = np.full((rows, cols), UNKNOWN, dtype=np.uint8)
    image[free] = FREE
    image[occupied] = OCCUPIED
    return image, (float(lo[0]), float(lo[1]))


def write_map_server(model, yaml_path, resolution: float, source: str = "") -> tuple[Path, Path]:
    """Write the grid of :func:`rasterise` as ``yaml_path`` and a PGM beside it; return both paths."""
    image, origin = rasterise(model, resolution)
    return write_grid(image, yaml_path, resolution, origin, "\n".join([
        "cmaplib: an occupancy grid of the configuration space (the robot's centre), from " + (source or "a saved map"),
        "occupied cells are the identified constraints on the centre: plan with zero inflation",
        "(robot radius 0); unknown (205) is what the map does not reach"]))


def _cells(points: np.ndarray, origin, resolution: float, rows: int):
    """(row, col) of the cells holding the points (row 0 at the top)."""
    col = np.floor((points[:, 0] - origin[0]) / resolution).astype(int)
    row = rows - 1 - np.floor((points[:, 1] - origin[1]) / resolution).astype(int)
    return (row, col)


def _seeds(model, resolution: float) -> np.ndarray:
    """Points on the free side of the constraints, two cells from them (see the module)."""
    back = 2.0 * resolution
    seeds = []
    for primitive in model.primitives:
        points, directions = np.asarray(primitive.points), np.asarray(primitive.directions)
        if len(points) and np.any(directions):
            norms = np.linalg.norm(directions, axis=1, keepdims=True)
            moving = norms[:, 0] > 0
            seeds.append(points[moving] - back * directions[moving] / norms[moving])
        elif primitive.kind == "line" and primitive.length > 0:
            seeds.append(((primitive.start + primitive.end) / 2 - back * primitive.normal)[None])
        elif primitive.kind == "arc" and not primitive.is_straight and primitive.length > 0:
            arc = primitive.polyline(resolution)
            middle = arc[len(arc) // 2]
            outward = (middle - primitive.center) / primitive.radius
            seeds.append((middle - back * outward if primitive.inside else middle + back * outward)[None])
    return np.vstack(seeds) if seeds else np.empty((0, 2))


def grid_image(free: np.ndarray, occupied=None) -> np.ndarray:
    """map_server's trinary image of a free mask: 254 free, 0 occupied, 205 unknown (not free, not ``occupied``)."""
    image = np.where(free, FREE, OCCUPIED).astype(np.uint8)
    if occupied is not None:
        image[~free & ~np.asarray(occupied, dtype=bool)] = UNKNOWN
    return image


def write_grid(image: np.ndarray, yaml_path, resolution: float, origin=(0.0, 0.0), comment: str = "",
               ) -> tuple[Path, Path]:
    """Write a trinary grey image (:func:`grid_image`) as a map_server YAML and a PGM beside it; return both paths.

    ``origin`` is the map position of the image's lower-left corner [m];
    ``comment`` goes at the top of the YAML, each line after a ``#``.
    """
    from PIL import Image

    yaml_path = Path(yaml_path)
    pgm = yaml_path.with_suffix(".pgm")
    buffer = io.BytesIO()
    Image.fromarray(np.asarray(image, dtype=np.uint8), mode="L").save(buffer, format="PPM")  # (binary PGM, P5)
    atomic_write_text(pgm, buffer.getvalue())
    atomic_write_text(yaml_path, "\n".join([
        *(f"# {line}" for line in comment.splitlines()), f"image: {pgm.name}", "mode: trinary",
        f"resolution: {float(resolution)!r}", f"origin: [{float(origin[0])!r}, {float(origin[1])!r}, 0.0]",
        "negate: 0", "occupied_thresh: 0.65", "free_thresh: 0.196", ""]))
    return yaml_path, pgm


def read_grid(path) -> tuple[np.ndarray, float, tuple[float, float]]:
    """A map_server map's free cells (row 0 at the top), its resolution [m] and origin (x, y) [m].

    A cell is free when its occupancy probability is below ``free_thresh``
    (occupied and unknown cells are not free).

    Raises
    ------
    InputError
        Naming the file, field and value of anything malformed.
    """
    path = Path(path)
    source = str(path)
    try:
        meta = yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(source, "file", f"byte {exc.start}", "not UTF-8 text: not a map_server YAML") from None
    except yaml.YAMLError as exc:
        raise InputError(source, "file", path.name, f"not valid YAML ({exc})") from None
    if not isinstance(meta, dict):
        raise InputError(source, "file", type(meta).__name__, "expected a map_server mapping")
    for key in ("image", "resolution", "origin", "occupied_thresh", "free_thresh"):
        if key not in meta:
            raise InputError(source, key, None, "missing map_server field")
    resolution = check(source, "resolution", meta["resolution"])
    occupied = check(source, "occupied_thresh", meta["occupied_thresh"])
    free = check(source, "free_thresh", meta["free_thresh"])
    if free >= occupied:
        raise InputError(source, "free_thresh", free, f"must be below occupied_thresh ({occupied})")
    origin = meta["origin"]
    if not isinstance(origin, list) or len(origin) < 2:
        raise InputError(source, "origin", origin, "expected [x, y, yaw]")
    ox, oy = (check(source, "origin", origin[i], f"origin[{i}]") for i in range(2))
    negate = meta.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise InputError(source, "negate", negate, "must be 0 or 1")
    image_path = (path.parent / str(meta["image"])).resolve()
    try:
        with Image.open(image_path) as image:
            pixels = np.asarray(image.convert("L"), dtype=float)
    except (OSError, ValueError, SyntaxError) as exc:  # PIL reports a bad header as any of these
        raise InputError(source, "image", str(meta["image"]), f"cannot read the image ({exc})") from None
    # map_server: p = (255 - value) / 255 is the occupancy probability (inverted when negate)
    occupancy = pixels / 255.0 if negate else (255.0 - pixels) / 255.0
    free_mask = occupancy < free
    if not free_mask.any():
        raise InputError(source, "image", str(meta["image"]), "no free cell: the map is all occupied or unknown")
    return free_mask, resolution, (ox, oy)
