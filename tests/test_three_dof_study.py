"""Section 5's study helpers on hand-made summaries: the checkpoints of a run, the points to a goal."""

import pandas as pd

from cmaplib.replication.three_dof import checkpoints_of, points_to_goal


def test_the_checkpoints_of_a_run_are_those_it_reaches_and_its_end():
    assert checkpoints_of([100, 500, 2000], 1000) == (100, 500, 1000)
    assert checkpoints_of([100, 500, 2000], 2000) == (100, 500, 2000)
    assert checkpoints_of([], 300) == (300,)


def test_the_points_to_a_goal_need_both_means_at_one_checkpoint():
    rows = [("3-D a", 100, 80.0, 95.0), ("3-D a", 200, 91.0, 89.0), ("3-D a", 400, 92.0, 90.0),
            ("3-D b", 100, 95.0, 50.0), ("3-D b", 200, 96.0, 60.0),
            ("2-D disc", 100, 99.0, 99.0)]
    summary = pd.DataFrame(rows, columns=["configuration", "points", "coverage_percent_mean", "precision_percent_mean"])
    summary["coverage_ceiling_percent_mean"], summary["runs"] = 97.0, 3
    goal = points_to_goal(summary, 90.0, 90.0)
    assert list(goal["configuration"]) == ["3-D a", "3-D b"]  # (the 2-D disc is not the car's)
    # a: 200 has the coverage but not the precision, 400 both; b: never the precision
    assert goal.iloc[0, 1] == 400 and pd.isna(goal.iloc[1, 1])
    assert list(goal["within"]) == [400, 200] and list(goal["final precision_percent"]) == [90.0, 60.0]
