"""Run every notebook headless with papermill, then render the report.

    python -m cmaplib.replication.reproduce [--quick] [--out DIR] [--only NAME ...] [--timeout SECONDS] [--jobs N]

Writes ``DIR/tables/*.csv``, ``DIR/figures/*.png``, executed notebooks in
``DIR/notebooks/`` and the HTML report in ``DIR/report/``. ``--quick`` runs
the same notebooks with small parameters (``QUICK_PARAMETERS``) into
``results/quick`` unless ``--out`` says otherwise; ``--only`` reruns some
notebooks and the report is rebuilt over every executed notebook in DIR,
each with the time it ran. ``--jobs`` notebooks run at once (one per core
by default), the longest first, and the summary after the others. A failing
notebook stops the run with exit status 1 and a line naming the notebook and
cell: no further notebook starts, those running finish, and what was already
written stays. A notebook of ``SOURCES`` is executed from another source with
parameters of its own (``map_study`` as ``fig03_aaai_map`` and ``fig04_museum_map``).
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .provenance import write_environment
from .report import NOTEBOOKS, build_report, record_commit, write_generated_tables
from .studies import notebook_sources
from .sweep import WORKERS_VARIABLE

__all__ = ["NOTEBOOKS", "QUICK_PARAMETERS", "SOURCES", "source", "main", "run_notebooks", "KERNEL_NAME",
           "remove_stale_figures"]

ROOT = Path(__file__).resolve().parents[2]  # (the checkout: cmaplib/replication/reproduce.py)
NOTEBOOK_DIR = ROOT / "notebooks"
KERNEL_NAME = "cmaplib"

#: Notebooks that read the others' tables: they run after all the others.
RUN_LAST = ("summary",)

#: Notebooks of ``NOTEBOOKS`` executed from another source with parameters of their own (one
#: parameterised study for both of the paper's maps); every other name is its own source.
SOURCES = notebook_sources()

#: Small parameters for ``--quick`` (CI and a first try); every other parameter keeps its default.
QUICK_PARAMETERS = {
    "environments": {},
    "range_sensor": {"environments": ["aaai1994"], "points": {"aaai1994": 400}, "alphas": [0.002, 0.01],
                     "scan_every": 20.0},
    "fig02_false_joining": {"points": 300, "seeds": [0]},
    "fig03_aaai_map": {"points": 400, "seeds": [0], "contact_models": ["stepping", "exact"]},
    "fig04_museum_map": {"points": 400, "seeds": [0], "contact_models": ["stepping", "exact"]},
    "fig05_06_primitive_sets": {"points": {"aaai1994": 400, "nmah": 400}, "checkpoint_every": 200, "seeds": [0]},
    "fig07_operation_sets": {"points": 300, "seeds": [0]},
    "fig08_alpha": {"points": 300, "seeds": [0], "alphas": [0.001, 0.002, 0.01, 0.05],
                    "contact_models": ["stepping", "exact"]},
    "fig09_beta": {"points": 300, "seeds": [0], "betas": [0.02, 0.1, 0.5]},
    "fig10_wall_following": {"points": 300, "checkpoint_every": 100, "headings_deg": [-90],
                             "spacings_m": [0.03, 0.25]},
    "fig11_12_three_dof": {"points": 600, "short_points": 300, "points_2d": 300, "checkpoints": [100, 200, 300, 600],
                           "seeds": [0], "figure_points": 300, "view_points": 600},
    "exploration": {"environments": {"fig1_office": 0.5}, "real_building": "", "seeds": [0],
                    "budgets": {"random": 1000, "wall": 300, "explore": 600}, "checkpoint_every": 100},
    "real_buildings": {"crop": [2.0, 5.0, 16.0, 19.0], "fallback_rooms": [2, 1], "checkpoints": 3,
                       "studies": [["random", 0.01, 0.01, 3000], ["random", 0.05, 0.05, 3000],
                                   ["random", 0.002, 0.01, 1000], ["explore", 0.01, 0.01, 1000]],
                       "speck_points": 1000},
    "real_logs": {"logs": ["orebro"], "scan_every": {"orebro": 8}, "anatomy_logs": ["orebro"],
                  "growth_logs": ["orebro"], "planning_pairs": 10,
                  "control_scans": 40,
                  "window": {"orebro": [-20.0, 8.5, -10.0, 13.0]}},
    "gap_anatomy": {"environments": ["aaai1994"], "contact_models": ["exact"], "counts": [250, 500, 1000],
                    "ceiling_counts": [500, 1000, 2000], "seeds": [0]},
    "memory": {"scales": [0.5, 1.0], "points_per_metre": 2.0},
    "planning": {"environments": {"aaai1994": 1000}, "explore_points": 800, "pairs": 20, "building": None},
    "interactive": {"points": 60},
    "summary": {},
}


def source(name: str) -> tuple[str, dict]:
    """The source notebook (in ``notebooks/``) that ``make reproduce`` executes as ``name``, and its parameters."""
    return SOURCES.get(name, (name, {}))


def ensure_kernel() -> None:
    """Register this environment's Python as the ``cmaplib`` Jupyter kernel, if it is not yet."""
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        spec = KernelSpecManager().get_kernel_spec(KERNEL_NAME)
        if Path(spec.argv[0]).resolve() == Path(sys.executable).resolve():
            return
    except NoSuchKernel:
        pass
    from ipykernel.kernelspec import install

    install(kernel_name=KERNEL_NAME, display_name="Python (cmaplib)", prefix=sys.prefix)


