"""A controller that explores with the map it is building (beyond the paper: 4.2.8, 5.3, 6).

The paper's random controller finds constraints by chance; it says a
controller that uses the identified constraints and goes where the map is
unknown "should be able to develop an accurate map many times faster". This
module splits such a controller in two:

- :class:`Explorer`, the decisions. It is built from what the robot knows of
  itself (start, radius, the identifier's settings) and told only what the
  robot observes: its position after each move and each constrained point.
  It never sees the world.
- :class:`ExploringController`, the body: the shared stepping and contact
  models of :class:`~cmaplib.sim.controllers.Controller` executing the
  Explorer's moves in the simulated world.

The Explorer's strategy (docs/decisions.md, "The exploring controller"):

1. *Seek*: drive straight in a random direction until constrained.
2. *Trace*: follow the constraint, keeping it on the right, one contact per
   step: back off at 45 degrees, approach at 45 degrees, turning further
   toward the constraint while it is not met (it curves away). The spacing
   of contacts comes from the model: a point joins a primitive of ``n``
   points spaced ``s`` apart when the length term of Eq. (3) grows by less
   than alpha, ``beta s / (n (n + 1)) < alpha``; the next contact is placed at
   half that largest spacing, between ``alpha / beta`` and 0.4 robot radii
   (``SPACING_RADII``; 0.4 radii everywhere when that is less), and at most
   ``2 eps + 0.03 l`` (``BOUNDARY_LOSS``; ``l`` the model's mean primitive
   length) where ``alpha / beta > 2 eps``: a boundary between primitives
   leaves the constraint between its two contacts, less eps at each,
   uncovered, and this keeps that below 3%.
   A trace ends when a contact lands on a constraint already traced in the
   same direction.
3. *Travel*: on a grid of what the traced constraints enclose (each traced
   chord walls off the cells on its obstacle side), go to the nearest
   reachable cell that is at least half as far from everywhere the robot
   has been (its path and the constraints) as the farthest such cell; where
   they do not enclose it yet, such cells lie at the frontier, beyond what
   is known. A contact that is not on a traced constraint starts a new
   trace (an obstacle inside the room).
4. *Refine*, when no enclosed cell is a robot radius from everywhere it has
   been (an unseen obstacle would hold a disc of that radius in the
   configuration space, which the path cannot have entered): probe the gaps
   between consecutive contacts of a trace held by different primitives, by
   bisection (the line-to-arc transitions and corners the spacing skipped).
5. *Done* when every gap is probed.

The parts: :mod:`.explorer` (the decisions), :mod:`.spacing` (Eq. 3's
spacing and the boundaries' cap, pure functions), :mod:`.phases` (the five
phases), :mod:`.traced` (the memory of traced segments), :mod:`.planning_map`
(what is known for planning and the free region), :mod:`.planning_grid` (the
grid, its marks and its cost and distance fields), :mod:`.grid_search` (A* and
Dijkstra's search on cells, knowing nothing of worlds) and :mod:`.controller`
(the body in the simulated world).
"""

from .controller import ExploringController
from .explorer import Explorer
from .grid_search import grid_path
from .planning_map import GRID
from .spacing import BOUNDARY_LOSS, SPACING_RADII, SPACING_SAFETY
from .traced import least_segment_distance

__all__ = ["Explorer", "ExploringController", "SPACING_SAFETY", "SPACING_RADII", "BOUNDARY_LOSS", "GRID",
           "grid_path", "least_segment_distance"]
