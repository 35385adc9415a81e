"""This checkout against another commit, in one process, runs interleaved: the ratios of a change.

    python benchmarks/compare.py REV [--repeat N] [--only TEXT] [--out results]

Separate runs of ``benchmarks/run.py`` on a shared 2-core machine vary by
20% from one minute to the next, more than the changes they are meant to
show. This script imports the package of commit ``REV`` (``git archive``
into a temporary directory, as ``cmaplib_<rev>``) beside this checkout's
and runs each workload on both, alternating, ``N`` times (each side first in
every other round, after a garbage collection); it reports each
side's least and median seconds and the ratio of the least (this checkout
over ``REV``; above 1 is slower). Both sides identify the same stream, and
the script checks they build the same model. Nothing here is asserted by a
test.

Workloads: identification of 3000 exact points of the round hall (long curved walls:
``environments/round_hall.geojson``, a world older commits lack: pass one that has it);
identification of 4000 recorded random points of aaai1994, all
primitives and lines only (set E); the random controller's simulation of
20,000 points (configuration space included); 20,000 points of aaai1994
tiled four times (the growing world of ``run.py``, shorter); the refined
identification (``refine=REFINE_EVERY``) of 3500 stepping points of nmah and
4000 exact points of aaai1994 at alpha 0.002 and 0.01.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import tiled_stream  # noqa: E402

import cmaplib  # noqa: E402
from cmaplib.method.identify import REFINE_EVERY  # noqa: E402
from cmaplib.replication import experiment, warmup  # noqa: E402
from cmaplib.replication.outputs import save_table  # noqa: E402


def load_commit(rev: str, into: Path):
    """The package of commit ``rev`` imported as ``cmaplib_<rev>`` from ``into`` (its worlds beside it).

    Its kernels compile on the first use (its numba cache lives in ``into``).
    """
    name = f"cmaplib_{rev.replace('-', '_').replace('~', '_').replace('^', '_')}"
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "cmaplib", "environments"], check=True,
                             capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    (into / "cmaplib").rename(into / name)
    sys.path.insert(0, str(into))
    return importlib.import_module(name)


def _module(package, name: str):
    """``package``'s module ``name`` (``replication.experiment``), or where an older layout had it (``experiment``)."""
    try:
        return importlib.import_module(f"{package.__name__}.{name}")
    except ModuleNotFoundError:
        return importlib.import_module(f"{package.__name__}.{name.rpartition('.')[2]}")


def _identify(package, stream, primitives, **options):
    identifier = package.ConstraintIdentifier(primitives=primitives, operations="E", **options)
    started = time.perf_counter()
    for i in range(len(stream)):
        identifier.partial_fit(stream.points[i], stream.directions[i], stream.paths[i])
    return time.perf_counter() - started, (len(identifier.primitives_), identifier.f_err_)


def _simulate(package, points):
    experiment = _module(package, "replication.experiment")
    started = time.perf_counter()
    stream = experiment.simulate(experiment.RunSettings("aaai1994", points=points, seed=0))
    return time.perf_counter() - started, (stream.points.tobytes(),)


def workloads(stream, tiled, refined, hall):
    return {
        "identify round_hall, 3000 exact points (long curved walls), lines+arcs+cubics, set E":
            lambda package: _identify(package, hall, "lines+arcs+cubics"),
        "identify aaai1994, 4000 random points, lines+arcs+cubics, set E":
            lambda package: _identify(package, stream, "lines+arcs+cubics"),
        "identify aaai1994, 4000 random points, lines, set E": lambda package: _identify(package, stream, "lines"),
        "random controller, aaai1994, 20000 constrained points (stepping contact)":
            lambda package: _simulate(package, 20000),
        "growing world, 20000 points (4 tiles of aaai1994), all primitives":
            lambda package: _identify(package, tiled, "lines+arcs+cubics"),
        **{f"refined (every {REFINE_EVERY}), {name}, alpha {alpha}, all primitives":
           (lambda package, s=refined[name], a=alpha: _identify(package, s, "lines+arcs+cubics", alpha=a,
                                                                refine=REFINE_EVERY))
           for name in refined for alpha in (0.002, 0.01)},
    }


def refined_streams():
    """The refinement's slowest settings (benchmarks/refine_goals.py): nmah, stepping; aaai1994, exact."""
    return {f"{environment}, {points} {contact} points": experiment.simulate(experiment.RunSettings(
        environment, points=points, seed=0, contact_model=contact))
        for environment, points, contact in (("nmah", 3500, "stepping"), ("aaai1994", 4000, "exact"))}


def main(argv=None) -> pd.DataFrame:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rev", help="the commit to compare with (e.g. HEAD~3, a tag, a hash)")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each workload on each side")
    parser.add_argument("--only", default="", help="run only the workloads whose name contains this text")
    parser.add_argument("--out", default=None, help="results directory to write tables/benchmark_compare.csv to")
    args = parser.parse_args(argv)
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], check=True,
                          capture_output=True, text=True).stdout.strip()
    with tempfile.TemporaryDirectory() as directory:
        other = load_commit(args.rev, Path(directory))
        warmup.warm_up()
        other_warm_up = getattr(_module(other, "replication.experiment"), "warm_up", None)
        (other_warm_up or _module(other, "replication.warmup").warm_up)()
        stream = experiment.simulate(experiment.RunSettings("aaai1994", points=4000, seed=0))
        tiled = tiled_stream(4, 5000)
        rows = []
        hall = experiment.simulate(experiment.RunSettings("round_hall", points=3000, seed=0, contact_model="exact"))
        for name, workload in workloads(stream, tiled, refined_streams(), hall).items():
            if args.only not in name:
                continue
            seconds = {args.rev: [], "this": []}
            answers = {}
            for repeat in range(args.repeat):
                sides = ((args.rev, other), ("this", cmaplib))
                for side, package in sides if repeat % 2 == 0 else sides[::-1]:  # (each side first half the time)
                    answers.pop(side, None)
                    gc.collect()  # (neither side pays for the other's garbage)
                    elapsed, answers[side] = workload(package)
                    seconds[side].append(elapsed)
            rows.append({"workload": name, "rev": args.rev, "this": head,
                         "rev_least_s": min(seconds[args.rev]), "rev_median_s": float(np.median(seconds[args.rev])),
                         "this_least_s": min(seconds["this"]), "this_median_s": float(np.median(seconds["this"])),
                         "ratio_least": min(seconds["this"]) / min(seconds[args.rev]),
                         "ratio_median": float(np.median(seconds["this"]) / np.median(seconds[args.rev])),
                         "same_result": answers[args.rev] == answers["this"], "repeats": args.repeat})
            print(f"{name}: {args.rev} {rows[-1]['rev_least_s']:.3f} s, this {rows[-1]['this_least_s']:.3f} s "
                  f"(least of {args.repeat}), ratio {rows[-1]['ratio_least']:.3f}, "
                  f"same result: {rows[-1]['same_result']}", flush=True)
    table = pd.DataFrame(rows)
    if args.out:
        save_table(table, args.out, "benchmark_compare")
    return table


if __name__ == "__main__":
    main()
