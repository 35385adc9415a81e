"""The verdict rules (cmaplib.replication.rules), the cause rules (cmaplib.replication.verdicts) and the claims
of the studies (cmaplib.replication.studies), on hand-made rows."""

import math

import pandas as pd
import pytest

from cmaplib.replication.rules import (
    below_verdict,
    count_verdict,
    fig5_verdict,
    fig6_verdict,
    percent_verdict,
    range_verdict,
)
from cmaplib.replication.studies import checks_table, claim_problems, summary_table
from cmaplib.replication.verdicts import (
    CAUSES,
    CLAIM_COLUMNS,
    count_causes,
    coverage_causes,
    describe_causes,
    trend_cause,
)

V_LOW, V_EPS = "verdict at the paper's alpha", "verdict at alpha = eps"


def test_count_and_percent_tolerances():
    assert count_verdict(246, 197) == "reproduced"  # 24.9% above
    assert count_verdict(247, 197) == "differs"  # 25.4% above
    assert count_verdict(148, 197) == "reproduced" and count_verdict(147, 197) == "differs"
    assert percent_verdict(97.3, 99.3) == "reproduced" and percent_verdict(97.2, 99.3) == "differs"
    assert percent_verdict(66.9, 62.0, tolerance=5.0) == "reproduced"
    assert below_verdict(13999, 14000) == "reproduced" and below_verdict(14000, 14000) == "differs"
    assert range_verdict(0.05, 0.05, 0.15) == "reproduced" and range_verdict(0.2, 0.05, 0.15) == "differs"


def test_trend_rules():
    assert fig5_verdict(lines=100, lines_arcs=85) == "reproduced"
    assert fig5_verdict(lines=100, lines_arcs=75) == "differs"  # arcs remove more than 20%
    assert fig5_verdict(lines=100, lines_arcs=101) == "differs"  # arcs must not add
    assert fig6_verdict(300, 87, 90) == "reproduced"
    assert fig6_verdict(300, 280, 280) == "differs"  # arcs remove less than 10%
    assert fig6_verdict(300, 100, 120) == "differs"  # cubics change it by more than 15%


def _row(**values):
    base = {"f_err": 1.0, "truth_f_err": 1.0, "truth_single_points": 0, "pieces_reached": 100,
            "constraint_pieces": 100}
    return {**base, **values}


def test_coverage_shares_add_up_to_the_difference_and_come_largest_first():
    row = _row(coverage_percent=70.0, truth_coverage_percent=88.0, coverage_ceiling_percent=92.0,
               f_err=1.5, truth_f_err=1.3, truth_single_points=40)
    causes = coverage_causes(99.3, row)
    assert [name for name, _ in causes] == ["optimiser", "density", "objective"]
    assert dict(causes) == pytest.approx({"optimiser": 18.0, "density": 7.3, "objective": 4.0})
    assert sum(size for _, size in causes) == pytest.approx(99.3 - 70.0)


def test_the_optimiser_is_not_blamed_within_two_percent_of_the_ground_truth_f_err():
    row = _row(coverage_percent=80.0, truth_coverage_percent=90.0, coverage_ceiling_percent=99.5,
               f_err=1.02, truth_f_err=1.0, truth_single_points=3)
    causes = coverage_causes(99.3, row)
    # the truth-greedy share (10 points) is left over, as "not explained"
    assert [name for name, _ in causes] == ["objective", "not explained"]
    assert dict(causes)["not explained"] == pytest.approx(10.0 - 0.2)


def test_a_small_share_is_not_a_cause():
    row = _row(coverage_percent=90.0, truth_coverage_percent=90.5, coverage_ceiling_percent=91.0,
               f_err=2.0, truth_f_err=1.0, truth_single_points=1)
    # gap 9.3: density 8.3 (a cause), objective 0.5 and optimiser 0.5 (under 10% of the gap)
    assert coverage_causes(99.3, row) == [("density", pytest.approx(8.3))]


def test_count_shares_with_the_world_as_reconstruction():
    # greedy 492, ground truth 204, pieces reached 116 of 116, paper 197
    row = _row(primitives=492, truth_primitives=204, pieces_reached=116, constraint_pieces=116,
               f_err=1.873, truth_f_err=1.305, truth_single_points=88)
    causes = count_causes(197, row)
    assert causes[0] == ("optimiser", 288)
    assert ("objective", 88) in causes
    # our world has 116 pieces where the paper's map has 197 primitives: against the difference, not a cause
    assert "reconstruction" not in dict(causes)
    assert sum(size for _, size in causes) == pytest.approx(492 - 197 - (116 - 197))


