"""The cmap command line: JSON keys, determinism, replay, and one-line errors."""

import json
import subprocess
import sys

import pytest

from cmaplib.cli import main
from cmaplib.method.identify import REFINE_EVERY
from cmaplib.replication.compare import timing_columns

REQUIRED_KEYS = {
    "environment", "points", "seed", "controller", "primitive_set", "operation_set", "alpha", "beta", "eps",
    "primitives", "primitives_by_type", "coverage_percent", "precision_percent", "samples", "map_bytes",
    "map_bytes_ours", "grid_bytes_10cm", "forced_splits", "seconds_simulate", "seconds_identify",
    "points_per_second", "f_err", "truth_primitives", "truth_f_err", "truth_coverage_percent",
    "coverage_ceiling_percent",
}


def _identify(capsys, *args):
    assert main(["identify", "fig1_office", "--points", "150", "--json", *args]) == 0
    return json.loads(capsys.readouterr().out)


def test_identify_json_has_every_key(capsys):
    result = _identify(capsys)
    assert REQUIRED_KEYS <= set(result)
    assert result["points"] == 150 and result["environment"] == "fig1_office"
    assert result["primitives"] == sum(result["primitives_by_type"].values())
    assert 0.0 <= result["coverage_percent"] <= 100.0 and 0.0 <= result["precision_percent"] <= 100.0
    assert (result["alpha"], result["beta"], result["eps"]) == (0.002, 0.1, 0.01)
    assert result["primitive_set"] == "lines+arcs+cubics" and result["operation_set"] == "E"


def test_identify_json_carries_the_objective_and_the_ground_truth(capsys):
    from cmaplib.evaluation.ground_truth import ground_truth_model
    from cmaplib.replication.experiment import RunSettings, run_identification

    result = _identify(capsys, "--contact-model", "exact")
    settings = RunSettings("fig1_office", points=150, contact_model="exact")
    _, identifier, stream = run_identification(settings)
    assert result["f_err"] == identifier.model_.f_err  # Eq. (4), evaluated literally
    truth = ground_truth_model(settings.space(), stream.points, stream.directions)
    assert (result["truth_primitives"], result["truth_f_err"]) == (truth.m, truth.f_err)
    assert result["truth_coverage_percent"] <= result["coverage_ceiling_percent"]


