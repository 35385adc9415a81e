"""What each numeric parameter may be: one table, checked in one place (scikit-learn's ``_parameter_constraints``).

The identifier (alpha, beta, eps), the run settings, the simulator (robot
radius, step), the explorer (its spacings), the map reader and the
map_server reader all call :func:`check` with the parameter's name, so a bad
value gives the same :class:`~cmaplib.errors.InputError` wherever it comes
in: the source (``parameters`` or the file), the field, the value, and what
it must be.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError

__all__ = ["Interval", "CONSTRAINTS", "check", "admits"]


@dataclass(frozen=True)
class Interval:
    """A real number between ``low`` and ``high`` (either open or closed, or unbounded when None).

    ``off``: +inf is admitted too, as the value that turns something off.
    """

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    off: bool = False

    def admits(self, value) -> bool:
        """Whether ``value`` is a number (not a bool) in the interval."""
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
            return False
        value = float(value)
        if math.isnan(value) or (math.isinf(value) and not (self.off and value > 0)):
            return False
        if self.low is not None and (value < self.low or (self.low_open and value == self.low)):
            return False
        return self.high is None or value <= self.high

    def describe(self) -> str:
        """What a value must be, for the error message (``a finite number > 0``)."""
        bounds = []
        if self.low is not None:
            bounds.append(f"{'>' if self.low_open else '>='} {self.low:g}")
        if self.high is not None:
            bounds.append(f"<= {self.high:g}")
        kind = "a number" if self.off else "a finite number"
        return " ".join([kind, " and ".join(bounds)]).strip() + (" (inf: off)" if self.off else "")


_POSITIVE = Interval(0.0, low_open=True)
_NON_NEGATIVE = Interval(0.0)
_PROBABILITY = Interval(0.0, 1.0)

#: Each numeric parameter's constraint, by name: Eq. (4)'s alpha, Eq. (3)'s beta, Eq. (2)'s eps, the robot, the
#: explorer's spacings (:mod:`cmaplib.sim.explore.spacing`), the identifier's max_gap, a map_server grid's fields,
#: a map's numbers.
CONSTRAINTS = {
    "alpha": _POSITIVE,
    "beta": _NON_NEGATIVE,
    "eps": _POSITIVE,
    "robot_radius": _POSITIVE,
    "step": _POSITIVE,
    "min_obstacle_area": _NON_NEGATIVE,
    "max_spacing": _POSITIVE,
    "trace_spacing": _POSITIVE,
    "boundary_loss": Interval(0.0, low_open=True, off=True),
    "max_gap": _POSITIVE,
    "resolution": _POSITIVE,
    "occupied_thresh": _PROBABILITY,
    "free_thresh": _PROBABILITY,
    "origin": Interval(),
    "f_err": Interval(),
}


def admits(name: str, value) -> bool:
    """Whether ``value`` is admitted for the parameter ``name``."""
    return CONSTRAINTS[name].admits(value)


def check(source: str, name: str, value, field: str | None = None) -> float:
    """``value`` as a float when ``CONSTRAINTS[name]`` admits it; otherwise an InputError.

    Parameters
    ----------
    source : str
        Where the value comes from: ``"parameters"`` or a file's name.
    name : str
        The parameter (a key of ``CONSTRAINTS``).
    value
        The value given.
    field : str, optional
        The field to name in the error (``origin[1]``); ``name`` by default.
    """
    constraint = CONSTRAINTS[name]
    if not constraint.admits(value):
        raise InputError(source, field or name, value, f"must be {constraint.describe()}")
    return float(value)
