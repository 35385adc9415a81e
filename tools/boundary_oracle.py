"""What contacts at the primitives' boundaries would buy: an oracle for the exploring controller (issue 17).

    python tools/boundary_oracle.py [MAP_YAML] [--rounds 5] [--gap 0.02]

Explores the map (r = 0.25 m, alpha = eps = 0.01, stepping contacts, the
explorer's defaults but the boundaries' cap off: the spacing this oracle was
written to study, contacts 0.1 m apart), then, in rounds: orders
every constrained point along the actual constraint it lies on, and wherever
two neighbours are held by different primitives and lie more than ``gap``
apart (and less than 0.3 m), adds the exact point of the constraint halfway
between them (along it) to the end of the stream; the stream is identified
afresh with the run's settings after each round. It prints the points,
coverage, primitives and compact bytes of each round. The added points are
what no robot measures (exact, where the model has its boundaries): the
oracle bounds what a controller that probes the gaps between primitives
could reach with that many points (docs/decisions.md, "The exploring
controller").
"""

import argparse
import dataclasses

import numpy as np
import shapely

from cmaplib.formats.stream import Stream
from cmaplib.replication.experiment import RunSettings, run_identification, simulate

WILLOW = "../shared/maps/willow_garage/willow-full.yaml"
#: Neighbours farther apart than this [m] are not a gap (they lie on either side of something else).
FARTHEST = 0.3


def identify(settings, space, points, directions, info):
    """The run's last row after identifying these points afresh (each reached by a short straight path)."""
    paths = tuple(np.array([p - 0.05 * d, p]) for p, d in zip(points, directions))
    stream = Stream(points, directions, paths, np.zeros(len(points)), info)
    settings = dataclasses.replace(settings, points=len(points))
    rows, identifier, _ = run_identification(settings, stream=stream, space=space)
    return rows[-1], identifier


def midpoints(rings, points, identifier, gap):
    """The exact constraint points halfway (along it) between neighbours held by different primitives."""
    owner = np.array([-1 if (o := identifier.primitive_of(p)) is None else o for p in points])
    found = shapely.STRtree(rings).query_nearest(shapely.points(points))
    ring = np.full(len(points), -1)
    ring[found[0]] = found[1]
    along = shapely.line_locate_point(np.asarray(rings, dtype=object)[ring], shapely.points(points))
    order = np.lexsort((along, ring))
    added = []
    for a, b in zip(order[:-1], order[1:]):
        if ring[a] == ring[b] and owner[a] != owner[b] and gap < np.hypot(*(points[b] - points[a])) < FARTHEST:
            added.append((shapely.get_coordinates(rings[ring[a]].interpolate(0.5 * (along[a] + along[b])))[0], b))
    return added


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("map", nargs="?", default=WILLOW)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--gap", type=float, default=0.02, help="[m]; 2 eps")
    args = parser.parse_args()
    settings = RunSettings(args.map, points=100000, controller="explore", robot_radius=0.25, alpha=0.01,
                           boundary_loss=float("inf"))
    space = settings.space()
    stream = simulate(settings, space)
    rings = list(shapely.get_parts(space.constraints))
    points, directions = stream.points.copy(), stream.directions.copy()
    print("round  points  coverage  primitives  compact bytes")
    for round_ in range(args.rounds + 1):
        row, identifier = identify(settings, space, points, directions, stream.info)
        print(f"{round_:5d}  {len(points):6d}  {row['coverage_percent']:7.1f}%  {row['primitives']:10d}  "
              f"{row['map_bytes_compact']:13d}", flush=True)
        added = midpoints(rings, points, identifier, args.gap) if round_ < args.rounds else []
        if not added:
            break
        points = np.vstack([points, [p for p, _ in added]])
        directions = np.vstack([directions, [directions[b] for _, b in added]])


if __name__ == "__main__":
    main()
