"""Saved maps: a constraint model as a GeoJSON FeatureCollection, written and read exactly.

One Feature per primitive. Its geometry is for a GIS to draw: a
LineString for a line, an arc or a cubic (within ``eps / 10`` of it); a
Polygon (a LineString when not planar) with z = theta / 2 for the car's
planar polygons. Its properties hold ``kind``, ``n_points``, ``err`` (err_j,
Eq. 3) and ``parameters``: everything the fit set
(:meth:`~cmaplib.method.primitives.base.FittedPrimitive.state`), each float written
exactly (the shortest text that reads back to the same float64; inf and nan
as the strings ``"inf"``, ``"-inf"``, ``"nan"``, strict JSON). Reading builds
the primitives from the parameters, not from the geometry: the same
parameters to the bit, hence the same distances. With ``with_points`` each
feature also holds its constrained points and directions, and the map can be
continued (``cmap identify --continue``).

Top-level members beside ``type`` and ``features``: ``format``
(``"cmaplib-map"``), ``format_version`` (:data:`FORMAT_VERSION`),
``cmaplib_version``, ``alpha``, ``beta``, ``eps``, ``robot_radius``,
``world``, ``f_err`` (Eq. 4), ``dimension``, ``period`` (a periodic axis's
period, or null), ``points_seen`` (how many points of the stream the map
has integrated) and ``with_points``. docs/map-format.md is the reference.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely

from ..atomic import atomic_write_text
from ..errors import InputError
from ..method.model import ConstraintModel
from ..method.primitives import PRIMITIVE_TYPES
from ..parameters import admits, check
from ..version import __version__

__all__ = ["FORMAT", "FORMAT_VERSION", "SavedMap", "write_map", "read_map", "map_document", "model_from_document"]

FORMAT = "cmaplib-map"

#: The version of the format this cmaplib writes and reads.
FORMAT_VERSION = 1

#: The GeoJSON geometry of an arc or a cubic strays at most eps times this from it.
GEOMETRY_TOLERANCE_OF_EPS = 0.1

_NON_FINITE = {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}


@dataclass(frozen=True)
class SavedMap:
    """A map read by :func:`read_map`: the model and what it was identified with.

    Attributes
    ----------
    model : ConstraintModel
    eps, robot_radius : float or None
    world : str or None
        The world's name or path as the writer gave it.
    min_obstacle_area : float or None
        The specks removed from a map_server world before it was identified
        (``load_world(min_obstacle_area=...)``, m^2; 0: none; None in maps
        written before it was recorded).
    period : tuple of float or None
        The identifier's period (:mod:`cmaplib.method.periodic`), None when no axis is periodic.
    points_seen : int or None
        How many points of the stream the model integrated.
    with_points : bool
        Whether the primitives hold their constrained points (needed to continue).
    f_err : float
        Eq. (4) as written: the literal sum over the points when the map was
        saved. (``model.f_err`` of a map read without its points sums the
        saved residuals instead: the same within rounding.)
    source : str
        The file it was read from.
    """

    model: ConstraintModel
    eps: float | None = None
    robot_radius: float | None = None
    world: str | None = None
    min_obstacle_area: float | None = None
    period: tuple | None = None
    points_seen: int | None = None
    with_points: bool = False
    f_err: float = math.nan
    source: str = "map"


def write_map(model: ConstraintModel, path, *, eps=None, robot_radius=None, world=None, period=None,
              points_seen=None, with_points: bool = False, min_obstacle_area=None) -> Path:
    """Write ``model`` to ``path`` as a GeoJSON map (atomically); return the path.

    ``eps`` also sets the drawing tolerance (``eps / 10``; 1e-4 m when not
    given). ``with_points`` stores each primitive's points and directions.

    Examples
    --------
    >>> import tempfile
    >>> import numpy as np
    >>> from cmaplib import ConstraintIdentifier
    >>> wall = np.column_stack([np.linspace(0.0, 2.0, 41), np.zeros(41)])
    >>> model = ConstraintIdentifier(alpha=0.01, eps=0.01, primitives="lines").fit(wall).model_
    >>> path = write_map(model, tempfile.mkdtemp() + "/wall.geojson", eps=0.01)
    >>> saved = read_map(path)
    >>> saved.eps, [p.kind for p in saved.model.primitives], saved.model.f_err == model.f_err
    (0.01, ['line'], True)
    >>> np.asarray(saved.model.primitives[0].geometry.coords).tolist()
    [[0.0, 0.0], [2.0, 0.0]]
    """
    document = map_document(model, eps=eps, robot_radius=robot_radius, world=world, period=period,
                            points_seen=points_seen, with_points=with_points, min_obstacle_area=min_obstacle_area)
    atomic_write_text(path, json.dumps(document, allow_nan=False, separators=(",", ":")) + "\n")
    return Path(path)


def map_document(model: ConstraintModel, *, eps=None, robot_radius=None, world=None, period=None,
                 points_seen=None, with_points: bool = False, min_obstacle_area=None) -> dict:
    """The GeoJSON document :func:`write_map` writes (a dict of JSON values)."""
    tolerance = GEOMETRY_TOLERANCE_OF_EPS * (eps if eps else 1e-3)
    features = []
    for primitive in model.primitives:
        properties = {"kind": primitive.kind, "n_points": int(primitive.n_points),
                      "err": _encode(float(primitive.error(model.beta))),
                      "parameters": {name: _encode(value) for name, value in primitive.state().items()}}
        if with_points:
            properties["points"] = _encode(np.asarray(primitive.points))
            properties["directions"] = _encode(np.asarray(primitive.directions))
        features.append({"type": "Feature", "geometry": _geometry(primitive, tolerance), "properties": properties})
    dimension = model.primitives[0].dimension if model.primitives else 2
    return {
        "type": "FeatureCollection", "format": FORMAT, "format_version": FORMAT_VERSION,
        "cmaplib_version": __version__, "alpha": _encode(float(model.alpha)), "beta": _encode(float(model.beta)),
        "eps": _encode(eps), "robot_radius": _encode(robot_radius), "world": None if world is None else str(world),
        "min_obstacle_area": _encode(min_obstacle_area),
        "f_err": _encode(float(model.f_err)), "dimension": dimension,
        "period": None if period is None else [_encode(float(p)) for p in period],
        "points_seen": None if points_seen is None else int(points_seen), "with_points": bool(with_points),
        "features": features,
    }


def read_map(path) -> SavedMap:
    """The map saved in ``path``; a bad file raises ``InputError`` naming the file, feature and field."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise InputError(source, "file", str(path), error.strerror or str(error)) from None
    except UnicodeDecodeError as error:
        raise InputError(source, "file", f"byte {error.start}", "not UTF-8 text: not a GeoJSON map") from None
    try:
        document = json.loads(text, parse_constant=lambda name: name)  # (Infinity / NaN: refused below)
    except json.JSONDecodeError as error:
        raise InputError(source, "file", f"line {error.lineno} column {error.colno}",
                         f"not JSON ({error.msg}): not a GeoJSON map") from None
    return model_from_document(document, source)


