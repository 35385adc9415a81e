"""The real-log study's judgement and goals from hand-made tables (results/tables/real_logs*.csv's columns)."""

import math

import numpy as np
import pandas as pd
import pytest

from cmaplib.replication.real_logs import GOALS, goals_table
from cmaplib.replication.studies import claim_problems
from cmaplib.replication.studies.real_logs import STUDY


def _row(log, method, bytes_, grid, inliers=98.5, support=96.0, walls=0.5, rate=20000.0):
    return {"log": log, "method": method, "map_bytes_compact": bytes_, "grid_png_bytes": grid,
            "compact_over_grid_png": bytes_ / grid, "inliers_percent": inliers, "support_percent": support,
            "false_walls_percent": walls, "endpoints_per_second": rate, "forced_splits": 100.0,
            "layer_percent": 50.0, "primitives": bytes_ / 5.0, "endpoints": 1000.0}


def _table(paper_bytes=(30000, 20000), recipe_bytes=(5000, 4000)):
    rows = []
    for log, p, r in zip(("a", "b"), paper_bytes, recipe_bytes):
        rows += [_row(log, "paper", p, 20000), _row(log, "laser recipe", r, 20000),
                 _row(log, "split-and-merge pile", 6000, 20000, inliers=90.0, walls=20.0)]
    rows.append(_row("c (simulated)", "paper", 100, 20000))  # (the control is never judged)
    return pd.DataFrame(rows)


def _tables(**named):
    return lambda name: named.get(name)


def test_the_compactness_claim_is_judged_on_the_paper_s_method_with_the_recipe_beside():
    rows = STUDY.claims(_tables(real_logs=_table()))
    (claim,) = rows
    assert claim["claim"] == "compact_real" and claim["rule"] == "considerably less memory"
    assert claim["verdict at alpha = eps"] == "differs"  # (30 kB and 20 kB against grids of 20 kB)
    assert claim["other settings"].startswith("laser recipe (beyond the paper): reproduced")
    assert "a 30.0 kB, 1.50x the grid's 20.0 kB" in claim["ours at alpha = eps"]
    assert claim_problems(pd.DataFrame(rows)) == []
    # half the grid or less on every log reproduces it (rule: the grid at least twice the map's bytes)
    (small,) = STUDY.claims(_tables(real_logs=_table(paper_bytes=(10000, 9000))))
    assert small["verdict at alpha = eps"] == "reproduced"
    (edge,) = STUDY.claims(_tables(real_logs=_table(paper_bytes=(10000, 10001))))
    assert edge["verdict at alpha = eps"] == "differs"


def test_the_planning_claim_needs_99_percent_valid_on_every_real_log():
    planning = pd.DataFrame([{"log": "a", "robot_radius": 0.2, "pairs": 50, "found_percent": 100.0,
                              "valid_percent": 100.0, "valid_where_seen_percent": 100.0, "length_ratio_median": 0.98},
                             {"log": "b", "robot_radius": 0.2, "pairs": 50, "found_percent": 96.0,
                              "valid_percent": 98.0, "valid_where_seen_percent": 100.0, "length_ratio_median": 0.97},
                             {"log": "c (simulated)", "robot_radius": 0.2, "pairs": 50, "found_percent": 100.0,
                              "valid_percent": 10.0, "valid_where_seen_percent": 50.0, "length_ratio_median": 0.9}])
    rows = STUDY.claims(_tables(real_logs=_table(), real_logs_planning=planning))
    planned = rows[1]
    assert planned["claim"] == "planning_real" and planned["verdict at alpha = eps"] == "differs"
    assert "b: 98% of 48 paths found valid" in planned["ours at alpha = eps"]
    assert planned["cause"] == "unknown space" and "100% of the paths found" in planned["why"]
    assert "c (simulated)" not in planned["ours at alpha = eps"]
    planning.loc[1, "valid_percent"] = 99.0
    assert STUDY.claims(_tables(real_logs=_table(), real_logs_planning=planning))[1][
        "verdict at alpha = eps"] == "reproduced"
    assert STUDY.claims(_tables()) == []


def test_the_goals_say_met_or_by_how_much():
    table = _table()
    recipe_a = (table["log"] == "a") & (table["method"] == "laser recipe")
    table.loc[recipe_a, "false_walls_percent"] = 3.5
    table.loc[recipe_a, "inliers_percent"] = 89.0  # (below the pile's 90: not at equal or better inliers)
    goals = goals_table(table).set_index(["log", "goal"])
    assert len(goals) == 2 * (len(GOALS) + 1)
    assert goals.loc[("a", "false walls <= 1%"), "met"] == False  # noqa: E712 (a numpy bool)
    assert goals.loc[("a", "false walls <= 1%"), "short_by"] == pytest.approx(2.5)
    assert goals.loc[("b", "bytes <= 1/5 of the grid's PNG"), "met"] == True  # noqa: E712 (4000 / 20000 = 0.2)
    # the pile: 6 kB at 90% inliers, 20% false walls; the recipe's 5 kB and 4 kB are fewer, a's at worse inliers
    pile = "fewer bytes than the pile at equal or better inliers and false walls"
    assert goals.loc[("b", pile), "met"] and not goals.loc[("a", pile), "met"]
    assert math.isclose(goals.loc[("b", pile), "target"], 6000.0)
    assert not np.any(goals.index.get_level_values("log") == "c (simulated)")  # (no recipe row: none)