def test_fewer_primitives_than_the_paper_blames_the_world_and_the_unreached_pieces():
    row = _row(primitives=14, truth_primitives=12, pieces_reached=10, constraint_pieces=64, f_err=1.0,
               truth_f_err=1.0, truth_single_points=2)
    causes = dict(count_causes(42, row))
    assert causes["density"] == -54 and "reconstruction" not in causes  # 64 pieces: more than the paper's 42
    assert set(causes) <= set(CAUSES)


def test_no_difference_no_cause_and_trends():
    assert coverage_causes(99.3, _row(coverage_percent=99.3, truth_coverage_percent=99.0,
                                      coverage_ceiling_percent=99.5)) == []
    assert trend_cause(True)[0][0] == "optimiser" and trend_cause(False)[0][0] == "objective"
    names, why = describe_causes([("optimiser", 18.0), ("density", 7.3)], " points")
    assert names == "optimiser; density" and why == "optimiser +18.0 points, density +7.3 points"
    assert describe_causes([("not explained", math.nan)]) == ("not explained", "")


def test_summary_table_from_hand_made_tables(tmp_path):
    tables = tmp_path / "tables"
    tables.mkdir()
    common = {"map_kB": 9.0, "f_err": 1.873, "truth_f_err": 1.305, "runs": 3,
              "truth_single_points": 88, "pieces_reached": 116, "constraint_pieces": 116}
    rows = [{**common, "contact_model": "stepping", "alpha": 0.002, "primitives": 492, "truth_primitives": 204,
             "coverage_percent": 68.9, "truth_coverage_percent": 88.3, "coverage_ceiling_percent": 92.3},
            {**common, "contact_model": "stepping", "alpha": 0.01, "primitives": 190, "truth_primitives": 180,
             "coverage_percent": 97.5, "truth_coverage_percent": 97.0, "coverage_ceiling_percent": 97.3,
             "f_err": 2.0, "truth_f_err": 2.0},
            {**common, "contact_model": "exact", "alpha": 0.002, "primitives": 200, "truth_primitives": 190,
             "coverage_percent": 98.0, "truth_coverage_percent": 97.0, "coverage_ceiling_percent": 99.0}]
    pd.DataFrame([{f"{k}_mean" if k not in ("alpha", "contact_model", "runs") else k: v for k, v in r.items()}
                  for r in rows]).to_csv(tables / "fig03_aaai_map.csv", index=False)
    # per seed, on the main contact model at the paper's alpha: one seed of three within 25% of 197
    pd.DataFrame({"contact_model": "stepping", "alpha": 0.002, "refine": 0, "primitives": [150, 600, 700],
                  "coverage_percent": [60.0, 70.0, 80.0], "map_kB": [9.0, 9.0, 9.0]}).to_csv(
        tables / "fig03_aaai_map_runs.csv", index=False)
    summary = summary_table(tables)
    assert list(summary.columns) == CLAIM_COLUMNS
    fig3 = summary.set_index("claim")
    assert len(fig3) == 3  # one row a claim: the exact contacts are a sensitivity, not rows of their own
    assert fig3.loc["aaai_primitives", V_LOW] == "differs"
    assert fig3.loc["aaai_primitives", V_EPS] == "reproduced"  # 190 within 25% of 197
    assert fig3.loc["aaai_primitives", "cause"].startswith("optimiser")
    assert fig3.loc["aaai_primitives", "every seed"] == "paper's alpha: no, 1 of 3 seeds"
    assert fig3.loc["aaai_primitives", "other settings"].startswith("exact: 200, reproduced")  # (no spread: the mean)
    assert fig3.loc["aaai_coverage", V_EPS] == "reproduced"  # 97.5 within 2 points
    assert fig3.loc["aaai_coverage", "cause"] == "optimiser; density; objective"
    assert fig3.loc["aaai_bytes", V_LOW] == "reproduced" and fig3.loc["aaai_bytes", "rule"] == "below"
    assert (summary.loc[summary[V_LOW] == "reproduced", "cause"] == "").all()
    assert fig3.loc["aaai_primitives", "judged on"] == "stepping contacts, mean of 3 seeds"
    assert claim_problems(summary) == []
    checks = checks_table(tables)
    assert checks.set_index("check").loc["n_combinations_20", "verdict"] == "reproduced"


def _claim(**values):
    base = dict.fromkeys(CLAIM_COLUMNS, "")
    base.update({"claim": "c", V_LOW: "differs", V_EPS: "differs", "cause": "objective",
                 "ours at the paper's alpha": 1})
    base.update(values)
    return base