def model_from_document(document, source: str = "map") -> SavedMap:
    """:func:`read_map` of a parsed document (``source`` names it in errors)."""
    if not isinstance(document, dict) or document.get("type") != "FeatureCollection":
        shown = document.get("type") if isinstance(document, dict) else type(document).__name__
        raise InputError(source, "type", shown, "must be 'FeatureCollection': not a GeoJSON map")
    if document.get("format") != FORMAT:
        raise InputError(source, "format", document.get("format"), f"must be {FORMAT!r}: not a cmaplib map")
    if document.get("format_version") != FORMAT_VERSION:
        raise InputError(source, "format_version", document.get("format_version"),
                         f"this cmaplib ({__version__}) reads format version {FORMAT_VERSION}")
    alpha = _number(document, "alpha", source)
    beta = _number(document, "beta", source)
    features = document.get("features")
    if not isinstance(features, list):
        raise InputError(source, "features", type(features).__name__, "must be a list of Features")
    primitives = tuple(_primitive(feature, f"features[{i}]", source) for i, feature in enumerate(features))
    dimensions = {p.dimension for p in primitives}
    if len(dimensions) > 1:
        raise InputError(source, "features", sorted(dimensions), "mixes 2-D and 3-D primitives")
    with_points = bool(document.get("with_points")) and all(p.points.shape[0] == p.n_points for p in primitives)
    period = document.get("period")
    if period is not None:
        if not isinstance(period, list) or not all(_is_number(_decode(p)) for p in period):
            raise InputError(source, "period", period, "must be null or a list of numbers")
        period = tuple(float(_decode(p)) for p in period)
    points_seen = document.get("points_seen")
    if points_seen is not None and (not isinstance(points_seen, int) or isinstance(points_seen, bool)
                                    or points_seen < 0):
        raise InputError(source, "points_seen", points_seen, "must be null or a whole number >= 0")
    model = ConstraintModel(primitives=primitives, alpha=alpha, beta=beta)
    return SavedMap(model=model, eps=_optional_number(document, "eps", source),
                    robot_radius=_optional_number(document, "robot_radius", source),
                    world=document.get("world"),
                    min_obstacle_area=_optional_number(document, "min_obstacle_area", source),
                    period=period, points_seen=points_seen, with_points=with_points,
                    f_err=_number(document, "f_err", source), source=source)


