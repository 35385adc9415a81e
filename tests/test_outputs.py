"""The reader's view of a result table (cmaplib.replication.outputs.reader_table), by hand."""

import numpy as np
import pandas as pd
import pytest

from cmaplib.replication.outputs import reader_heading, reader_table, save_table


def test_a_measure_is_its_mean_and_spread_to_the_spreads_two_digits():
    table = pd.DataFrame({"primitives_mean": [2179.3, 151.0], "primitives_std": [22.1, 0.0],
                          "f_err_mean": [5.70412, 1.27761], "f_err_std": [0.0123, np.nan]})
    shown = reader_table(table, ["primitives", "f_err"])
    assert shown["primitives"].tolist() == ["2179 ± 22", "151 ± 0"]  # (no spread: the mean as it is)
    # 0.0123 to two significant digits: three decimals, the mean too; a missing spread: the mean alone
    assert shown["f_err"].tolist() == ["5.704 ± 0.012", "1.278"]


def test_one_run_has_no_spread():
    table = pd.DataFrame({"primitives_mean": [2179.0, 151.0], "primitives_std": [0.0, 3.0], "runs": [1, 3]})
    assert reader_table(table, ["primitives"])["primitives"].tolist() == ["2179", "151.0 ± 3.0"]


def test_percentages_keep_one_decimal_and_whole_numbers_none():
    table = pd.DataFrame({"coverage_percent_mean": [95.333, 8.5], "coverage_percent_std": [0.0449, 1.26],
                          "valid_percent": [100.0, 69.5], "bytes": [272800.0, 5012345.0]})
    shown = reader_table(table, ["coverage_percent", "valid_percent", "bytes"])
    # a spread of 0.0449 would want three decimals: a percentage keeps one
    assert shown["coverage_percent"].tolist() == ["95.3 ± 0.0", "8.5 ± 1.3"]
    assert shown["valid_percent"].tolist() == ["100.0", "69.5"]
    assert shown["bytes"].tolist() == ["272 800", "5 012 345"]


def test_other_numbers_keep_four_significant_digits_without_trailing_zeros():
    table = pd.DataFrame({"alpha": [0.002, 0.01], "ratio": [1.00143, 70.9149], "ms": [0.14, 0.2811]})
    shown = reader_table(table)
    assert shown["alpha"].tolist() == ["0.002", "0.01"]
    assert shown["ratio"].tolist() == ["1.001", "70.91"]
    assert shown["ms"].tolist() == ["0.14", "0.2811"]


def test_text_flags_and_missing_cells():
    table = pd.DataFrame({"world": ["nmah", None], "goal_met": [True, False], "points": [np.nan, 12.0]})
    shown = reader_table(table)
    assert shown.to_dict("list") == {"world": ["nmah", ""], "goal_met": ["True", "False"], "points": ["", "12"]}


def test_a_column_that_is_not_there_is_named_with_the_columns_there_are():
    with pytest.raises(KeyError, match="no column 'coverage' .*it has: alpha, coverage_percent_mean"):
        reader_table(pd.DataFrame({"alpha": [1.0], "coverage_percent_mean": [2.0]}), ["coverage"])


def test_the_saved_table_keeps_every_digit_and_column(tmp_path):
    table = pd.DataFrame({"alpha": [0.0020000001], "primitives_mean": [2179.3333333]})
    save_table(table, tmp_path, "t")
    assert pd.read_csv(tmp_path / "tables" / "t.csv").equals(table)


def test_a_reader_heading_has_words_and_a_percent_sign():
    assert reader_heading("coverage_percent") == "coverage %"
    assert reader_heading("truth_f_err") == "truth f err"


def test_a_size_in_kb_keeps_one_decimal_as_a_percentage_does():
    table = pd.DataFrame({"map_kB_mean": [111.2384, 8.0], "map_kB_std": [0.0123, 2.5], "grid_kB": [272.0, 19.65]})
    shown = reader_table(table, ["map_kB", "grid_kB"])
    assert shown["map_kB"].tolist() == ["111.2 ± 0.0", "8.0 ± 2.5"]  # (a spread of 0.0123 would want three)
    assert shown["grid_kB"].tolist() == ["272.0", "19.6"]


def test_a_figure_renders_to_the_same_bytes_every_time_with_no_date_or_software():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pytest

    from cmaplib.replication.outputs import figure_bytes

    figure, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    png, svg = figure_bytes(figure, ".png"), figure_bytes(figure, ".svg")
    assert png == figure_bytes(figure, ".png") and png[:8] == b"\x89PNG\r\n\x1a\n" and b"Software" not in png
    assert svg == figure_bytes(figure, ".svg") and b"<dc:date>" not in svg and b"<svg" in svg
    with pytest.raises(ValueError, match="pdf"):
        figure_bytes(figure, ".pdf")
    plt.close(figure)
