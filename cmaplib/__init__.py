"""cmaplib: geometric constraint identification and mapping for mobile robots.

The reference implementation of "Geometric Constraint Identification and
Mapping for Mobile Robots": constrained points in, a compact geometric model
of the constraints on the robot out (Eq. 1-16).
"""

from .identify import ConstraintIdentifier, StepRecord, reference_identifier
from .model import ConstraintModel, f_err, map_bytes, n_combinations
from .operations import OPERATION_SETS, OPERATIONS, Operation, expand
from .primitives import (
    PRIMITIVE_SETS,
    PRIMITIVE_TYPES,
    ArcSegment,
    CubicSegment,
    LineSegment,
    Primitive,
)

__all__ = [
    "ConstraintIdentifier",
    "reference_identifier",
    "StepRecord",
    "ConstraintModel",
    "f_err",
    "map_bytes",
    "n_combinations",
    "OPERATION_SETS",
    "OPERATIONS",
    "Operation",
    "expand",
    "PRIMITIVE_SETS",
    "PRIMITIVE_TYPES",
    "ArcSegment",
    "CubicSegment",
    "LineSegment",
    "Primitive",
]

__version__ = "0.1.0"
