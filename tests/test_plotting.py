"""The figures' drawing: what the axes hold after plot_model."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from cmaplib.method.model import ConstraintModel  # noqa: E402
from cmaplib.method.primitives import ArcSegment, LineSegment  # noqa: E402
from cmaplib.replication.plotting import KIND_COLOURS, plot_model  # noqa: E402


def test_plot_model_draws_one_artist_per_kind_with_every_primitive():
    angles = np.linspace(0.0, 1.5, 20)
    primitives = (LineSegment.from_points([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
                  ArcSegment.from_points(np.c_[np.cos(angles), np.sin(angles)]),
                  LineSegment.from_points([[5.0, 5.0]]),  # a single point: a marker
                  LineSegment.from_points([[0.0, 1.0], [0.0, 3.0]]),
                  LineSegment.from_points([[6.0, 5.0]]))
    fig, ax = plt.subplots()
    plot_model(ConstraintModel(primitives, 0.002, 0.1), ax)
    collections = {c.get_label(): c for c in ax.collections if isinstance(c, LineCollection)}
    assert sorted(collections) == ["arc", "line"]
    assert len(collections["line"].get_segments()) == 2 and len(collections["arc"].get_segments()) == 1
    ends = np.sort(collections["line"].get_segments()[1], axis=0)  # (a fit may run either way)
    np.testing.assert_allclose(ends, [[0.0, 1.0], [0.0, 3.0]], atol=1e-12)
    markers = [line for line in ax.lines if line.get_marker() == "."]
    assert len(markers) == 1
    np.testing.assert_array_equal(markers[0].get_xydata(), [[5.0, 5.0], [6.0, 5.0]])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["line", "arc"]  # once each, first seen first
    assert tuple(collections["arc"].get_colors()[0][:3]) == matplotlib.colors.to_rgb(KIND_COLOURS["arc"])
    x0, x1 = ax.get_xlim()
    assert x0 <= 0.0 and x1 >= 6.0  # the view holds every primitive
    plt.close(fig)


def test_the_interactive_notebook_s_parts_show_a_step_and_build_their_widgets():
    import ipywidgets

    from cmaplib.replication.interactive import controls, identify_recorded, show_step

    recorded = identify_recorded("fig1_office", "random", "stepping", 30, 0, "lines", "E", 0.002, 0.1)
    figure, candidates = show_step(recorded, 12)
    record = recorded.identifier.history_[11]
    chosen = candidates.loc[candidates["chosen"], "operation"]
    assert len(chosen) == 1 and chosen.item() == record.operation
    assert candidates["f_err"].is_monotonic_increasing and len(candidates) == len(record.candidates)
    assert figure.axes[0].get_title().startswith(f"after point 12: {record.operation}, m = {record.m}")
    panel = controls(recorded, 12)
    assert isinstance(panel, ipywidgets.VBox) and len(panel.children) == 2
    plt.close("all")


def test_the_interactive_parts_step_the_car_too():
    from cmaplib.replication.interactive import controls, identify_recorded, show_step

    recorded = identify_recorded("room3dof", "random", "stepping", 40, 1, "bounded_polygons", "table2", 0.01, 0.1,
                                 dof=3)
    assert recorded.identifier.primitives_[0].kind == "polygon_bounded"
    figure, candidates = show_step(recorded, 30)
    record = recorded.identifier.history_[29]
    assert candidates.loc[candidates["chosen"], "operation"].item() == record.operation
    assert figure.axes[0].get_title() == (f"after point 30: {record.operation}, m = {record.m}, "
                                          f"f_err = {record.f_err:.5f} (x-y projection)")
    assert len(controls(recorded, 30).children) == 2
    plt.close("all")
