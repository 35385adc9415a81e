"""Worlds as data files: GeoJSON floor plans and ROS map_server occupancy grids.

GeoJSON schema (environments/README.md): a FeatureCollection in metres whose
features carry ``properties.role``:

- ``"boundary"``: one Polygon (holes allowed); its inside is where the robot may be;
- ``"obstacle"``: Polygon / MultiPolygon, or LineString / MultiLineString (thin walls);
- ``"start"``: one Point, the robot's start.

A top-level ``"name"`` is optional. A map_server YAML names an image (PGM or
PNG) whose occupied and unknown cells are obstacles.
"""

from __future__ import annotations

import dataclasses
import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
import shapely.affinity
import shapely.geometry
from scipy import ndimage

from ..errors import InputError
from ..formats.map_server import read_grid
from .floorplan import remove_specks

__all__ = ["World", "load_world", "world_from_grid", "environment_path", "ENVIRONMENTS_DIR",
           "MAX_COORDINATE"]

def _environments_dir() -> Path:
    """Where the named worlds are: ``cmaplib/environments`` in a wheel, else ``environments/`` of a checkout."""
    installed, checkout = (Path(__file__).resolve().parents[k] / "environments" for k in (1, 2))
    return installed if any(installed.glob("*.geojson")) else checkout


#: Where the named environments live (``cmap identify aaai1994`` reads ``aaai1994.geojson`` there).
ENVIRONMENTS_DIR = _environments_dir()
#: Coordinates beyond this are taken as a unit mistake, not a building [m].
MAX_COORDINATE = 1.0e5

_ROLES = ("boundary", "obstacle", "start")
_OBSTACLE_TYPES = ("Polygon", "MultiPolygon", "LineString", "MultiLineString")


