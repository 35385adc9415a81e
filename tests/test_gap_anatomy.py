"""The gap-anatomy study's helpers (cmaplib.replication.gap_anatomy)."""

import math

import numpy as np
import pandas as pd
import pytest

from cmaplib.evaluation.ceiling import coverage_ceiling_percent
from cmaplib.replication.experiment import RunSettings, simulate
from cmaplib.replication.gap_anatomy import anatomy_table, ceiling_curve, density_to_reach, optimiser_excess_percent


def test_density_to_reach_interpolates_between_the_measured_densities():
    curve = pd.DataFrame({"points_per_metre": [10.0, 20.0, 40.0], "coverage_ceiling_percent": [90.0, 98.0, 99.5]})
    # 99.3 lies 1.3 / 1.5 of the way from 98 (20 per metre) to 99.5 (40 per metre)
    assert density_to_reach(curve, 99.3) == pytest.approx(20 + 20 * 1.3 / 1.5)
    assert density_to_reach(curve, 85.0) == 10.0
    assert math.isinf(density_to_reach(curve, 99.9))


def test_the_ceiling_curve_is_the_ceiling_of_each_prefix():
    settings = RunSettings("fig1_office", points=300, contact_model="exact", seed=2)
    curve = ceiling_curve(settings, [100, 300])
    stream = simulate(settings)
    space = settings.space()
    for count, value in zip(curve["points"], curve["coverage_ceiling_percent"]):
        assert value == coverage_ceiling_percent(space, stream.points[:count], settings.eps)
    assert curve["points_per_metre"].tolist() == pytest.approx([c / space.constraint_length for c in (100, 300)])


def test_anatomy_table_averages_runs_and_the_optimiser_excess():
    runs = pd.DataFrame({"environment": ["w", "w"], "contact_model": ["exact"] * 2, "alpha": [0.002] * 2,
                         "points": [100, 100], "constraint_length": [50.0, 50.0], "seed": [0, 1],
                         "primitives": [10, 20], "truth_primitives": [8, 8], "f_err": [1.1, 1.5],
                         "truth_f_err": [1.0, 1.0], "coverage_percent": [50.0, 60.0],
                         "truth_coverage_percent": [70.0, 70.0], "coverage_ceiling_percent": [80.0, 80.0]})
    table = anatomy_table(runs)
    assert len(table) == 1 and table["runs"].item() == 2
    assert table["points_per_metre_mean"].item() == 2.0
    assert table["optimiser_excess_percent_mean"].item() == pytest.approx(30.0)  # (10% + 50%) / 2
    assert optimiser_excess_percent(1.305 * 1.02, 1.305) == pytest.approx(2.0)
    assert np.isclose(table["primitives_mean"].item(), 15.0)


def test_ceiling_curves_in_parallel_are_the_curves_one_by_one():
    from cmaplib.replication.gap_anatomy import ceiling_curves

    runs = [RunSettings("fig1_office", contact_model="exact", seed=seed) for seed in (0, 1)]
    together = ceiling_curves(runs, [50, 100], n_jobs=2)
    alone = pd.concat([ceiling_curve(run, [50, 100]) for run in runs], ignore_index=True)
    pd.testing.assert_frame_equal(together, alone)
