"""Write the reconstructed environments of the paper as GeoJSON (see README.md).

The GeoJSON files are the data the project loads; this script only records
how they were drawn. Run it from the repository root to regenerate them:

    python environments/build_environments.py
"""

from __future__ import annotations

import json
from pathlib import Path

import shapely
import shapely.ops
from shapely.geometry import mapping

HERE = Path(__file__).resolve().parent
#: Segments per quarter circle of the round walls and objects drawn here.
ROUND = 32


def feature(role, geometry, **extra):
    return {"type": "Feature", "properties": {"role": role, **extra},
            "geometry": mapping(shapely.set_precision(geometry, 1e-6))}


def doorwayed_wall(start, end, doors):
    """A thin straight wall from start to end with gaps [(a, b), ...] measured along it [m]."""
    line = shapely.LineString([start, end])
    pieces, cursor = [], 0.0
    for a, b in sorted(doors) + [(line.length, line.length)]:
        if a > cursor:
            pieces.append(shapely.ops.substring(line, cursor, a))
        cursor = b
    return shapely.MultiLineString(pieces)


def disc(x, y, r):
    return shapely.Point(x, y).buffer(r, quad_segs=ROUND)


def write(name, description, boundary, obstacles, start):
    collection = {
        "type": "FeatureCollection",
        "name": name,
        "description": description,
        "features": [feature("boundary", boundary)]
        + [feature("obstacle", g, label=label) for label, g in obstacles]
        + [feature("start", shapely.Point(start))],
    }
    (HERE / f"{name}.geojson").write_text(json.dumps(collection, indent=1) + "\n")


def fig1_office():
    boundary = shapely.Polygon([(0, 0), (10, 0), (10, 7), (4, 7), (4, 5), (0, 5)])
    obstacles = [
        ("partition", shapely.LineString([(7, 0), (7, 3)])),
        ("desk", shapely.box(1.5, 2.5, 3.5, 3.3)),
    ]
    write("fig1_office", "Small office (Fig. 1): straight walls whose convex corners and wall ends "
          "give curved constraints", boundary, obstacles, (1.0, 1.0))


def fig2_false_join():
    boundary = shapely.box(0, 0, 12, 8)
    obstacles = [("wall with a 1.8 m passage", doorwayed_wall((0, 4), (12, 4), [(5.0, 6.8)]))]
    write("fig2_false_join", "Passageway and corners where false joining happens (Fig. 2)",
          boundary, obstacles, (2.0, 2.0))


def aaai1994():
    boundary = shapely.box(0, 0, 32, 23)
    obstacles = [
        ("south corridor wall", doorwayed_wall((0, 9), (32, 9), [(2.5, 5), (10.5, 13), (18.5, 21), (26.5, 29)])),
        ("north corridor wall", doorwayed_wall((0, 14), (32, 14), [(4.5, 7), (14.5, 17), (25.5, 28)])),
        ("south rooms", shapely.MultiLineString([[(8, 0), (8, 9)], [(16, 0), (16, 6.5)], [(24, 0), (24, 9)]])),
        ("north rooms", shapely.MultiLineString([[(10, 14), (10, 23)], [(21, 17), (21, 23)]])),
        ("office partition", shapely.MultiLineString([[(26, 18), (29, 18)], [(29, 18), (29, 21)]])),
        ("desk 1", shapely.box(3, 2, 5.5, 3.2)),
        ("desk 2", shapely.box(12, 3, 13.2, 5.5)),
        ("cabinet", shapely.box(18, 0, 21, 1.2)),
        ("table", shapely.box(4, 18, 6.5, 20)),
        ("boxes", shapely.box(14, 19, 16, 20.5)),
        ("corridor pillar", shapely.box(15.6, 11.1, 16.4, 11.9)),
    ]
    write("aaai1994", "Reconstruction of the 1994 AAAI robot competition arena (about 32 m x 23 m): "
          "office partitions, rooms and corridors; few and slight curved constraints", boundary, obstacles,
          (2.0, 11.5))


def nmah():
    # Kept compact so that its total constraint length is of the order of aaai1994's, as the
    # paper's sample counts (509 vs 595 at one uniform spacing) imply; see README.md.
    hall = shapely.box(0, 0, 77, 16).union(disc(77, 8, 8))
    ring_wall = disc(40, 8, 5.3).difference(disc(40, 8, 5.0))
    junctions = shapely.union(shapely.box(34, 6.8, 35.5, 9.2), shapely.box(44.5, 6.8, 46, 9.2))
    obstacles = [
        ("left room partition", shapely.MultiLineString([[(20, 0), (20, 5)], [(20, 11), (20, 16)]])),
        ("display case", shapely.box(9, 3, 10.5, 13)),
        ("upper small circle", disc(7.45, 11, 0.4)),  # 1.15 m to the case: the robot just fits
        ("lower small circle", disc(7.75, 5, 0.4)),  # 0.85 m to the case: it does not
        ("annular room wall", ring_wall.difference(junctions)),
        # the annular room joins the north and south walls: the west and east halls meet only in it
        ("annular room links", shapely.MultiLineString([[(40, 13.15), (40, 16)], [(40, 0), (40, 2.85)]])),
        ("annular room island", disc(40, 8, 2)),
        ("right hall case", shapely.box(55, 6, 60, 10)),
    ]
    write("nmah", "Reconstruction of the National Museum of American History hall (about 85 m long): "
          "circular walls, an annular room joining the west and east halls through two junctions, islands in "
          "the middle of rooms, and two "
          "small circular objects in the left room", hall, obstacles, (3.0, 3.0))


def room3dof():
    boundary = shapely.box(0, 0, 2, 2).union(shapely.box(2, 0.5, 3, 1.5))
    write("room3dof", "The three-degree-of-freedom experiment (Fig. 11): a 2 m square room with a 1 m square "
          "added on one side", shapely.normalize(boundary), [], (1.0, 1.0))


def round_hall():
    """Beyond the paper: the generated round hall of seed 0 (cmaplib.sim.halls), long curved walls."""
    from cmaplib.sim.halls import round_hall as generated

    world = generated(0)
    write("round_hall", "Beyond the paper: a round hall of radius 6 m (a concave circular wall), a 4 m x 3 m annex "
          "and a square pillar turned 30 degrees (cmaplib.sim.halls.round_hall(0))", world.boundary,
          [("pillar", world.obstacles)], (world.start.x, world.start.y))


if __name__ == "__main__":
    for build in (fig1_office, fig2_false_join, aaai1994, nmah, room3dof, round_hall):
        build()
