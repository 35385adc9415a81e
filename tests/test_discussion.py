"""The front page's bullets beyond the paper (cmaplib.replication.discussion), from hand-made tables."""

import pandas as pd

from cmaplib.replication.discussion import beyond_the_paper, gap_anatomy_findings


def test_each_study_says_its_tables_numbers(tmp_path):
    pd.DataFrame({"world": ["aaai1994", "willow"], "points_ratio_mean": [3.633, 1.0], "points_ratio_min": [3.4, 1.0],
                  "goal": [95.0, 95.0], "bound": ["=", "unreached"]}).to_csv(tmp_path / "exploration.csv")
    pd.DataFrame({"alpha": [0.002, 0.002, 0.01], "contact_model": ["exact", "exact", "exact"], "refine": [0, 500, 0],
                  "primitives_mean": [406.3, 223.0, 130.0], "coverage_percent_mean": [72.89, 83.70, 89.8],
                  "f_err_mean": [1.6808, 1.2531, 2.5]}).to_csv(tmp_path / "fig03_aaai_map.csv")
    pd.DataFrame({"setting": ["a", "b", "c"], "coverage_percent": [92.9, 94.54, 42.5], "primitives": [6883, 2610, 3916],
                  "map_bytes_compact": [52915, 18257, 100], "compact_over_png_5cm": [2.84, 0.981, 0.01]}
                 ).to_csv(tmp_path / "real_buildings_bytes.csv")
    pd.DataFrame({"map": ["nmah, explore", "nmah, explore", "nmah, random"],
                  "planner": ["map (gap 0 m)", "map + discs (gap 0 m)", "map + discs (gap 0 m)"],
                  "coverage_percent": [98.0, 98.0, 93.7], "valid_within_eps_percent": [36.5, 100.0, 98.5],
                  "length_over_optimum": [1.0, 1.00043, 1.0056], "grid5_query_over_this": [76.6, 70.94, 69.4]}
                 ).to_csv(tmp_path / "planning.csv")
    lines = beyond_the_paper(tmp_path)
    # (willow: its goal unreached, left out)
    assert lines[0] == ("- [The exploring controller](exploring-controller.md): aaai1994 3.6 times fewer points to 95% "
                        "coverage than the random controller (at least 3.4 on every seed).")
    assert "406 primitives and 72.9% coverage for the greedy, 223 and 83.7% refined (f_err 1.681 to 1.253)" in lines[1]
    # the smallest map at 90% or more: b, not c (below 90%)
    assert "(b: 94.5%, 2610 primitives) takes 18,257 compact bytes, 0.98 of the 5 cm grid's PNG" in lines[2]
    assert lines[3].endswith("nmah, explore (98.0% coverage): 100.0% of the paths valid, 1.0004 of the optimum's "
                             "length, queries 70.9 times faster than A* on the 5 cm grid.")


def test_an_absent_table_leaves_its_bullet_out(tmp_path):
    assert beyond_the_paper(tmp_path) == []


def test_the_gap_anatomy_says_both_alphas_and_the_density_the_paper_would_need(tmp_path):
    pd.DataFrame({"environment": ["w"] * 3, "contact_model": ["exact"] * 3, "alpha": [0.002, 0.01, 0.002],
                  "refine": [0, 0, 0], "points": [4000, 4000, 2000], "primitives_mean": [406.3, 130.0, 1.0],
                  "truth_primitives_mean": [179.3, 118.7, 1.0], "optimiser_excess_percent_mean": [30.9, -0.5, 0.0],
                  "coverage_ceiling_percent_mean": [92.19, 92.19, 50.0]}).to_csv(tmp_path / "gap_anatomy.csv")
    pd.DataFrame({"environment": ["w", "w"], "paper_coverage_percent": [99.3, 99.3],
                  "paper_points_per_metre": [11.57, 11.57], "points_per_metre_needed": [104.0, 124.5]}
                 ).to_csv(tmp_path / "gap_anatomy_density.csv")
    assert gap_anatomy_findings(tmp_path) == [
        "- *w, 4000 points:* exact contacts at the paper's alpha: the greedy 406 primitives, the ground-truth model "
        "179, the greedy's f_err 31% above it; exact contacts at alpha = eps: the greedy 130 primitives, the "
        "ground-truth model 119, the greedy's f_err 0% below it. The coverage these points allow (the ceiling) is at "
        "most 92.2%; the paper's 99.3% needs 104-124 points per metre, where the paper reports it at 11.6."]
    assert gap_anatomy_findings(tmp_path, points=8000) == []
