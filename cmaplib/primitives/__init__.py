"""Geometric primitives that model constraints (Section 4.1, 5.1).

``PRIMITIVE_TYPES`` maps each primitive's name to its class and
``PRIMITIVE_SETS`` names the combinations compared in Section 4.2.5.
"""

from ..errors import InputError
from .arc import ArcSegment
from .base import FittedPrimitive, Primitive, farthest_pair, segment_distance
from .cubic import CubicSegment, cubic_normal_equations
from .line import LineSegment

__all__ = [
    "Primitive",
    "FittedPrimitive",
    "LineSegment",
    "ArcSegment",
    "CubicSegment",
    "PRIMITIVE_TYPES",
    "PRIMITIVE_SETS",
    "primitive_set",
    "cubic_normal_equations",
    "farthest_pair",
    "segment_distance",
]

#: Primitive name -> class.
PRIMITIVE_TYPES = {cls.kind: cls for cls in (LineSegment, ArcSegment, CubicSegment)}

#: The primitive sets of Section 4.2.5 (Figs. 5 and 6), by name.
PRIMITIVE_SETS = {
    "lines": ("line",),
    "lines+arcs": ("line", "arc"),
    "lines+arcs+cubics": ("line", "arc", "cubic"),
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
