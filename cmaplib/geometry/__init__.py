"""The plane geometry the parts share, each algorithm once: distances, crossings, hulls, segment-cell walks.

- :mod:`.segments`: the one point-to-segment distance (and the parameter of
  its foot), the robust orientation sign and the crossing of two segments
  (a sign the floating point does not decide is not taken as known), a
  segment against a box (Liang and Barsky's clip).
- :mod:`.hull`: the lexicographic order of points and Andrew's monotone
  chain over it, the convex hull of the 2-D primitives' extremes and of a
  polygon's projections.
- :mod:`.cells`: a segment onto the cells of a grid, the four walks a reader
  meets: every cell it passes widened by rounding (the indexes: the forced
  split's grid and the planner's edge grid), Bresenham's line (an occupancy
  grid's ray casting), Amanatides and Woo's traversal (every cell, in order:
  the seen-free test), and samples along it (the one rasteriser, and the
  denser samples a path's check reads).

Every function is a kernel (:mod:`cmaplib.compiled`) or numpy on arrays; the
method, planning, formats, the simulator and the evaluation import them, and
this part imports only the foundation (ARCHITECTURE.md).
"""
