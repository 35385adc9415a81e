"""The contract every primitive satisfies, and the geometry helpers they share.

A primitive (Section 3.1) is a small immutable value fitted to the constrained
points assigned to it. It knows its shape, its distance function
``dist(prim_j, x)`` and its error function ``err_j`` (Eq. 3).
"""

from __future__ import annotations

from typing import ClassVar, Protocol, runtime_checkable

import numpy as np
import shapely

from ...geometry.segments import segment_distance
from . import split_kernels
from .kernels import farthest_pair, primitive_error

__all__ = [
    "Primitive",
    "FittedPrimitive",
    "as_points",
    "farthest_pair",
    "query_points",
    "segment_distance",
]


@runtime_checkable
class Primitive(Protocol):
    """What the identifier needs of a primitive (Sections 3.1 and 4.1).

    Attributes
    ----------
    kind : str
        Name of the primitive type (``"line"``, ``"arc"``, ``"cubic"``, ``"polygon"``).
    dimension : int
        Coordinates per point: 2 for (x, y), 3 for (x, y, theta / 2).
    paper_nbytes : int
        Storage of one primitive as the paper accounts it (Section 4.2) [bytes].
    points : ndarray, shape (n_j, dimension)
        The constrained points assigned to the primitive [m].
    directions : ndarray, shape (n_j, dimension)
        Unit motion direction of the robot when each point was observed
        (zeros when unknown); it tells which side is constrained.
    """

    kind: ClassVar[str]
    paper_nbytes: ClassVar[int]
    dimension: ClassVar[int]
    points: np.ndarray
    directions: np.ndarray

    @classmethod
    def from_points(cls, points, directions=None) -> Primitive: ...

    @property
    def n_points(self) -> int: ...

    @property
    def length(self) -> float: ...

    @property
    def bounds(self) -> tuple[float, float, float, float]: ...

    @property
    def residual(self) -> float: ...

    @property
    def params(self) -> np.ndarray: ...

    @property
    def geometry(self) -> shapely.Geometry: ...

    def distance(self, points) -> np.ndarray: ...

    def parameter(self, points) -> np.ndarray: ...

    def error(self, beta: float) -> float: ...


def as_points(points, name: str = "points", dimension: int = 2) -> np.ndarray:
    """Return ``points`` as a read-only float64 array of shape (n, dimension).

    Raises
    ------
    ValueError
        If the array is not (n, dimension), is empty, or holds a non-finite value.
    """
    array = np.array(points, dtype=np.float64, copy=True)
    if array.size == 0 or array.size % dimension or (array.ndim == 2 and array.shape[1] != dimension):
        raise ValueError(f"{name}: need an array of shape (n, {dimension}), n >= 1, got shape {array.shape}")
    array = array.reshape(-1, dimension)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: every coordinate must be finite")
    array.setflags(write=False)
    return array


def query_points(points, dimension: int = 2) -> np.ndarray:
    """``points`` as a C-contiguous float64 array of shape (n, dimension), what the kernels take."""
    return np.ascontiguousarray(np.reshape(points, (-1, dimension)), dtype=np.float64)


def _as_directions(directions, n: int, dimension: int = 2) -> np.ndarray:
    if directions is None:
        array = np.zeros((n, dimension))
    else:
        array = np.array(directions, dtype=np.float64, copy=True).reshape(-1, dimension)
        if array.shape[0] != n:
            raise ValueError(f"directions: expected {n} rows, got {array.shape[0]}")
        array[~np.isfinite(array)] = 0.0
    array.setflags(write=False)
    return array


