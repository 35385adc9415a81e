"""The body that carries out an Explorer's moves in the simulated world."""

from __future__ import annotations

import numpy as np

from ...method.identify import ConstraintIdentifier
from ...paper import DEFAULTS
from ..controllers import Controller
from .explorer import Explorer
from .spacing import BOUNDARY_LOSS

__all__ = ["ExploringController"]


class ExploringController(Controller):
    """The body that carries out an :class:`Explorer`'s moves (beyond the paper).

    Builds its own :class:`Explorer` from the start, the robot radius, the
    seed and the identifier's settings; the Explorer never receives the
    space. The stream ends early (``info["finished"]``) when the Explorer has
    nothing left to explore.

    Parameters
    ----------
    space, seed, step, contact_model, start, stepping
        As for :class:`~cmaplib.sim.controllers.Controller`.
    identifier : dict, optional
        Keyword arguments of the Explorer's :class:`ConstraintIdentifier`
        (the paper's settings by default); use the settings the stream will
        be identified with.
    max_spacing, boundary_loss : float, optional
        See :class:`Explorer`.
    """

    name = "explore"

    def __init__(self, space, *, seed=0, step=DEFAULTS["step"], contact_model="stepping", start=None,
                 stepping="raycast", identifier=None, max_spacing=None, boundary_loss=BOUNDARY_LOSS):
        super().__init__(space, seed=seed, step=step, contact_model=contact_model, start=start, stepping=stepping)
        self.explorer = Explorer(self.position.copy(), space.robot_radius, ConstraintIdentifier(**(identifier or {})),
                                 seed=seed, max_spacing=max_spacing, boundary_loss=boundary_loss)

    def next_contact(self):
        path = [self.position.copy()]
        while True:
            move = self.explorer.next_move()
            if move is None:
                return None
            direction, distance = move
            max_steps = None if distance is None else max(1, int(round(distance / self.step)))
            _, constrained = self._move(direction, max_steps)
            path.append(self.position.copy())
            if constrained:
                point = self._contact_point(direction)
                path = np.array(path)
                self.explorer.contact(self.position.copy(), point, direction, path)
                return point, direction, path
            self.explorer.moved(self.position.copy())
