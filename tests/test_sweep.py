"""Sweeps: grid order, determinism, resume after SIGKILL, and the Dask path."""

import dataclasses
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cmaplib.errors import InputError
from cmaplib.replication.compare import timing_columns
from cmaplib.replication.experiment import RunSettings
from cmaplib.replication.sweep import grid, run_sweep, settings_key

BASE = RunSettings("fig1_office", points=120, checkpoints=(60,))


def _without_timing(table):
    return table.drop(columns=timing_columns(table.columns))


def test_grid_is_the_product_in_a_fixed_order():
    runs = grid(BASE, seed=[0, 1], alpha=[0.002, 0.01])
    assert [(r.seed, r.alpha) for r in runs] == [(0, 0.002), (0, 0.01), (1, 0.002), (1, 0.01)]
    assert len({settings_key(r) for r in runs}) == 4


def test_same_grid_same_table_and_streams_shared(tmp_path):
    runs = grid(BASE, primitives=["lines", "lines+arcs"], seed=[0, 1])
    first = run_sweep(runs, tmp_path / "a", n_jobs=2, progress="none")
    second = run_sweep(runs, tmp_path / "b", n_jobs=1, progress="none")
    pd.testing.assert_frame_equal(_without_timing(first), _without_timing(second))
    assert first.attrs["computed"] == 4
    assert len(list((tmp_path / "a" / "streams").iterdir())) == 2  # one recorded stream per seed
    assert list(first["points"]) == [60, 120] * 4
    again = run_sweep(runs, tmp_path / "a", progress="none")
    assert again.attrs["computed"] == 0


SCRIPT = """
import sys
from cmaplib.replication.experiment import RunSettings
from cmaplib.replication.sweep import grid, run_sweep
runs = grid(RunSettings("fig1_office", points=300), seed=list(range(8)))
run_sweep(runs, sys.argv[1], n_jobs=1, progress="none")
"""


def test_killed_sweep_resumes_without_recomputing(tmp_path):
    cache = tmp_path / "cache"
    process = subprocess.Popen([sys.executable, "-c", SCRIPT, str(cache)])
    runs_dir = cache / "runs"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(runs_dir.glob("*.json")) if runs_dir.exists() else []) < 2:
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    finished = {p.name: p.stat().st_mtime_ns for p in runs_dir.glob("*.json")}
    assert 2 <= len(finished) < 8
    assert not [p for p in cache.rglob("*") if p.name.endswith(".tmp")]  # nothing half-written
    for path in runs_dir.glob("*.json"):
        json.loads(path.read_text())  # every file that exists is whole
    runs = grid(RunSettings("fig1_office", points=300), seed=list(range(8)))
    resumed = run_sweep(runs, cache, n_jobs=1, progress="none")
    assert resumed.attrs["computed"] == 8 - len(finished)
    assert {p.name: p.stat().st_mtime_ns for p in runs_dir.glob("*.json") if p.name in finished} == finished
    fresh = run_sweep(runs, tmp_path / "fresh", n_jobs=2, progress="none")
    pd.testing.assert_frame_equal(_without_timing(resumed), _without_timing(fresh))


def test_a_cache_entry_that_cannot_be_read_is_named_and_computed_again(tmp_path, capsys):
    # a run's rows cut short, a run's model and a recorded stream damaged: each named on stderr, each computed again,
    # and the table the same as from an empty cache
    from cmaplib.replication.sweep import _model_path, _run_path, _stream_path, run_result

    runs = grid(BASE, seed=[0, 1])
    cache = tmp_path / "cache"
    first = run_sweep(runs, cache, n_jobs=1, progress="none")
    rows_file, stream_file = _run_path(cache, runs[0]), _stream_path(cache, runs[1])
    rows_file.write_text(rows_file.read_text()[:40])  # "Unterminated string" where it stops
    stream_file.write_text(stream_file.read_text()[:200] + "x")
    _run_path(cache, runs[1]).unlink()  # (so that the run reads its damaged stream)
    capsys.readouterr()
    again = run_sweep(runs, cache, n_jobs=1, progress="none")
    err = capsys.readouterr().err
    assert again.attrs["computed"] == 2
    assert f"the cache entry {rows_file} cannot be read (JSONDecodeError" in err
    assert f"the cache entry {stream_file} cannot be read (InputError" in err
    pd.testing.assert_frame_equal(_without_timing(first), _without_timing(again))
    model_file = _model_path(cache, runs[0])
    model_file.write_bytes(model_file.read_bytes()[:30])
    rows, model, stream = run_result(runs[0], cache)
    assert f"the cache entry {model_file} cannot be read" in capsys.readouterr().err
    assert len(model.primitives) == rows[-1]["primitives"] and len(stream) == BASE.points


