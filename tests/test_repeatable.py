"""Same command, same seed: byte-identical JSON and CSV (timing aside), in one process and across processes."""

import json
import subprocess
import sys

import pytest

from cmaplib.cli import main
from cmaplib.replication.compare import timing_columns


def _cmap(*args):
    return subprocess.run([sys.executable, "-m", "cmaplib", *args], capture_output=True, text=True, check=True).stdout


def _strip_timing(text):
    result = json.loads(text)
    for key in timing_columns(result):
        result.pop(key)
    return json.dumps(result, sort_keys=True)


def test_identify_json_is_identical_across_processes(capsys):
    args = ["identify", "fig1_office", "--points", "250", "--seed", "4", "--json"]
    first, second = _cmap(*args), _cmap(*args)
    assert _strip_timing(first) == _strip_timing(second)
    assert main(args) == 0  # and in this process
    assert _strip_timing(capsys.readouterr().out) == _strip_timing(first)


def test_simulate_csv_is_byte_identical_across_processes(tmp_path):
    for name in ("a", "b"):
        _cmap("simulate", "aaai1994", "--points", "300", "--seed", "9", "--controller", "wall",
              "--out", str(tmp_path / f"{name}.csv"))
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert main(["simulate", "aaai1994", "--points", "300", "--seed", "9", "--controller", "wall",
                 "--out", str(tmp_path / "c.csv")]) == 0
    assert (tmp_path / "c.csv").read_bytes() == (tmp_path / "a.csv").read_bytes()


SWEEP = """
import sys
from cmaplib.replication.experiment import RunSettings
from cmaplib.replication.compare import timing_columns
from cmaplib.replication.sweep import grid, run_sweep
runs = grid(RunSettings("fig2_false_join", points=150), seed=[0, 1], alpha=[0.002, 0.02])
table = run_sweep(runs, sys.argv[1], n_jobs=int(sys.argv[3]), progress="none")
table.drop(columns=timing_columns(table.columns)).to_csv(sys.argv[2], index=False)
"""


@pytest.mark.parametrize("jobs", [(1, 2)])
def test_sweep_table_is_byte_identical_across_processes(tmp_path, jobs):
    for name, n_jobs in zip("ab", jobs):
        subprocess.run([sys.executable, "-c", SWEEP, str(tmp_path / f"cache_{name}"), str(tmp_path / f"{name}.csv"),
                        str(n_jobs)], check=True)
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
