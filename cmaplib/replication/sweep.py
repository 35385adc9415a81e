"""Sweeps: many identification runs over a grid of settings, resumable and parallel.

Every distinct stream in the grid is simulated once and recorded as CSV, and
every run replays its recorded stream, so settings compared in one grid see
identical points (4.2.5). Each finished run is written at once, atomically,
as one JSON file named by the hash of its settings, its final model beside it
(pickled, for :func:`run_result`); a rerun of the same grid
loads what is there and computes only what is missing, so an interrupted
sweep resumes without recomputing and the same grid always gives the same
table (timing columns aside). A cache entry that cannot be read (a file cut
short or damaged by something other than the sweep, which writes atomically)
is named on stderr and computed again.

Runs go to joblib's process pool (``backend="loky"``, :func:`default_workers` processes)
or to a Dask cluster (``backend="dask"``, scheduler address from
``scheduler`` or the ``CMAPLIB_DASK_SCHEDULER`` environment variable).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import pickle
import sys
import time
from pathlib import Path

import pandas as pd

from ..atomic import atomic_write_text
from ..errors import InputError
from ..formats.stream import read_stream, write_stream
from .experiment import RunSettings, run_identification, simulate
from .outputs import in_notebook

__all__ = ["run_sweep", "run_result", "grid", "settings_key", "default_workers", "WORKERS_VARIABLE"]

#: Version of a run's rows: part of a finished run's file name, so that rows of an older layout are recomputed
#: (3: the car's rows have the ground-truth keys; 4: a refined run keeps the lower of its two schedules and its
#: rows say which, ``schedule``).
ROWS_VERSION = 4

#: The environment variable that sets a sweep's worker processes when the caller does not.
WORKERS_VARIABLE = "CMAPLIB_WORKERS"
#: A sweep's worker processes when neither the caller nor ``WORKERS_VARIABLE`` says.
DEFAULT_WORKERS = 2


def default_workers() -> int:
    """Worker processes of a sweep by default: ``CMAPLIB_WORKERS`` if set, else ``DEFAULT_WORKERS``.

    ``make reproduce`` runs a notebook per core and sets it to 1: the cores
    are busy with notebooks, and a worker per notebook and core would only
    add processes to start and switch between.

    Raises
    ------
    InputError
        If the variable is set to anything but a whole number >= 1.
    """
    text = os.environ.get(WORKERS_VARIABLE)
    if text is None or text == "":
        return DEFAULT_WORKERS
    try:
        workers = int(text)
    except ValueError:
        workers = 0
    if workers < 1:
        raise InputError("environment", WORKERS_VARIABLE, text, "must be a whole number >= 1")
    return workers


def grid(base: RunSettings | None = None, **axes) -> list[RunSettings]:
    """The Cartesian product of ``axes`` (field name -> values) over ``base``, in a fixed order."""
    base = base or RunSettings(environment="aaai1994")
    runs = [base]
    for name, values in axes.items():
        runs = [dataclasses.replace(run, **{name: value}) for run in runs for value in values]
    return runs


#: Settings added after the first sweeps, with the value that leaves a run as it was: left out of its key.
_OFF_BY_DEFAULT = {"refine": 0, "min_obstacle_area": 0.0, "trace_spacing": None, "boundary_loss": None}


def settings_key(settings) -> str:
    """A stable name for a settings object (or a stream key)."""
    fields = dataclasses.asdict(settings) if dataclasses.is_dataclass(settings) else settings
    if isinstance(fields, dict):  # (the options off: the paper's runs keep their names)
        fields = {k: v for k, v in fields.items() if k not in _OFF_BY_DEFAULT or v != _OFF_BY_DEFAULT[k]}
    text = json.dumps(fields, sort_keys=True, default=str)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def _stream_name(settings: RunSettings) -> str:
    return settings_key(list(settings.stream_key()))


def _stream_path(cache: Path, settings: RunSettings) -> Path:
    return cache / "streams" / f"{_stream_name(settings)}.csv"


def _record_stream(settings: RunSettings, path: str) -> str:
    write_stream(path, simulate(settings))
    return path


def _unreadable(path: Path, error: Exception) -> None:
    """Say on stderr that the cache entry ``path`` cannot be read and will be computed again; remove it."""
    print(f"sweep: the cache entry {path} cannot be read ({type(error).__name__}: {error}); computing it again",
          file=sys.stderr, flush=True)
    path.unlink(missing_ok=True)


def _cached_rows(path: Path) -> list[dict] | None:
    """A finished run's rows from its cache file; None when there is none, or it cannot be read (then removed)."""
    try:
        rows = json.loads(path.read_text(encoding="utf-8"))["rows"]
        if not isinstance(rows, list):
            raise TypeError(f"rows is a {type(rows).__name__}, not a list")
        return rows
    except FileNotFoundError:
        return None
    except (ValueError, KeyError, TypeError) as error:  # (JSONDecodeError and UnicodeDecodeError are ValueErrors)
        _unreadable(path, error)
        return None