@dataclass(frozen=True)
class World:
    """A floor plan: where the robot may be, what is in the way, where it starts.

    Attributes
    ----------
    name : str
    boundary : shapely Polygon or MultiPolygon
        The robot may be inside it; its rings are walls [m].
    obstacles : shapely geometry
        Union of obstacles (areas and thin walls); empty when there are none [m].
    start : shapely Point or None
        The robot's start [m]; None lets the configuration space choose one.
    source : str
        The file it came from (for error messages).
    specks_removed : int
        Occupied components of a map_server map made free by its loader's
        ``min_obstacle_area`` (:func:`cmaplib.sim.floorplan.remove_specks`).
    """

    name: str
    boundary: shapely.Geometry
    obstacles: shapely.Geometry
    start: shapely.Point | None
    source: str = "<memory>"
    specks_removed: int = 0

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(min x, min y, max x, max y) of the boundary [m]."""
        return tuple(float(v) for v in self.boundary.bounds)

    def scaled(self, factor: float) -> World:
        """The same floor plan ``factor`` times larger about the origin (the robot keeps its size)."""
        if not (np.isfinite(factor) and factor > 0):
            raise InputError(self.source, "scale", factor, "must be a finite number > 0")
        grow = lambda g: shapely.affinity.scale(g, factor, factor, origin=(0, 0))  # noqa: E731
        start = None if self.start is None else grow(self.start)
        name = self.name if factor == 1 else f"{self.name}x{factor:g}"
        return World(name, grow(self.boundary), grow(self.obstacles), start, self.source, self.specks_removed)


def environment_path(name_or_path) -> Path:
    """Resolve an environment name (``"aaai1994"``) or a path to a file."""
    path = Path(name_or_path)
    if path.suffix in (".geojson", ".json", ".yaml", ".yml"):
        return path
    for suffix in (".geojson", ".yaml"):
        candidate = ENVIRONMENTS_DIR / f"{name_or_path}{suffix}"
        if candidate.exists():
            return candidate
    known = sorted(p.stem for p in ENVIRONMENTS_DIR.glob("*.geojson"))
    names = ", ".join(known) if known else f"none found in {ENVIRONMENTS_DIR}: a broken install?"
    raise InputError("arguments", "ENV", str(name_or_path),
                     f"not an environment name ({names}) nor a .geojson/.yaml path")


def load_world(name_or_path, *, start=None, min_obstacle_area: float = 0.0) -> World:
    """Load a world from an environment name, a GeoJSON file or a map_server YAML.

    Parameters
    ----------
    name_or_path : str or Path
    start : (float, float), optional
        Override the start [m].
    min_obstacle_area : float
        A map_server map's occupied components smaller than this [m^2] that
        do not touch the image's border are made free (SLAM specks;
        :func:`cmaplib.sim.floorplan.remove_specks`); 0, the default, keeps
        every one. Their number is the world's ``specks_removed``. Not for a
        GeoJSON world (an input error when > 0).

    Raises
    ------
    InputError
        Naming the file, field and value of anything malformed.
    """
    path = environment_path(name_or_path)
    if not path.exists():
        raise InputError(str(path), "file", str(path), "does not exist")
    if path.suffix in (".yaml", ".yml"):
        world = _load_map_server(path, min_obstacle_area)
    elif min_obstacle_area:
        raise InputError(str(path), "min_obstacle_area", min_obstacle_area,
                         "applies to map_server maps (a grid), not to a GeoJSON world")
    else:
        world = _load_geojson(path)
    if start is not None:
        world = World(world.name, world.boundary, world.obstacles, shapely.Point(*map(float, start)),
                      world.source, world.specks_removed)
    return world


# -- GeoJSON ----------------------------------------------------------------------------


def _load_geojson(path: Path) -> World:
    source = str(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(source, "file", path.name, f"not valid JSON ({exc})") from None
    if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
        kind = data.get("type") if isinstance(data, dict) else type(data).__name__
        raise InputError(source, "type", kind, "expected a GeoJSON FeatureCollection")
    features = data.get("features")
    if not isinstance(features, list):
        raise InputError(source, "features", features, "expected a list of features")
    found = {role: [] for role in _ROLES}
    for index, feature in enumerate(features):
        field = f"features[{index}]"
        props = feature.get("properties") if isinstance(feature, dict) else None
        role = props.get("role") if isinstance(props, dict) else None
        if role not in _ROLES:
            raise InputError(source, f"{field}.properties.role", role, f"must be one of {list(_ROLES)}")
        geometry = _geometry(source, f"{field}.geometry", feature.get("geometry"))
        allowed = {"boundary": ("Polygon",), "obstacle": _OBSTACLE_TYPES, "start": ("Point",)}[role]
        if geometry.geom_type not in allowed:
            raise InputError(source, f"{field}.geometry.type", geometry.geom_type,
                             f"a {role} must be a {' or '.join(allowed)}")
        found[role].append((field, geometry))
    for role in ("boundary", "start"):
        if len(found[role]) != 1:
            raise InputError(source, f"features (role {role!r})", len(found[role]),
                             f"need exactly one {role} feature")
    (_, boundary), = found["boundary"]
    obstacles = shapely.union_all([g for _, g in found["obstacle"]]) if found["obstacle"] else (
        shapely.GeometryCollection())
    (start_field, start), = found["start"]
    if not boundary.covers(start):
        raise InputError(source, f"{start_field}.geometry.coordinates", list(start.coords[0]),
                         "the start lies outside the boundary")
    if not obstacles.is_empty and obstacles.intersects(start) and not obstacles.boundary.intersects(start):
        raise InputError(source, f"{start_field}.geometry.coordinates", list(start.coords[0]),
                         "the start lies inside an obstacle")
    return World(str(data.get("name") or path.stem), boundary, obstacles, start, source)


def _geometry(source: str, field: str, raw) -> shapely.Geometry:
    try:
        with warnings.catch_warnings():  # NaN coordinates warn here; they are reported below
            warnings.simplefilter("ignore", RuntimeWarning)
            geometry = shapely.geometry.shape(raw)
    except Exception as exc:  # shapely raises several types for malformed GeoJSON
        raise InputError(source, field, raw, f"not a GeoJSON geometry ({type(exc).__name__}: {exc})") from None
    if geometry.is_empty:
        raise InputError(source, field, raw, "empty geometry")
    coords = shapely.get_coordinates(geometry)
    if not np.all(np.isfinite(coords)):
        raise InputError(source, f"{field}.coordinates", raw, "coordinates must be finite numbers")
    if np.abs(coords).max() > MAX_COORDINATE:
        raise InputError(source, f"{field}.coordinates", float(np.abs(coords).max()),
                         f"coordinates beyond {MAX_COORDINATE:g} m: are the units metres?")
    if not geometry.is_valid:
        raise InputError(source, field, geometry.geom_type,
                         f"invalid geometry: {shapely.is_valid_reason(geometry)}")
    if geometry.geom_type.endswith("Polygon") and geometry.area == 0.0:
        raise InputError(source, field, geometry.geom_type, "polygon with zero area")
    return geometry


# -- map_server occupancy grids --------------------------------------------------------------


def _load_map_server(path: Path, min_obstacle_area: float = 0.0) -> World:
    free_mask, resolution, origin = read_grid(path)
    free_mask, removed = remove_specks(free_mask, resolution, min_obstacle_area)
    world = world_from_grid(free_mask, resolution, origin, name=path.stem, source=str(path))
    return dataclasses.replace(world, specks_removed=removed)


def world_from_grid(free_mask: np.ndarray, resolution: float, origin=(0.0, 0.0), name="grid",
                    source="<memory>") -> World:
    """A world whose free region is the union of the free cells of a grid.

    Row 0 of ``free_mask`` is the top of the map (image order). Occupied and
    unknown cells are obstacles: the boundary is the free region itself. The
    start is the free cell farthest from any non-free cell (first in image
    order on ties), so that the largest robot fits there.
    """
    free_mask = np.asarray(free_mask, dtype=bool)
    height = free_mask.shape[0]
    ox, oy = origin
    boxes = []
    for row in range(height):  # runs of free cells, in whole cells (exact), y up
        line = np.concatenate([[False], free_mask[row], [False]])
        edges = np.flatnonzero(line[1:] != line[:-1])
        y0 = height - 1 - row
        boxes.extend(shapely.box(c0, y0, c1, y0 + 1) for c0, c1 in zip(edges[::2], edges[1::2]))
    cells = shapely.union_all(boxes) if boxes else shapely.Polygon()
    region = shapely.transform(cells, lambda xy: xy * resolution + np.array([ox, oy]))
    clearance = ndimage.distance_transform_edt(np.pad(free_mask, 1))[1:-1, 1:-1]
    row, col = np.unravel_index(int(np.argmax(clearance)), clearance.shape)
    start = shapely.Point(ox + (col + 0.5) * resolution, oy + (height - 1 - row + 0.5) * resolution)
    return World(name, region, shapely.GeometryCollection(), start, source)
