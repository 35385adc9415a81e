"""Geometric primitives that model constraints (Sections 4.1 and 5.1).

``PRIMITIVE_TYPES`` maps each primitive's name to its class and
``PRIMITIVE_SETS`` names the combinations compared in Section 4.2.5.
"""

from ...errors import InputError
from .arc import ArcSegment
from .base import FittedPrimitive, Primitive, farthest_pair, segment_distance
from .cubic import CubicSegment, cubic_normal_equations
from .line import LineSegment
from .polygon import BoundedPlanarPolygon, PlanarPolygon

__all__ = [
    "Primitive",
    "FittedPrimitive",
    "LineSegment",
    "ArcSegment",
    "CubicSegment",
    "PlanarPolygon",
    "BoundedPlanarPolygon",
    "PRIMITIVE_TYPES",
    "PRIMITIVE_SETS",
    "primitive_set",
    "primitive_sets_of_dimension",
    "cubic_normal_equations",
    "farthest_pair",
    "segment_distance",
]

#: Primitive name -> class.
PRIMITIVE_TYPES = {cls.kind: cls for cls in (LineSegment, ArcSegment, CubicSegment,
                                              PlanarPolygon, BoundedPlanarPolygon)}

#: The primitive sets of Section 4.2.5 (Figs. 5 and 6) and of Section 5.1, by name.
PRIMITIVE_SETS = {
    "lines": ("line",),
    "lines+arcs": ("line", "arc"),
    "lines+arcs+cubics": ("line", "arc", "cubic"),
    "polygons": ("polygon",),  # Eq. (18): distance to the plane
    "bounded_polygons": ("polygon_bounded",),  # beyond the paper: distance to the polygon
}


def primitive_set(name) -> tuple[str, ...]:
    """Primitive names of a set given by name (``"lines+arcs"``) or as names.

    Raises
    ------
    ValueError
        For an unknown set or primitive name.
    """
    if isinstance(name, str):
        if name not in PRIMITIVE_SETS:
            raise InputError("parameters", "primitives", name,
                             f"unknown primitive set; choose one of {sorted(PRIMITIVE_SETS)}")
        return PRIMITIVE_SETS[name]
    kinds = tuple(name)
    unknown = [k for k in kinds if k not in PRIMITIVE_TYPES]
    if unknown or not kinds:
        raise InputError("parameters", "primitives", unknown or kinds,
                         f"unknown primitive name; choose from {sorted(PRIMITIVE_TYPES)}")
    return kinds


def primitive_sets_of_dimension(dimension: int) -> tuple[str, ...]:
    """Names of the primitive sets whose primitives have ``dimension`` coordinates."""
    return tuple(name for name, kinds in PRIMITIVE_SETS.items()
                 if all(PRIMITIVE_TYPES[k].dimension == dimension for k in kinds))