def test_identify_hints_when_most_points_stay_single(capsys):
    # stepping contacts at the paper's alpha: the model fragments
    assert main(["identify", "fig1_office", "--points", "150"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("cmap: note: ") and "--alpha 0.01" in err[0]
    assert "gap_anatomy" in err[0]
    # at alpha = eps most points join: no hint
    assert main(["identify", "fig1_office", "--points", "150", "--alpha", "0.01", "--contact-model", "exact"]) == 0
    assert capsys.readouterr().err == ""


def test_same_seed_same_json_but_timings(capsys):
    a, b = _identify(capsys, "--seed", "3"), _identify(capsys, "--seed", "3")
    timing = timing_columns(a)
    assert set(timing) == {"seconds_simulate", "seconds_identify", "points_per_second"}  # (the run's timings, all)
    for key in timing:
        a.pop(key), b.pop(key)
    assert a == b


def test_replay_gives_the_same_model_as_simulating(capsys, tmp_path):
    out = tmp_path / "stream.csv"
    assert main(["simulate", "fig1_office", "--points", "150", "--seed", "3", "--out", str(out)]) == 0
    capsys.readouterr()
    replayed = _identify(capsys, "--replay", str(out), "--seed", "3")
    simulated = _identify(capsys, "--seed", "3")
    for key in ("primitives", "primitives_by_type", "coverage_percent", "precision_percent", "forced_splits"):
        assert replayed[key] == simulated[key], key


@pytest.mark.parametrize(
    "args, expected",
    [
        (["identify", "atlantis"], "cmap: error: arguments: ENV = 'atlantis': not an environment name"),
        (["identify", "fig1_office", "--alpha", "-1"],
         "cmap: error: parameters: alpha = -1.0: must be a finite number > 0"),
        (["identify", "fig1_office", "--points", "0"],
         "cmap: error: arguments: argument --points: 0: must be a whole number > 0"),
        (["identify", "fig1_office", "--operations", "Q"],
         "cmap: error: arguments: argument --operations: invalid choice"),
        (["identify", "fig1_office", "--replay", "nowhere.csv"],
         "cmap: error: nowhere.csv: file = 'nowhere.csv': cannot read"),
        (["identify", "fig1_office", "--robot-radius", "5"], "robot_radius = 5.0: the robot fits nowhere"),
        (["identify", "fig1_office", "--controller", "explore", "--boundary-loss", "0"],
         "cmap: error: parameters: boundary_loss = 0.0: must be a number > 0 (inf: off)"),
    ],
)
def test_bad_input_is_one_line_and_status_2(capsys, args, expected):
    try:
        code = main(args)
    except SystemExit as stop:  # argparse's own errors exit from inside
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert expected in err


def test_python_dash_m(tmp_path):
    run = subprocess.run([sys.executable, "-m", "cmaplib", "identify", "fig2_false_join", "--points", "50"],
                         capture_output=True, text=True, check=True)
    assert run.stdout.startswith("fig2_false_join: 50 constrained points")


def test_replayed_points_outside_the_world_are_named(capsys, tmp_path):
    path = tmp_path / "far.csv"
    path.write_text("x,y\n1.0,1.0\n250.0,3.0\n")
    assert main(["identify", "fig1_office", "--replay", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: line 3, columns x, y = [250.0, 3.0]: outside the boundary of fig1_office" in err


def test_duplicate_points_are_allowed(capsys, tmp_path):
    path = tmp_path / "twice.csv"
    path.write_text("x,y\n1.0,0.5\n1.0,0.5\n2.0,0.5\n2.0,0.5\n")
    assert main(["identify", "fig1_office", "--replay", str(path), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["points"] == 4 and result["primitives"] <= 2


def test_identify_refine_lowers_f_err_and_says_so(capsys):
    from cmaplib.replication.experiment import RunSettings, run_identification

    greedy = _identify(capsys, "--contact-model", "exact", "--points", "600")
    refined = _identify(capsys, "--contact-model", "exact", "--points", "600", "--refine", "200")
    assert "refine" not in greedy and (refined["refine"], refined["points"]) == (200, 600)
    assert refined["refined"] > 0 and refined["f_err"] < greedy["f_err"]
    assert refined["truth_f_err"] == greedy["truth_f_err"]  # the same points
    _, identifier, _ = run_identification(RunSettings("fig1_office", points=600, contact_model="exact", refine=200))
    assert refined["f_err"] == identifier.model_.f_err
    end = _identify(capsys, "--points", "100", "--refine", "end")  # once, at the end
    assert (end["refine"], end["schedule"]) == (100, "end")
    alone = _identify(capsys, "--contact-model", "exact", "--points", "600", "--refine")  # the studies' schedule
    every = _identify(capsys, "--contact-model", "exact", "--points", "600", "--refine", str(REFINE_EVERY))
    assert alone["refine"] == REFINE_EVERY and alone["f_err"] == every["f_err"] and alone["schedule"] == \
        every["schedule"]


def test_the_boundary_loss_reaches_the_explorer_and_its_rows(capsys):
    default = _identify(capsys, "--controller", "explore", "--alpha", "0.01")  # (alpha / beta > 2 eps: capped)
    off = _identify(capsys, "--controller", "explore", "--alpha", "0.01", "--boundary-loss", "inf")
    # (a loss set is a column of the run's row; JSON has no infinity, so off prints as null)
    assert "boundary_loss" not in default and "boundary_loss" in off and off["boundary_loss"] is None
    assert _identify(capsys, "--controller", "explore", "--boundary-loss", "0.05")["boundary_loss"] == 0.05
    assert off["travelled"] != default["travelled"]  # (other contacts: the cap changes the trace's spacing)


def test_the_paper_s_runs_keep_their_cache_names():
    import dataclasses

    from cmaplib.replication.experiment import RunSettings
    from cmaplib.replication.sweep import settings_key

    settings = RunSettings("aaai1994", points=4000, alpha=0.01)
    assert settings_key(settings) == settings_key({k: v for k, v in dataclasses.asdict(settings).items()
                                                   if k != "refine"})
    assert settings_key(dataclasses.replace(settings, refine=500)) != settings_key(settings)


def test_replay_takes_the_whole_stream_and_says_when_points_ask_more(tmp_path, capsys):
    stream = tmp_path / "s.csv"
    assert main(["simulate", "fig1_office", "--points", "120", "--out", str(stream)]) == 0
    capsys.readouterr()
    assert main(["identify", "fig1_office", "--replay", str(stream), "--json", "--alpha", "0.01"]) == 0
    assert json.loads(capsys.readouterr().out)["points"] == 120  # all of it, not the default 1000's cut
    assert main(["identify", "fig1_office", "--replay", str(stream), "--points", "50", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["points"] == 50
    assert main(["identify", "fig1_office", "--replay", str(stream), "--points", "500", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["points"] == 120
    assert "holds 120 points, fewer than --points 500" in captured.err


def test_json_is_strict_with_null_for_what_is_not_finite(tmp_path, capsys):
    stream = tmp_path / "xy.csv"
    stream.write_text("x,y\n1.0,0.5\n2.0,0.5\n3.0,0.5\n")  # no travelled column: NaN before
    assert main(["identify", "fig1_office", "--replay", str(stream), "--json"]) == 0
    text = capsys.readouterr().out
    result = json.loads(text, parse_constant=lambda name: pytest.fail(f"{name} is not JSON"))
    assert result["travelled"] is None and result["points"] == 3


def test_a_run_the_machine_cannot_hold_is_refused_with_the_numbers(capsys):
    assert main(["identify", "aaai1994", "--points", str(10**12)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "GiB" in err and "--points" in err


def test_ctrl_c_exits_130_and_leaves_no_file(tmp_path):
    import signal
    import time

    # (SIGINT restored in the child: a shell's background job inherits it ignored, and Python keeps it so)
    process = subprocess.Popen([sys.executable, "-m", "cmaplib", "identify", "aaai1994", "--points", "400000",
                                "--map-out", str(tmp_path / "m.geojson"), "--quiet"],
                               stderr=subprocess.PIPE, text=True, cwd=tmp_path,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(4.0)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130
    assert err.strip().startswith("cmap: interrupted after") and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # no map, no temporary file


def test_simulate_writes_as_it_goes_the_same_file(tmp_path, capsys):
    from cmaplib.formats.stream import write_stream
    from cmaplib.replication.experiment import RunSettings, simulate

    assert main(["simulate", "nmah", "--points", "400", "--seed", "5", "--out", str(tmp_path / "a.csv")]) == 0
    write_stream(tmp_path / "b.csv", simulate(RunSettings("nmah", points=400, seed=5)))
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.csv"]  # (no temporary file left)
