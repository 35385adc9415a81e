"""The car drives every seed to its points without getting stuck: room3dof and a generated building (issue 32).

    python tools/car_endurance.py [--points 50000] [--seeds 10] [--jobs 2]

For each world and seed, simulates the random car (stepping contacts) to
``points`` constrained points and prints one row: the points reached, how
often the car reversed along its track (wedged, :class:`RandomCarController`),
the least and largest theta it reported (the orientation stays in [0, 2 pi)),
and the seconds. A run that fails prints its one-line error instead. Not a
test (about a minute a run): its rows are in the note of the change.
"""

import argparse
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

from cmaplib.replication.experiment import RunSettings, controller_of
from cmaplib.sim.floorplan import building_file


def drive(world: str, seed: int, points: int) -> dict:
    started = time.perf_counter()
    controller = controller_of(RunSettings(world, points=points, seed=seed, dof=3, primitives="polygons"))
    try:
        stream = controller.run(points)
    except RuntimeError as error:
        return {"world": world, "seed": seed, "error": " ".join(str(error).split())}
    theta = stream.points[:, 2]
    return {"world": world, "seed": seed, "points": len(stream), "reversals": controller.reversals,
            "theta_min": float(theta.min()), "theta_max": float(theta.max()),
            "seconds": round(time.perf_counter() - started, 1)}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=50000)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as directory:
        building, _ = building_file(None, directory, rooms=(2, 2), seed=0)  # (a generated building)
        tasks = [(world, seed) for world in ("room3dof", building) for seed in range(args.seeds)]
        with ProcessPoolExecutor(args.jobs) as pool:
            for row in pool.map(drive, *zip(*tasks), [args.points] * len(tasks)):
                row["world"] = "room3dof" if row["world"] == "room3dof" else "generated building"
                print(row, flush=True)


if __name__ == "__main__":
    main()