class FittedPrimitive:
    """Shared behaviour of the primitives: point storage and Eq. (3).

    Points have ``dimension`` coordinates: 2 for the circular robot (x, y),
    3 for the rectangular one (x, y, theta / 2). Subclasses implement ``_fit`` (set their shape from ``self.points``),
    ``distance``, ``parameter``, ``length``, ``bounds``, ``params`` and
    ``geometry``; ``_fit`` returns the residual (the first term of Eq. 3).
    """

    kind: ClassVar[str] = ""
    paper_nbytes: ClassVar[int] = 0
    dimension: ClassVar[int] = 2
    #: The kind's code in the compiled kernels (``kernels.LINE``, ...); None for a kind they do not fit.
    code: ClassVar[int | None] = None

    __slots__ = ("points", "directions", "_n_points", "_residual", "_geometry")

    #: Slots that are not the fitted shape: the points (stored apart), the cached geometry.
    _NOT_STATE = ("points", "directions", "_geometry")

    def __init__(self, points, directions=None):
        points = as_points(points, dimension=self.dimension)
        self._settle(points, _as_directions(directions, points.shape[0], self.dimension))

    def _settle(self, points: np.ndarray, directions: np.ndarray) -> None:
        """Hold ``points`` and ``directions`` (arrays of the primitive's own), fit, then make them read-only.

        The fit runs on writable arrays: numba compiles a kernel once per
        array type, and a read-only array is another type than the arrays the
        compiled scoring builds.
        """
        points.setflags(write=True)
        directions.setflags(write=True)
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "directions", directions)
        object.__setattr__(self, "_n_points", points.shape[0])
        object.__setattr__(self, "_residual", float(self._fit()))
        points.setflags(write=False)
        directions.setflags(write=False)

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __reduce__(self):
        """Pickled as its points and directions, refitted when loaded: the fit is deterministic, so the
        loaded primitive has the same parameters to the bit (a sweep keeps its runs' models so)."""
        return type(self).from_arrays, (np.array(self.points), np.array(self.directions))

    def _set(self, **fields):
        for name, value in fields.items():
            object.__setattr__(self, name, value)

    def _fit(self) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    @classmethod
    def from_points(cls, points, directions=None):
        """Fit the primitive to ``points`` (and the robot's motion ``directions``)."""
        return cls(points, directions)

    @classmethod
    def from_arrays(cls, points: np.ndarray, directions: np.ndarray):
        """Fit to checked arrays without checking them again (the identifier's path).

        ``points`` and ``directions`` must be float64 of shape (n, dimension),
        finite, n >= 1 (what ``from_points`` checks); views are copied (an
        array that owns its memory is kept), and both are made read-only.
        """
        self = object.__new__(cls)
        points = points.copy() if points.base is not None or not points.flags.writeable else points
        directions = directions.copy() if directions.base is not None or not directions.flags.writeable \
            else directions
        self._settle(points, directions)
        return self

    @classmethod
    def _state_slots(cls) -> tuple[str, ...]:
        """The slots the fit sets (the shape, n_j, the residual), in a fixed order."""
        slots = [slot for klass in reversed(cls.__mro__) for slot in getattr(klass, "__slots__", ())]
        return tuple(slot for slot in slots if slot not in cls._NOT_STATE)

    @classmethod
    def state_fields(cls) -> tuple[str, ...]:
        """:meth:`state`'s keys: the names of the slots the fit sets, without a leading underscore."""
        return tuple(slot.lstrip("_") for slot in cls._state_slots())

    def state(self) -> dict:
        """What the fit set, by :meth:`state_fields` name: every parameter, exactly (arrays are copies).

        With :meth:`from_state` it rebuilds the primitive without fitting it
        again: the same parameters to the bit, hence the same distances
        (:mod:`cmaplib.formats.geojson` saves maps so).
        """
        values = {}
        for slot in self._state_slots():
            value = getattr(self, slot)
            values[slot.lstrip("_")] = value.copy() if isinstance(value, np.ndarray) else value
        return values

    @classmethod
    def from_state(cls, state: dict, points=None, directions=None):
        """The primitive whose fit set ``state`` (:meth:`state`), with its points when given.

        Without points the primitive has none (``points`` of shape (0, d)) but
        keeps its n_j and residual, so its err_j (Eq. 3) is the saved one; it
        measures distances and draws as the saved primitive. Raises
        ``KeyError`` naming a missing field.
        """
        self = object.__new__(cls)
        for slot in cls._state_slots():
            value = state[slot.lstrip("_")]
            if isinstance(value, np.ndarray):
                value = value.copy()
                value.setflags(write=False)
            object.__setattr__(self, slot, value)
        d = cls.dimension
        points = np.empty((0, d)) if points is None else np.array(points, dtype=np.float64).reshape(-1, d)
        directions = (np.zeros_like(points) if directions is None
                      else np.array(directions, dtype=np.float64).reshape(-1, d))
        for array in (points, directions):
            array.setflags(write=False)
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "directions", directions)
        return self

    def with_point(self, point, direction=None):
        """The same kind of primitive refitted with one more point (a join, 4.2.2)."""
        point = np.asarray(point, dtype=float).reshape(1, self.dimension)
        if not np.all(np.isfinite(point)):
            raise ValueError("point: every coordinate must be finite")
        direction = np.zeros((1, self.dimension)) if direction is None else np.where(
            np.isfinite(direction), direction, 0.0).reshape(1, self.dimension)
        return self.from_arrays(np.concatenate([self.points, point]),
                                np.concatenate([self.directions, direction]))

    @property
    def n_points(self) -> int:
        """Number of constrained points assigned, n_j."""
        return self._n_points

    @property
    def residual(self) -> float:
        """Sum of the distances of the assigned points, first term of Eq. (3) [m]."""
        return self._residual

    def split_order(self) -> tuple[np.ndarray, int]:
        """Where the primitive divides at its largest deviation (4.2.4): ``split_kernels.split_order``'s answer.

        Returns the points' order along the primitive and the position in it
        of the last point of the first part. The 2-D kinds ask the kernel (the
        same answer the compiled scoring computes); the others order by
        ``parameter`` and measure by ``distance``.
        """
        if self.code is not None:  # (writable copies: a read-only array is another signature for numba)
            return split_kernels.split_order(self.code, np.array(self.points), np.array(self.directions))
        return split_kernels.deviation_cut(self.parameter(self.points), self.distance(self.points))

    def error(self, beta: float) -> float:
        """Eq. (3): sum of point distances plus ``beta * length / n_j`` (``kernels.primitive_error``)."""
        return primitive_error(self._residual, self.length, self.n_points, beta)

    @property
    def geometry(self) -> shapely.Geometry:
        """The primitive as a shapely geometry (computed once), for crossings and plots."""
        try:
            return self._geometry
        except AttributeError:
            object.__setattr__(self, "_geometry", self._make_geometry())
            return self._geometry

    def _make_geometry(self) -> shapely.Geometry:  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def nbytes(self) -> int:
        """Bytes of our map representation of this primitive (``params``)."""
        return int(self.params.nbytes)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(n_points={self.n_points}, length={self.length:.4g})"