def _cached_stream(settings: RunSettings, path: str):
    """The recorded stream at ``path``; recorded again when it cannot be read."""
    try:
        return read_stream(path)
    except InputError as error:
        _unreadable(Path(path), error)
        return read_stream(_record_stream(settings, path))


def _cached_model(settings: RunSettings, stream_path: str, path: Path):
    """The final model kept beside a run's rows; computed again when missing or unreadable."""
    if path.exists():
        try:
            return pickle.loads(path.read_bytes())
        except (pickle.UnpicklingError, EOFError, ValueError, TypeError, AttributeError, ImportError) as error:
            _unreadable(path, error)
    _run(settings, stream_path, str(path))
    return pickle.loads(path.read_bytes())


def _run_path(cache: Path, settings: RunSettings, suffix: str = ".json") -> Path:
    """A finished run's rows (``.json``) or final model (``.model.pickle``) in ``cache``.

    Named after the settings and what their stream depends on (a controller
    that behaves differently gives its streams new keys, and so its rows).
    """
    return cache / "runs" / f"{settings_key(settings)}-{_stream_name(settings)[:8]}-v{ROWS_VERSION}{suffix}"


def _model_path(cache: Path, settings: RunSettings) -> Path:
    return _run_path(cache, settings, ".model.pickle")


def _run(settings: RunSettings, stream_path: str, model_path: str) -> list[dict]:
    """Identify the recorded stream; keep the final model (pickled) for :func:`run_result`; return the rows.

    A replay is the first ``settings.points`` of its file, checked
    (:func:`cmaplib.replication.experiment.replayed`), as on the command line.
    """
    stream = None if settings.replay else _cached_stream(settings, stream_path)
    rows, identifier, _ = run_identification(settings, stream=stream)
    atomic_write_text(model_path, pickle.dumps(identifier.model_))
    return rows


def run_result(settings: RunSettings, cache_dir):
    """One run of a sweep cached in ``cache_dir``: its rows, its final model and its stream.

    What a figure of a run of the sweep needs, without identifying again:
    the rows from the run's file, the model the sweep kept beside it, the
    stream from its recording. A run not in the cache is computed (as a
    sweep of one run), and so is the model of a run cached without one.

    Returns
    -------
    rows : list of dict
        As ``run_identification`` returns them (one per checkpoint).
    model : ConstraintModel
        The model after the whole stream.
    stream : Stream
    """
    cache = Path(cache_dir)
    run_sweep([settings], cache, n_jobs=1, progress="none")
    rows = _cached_rows(_run_path(cache, settings))
    stream_path = str(settings.replay or _stream_path(cache, settings))
    model = _cached_model(settings, stream_path, _model_path(cache, settings))
    return rows, model, _cached_stream(settings, stream_path)


def _progress(total: int, description: str, mode: str):
    """A callable advancing a progress display: a tqdm bar, one line updated in place, a few log lines, or nothing."""
    if mode == "bar":
        from tqdm.auto import tqdm

        bar = tqdm(total=total, desc=description)
        return bar.update, bar.close
    if mode == "line":  # (a notebook: one output, updated in place and emptied at the end)
        from IPython.display import display

        state = {"done": 0, "started": time.perf_counter()}
        handle = display({"text/plain": f"{description}: 0/{total}"}, raw=True, display_id=True)

        def update(n=1):
            state["done"] += n
            seconds = time.perf_counter() - state["started"]
            left = seconds / state["done"] * (total - state["done"])
            handle.update({"text/plain": f"{description}: {state['done']}/{total}, about {left:.0f} s left"},
                          raw=True)

        return update, lambda: handle.update({"text/plain": ""}, raw=True)
    if mode == "lines":
        state = {"done": 0, "shown": -1}

        def update(n=1):
            state["done"] += n
            tenth = (10 * state["done"]) // max(total, 1)
            if tenth != state["shown"]:
                state["shown"] = tenth
                print(f"{description}: {state['done']}/{total}", flush=True)

        return update, lambda: None
    return (lambda n=1: None), (lambda: None)