def test_an_inconsistent_claim_is_found():
    problems = claim_problems(pd.DataFrame([
        _claim(claim="a", **{V_LOW: "reproduced", V_EPS: "reproduced", "cause": "objective",
                             "every seed": "yes: 3 of 3 seeds"}),
        _claim(claim="b", cause="not explained", why="the map holds many primitives"),
        _claim(claim="c", **{V_LOW: "reproduced", "cause": "", "every seed": "no: 2 of 3 seeds"}),
        _claim(claim="d", cause=""),
        _claim(claim="e", **{"ours at the paper's alpha": "= 3.6x fewer points"}),
        _claim(claim="e"),
        _claim(claim="f", **{V_EPS: "maybe"}),
        _claim(claim="g", **{V_LOW: "reproduced", "cause": "", "every seed": ""}),
    ]))
    assert [p.split(":")[0] for p in problems] == ["a", "b", "c", "d", "e", "f", "g", "e"]
    assert "reproduced with a cause" in problems[0] and "beside a why that explains" in problems[1]
    assert "not on every seed (no: 2 of 3 seeds)" in problems[2] and "stray '='" in problems[4]
    assert problems[-1] == "e: listed twice"


def test_an_exploration_goal_met_only_at_another_trace_spacing_names_the_spacing(tmp_path):
    tables = tmp_path / "tables"
    tables.mkdir()
    base = {"seeds": 3, "points_ratio_std": 0.5, "travelled_ratio_std": 1.0, "travelled_ratio_min": 19.8,
            "random_points_mean": 7750.0, "random_all_reached": True, "explore_all_reached": True,
            "random_final_coverage_mean": 98.8, "explore_final_coverage_mean": 99.1, "bound": "=", "goal": 95.0}
    met = {"points_ratio_mean": 4.1, "points_ratio_min": 3.8, "travelled_ratio_mean": 21.1, "goal_met": True}
    missed = {"points_ratio_mean": 3.4, "points_ratio_min": 2.9, "travelled_ratio_mean": 52.7, "goal_met": False}
    pd.DataFrame([{**base, "world": "aaai1994", **met, "explore_points_mean": 2500.0},
                  {**base, "world": "nmah", **missed, "explore_points_mean": 2250.0}]).to_csv(
        tables / "exploration.csv", index=False)
    row = summary_table(tables).set_index("claim").loc["explore_faster"]
    assert row[V_LOW] == "differs"  # (one claim, judged on both of the paper's worlds: nmah misses it)
    assert row["cause"] == "not explained" and row["why"].startswith("unexplained: ")
    assert "aaai1994: 4.1 times fewer points (least 3.8)" in row["ours at the paper's alpha"]
    wider = {"points_ratio_mean": 5.2, "points_ratio_min": 4.3, "travelled_ratio_mean": 10.6, "goal_met": True}
    spacing = [{**base, "world": "aaai1994", **met, "trace_spacing": 0.4},
               {**base, "world": "nmah", **missed, "trace_spacing": 0.4},
               {**base, "world": "nmah", **wider, "trace_spacing": 1.0}]
    pd.DataFrame(spacing).to_csv(tables / "exploration_spacing.csv", index=False)
    row = summary_table(tables).set_index("claim").loc["explore_faster"]
    assert row["cause"] == "trace spacing"
    assert "at most 1 robot radius apart" in row["why"] and "5.2 times fewer points (least 4.3)" in row["why"]


def test_the_real_building_verdict_by_hand():
    # two settings against a 5 cm grid of 1200 PNG bytes and 5000 bits; the claim holds, holds uncompressed, or not
    import pandas as pd

    from cmaplib.replication.verdicts import real_building_verdict

    grids = pd.DataFrame({"resolution_m": [0.1, 0.05], "png_bytes": [400.0, 1200.0], "bits_bytes": [1250.0, 5000.0],
                          "bytes": [10000.0, 40000.0]})

    def table(compact, coverage):
        return pd.DataFrame({"points": [100, 200], "coverage_percent": coverage, "map_bytes": [2000.0, 900.0],
                             "map_bytes_compact": compact}, index=pd.Index(["a", "b"], name="setting"))

    holds = real_building_verdict(table([1000.0, 500.0], [95.0, 80.0]), grids, "house")
    assert holds == ("house: the smallest map at >= 90% coverage is a: 1000 bytes (compact encoding; 2000 in the "
                     "paper's accounting) at 95.0% coverage after 100 points; the 5 cm grid takes 1200 bytes as a PNG, "
                     "5000 at one bit a cell and 40000 at one byte (400, 1250 and 10000 at 10 cm). The claim holds "
                     "against the compressed grid too: the map is no larger than the 5 cm grid's PNG.")
    # the smaller of two covering maps is the one judged: b (3000) rather than a (4000)
    uncompressed = real_building_verdict(table([4000.0, 3000.0], [95.0, 91.0]), grids, "house")
    assert "the smallest map at >= 90% coverage is b: 3000 bytes" in uncompressed
    assert uncompressed.endswith("The claim holds against an uncompressed grid, not against its PNG: a compressed "
                                 "grid of a real building is smaller than its geometric map.")
    # none reaches 90%: the most covering (a, 85%) scaled to every constraint, 4500 / 0.85 = 5294 > 5000 bits
    short = real_building_verdict(table([4500.0, 100.0], [85.0, 80.0]), grids, "house")
    assert short.startswith("house: no setting reached 90% coverage; the most covering is a: 4500 bytes")
    assert "about 5294 bytes (an estimate)" in short
    assert short.endswith("The claim does not hold here: the grid is smaller, even uncompressed.")


