"""The trace's spacing of contacts: Eq. (3)'s joining spacing and the boundaries' cap, as pure functions.

A point joins a primitive of ``n`` points spaced ``s`` apart when the length
term of Eq. (3) grows by less than alpha, ``beta s / (n (n + 1)) < alpha``;
the trace places its next contact at ``SPACING_SAFETY`` of that largest
spacing, between the least spacing (:func:`least_spacing`) and the largest
(``SPACING_RADII`` robot radii), at most ``TURN_STEP`` of turn where the
constraint curves, and at most :func:`boundary_spacing` where
:func:`caps_boundaries` (docs/decisions.md, "The boundaries' cap").
"""

from __future__ import annotations

import numpy as np

__all__ = ["SPACING_SAFETY", "TURN_STEP", "SPACING_RADII", "BOUNDARY_LOSS", "least_spacing", "caps_boundaries",
           "boundary_spacing", "joining_spacing"]

#: Fraction of the largest spacing at which a contact still joins its primitive (Eq. 3) that the trace uses.
SPACING_SAFETY = 0.5
#: Largest turn of the constraint between two contacts of a trace [rad]: caps the spacing where it curves.
TURN_STEP = np.radians(20.0)
#: Largest spacing of contacts along a trace, in robot radii (wider, a trace steps over such passages' mouths).
SPACING_RADII = 0.4
#: Largest share of the traced length that the boundaries between primitives may leave uncovered. Contacts ``s``
#: apart on either side of a boundary leave ``s - 2 eps`` of the constraint between them farther than eps from both
#: primitives; with primitives ``l`` long on average that is a share ``(s - 2 eps) / l``, so a trace keeps
#: ``s <= 2 eps + BOUNDARY_LOSS * l``, ``l`` the traced length over the model's primitives (docs/decisions.md,
#: "The boundaries' cap": at the finish l is 0.26 m on a window of Willow at alpha = eps = 0.01 m). Only where
#: alpha / beta > 2 eps (``Explorer.caps_boundaries``): at the paper's values Eq. (3)'s spacing does it.
BOUNDARY_LOSS = 0.03


def least_spacing(alpha: float, beta: float, max_spacing: float) -> float:
    """The least spacing of contacts [m]: ``SPACING_SAFETY`` of two points' joining spacing ``2 alpha / beta``.

    Eq. (3): two points ``d`` apart join when ``beta d / 2 < alpha``; never
    more than ``max_spacing``.
    """
    return min(SPACING_SAFETY * 2.0 * alpha / beta, max_spacing)


def caps_boundaries(alpha: float, beta: float, eps: float, boundary_loss: float) -> bool:
    """Whether the boundaries' cap binds: a finite ``boundary_loss`` and Eq. (3)'s least spacing above ``2 eps``.

    At or below ``2 eps`` (the paper's values: alpha / beta = 2 eps), Eq. (3)'s
    spacing is already short where the primitives are (docs/decisions.md).
    """
    return bool(np.isfinite(boundary_loss) and alpha / beta > 2.0 * eps)


def boundary_spacing(eps: float, boundary_loss: float, traced_length: float, primitives: int) -> float:
    """``2 eps + boundary_loss * l`` [m], ``l = traced_length / primitives`` the model's mean primitive length.

    Contacts ``s`` apart on either side of a boundary leave ``s - 2 eps`` of
    the constraint farther than eps from both primitives, a share
    ``(s - 2 eps) / l`` of it; this spacing keeps that share at
    ``boundary_loss``.
    """
    mean = traced_length / max(1, primitives)
    return 2.0 * eps + boundary_loss * mean


def joining_spacing(n: int, alpha: float, beta: float, curvature: float, least: float, most: float,
                    boundary: float = np.inf) -> float:
    """The spacing to the next contact [m] beside a primitive of ``n`` points (Eq. 3), clipped and capped.

    ``SPACING_SAFETY * alpha * n (n + 1) / beta``, at most ``TURN_STEP /
    curvature`` where the constraint turns (``curvature`` [rad / m] > 0),
    clipped to ``[least, most]``, then at most ``boundary``
    (:func:`boundary_spacing`, or inf).
    """
    largest = SPACING_SAFETY * alpha * n * (n + 1) / beta
    if curvature > 0.0:  # where the constraint turns, at most TURN_STEP per contact
        largest = min(largest, TURN_STEP / curvature)
    return min(float(np.clip(largest, least, most)), boundary)
