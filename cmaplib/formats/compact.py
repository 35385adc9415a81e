"""A compact binary encoding of a map: each primitive as a few points on it, quantised to eps / 4.

Layout (all integers little-endian; docs/map-format.md is the reference)::

    b"CMAP"            magic
    u8                 version (:data:`VERSION`)
    u8                 dimension (2, or 3 for the car's polygons)
    f64 f64 f64        quantum q (eps / 4 by default) [m], alpha, beta
    zlib(body)         level 9

    body: varint m, then for each primitive
        u8             code: 2 * kind index (``KINDS``) + side bit
        varint k       points that follow
        k * dimension  zigzag varints: each coordinate round(c / q), minus the previous point's

The points of each kind: a line its two end-points (one when it has no
length), the side bit telling whether its normal is to the left of
start -> end; an arc its start, middle and end (two or one when straight or
a point), the side bit its ``inside``; a cubic its points at the extents and
at a third and two thirds of the way (one when it has no width); a polygon
its vertices (its end-points when not planar), the side bit whether its
normal is opposite to the one the plane through them takes by default.

Decoding builds each primitive from those points by the kind's own fit
(the line, the arc through points along it, the polygon) or, for the cubic,
from the cubic through its four points between its extents: every point of
the decoded primitive lies within about q of the original (a quarter of
eps), so the coverage the decoded map gives equals the original's up to
the few samples that lie within q of eps from it. What the encoding does not
keep: the constrained points, n_j and err_j (a decoded primitive has n_j = 1
and err_j = 0: its f_err is not the identified one).
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

from ..errors import InputError
from ..method.model import ConstraintModel
from ..method.primitives import PRIMITIVE_TYPES, cubic_kernels, kernels

__all__ = ["VERSION", "KINDS", "encode", "decode", "compact_bytes"]

MAGIC = b"CMAP"
VERSION = 1

#: The kinds, in the order of their code.
KINDS = ("line", "arc", "cubic", "polygon", "polygon_bounded")

#: The quantum as a fraction of eps.
QUANTUM_OF_EPS = 0.25

_HEADER = struct.Struct("<4sBBddd")


def compact_bytes(model: ConstraintModel, eps: float) -> int:
    """Length of :func:`encode` of ``model`` with the quantum eps / 4 [bytes]."""
    return len(encode(model, QUANTUM_OF_EPS * eps))


def encode(model: ConstraintModel, quantum: float) -> bytes:
    """The compact encoding of ``model`` with coordinates quantised to ``quantum`` [m]."""
    if not quantum > 0:
        raise InputError("parameters", "quantum", quantum, "must be > 0")
    dimension = model.primitives[0].dimension if model.primitives else 2
    body = bytearray(_varint(len(model.primitives)))
    previous = np.zeros(dimension, dtype=np.int64)
    for primitive in model.primitives:
        points, side = _key_points(primitive)
        integers = np.rint(np.asarray(points, dtype=float) / quantum).astype(np.int64)
        if primitive.kind.startswith("polygon"):  # the side relative to the decoded plane's own normal
            side = bool(_decoded_polygon(primitive.kind, integers * quantum, False).normal @ primitive.normal < 0)
        body.append(2 * KINDS.index(primitive.kind) + int(side))
        body += _varint(len(integers))
        for point in integers:
            for delta in point - previous:
                body += _varint(_zigzag(int(delta)))
            previous = point
    header = _HEADER.pack(MAGIC, VERSION, dimension, float(quantum), float(model.alpha), float(model.beta))
    return header + zlib.compress(bytes(body), 9)


def decode(data: bytes, source: str = "compact map") -> ConstraintModel:
    """The map of :func:`encode`'s bytes (each primitive rebuilt from its points; see the module)."""
    if len(data) < _HEADER.size:
        raise InputError(source, "header", len(data), f"needs {_HEADER.size} bytes: not a compact map")
    magic, version, dimension, quantum, alpha, beta = _HEADER.unpack_from(data)
    if magic != MAGIC:
        raise InputError(source, "magic", magic, f"must be {MAGIC!r}: not a compact map")
    if version != VERSION:
        raise InputError(source, "version", version, f"this cmaplib reads version {VERSION}")
    try:
        body = zlib.decompress(data[_HEADER.size:])
    except zlib.error as error:
        raise InputError(source, "body", len(data) - _HEADER.size, f"not zlib data: {error}") from None
    reader = _Reader(body, source)
    count = reader.varint()
    previous = np.zeros(dimension, dtype=np.int64)
    primitives = []
    for index in range(count):
        code = reader.byte()
        if code // 2 >= len(KINDS):
            raise InputError(source, f"primitive {index}", code, "unknown kind code")
        kind, side = KINDS[code // 2], bool(code % 2)
        integers = np.empty((reader.varint(), dimension), dtype=np.int64)
        for row in range(len(integers)):
            previous = previous + np.array([_unzigzag(reader.varint()) for _ in range(dimension)], dtype=np.int64)
            integers[row] = previous
        if not len(integers):
            raise InputError(source, f"primitive {index}", 0, "has no points")
        primitives.append(_decoded(kind, integers * quantum, side))
    return ConstraintModel(primitives=tuple(primitives), alpha=alpha, beta=beta)


def _key_points(primitive):
    """The points that stand for ``primitive`` (see the module) and its side bit."""
    kind = primitive.kind
    if kind == "line":
        if primitive.length == 0.0:
            return primitive.start[None], False
        left = np.array([-primitive.direction[1], primitive.direction[0]])
        return np.array([primitive.start, primitive.end]), bool(primitive.normal @ left > 0)
    if kind == "arc":
        if primitive.is_straight or primitive.length == 0.0:
            ends = primitive.end_points
            return (ends[:1] if primitive.length == 0.0 else ends), primitive.inside
        angles = primitive.start_angle + np.array([0.0, 0.5, 1.0]) * primitive.sweep
        return primitive.center + primitive.radius * np.c_[np.cos(angles), np.sin(angles)], primitive.inside
    if kind == "cubic":
        if primitive.x_max == primitive.x_min:
            return primitive.evaluate_xy([primitive.x_min]), False
        return primitive.evaluate_xy(np.linspace(primitive.x_min, primitive.x_max, 4)), False
    vertices = primitive.vertices  # (its two end-points when it spans no plane)
    return (vertices[:1] if primitive.length == 0.0 else vertices), False


def _decoded(kind: str, points: np.ndarray, side: bool):
    """The primitive of ``kind`` that the points and the side bit stand for."""
    cls = PRIMITIVE_TYPES[kind]
    if len(points) == 1 or kind == "line":
        directions = np.zeros_like(points)
        if len(points) == 2:
            along = points[1] - points[0]
            left = np.array([-along[1], along[0]])
            directions[:] = left if side else -left
        return cls.from_points(points, directions)
    if kind == "arc":
        return _decoded_arc(points, side)
    if kind == "cubic":
        return _decoded_cubic(points)
    return _decoded_polygon(kind, points, side)


def _decoded_arc(points: np.ndarray, inside: bool):
    """The arc from ``points[0]`` through ``points[1]`` to ``points[-1]`` (straight with two points)."""
    cls = PRIMITIVE_TYPES["arc"]
    if len(points) == 2:
        return cls.from_points(points)
    center = kernels.circumcenter(points[0], points[1], points[2])
    if not np.all(np.isfinite(center)):  # (quantised onto one line: its chord)
        return cls.from_points(points[[0, 2]])
    angles = np.arctan2(points[:, 1] - center[1], points[:, 0] - center[0])
    sweep = np.mod(angles[2] - angles[0], kernels.TWO_PI)
    if np.mod(angles[1] - angles[0], kernels.TWO_PI) > sweep:  # the middle lies the other way round
        angles[0], sweep = angles[2], kernels.TWO_PI - sweep
    radius = float(np.mean(np.hypot(points[:, 0] - center[0], points[:, 1] - center[1])))
    # enough points along it that the widest gap between them is the missing section (4.1.2)
    count = int(min(max(3, np.ceil(sweep / max(kernels.TWO_PI - sweep, 1e-9)) + 2), 256))
    along = angles[0] + np.linspace(0.0, sweep, count)
    outward = np.c_[np.cos(along), np.sin(along)]
    return cls.from_points(center + radius * outward, outward if inside else -outward)


def _decoded_cubic(points: np.ndarray):
    """The cubic through the four points, between the first's and the last's x."""
    cls = PRIMITIVE_TYPES["cubic"]
    x, y = points[:, 0], points[:, 1]
    x0 = float(np.mean(x))
    scale = float(np.max(np.abs(x - x0))) or 1.0
    u = (x - x0) / scale
    try:
        coefficients = np.linalg.solve(np.vander(u, 4), y)
    except np.linalg.LinAlgError:  # (quantised onto one x: the kind's own fit)
        return cls.from_points(points)
    x_min, x_max = float(min(x[0], x[-1])), float(max(x[0], x[-1]))
    samples, length = cubic_kernels.cubic_samples(coefficients, x0, scale, x_min, x_max)
    return cls.from_state({"n_points": 1, "residual": 0.0, "coefficients_u": coefficients, "x0": x0, "scale": scale,
                           "x_min": x_min, "x_max": x_max, "samples": samples, "length": float(length)})


def _decoded_polygon(kind: str, points: np.ndarray, flipped: bool):
    """The polygon fitted to its vertices, its normal turned when ``flipped``."""
    cls = PRIMITIVE_TYPES[kind]
    polygon = cls.from_points(points)
    if flipped:
        polygon = cls.from_points(points, np.tile(-polygon.normal, (len(points), 1)))
    return polygon


def _varint(value: int) -> bytes:
    out = bytearray()
    while True:
        low, value = value & 0x7F, value >> 7
        if value:
            out.append(low | 0x80)
        else:
            out.append(low)
            return bytes(out)


def _zigzag(value: int) -> int:
    return 2 * value if value >= 0 else -2 * value - 1


def _unzigzag(value: int) -> int:
    return value // 2 if value % 2 == 0 else -(value + 1) // 2


class _Reader:
    """Bytes and varints from a body, with an InputError where it ends too soon."""

    def __init__(self, data: bytes, source: str):
        self.data, self.at, self.source = data, 0, source

    def byte(self) -> int:
        if self.at >= len(self.data):
            raise InputError(self.source, "body", self.at, "ends before the primitives it counts")
        self.at += 1
        return self.data[self.at - 1]

    def varint(self) -> int:
        value = shift = 0
        while True:
            byte = self.byte()
            value |= (byte & 0x7F) << shift
            if byte < 0x80:
                return value
            shift += 7