def test_the_3d_claim_is_one_row_with_the_other_configurations_beside_it(tmp_path):
    tables = tmp_path / "tables"
    tables.mkdir()
    names = ["3-D polygons, alpha 0.002, theta in [0, 2 pi)", "3-D polygons, alpha 0.01, theta in [0, 2 pi)",
             "3-D bounded_polygons, alpha 0.01, periodic theta"]
    pd.DataFrame([{"configuration": n, "paper: points for its model": 500, "ours: points to 95% coverage": None,
                   "ours: at points": 500, "primitives": p, "coverage_percent": c, "precision_percent": 65.1}
                  for n, p, c in zip(names, [366, 183, 100.7], [0.7, 16.6, 16.7])]
                 ).to_csv(tables / "fig11_12_paper_comparison.csv", index=False)
    pd.DataFrame([{"configuration": names[0], "points": 500, "coverage_percent_mean": 0.7,
                   "truth_coverage_percent_mean": 29.2, "coverage_ceiling_percent_mean": 29.3, "f_err_mean": 2.3,
                   "truth_f_err_mean": 2.5, "truth_single_points_mean": 10, "truth_primitives_mean": 65,
                   "pieces_reached_mean": 36, "constraint_pieces_mean": 40, "false_joins_mean": 45}]
                 ).to_csv(tables / "fig11_12_three_dof.csv", index=False)
    summary = summary_table(tables)
    assert summary["claim"].tolist() == ["room3dof_points_3d"]
    row = summary.iloc[0]
    assert (row[V_LOW], row[V_EPS]) == ("differs", "differs")
    # 95 - 29.3 is the density's (65.7 points), the ceiling stated; the optimiser not blamed (f_err below truth's)
    assert row["cause"].startswith("density") and row["why"].startswith("density +65.7 points")
    assert "ceiling 29.3%" in row["why"] and "45 false joins at 500 points" in row["why"]
    assert row["other settings"].startswith("bounded_polygons, alpha 0.01, periodic theta: 101 polygons")


def test_the_coverage_samples_rest_on_a_spacing_the_paper_does_not_give(tmp_path):
    # 595 samples over 345.7 m of constraints would be one every 0.581 m: not comparable, with that number
    tables = tmp_path / "tables"
    tables.mkdir()
    pd.DataFrame([{"environment": "aaai1994", "constraint_length_m": 345.7, "coverage_samples": 691},
                  {"environment": "nmah", "constraint_length_m": 348.4, "coverage_samples": 695}]
                 ).to_csv(tables / "environments.csv", index=False)
    rows = checks_table(tables).set_index("the paper says")
    row = rows.loc["595 coverage samples"]
    assert row["verdict"] == "not comparable"
    assert "ours is 0.50 m" in row["why"] and "one every 0.58 m" in row["why"]
    assert "one every 0.68 m" in rows.loc["509 coverage samples", "why"]  # (348.4 / 509)


def test_a_study_judges_the_main_contact_models_rows_and_nothing_without_them():
    from cmaplib.replication.verdicts import judged_models

    table = pd.DataFrame({"contact_model": ["exact", "stepping", "exact"], "coverage": [1.0, 2.0, 3.0]})
    models = judged_models(table)
    assert list(models) == ["stepping", "exact"]  # (the main one first)
    assert models["exact"]["coverage"].tolist() == [1.0, 3.0]
    assert judged_models(table[table["contact_model"] == "exact"]) == {}  # (no main rows: no claim)
    assert judged_models(None) == {} and judged_models(table.drop(columns="contact_model")) == {}
