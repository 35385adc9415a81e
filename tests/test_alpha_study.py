"""The alpha rule and the sweep summaries."""

import numpy as np
import pandas as pd
import pytest

from cmaplib.method.alpha import estimate_alpha, local_residuals
from cmaplib.replication.summaries import knee, summarize


def test_local_residuals_of_collinear_points_are_zero():
    points = np.c_[np.linspace(0, 5, 50), 2 * np.linspace(0, 5, 50) + 1]
    np.testing.assert_allclose(local_residuals(points), 0.0, atol=1e-12)


def test_alpha_rule_tracks_the_contact_noise():
    rng = np.random.default_rng(0)
    x = np.sort(rng.uniform(0, 20, 2000))  # dense: the spacing term (0.1 * ~3 mm / 2) is negligible
    for width in (0.004, 0.01):  # offsets uniform in [0, width], like the stepping contact model
        points = np.c_[x, rng.uniform(0, width, len(x))]
        alpha = estimate_alpha(points, eps=0.01)
        # twice the median residual of a uniform spread of this width is near width / 2
        assert 0.3 * width <= alpha <= 0.6 * width
    assert estimate_alpha(np.c_[x, np.zeros_like(x)], eps=0.01) == pytest.approx(0.001)  # clipped at 0.1 eps
    assert estimate_alpha(np.c_[x, rng.uniform(0, 0.2, len(x))], eps=0.01) == pytest.approx(0.01)  # at eps


def test_alpha_rule_pairs_typical_neighbours_of_sparse_points():
    x = np.arange(0, 30, 0.08)  # exact points 8 cm apart: pairing needs alpha > 0.1 * 0.08 / 2
    assert estimate_alpha(np.c_[x, np.zeros_like(x)], eps=0.01, beta=0.1) == pytest.approx(0.004)


def test_knee_is_the_first_x_within_the_fraction_of_the_best():
    assert knee([0.001, 0.002, 0.005, 0.01], [10.0, 50.0, 96.0, 100.0]) == 0.005
    assert knee([0.01, 0.001, 0.005], [100.0, 10.0, 94.0], fraction=0.9) == 0.005


def test_summarize_means_and_sample_std():
    table = pd.DataFrame({"alpha": [1, 1, 2], "primitives": [10, 20, 5], "coverage_percent": [50, 70, 90]})
    summary = summarize(table, "alpha", ["primitives", "coverage_percent"])
    assert summary["primitives_mean"].tolist() == [15.0, 5.0]
    assert summary["primitives_std"].tolist() == pytest.approx([np.std([10, 20], ddof=1), 0.0])
    assert summary["runs"].tolist() == [2, 1]