def _geometry(primitive, tolerance: float) -> dict:
    """The feature's GeoJSON geometry: what a GIS draws (not read back)."""
    if primitive.dimension == 3:  # (x, y, theta / 2): the vertices, closed
        vertices = np.asarray(primitive.vertices, dtype=float)
        if primitive.is_planar and len(vertices) >= 3:
            ring = np.vstack([vertices, vertices[:1]])
            return {"type": "Polygon", "coordinates": [_encode(ring)]}
        return {"type": "LineString", "coordinates": _encode(np.vstack([vertices[:1], vertices[-1:]]))}
    return {"type": "LineString", "coordinates": _encode(primitive.polyline(tolerance))}


def _primitive(feature, where: str, source: str):
    """The primitive of one Feature (from its ``parameters``)."""
    if not isinstance(feature, dict) or not isinstance(feature.get("properties"), dict):
        raise InputError(source, f"{where}.properties", feature if not isinstance(feature, dict) else None,
                         "every feature needs properties")
    properties = feature["properties"]
    kind = properties.get("kind")
    if kind not in PRIMITIVE_TYPES:
        raise InputError(source, f"{where}.properties.kind", kind, f"must be one of {sorted(PRIMITIVE_TYPES)}")
    cls = PRIMITIVE_TYPES[kind]
    parameters = properties.get("parameters")
    if not isinstance(parameters, dict):
        raise InputError(source, f"{where}.properties.parameters", parameters, "must be an object")
    reference = _reference_state(cls)
    if cls.dimension == 3 and "corners" not in parameters and isinstance(parameters.get("hull2d"), dict):
        parameters = {**parameters, "corners": _legacy_corners(parameters["hull2d"], source, where)}
    state = {}
    for name, expected in reference.items():
        field = f"{where}.properties.parameters.{name}"
        if name not in parameters:
            raise InputError(source, field, None, f"missing: a {kind} needs {', '.join(reference)}")
        value = _decode(parameters[name])
        if name in _MAY_BE_EMPTY and isinstance(value, list) and not value:
            state[name] = np.empty((0, *expected.shape[1:]))
            continue
        state[name] = _checked(value, expected, field, source, name not in _VARIABLE_LENGTH)
    if state.get("is_planar") and len(state["corners"]) < 3:
        raise InputError(source, f"{where}.properties.parameters.corners", len(state["corners"]),
                         "a planar polygon needs at least 3 corners")
    if state["n_points"] < 1:
        raise InputError(source, f"{where}.properties.parameters.n_points", state["n_points"], "must be >= 1")
    points = directions = None
    if "points" in properties:
        points = _checked(_decode(properties["points"]), np.zeros((state["n_points"], cls.dimension)),
                          f"{where}.properties.points", source, exact_shape=True)
        directions = _checked(_decode(properties.get("directions", _encode(np.zeros_like(points)))),
                              np.zeros_like(points), f"{where}.properties.directions", source, exact_shape=True)
    return cls.from_state(state, points, directions)


