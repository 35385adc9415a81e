"""When the identifier refines its model (beyond the paper), and what a run of it holds of the stream.

:class:`RefinementSchedule` is the refinement's schedule and memory: never
(the paper), once at the end of the stream (``"end"``), or every K points as
well; the robot's paths the refinement must not merge across (4.2.4); what
it need not try again; and the changes it applied. :class:`Run` is what an
identifier holds of the stream it integrates: the model state, the scorer
(which keeps its own per-stream memory), the schedule and the counts. A
batch run with a periodic schedule runs the greedy beside it (its own
:class:`Run`, refined at the end only) and keeps the run whose model has the
lower f_err (Eq. 4): the identifier then holds that run, nothing copied out
of it (:meth:`cmaplib.method.identify.ConstraintIdentifier.finish`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .pass_through import PathIndex
from .refine import refine

__all__ = ["RefinementSchedule", "Run", "refine_every"]


def refine_every(value, period) -> tuple[int, bool]:
    """Points between refinements (0: none before the end) and whether to refine at all, for ``refine``."""
    whole = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    if value is False or value is None or (whole and value == 0):
        return 0, False
    if value is True or (isinstance(value, str) and value == "end"):
        every = 0
    elif whole and value > 0:
        every = int(value)
    else:
        raise InputError("parameters", "refine", value, 'must be False, True, "end" or a whole number of points >= 0')
    if period is not None:
        raise InputError("parameters", "refine", value, "does not support a periodic axis")
    return every, True


class RefinementSchedule:
    """The refinement's schedule (``refine``: False, ``"end"``/True or K points) and what it remembers.

    Attributes
    ----------
    every : int
        Points between two refinements (0: none before the end of the stream).
    active : bool
        Whether it refines at all (False: the paper's greedy).
    paths : PathIndex
        The robot's paths, which a refinement never merges across (4.2.4).
    applied : int
        The changes the refinements applied.
    """

    def __init__(self, refine_value, period=None):
        self.every, self.active = refine_every(refine_value, period)
        self.paths = PathIndex()
        self.applied = 0
        self._settled = {}  # (what the refinement need not try again: cmaplib.method.refine.refine)
        self._refined_at = None  # (the model state's changes at the last refinement)

    @property
    def name(self) -> str | None:
        """``"every K"`` or ``"end"`` (None when it never refines)."""
        return None if not self.active else (f"every {self.every}" if self.every else "end")

    def record(self, path) -> None:
        """Keep a path the robot took (only when refining: the greedy never looks back)."""
        if self.active:
            self.paths.add(path)

    def due(self, n_points: int) -> bool:
        """Whether a periodic refinement falls after the ``n_points``-th point."""
        return bool(self.every) and n_points % self.every == 0

    def refine(self, state, kinds, alpha: float, beta: float, eps: float, compiled: bool, whole: bool = False) -> int:
        """Refine ``state`` now (:func:`.refine.refine`): the primitives changed since the last refinement, or the
        whole model the first time or with ``whole``; the number of changes applied."""
        since = self._refined_at
        keys = None if since is None or whole else sorted(k for k, stamp in state.stamp.items() if stamp > since)
        applied = refine(state, kinds, alpha, beta, keys, self.paths, eps, self._settled, compiled=compiled)
        self._refined_at = state.changes
        self.applied += applied
        return applied


@dataclass
class Run:
    """What an identifier holds of one stream: the model state, its scorer, the schedule and the counts."""

    scorer: object
    state: object
    schedule: RefinementSchedule
    n_points: int = 0
    n_forced_splits: int = 0
    greedy: object = field(default=None)  # (the greedy identifier beside a periodic schedule, for a batch run)