def _map_unordered(function, tasks, n_jobs, backend, scheduler):
    """Yield (task, result) as each task finishes."""
    if not tasks:
        return
    if backend == "dask":
        from distributed import Client, as_completed

        address = scheduler or os.environ.get("CMAPLIB_DASK_SCHEDULER")
        if not address:
            raise ValueError("backend='dask' needs a scheduler address (scheduler= or CMAPLIB_DASK_SCHEDULER)")
        with Client(address) as client:
            futures = {client.submit(function, *task, pure=False): task for task in tasks}
            for future in as_completed(futures):
                yield futures[future], future.result()
        return
    if backend != "loky":
        raise ValueError(f"backend: unknown backend {backend!r}; choose 'loky' or 'dask'")
    if n_jobs == 1:
        for task in tasks:
            yield task, function(*task)
        return
    from joblib import Parallel, delayed

    parallel = Parallel(n_jobs=n_jobs, return_as="generator_unordered")
    results = parallel(delayed(_tagged)(i, function, task) for i, task in enumerate(tasks))
    for index, result in results:
        yield tasks[index], result


def _tagged(index, function, task):
    return index, function(*task)


def run_sweep(runs, cache_dir, *, n_jobs: int | None = None, backend: str = "loky", scheduler: str | None = None,
              progress: str | None = None) -> pd.DataFrame:
    """Run every settings object of ``runs``; return one row per run and checkpoint.

    Parameters
    ----------
    runs : sequence of RunSettings
    cache_dir : path
        Where recorded streams (``streams/``) and finished runs (``runs/``) are kept.
    n_jobs : int, optional
        Worker processes for the loky backend (:func:`default_workers` by default).
    backend : {"loky", "dask"}
    scheduler : str, optional
        Dask scheduler address (or set ``CMAPLIB_DASK_SCHEDULER``).
    progress : {"bar", "line", "lines", "none"}, optional
        Progress display. By default, in a notebook one line updated in place
        and emptied when the sweep ends (so that an executed notebook, and the
        report, keep no progress); elsewhere a bar, or log lines when
        ``CMAPLIB_BATCH`` is set.

    Returns
    -------
    DataFrame
        Rows in the order of ``runs`` (and checkpoints within a run);
        ``attrs["computed"]`` counts the runs computed by this call;
        ``refine`` is 0 in the paper's greedy runs' rows.
    """
    runs = list(runs)
    n_jobs = default_workers() if n_jobs is None else n_jobs
    cache = Path(cache_dir)
    (cache / "runs").mkdir(parents=True, exist_ok=True)
    progress = progress or ("line" if in_notebook() else "lines" if os.environ.get("CMAPLIB_BATCH") else "bar")
    streams = {}
    for run in runs:
        if not run.replay:
            streams.setdefault(_stream_path(cache, run), run)
    missing_streams = [(s, str(p)) for p, s in streams.items() if not p.exists()]
    update, close = _progress(len(missing_streams), "streams", progress)
    for _ in _map_unordered(_record_stream, missing_streams, n_jobs, backend, scheduler):
        update()
    close()

    found = {settings_key(run): _cached_rows(_run_path(cache, run)) for run in runs}
    pending = [(run, run.replay or str(_stream_path(cache, run)), str(_model_path(cache, run)))
               for run in runs if found[settings_key(run)] is None]
    unique = list({settings_key(task[0]): task for task in pending}.values())
    update, close = _progress(len(unique), "runs", progress)
    for (run, _, _), rows in _map_unordered(_run, unique, n_jobs, backend, scheduler):
        atomic_write_text(_run_path(cache, run), json.dumps({"settings": dataclasses.asdict(run), "rows": rows}))
        found[settings_key(run)] = json.loads(json.dumps(rows))  # (as a rerun reads them from the file)
        update()
    close()
    per_run = [found[settings_key(run)] for run in runs]
    table = pd.DataFrame([row for rows in per_run for row in rows])
    # the paper's greedy runs' rows leave ``refine`` out (their cached files stay valid): 0
    table["refine"] = table["refine"].fillna(0).astype(int) if "refine" in table else 0
    table.attrs["computed"] = len(unique)
    return table