def test_dask_backend_on_a_local_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    runs = grid(BASE, seed=[0, 1, 2])
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        table = run_sweep(runs, tmp_path / "dask", backend="dask", scheduler=cluster.scheduler_address,
                          progress="none")
    local = run_sweep(runs, tmp_path / "local", n_jobs=1, progress="none")
    pd.testing.assert_frame_equal(_without_timing(table), _without_timing(local))


def test_dask_backend_needs_an_address(tmp_path, monkeypatch):
    monkeypatch.delenv("CMAPLIB_DASK_SCHEDULER", raising=False)
    with pytest.raises(ValueError, match="needs a scheduler address"):
        run_sweep(grid(BASE, seed=[0]), tmp_path, backend="dask", progress="none")


def test_a_sweeps_workers_come_from_the_environment_or_default_to_two(monkeypatch):
    from cmaplib.errors import InputError
    from cmaplib.replication.sweep import WORKERS_VARIABLE, default_workers

    monkeypatch.delenv(WORKERS_VARIABLE, raising=False)
    assert default_workers() == 2
    monkeypatch.setenv(WORKERS_VARIABLE, "1")
    assert default_workers() == 1
    for bad in ("0", "two", "-3"):
        monkeypatch.setenv(WORKERS_VARIABLE, bad)
        with pytest.raises(InputError, match=f"{WORKERS_VARIABLE}.*{bad}"):
            default_workers()


def test_run_result_gives_a_sweeps_rows_and_final_model_without_identifying_again(tmp_path):
    from cmaplib.replication.experiment import run_identification
    from cmaplib.replication.sweep import run_result

    runs = grid(BASE, seed=[0, 1])
    table = run_sweep(runs, tmp_path, n_jobs=1, progress="none")
    rows, model, stream = run_result(runs[1], tmp_path)
    expected_rows, identifier, expected_stream = run_identification(runs[1])
    timing = set(timing_columns(rows[-1]))
    assert timing == {"seconds_simulate", "seconds_identify", "points_per_second"}  # (a run's timings, all)
    assert [{k: v for k, v in r.items() if k not in timing} for r in rows] == \
        [{k: v for k, v in r.items() if k not in timing} for r in expected_rows]
    assert rows[-1]["primitives"] == table[table["seed"] == 1]["primitives"].iloc[-1]
    assert np.array_equal(stream.points, expected_stream.points)
    assert model.f_err == identifier.model_.f_err and model.m == identifier.model_.m
    for kept, fresh in zip(model.primitives, identifier.model_.primitives):
        assert type(kept) is type(fresh) and np.array_equal(kept.params, fresh.params, equal_nan=True)
    # a run cached without its model (an older cache) gets one; a run not in the cache is computed
    for path in tmp_path.glob("runs/*.model.pickle"):
        path.unlink()
    assert run_result(runs[1], tmp_path)[1].f_err == identifier.model_.f_err
    other = dataclasses.replace(BASE, seed=5)
    assert run_result(other, tmp_path)[0][-1]["seed"] == 5
    assert len(list(tmp_path.glob("runs/*.model.pickle"))) == 2  # runs[1] again, and the new one


def test_an_explorer_s_runs_are_keyed_by_its_boundary_loss_and_other_runs_are_not():
    # the exploring controller's streams (and so its runs' rows) depend on the boundaries' cap on its spacing:
    # runs recorded before the cap existed carry no loss in their stream key and are not reused
    from cmaplib.replication.sweep import _run_path
    from cmaplib.sim.explore import BOUNDARY_LOSS

    explore = RunSettings("fig1_office", controller="explore")
    assert explore.stream_key()[-2:] == ("boundary_loss", BOUNDARY_LOSS)
    off = dataclasses.replace(explore, boundary_loss=float("inf"))
    assert off.stream_key() != explore.stream_key()
    assert _run_path(Path("c"), off) != _run_path(Path("c"), explore)
    # a run named by its loss equal to the default is the same stream
    assert dataclasses.replace(explore, boundary_loss=BOUNDARY_LOSS).stream_key() == explore.stream_key()
    random = RunSettings("fig1_office")
    assert dataclasses.replace(random, boundary_loss=0.5).stream_key() == random.stream_key()
    assert settings_key(random) == settings_key({k: v for k, v in dataclasses.asdict(random).items()
                                                 if k != "boundary_loss"})
    with pytest.raises(InputError, match="boundary_loss"):
        RunSettings("fig1_office", controller="explore", boundary_loss=0.0)


def test_a_replayed_run_takes_its_points_of_the_recording(tmp_path):
    from cmaplib.formats.stream import write_stream
    from cmaplib.replication.experiment import simulate

    recording = tmp_path / "s.csv"
    write_stream(recording, simulate(dataclasses.replace(BASE, points=120)))
    runs = [RunSettings("fig1_office", points=n, replay=str(recording)) for n in (50, 120)]
    table = run_sweep(runs, tmp_path / "cache", n_jobs=1, progress="none")
    assert table["points"].tolist() == [50, 120]  # (the whole recording before, whatever points said)