def default_jobs() -> int:
    """Notebooks run at once by default: one per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def schedule(names, out_dir, fallback_dir=None) -> list[str]:
    """``names`` in the order to start them: longest first by their last run in ``out_dir``.

    Starting the longest first keeps the workers busy to the end (the
    durations papermill recorded in the executed notebooks). A notebook that
    never ran in ``out_dir`` takes its duration in ``fallback_dir`` (the
    committed results, for a first QUICK run: the same notebooks are long
    there), else comes first, in ``NOTEBOOKS`` order. The notebooks of
    ``RUN_LAST`` are not included: they read the others' tables.
    """
    def duration(directory, name):
        try:
            book = json.loads((Path(directory) / "notebooks" / f"{name}.ipynb").read_text())
            return float(book["metadata"]["papermill"]["duration"])
        except (OSError, ValueError, KeyError, TypeError):
            return math.inf

    def last_duration(name):
        seconds = duration(out_dir, name)
        return duration(fallback_dir, name) if math.isinf(seconds) and fallback_dir is not None else seconds
    rest = [n for n in names if n not in RUN_LAST]
    return sorted(rest, key=lambda n: (-last_duration(n), rest.index(n)))


def run_notebooks(out_dir, quick: bool = False, only=None, timeout: int = 7200, log=None,
                  notebook_dir=NOTEBOOK_DIR, names=NOTEBOOKS, jobs: int | None = None) -> int:
    """Execute the notebooks into ``out_dir``, ``jobs`` at a time; return 0, or 1 after a failure.

    The compiled kernels are used once first (:func:`cmaplib.replication.warmup.warm_up`),
    so that notebooks started together do not each compile them. After a
    failure no further notebook starts; those running finish. A full run into
    the checkout's ``results/`` then writes README's and the docs pages' tables
    of results (:func:`cmaplib.replication.report.write_generated_tables`)
    before it builds the site.
    """
    import papermill
    from nbclient.exceptions import CellTimeoutError
    from papermill.exceptions import PapermillExecutionError

    from .warmup import warm_up

    log = log or _say
    begun = time.time()
    ensure_kernel()
    out_dir = Path(out_dir).resolve()
    (out_dir / "notebooks").mkdir(parents=True, exist_ok=True)
    record_commit(out_dir)  # (the report names it: make docs rebuilds the site from these results later)
    write_environment(out_dir)  # (Python, the platform and every package's version: the report's environment page)
    os.environ.setdefault("CMAPLIB_BATCH", "1")
    jobs = default_jobs() if jobs is None else max(1, int(jobs))
    if jobs > 1:  # a notebook per core: each sweep on one process (sweep.default_workers), unless set
        os.environ.setdefault(WORKERS_VARIABLE, "1")
    selected = [n for n in names if not only or n in only]
    log(f"reproduce: compiled kernels ready in {warm_up():.0f} s")
    failed = threading.Event()

    def execute(name) -> None:
        if failed.is_set():
            return
        # paths relative to where the notebook runs, and to here: the notebook records them
        notebook, own = source(name)
        shown = notebook if notebook == name else f"{notebook}.ipynb as {name}"
        parameters = {"out_dir": os.path.relpath(out_dir, notebook_dir), **own,
                      **(QUICK_PARAMETERS.get(name, {}) if quick else {})}
        started = time.perf_counter()
        log(f"reproduce: {name}.ipynb ...")
        try:
            papermill.execute_notebook(
                os.path.relpath(Path(notebook_dir) / f"{notebook}.ipynb"),
                os.path.relpath(out_dir / "notebooks" / f"{name}.ipynb"),
                # the kernel starts in notebook_dir (nbclient's resources); papermill's cwd= would
                # chdir this whole process, under the feet of the notebooks running beside
                parameters=parameters, kernel_name=KERNEL_NAME, resources={"metadata": {"path": str(notebook_dir)}},
                progress_bar=False, execution_timeout=timeout,
                stdout_file=_Prefixed(sys.stdout, name) if jobs > 1 else sys.stdout,
            )
        except PapermillExecutionError as error:
            failed.set()
            log(f"reproduce: notebooks/{shown}.ipynb failed in cell {error.exec_count}: "
                f"{error.ename}: {error.evalue}")
            return
        except CellTimeoutError:
            failed.set()
            log(f"reproduce: notebooks/{shown}.ipynb: a cell ran longer than --timeout {timeout} s; "
                f"sweeps resume from their cache when rerun with a longer --timeout")
            return
        except BaseException:
            failed.set()  # (raised by future.result() below; no further notebook starts)
            raise
        log(f"reproduce: {name}.ipynb done in {time.perf_counter() - started:.0f} s")

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        order = schedule(selected, out_dir, NOTEBOOK_DIR.parent / "results")
        for future in [pool.submit(execute, name) for name in order]:
            future.result()  # (an unexpected error is raised here, not lost)
    for name in selected:
        if name in RUN_LAST and not failed.is_set():
            execute(name)
    if failed.is_set():
        return 1
    if not only:  # (every notebook ran: a figure none of them wrote is a stray of an earlier run's names)
        stale = remove_stale_figures(out_dir, begun)
        if stale:
            log(f"reproduce: removed {len(stale)} figures no notebook wrote: {', '.join(stale)}")
    if not quick and out_dir == (ROOT / "results").resolve():
        write_generated_tables(out_dir, log=log)  # (README's and the docs' tables follow the results they show)
    build_report(out_dir, names, log=log)  # (the executed ones among them, also those of earlier runs)
    return 0


def remove_stale_figures(out_dir, since: float) -> list[str]:
    """Remove the figures of ``out_dir/figures`` last written before ``since`` (a time); their names.

    After a run of every notebook, a figure older than the run is one no notebook writes any more (a figure
    renamed or split): left there, it would be shown as a notebook's thumbnail.
    """
    stale = sorted(p for p in (Path(out_dir) / "figures").glob("*.png") if p.stat().st_mtime < since)
    for path in stale:
        path.unlink()
    return [p.name for p in stale]


_OUTPUT = threading.Lock()


def _say(line: str) -> None:
    """Write one whole line to stdout and flush it (notebooks running together write too)."""
    with _OUTPUT:
        sys.stdout.write(line + "\n")
        sys.stdout.flush()


class _Prefixed(io.TextIOBase):
    """A text stream that writes each line to ``stream`` after ``[name] ``."""

    def __init__(self, stream, name: str):
        self._stream, self._prefix, self._partial = stream, f"[{name}] ", ""

    def write(self, text: str) -> int:
        lines = (self._partial + text).split("\n")
        self._partial = lines.pop()
        with _OUTPUT:
            for line in lines:
                self._stream.write(self._prefix + line + "\n")
            self._stream.flush()
        return len(text)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m cmaplib.replication.reproduce",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small parameters, into results/quick")
    parser.add_argument("--out", default=None)
    parser.add_argument("--only", nargs="*", default=None, help="run only these notebooks")
    parser.add_argument("--timeout", type=int, default=7200, help="per-cell timeout [s]")
    parser.add_argument("--jobs", type=int, default=None,
                        help="notebooks run at once (default: one per core)")
    args = parser.parse_args(argv)
    unknown = [n for n in (args.only or []) if n not in NOTEBOOKS]
    if unknown:
        print(f"reproduce: error: --only = {unknown}: not notebooks ({', '.join(NOTEBOOKS)})", file=sys.stderr)
        return 2
    out = args.out or str(ROOT / ("results/quick" if args.quick else "results"))
    return run_notebooks(out, quick=args.quick, only=args.only, timeout=args.timeout, jobs=args.jobs)


if __name__ == "__main__":
    sys.exit(main())