def _legacy_corners(hull, source: str, where: str):
    """A polygon's corners from the shapely hull that older maps saved instead (``hull2d``, WKB): they stay readable."""
    geometry = _decode(hull)
    if not isinstance(geometry, shapely.Polygon):
        raise InputError(source, f"{where}.properties.parameters.hull2d", hull, "must be a polygon's WKB")
    return _encode(np.asarray(geometry.exterior.coords)[:-1])


_REFERENCES: dict = {}

#: Parameters whose first length varies from one primitive to another (a polygon's vertices).
_VARIABLE_LENGTH = {"vertices", "corners"}
#: Parameters that may be empty: a polygon whose points are collinear has no plane, so no corners in it.
_MAY_BE_EMPTY = {"corners"}


def _reference_state(cls) -> dict:
    """A fitted primitive's state of ``cls``: the types and shapes a saved one must have."""
    if cls not in _REFERENCES:
        points = np.array([[0.0, 0.0, 0.0], [1.0, 0.1, 0.0], [2.0, 0.0, 0.3], [1.0, 1.0, 0.2]])[:, :cls.dimension]
        _REFERENCES[cls] = cls.from_points(points, np.ones_like(points)).state()
    return _REFERENCES[cls]


def _checked(value, expected, field: str, source: str, exact_shape: bool = False):
    """``value`` (decoded) as the type of ``expected`` (a reference state value), or an InputError."""
    if isinstance(expected, np.ndarray):
        try:
            array = np.array(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError(source, field, value, "must be an array of numbers") from None
        shape_ok = array.shape == expected.shape if exact_shape else (
            array.ndim == expected.ndim and array.shape[1:] == expected.shape[1:] and array.size > 0)
        if not shape_ok:
            raise InputError(source, field, list(array.shape), f"must have the shape {list(expected.shape)}"
                             + ("" if exact_shape else " (the first length may differ)"))
        if not np.all(np.isfinite(array)):
            raise InputError(source, field, value, "every coordinate must be finite")
        return array
    if isinstance(expected, (bool, np.bool_)):
        if not isinstance(value, bool):
            raise InputError(source, field, value, "must be true or false")
        return value
    if isinstance(expected, (int, np.integer)):
        if not isinstance(value, int) or isinstance(value, bool):
            raise InputError(source, field, value, "must be a whole number")
        return value
    if isinstance(expected, float):
        if not _is_number(value):
            raise InputError(source, field, value, "must be a number (or \"inf\", \"-inf\", \"nan\")")
        return float(value)
    if expected is None or isinstance(expected, shapely.Geometry):
        if value is None or isinstance(value, shapely.Geometry):
            return value
        raise InputError(source, field, value, "must be null or {\"wkb\": hex}")
    raise InputError(source, field, value, f"cannot be read as {type(expected).__name__}")  # pragma: no cover


def _encode(value):
    """A JSON value for a state value: exact floats, non-finite ones as strings, arrays as nested lists."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        if math.isfinite(value):
            return value
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, np.ndarray):
        return [_encode(v) for v in value] if value.ndim > 1 else [_encode(float(v)) for v in value]
    if isinstance(value, shapely.Geometry):
        return {"wkb": shapely.to_wkb(value, hex=True)}
    raise TypeError(f"cannot save {type(value).__name__}")  # pragma: no cover - the primitives' state


def _decode(value):
    """The inverse of :func:`_encode`, but arrays stay lists (the reference state says what becomes an array)."""
    if isinstance(value, str):
        return _NON_FINITE.get(value, value)
    if isinstance(value, list):
        return [_decode(v) for v in value]
    if isinstance(value, dict) and set(value) == {"wkb"} and isinstance(value["wkb"], str):
        try:
            return shapely.from_wkb(value["wkb"])
        except shapely.errors.GEOSException:
            return value
    return value


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number(document, name: str, source: str) -> float:
    """The map's number ``name`` (decoded: "inf" is inf), checked against ``parameters.CONSTRAINTS``."""
    value = _decode(document.get(name))
    if not admits(name, value):
        check(source, name, document.get(name))  # (raises, naming the value as written)
    return float(value)


def _optional_number(document, name: str, source: str):
    return None if document.get(name) is None else _number(document, name, source)
