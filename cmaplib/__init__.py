"""cmaplib: geometric constraint identification and mapping for mobile robots.

The reference implementation of "Geometric Constraint Identification and
Mapping for Mobile Robots": constrained points in, a compact geometric model
of the constraints on the robot out (Eq. 1-16).
"""

from .method.identify import ConstraintIdentifier, StepRecord, reference_identifier
from .method.model import ConstraintModel, f_err, map_bytes, n_combinations
from .method.operations import OPERATION_SETS, OPERATIONS, Operation, expand
from .method.primitives import (
    PRIMITIVE_SETS,
    PRIMITIVE_TYPES,
    ArcSegment,
    CubicSegment,
    LineSegment,
    Primitive,
)
from .version import __version__

__all__ = [
    "__version__",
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
