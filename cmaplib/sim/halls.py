"""Generated worlds with curved walls: round halls, for tests and benchmarks beyond the paper's worlds.

The paper's worlds (and the floor-plan generator, :mod:`cmaplib.sim.floorplan`)
are mostly straight walls. A round hall is a circular room (its wall is a
concave circular constraint, one arc that ends up holding hundreds of
points), with an annex (a rectangular room opening off it), a square pillar
turned by some angle and, for seeds other than 0, round pillars. Seed 0 is
the fixed hall of ``environments/round_hall.geojson`` (the benchmark's);
every other seed draws the sizes, the annex's side and the pillars at
random, for property tests over many worlds.
"""

from __future__ import annotations

import numpy as np
import shapely
import shapely.affinity

from .world import World

__all__ = ["round_hall", "CLEARANCE"]

#: Least free gap between pillars, and between a pillar and the wall [m]: a robot of the paper's
#: radius (0.5 m) passes every one.
CLEARANCE = 1.2
#: Segments per quarter circle of the drawn walls and pillars.
QUAD_SEGMENTS = 32


def round_hall(seed: int = 0) -> World:
    """A round hall with an annex, a turned square pillar and (seed > 0) round pillars.

    Parameters
    ----------
    seed : int
        0 gives the fixed hall (radius 6 m, centre (8, 8), an annex 4 m x 3 m
        to the east, a 1.2 m pillar turned 30 degrees); others draw a radius of
        4-8 m, the annex's side and size, the pillar's place and angle and 0-2
        round pillars of radius 0.3-0.8 m.

    Returns
    -------
    World
        Named ``round_hall`` (seed 0) or ``round_hall_<seed>``; the start is
        the centre of the hall's free space nearest its middle.
    """
    rng = np.random.default_rng(seed)
    if seed == 0:
        radius, side, annex, angle, size, at, discs = 6.0, 0.0, (4.0, 3.0), 30.0, 1.2, (-2.0, 1.0), []
    else:
        radius = float(rng.uniform(4.0, 8.0))
        side = float(rng.choice([0.0, 90.0, 180.0, 270.0]))
        annex = (float(rng.uniform(2.0, 5.0)), float(rng.uniform(2.0, 4.0)))
        angle, size = float(rng.uniform(0.0, 90.0)), float(rng.uniform(0.6, 1.6))
        at, discs = None, [float(rng.uniform(0.3, 0.8)) for _ in range(int(rng.integers(0, 3)))]
    centre = np.array([radius + 2.0, radius + 2.0])
    hall = shapely.Point(*centre).buffer(radius, quad_segs=QUAD_SEGMENTS)
    length, width = annex  # east of the centre, turned to its side
    room = shapely.box(radius - 0.5, -width / 2, radius + length, width / 2)
    room = shapely.affinity.translate(shapely.affinity.rotate(room, side, origin=(0, 0)), *centre)
    boundary = shapely.union(hall, room)
    pillars = []
    square = shapely.box(-size / 2, -size / 2, size / 2, size / 2)
    shapes = [square] + [shapely.Point(0, 0).buffer(r, quad_segs=QUAD_SEGMENTS) for r in discs]
    for index, shape in enumerate(shapes):
        if index == 0 and at is not None:
            pillars.append(shapely.affinity.translate(shapely.affinity.rotate(square, angle), *(centre + at)))
            continue
        for _ in range(1000):  # (rejection: a free gap of CLEARANCE to the wall and the other pillars)
            offset = rng.uniform(-radius, radius, 2)
            placed = shapely.affinity.translate(shapely.affinity.rotate(shape, angle), *(centre + offset))
            if hall.buffer(-CLEARANCE).contains(placed) and all(placed.distance(p) > CLEARANCE for p in pillars):
                pillars.append(placed)
                break
    obstacles = shapely.union_all(pillars)
    free = boundary.difference(obstacles.buffer(CLEARANCE / 2)).buffer(-CLEARANCE / 2)
    start = shapely.Point(*centre) if free.contains(shapely.Point(*centre)) else free.point_on_surface()
    name = "round_hall" if seed == 0 else f"round_hall_{seed}"
    return World(name, boundary, obstacles, start, source=f"<round_hall({seed})>")
