"""The figures: what plot_model draws, and every figure function readable as the report shows it.

Each figure function draws small inputs (synthetic tables, short runs of the
small worlds) and is checked as it is saved (``outputs.save_figure``): at most
1000 px wide and no taller than 1.5 times its width, every text at least 9 px
on a page that shows it at most 960 px wide, axes labelled with their units,
every labelled mark in a legend, a legend overlapping no axes' data, one
style a legend entry and one colour a primitive kind.
"""

import inspect
import re
import types

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.container import BarContainer, ErrorbarContainer  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from PIL import Image  # noqa: E402

from cmaplib.method.model import ConstraintModel  # noqa: E402
from cmaplib.method.primitives import ArcSegment, LineSegment  # noqa: E402
from cmaplib.replication import plotting  # noqa: E402
from cmaplib.replication.experiment import RunSettings  # noqa: E402
from cmaplib.replication.outputs import save_figure  # noqa: E402
from cmaplib.replication.plotting import KIND_COLOURS, KIND_NAMES, plot_model  # noqa: E402

#: The widest a figure is shown on a page [px] (the report's column at 1280 px), and the least a text may be there.
PAGE_WIDTH, LEAST_TEXT_PX = 960, 9.0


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
    # once each, first seen first; the single points their own key
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["line", "line of a single point", "arc"]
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
    # every label is shown whole: the description takes the width it needs
    described = [w for box in panel.children for w in getattr(box, "children", ()) if getattr(w, "description", "")]
    assert len(described) >= 10
    assert all(w.style.description_width == "initial" for w in described if hasattr(w.style, "description_width"))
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
                                          f"f_err = {record.f_err:.5f} m (x-y projection)")
    assert len(controls(recorded, 30).children) == 2
    plt.close("all")


# ---- every figure function, as the report shows it ----


def _style(handle):
    """What a legend key looks like: kind, colour, line style, marker (two entries alike are one meaning)."""
    if isinstance(handle, ErrorbarContainer):
        handle = handle.lines[0]
    if isinstance(handle, BarContainer):
        handle = handle.patches[0]
    if isinstance(handle, Line2D):
        style = handle.get_linestyle() if handle.get_linestyle() not in ("None", "", " ") else "none"
        return ("line", tuple(np.round(to_rgba(handle.get_color()), 3)), style, str(handle.get_marker()))
    if isinstance(handle, LineCollection):
        dashes = handle.get_linestyle()[0][1]
        return ("line", tuple(np.round(handle.get_colors()[0], 3)), "-" if dashes is None else "--", "None")
    if isinstance(handle, PolyCollection):
        return ("patch", tuple(np.round(handle.get_facecolor()[0], 3)))
    if isinstance(handle, Patch):
        return ("patch", tuple(np.round(handle.get_facecolor(), 3)))
    return (type(handle).__name__,)


def _named_ticks(axis) -> bool:
    """Whether an axis's ticks name things (operation sets, worlds) rather than number them."""
    def number(text):
        try:
            float(text.replace("\N{MINUS SIGN}", "-"))
        except ValueError:
            return text.startswith("$")  # (mathtext: 10^2)
        return True

    labels = [t.get_text() for t in axis.get_ticklabels() if t.get_text()]
    return bool(labels) and not all(number(text) for text in labels)


def _legends(fig):
    return [*fig.legends, *[ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]]


def check_figure(fig, tmp_path, name="figure"):
    """Every rule of a figure a reader can read; returns the figure's labelled artists by label."""
    dpi = inspect.signature(save_figure).parameters["dpi"].default
    save_figure(fig, tmp_path, name, show=False)
    width, height = Image.open(tmp_path / "figures" / f"{name}.png").size
    assert width <= 1000, f"{name}: {width} px wide at {dpi} dpi"
    assert height <= 1.5 * width, f"{name}: {width} x {height} px, taller than 1.5 times its width"
    renderer = fig.canvas.get_renderer()
    on_page = dpi / 72 * min(1.0, PAGE_WIDTH / width)  # (px on the page per pt)
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    smallest = min(texts, key=lambda t: t.get_fontsize())
    assert smallest.get_fontsize() * on_page >= LEAST_TEXT_PX, (name, smallest.get_text(), smallest.get_fontsize())
    labelled = {}
    for ax in fig.axes:
        if not ax.axison:
            continue
        for axis, text in ((ax.xaxis, ax.get_xlabel()), (ax.yaxis, ax.get_ylabel())):
            assert text.strip(), f"{name}: an axis without a label ({ax.get_title()!r})"
            categories = _named_ticks(axis)  # (bars of named things: no unit)
            assert categories or re.search(r"\[[^\]]+\]", text), f"{name}: {text!r} has no unit in brackets"
        for handle, label in zip(*ax.get_legend_handles_labels()):
            labelled.setdefault(label, []).append(handle)
    legends = _legends(fig)
    shown = {t.get_text() for legend in legends for t in legend.get_texts()}
    assert set(labelled) <= shown, f"{name}: marks without a key: {sorted(set(labelled) - shown)}"
    for label, handles in labelled.items():  # (one label, one colour: a bar and a line of one series alike)
        assert len({_style(h)[1:2] for h in handles}) == 1, f"{name}: {label!r} drawn in several colours"
    for legend in legends:
        styles = {}
        for handle, text in zip(legend.legend_handles, legend.get_texts()):
            styles.setdefault(_style(handle), []).append(text.get_text())
        alike = [texts for texts in styles.values() if len(texts) > 1]
        assert not alike, f"{name}: legend entries drawn alike: {alike}"
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            if not ax.has_data() or not ax.axison:
                continue
            data = ax.dataLim.transformed(ax.transData)
            shown_data = type(data).intersection(data, ax.bbox)
            if shown_data is not None and shown_data.width > 0 and shown_data.height > 0:
                assert not box.overlaps(shown_data), f"{name}: a legend covers the data of {ax.get_title()!r}"
    for kind, colour in KIND_COLOURS.items():  # (one colour a primitive kind, in every figure)
        for handle in labelled.get(KIND_NAMES[kind], []):
            assert _style(handle)[1][:3] == tuple(np.round(to_rgba(colour), 3))[:3], (name, kind)
    return labelled


def _summary(by: dict, metrics, runs=3, seed=0):
    """A summarize-like table: every combination of ``by``, each metric's mean and spread, ``runs``."""
    rng = np.random.default_rng(seed)
    index = pd.MultiIndex.from_product(list(by.values()), names=list(by)).to_frame(index=False)
    for metric in metrics:
        index[f"{metric}_mean"] = rng.uniform(10, 90, len(index))
        index[f"{metric}_std"] = rng.uniform(0, 5, len(index))
    index["runs"] = runs
    return index


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("cache")


def _small_run(**options):
    return RunSettings(**{"environment": "fig1_office", "points": 60, "seed": 0, "contact_model": "exact", **options})


def _environment():
    from cmaplib.sim import configuration_space, load_world

    world = load_world("fig1_office")
    return plotting.environment_figure("fig1_office", world, configuration_space(world, 0.5), 0.5)


def _false_joining(cache):
    return plotting.false_joining_figure(_small_run(environment="fig2_false_join"), [0.05, 0.002], ["high", "low"],
                                         cache)


def _map_study(cache):
    return plotting.map_study_figure(_small_run(), 0.002, ["stepping", "exact"], cache)


def _map_study_wide(cache):  # (a long world: one column of maps)
    return plotting.map_study_figure(_small_run(environment="nmah", points=80), 0.01, ["stepping", "half_step",
                                                                                        "exact"], cache)


def _primitive_sets():
    summary = _summary({"environment": ["aaai1994"], "alpha": [0.002, 0.01], "refine": [0, 500],
                        "primitive_set": ["lines", "lines+arcs", "lines+arcs+cubics"], "points": [500, 1000, 1500]},
                       ["primitives", "coverage_percent"])
    return plotting.primitive_sets_figure(summary, "aaai1994", [0.002, 0.01], [0, 500])


def _operation_sets():
    summary = _summary({"alpha": [0.002, 0.01], "operation_set": list("ABCDE"), "refine": [0, 500]},
                       ["primitives", "coverage_percent"])
    return plotting.operation_sets_figure(summary, [0.002, 0.01], list("ABCDE"), "Fig. 7: operation sets")


def _alpha():
    summary = _summary({"contact_model": ["stepping", "half_step", "exact"], "alpha": [0.001, 0.002, 0.01, 0.05]},
                       ["primitives", "coverage_percent"])
    return plotting.alpha_figure(summary, 0.01, "Fig. 8: alpha")


def _beta():
    summary = _summary({"alpha": [0.002, 0.01], "beta": [0.02, 0.1, 0.5]},
                       ["primitives", "coverage_percent", "precision_percent"])
    return plotting.beta_figure(summary, "Fig. 9: beta")


def _wall_following(cache):
    from cmaplib.replication.sweep import run_result

    settings = _small_run(controller="random")
    rows, model, stream = run_result(settings, cache)
    return plotting.wall_following_figure(settings, rows, model, stream, "wall following")


def _wall_following_curves():
    summary = _summary({"alpha": [0.002, 0.01], "wall_spacing": [0.03, 0.25], "points": [100, 500, 1000, 1500]},
                       ["primitives", "coverage_percent"])
    return plotting.wall_following_curves_figure(summary)


def _three_dof_curves():
    names = ["3-D polygons, alpha 0.002, theta in [0, 2 pi)", "3-D bounded_polygons, alpha 0.01, periodic theta",
             "2-D disc r = 0.2236 m, exact contact, alpha 0.01"]
    metrics = ["primitives", "coverage_percent", "precision_percent"]
    summary = _summary({"configuration": names, "points": [100, 350, 500, 1000, 5000]},
                       [*metrics, "f_err", "truth_f_err", "coverage_ceiling_percent"])
    return plotting.three_dof_curves_figure(summary, metrics)


def _three_dof_runs():
    base = RunSettings("room3dof", points=40, seed=0, dof=3, primitives="bounded_polygons", operations="table2",
                       contact_model="stepping", alpha=0.01, beta=0.1)
    return [base, RunSettings(**{**base.__dict__, "primitives": "polygons"}),
            RunSettings(**{**base.__dict__, "periodic": True})]


def _three_dof_map(cache):
    from cmaplib.replication.three_dof import model_after

    runs = _three_dof_runs()
    panels = [(title, run, *model_after(run, 30, cache)) for title, run in zip(["bounded", "paper's"], runs)]
    return plotting.three_dof_map_figure(panels, [1.6, 1.45, 2.0, 2.0], 30)


def _seam(cache):
    from cmaplib.replication.three_dof import seam_study

    runs = [r for r in _three_dof_runs() if r.primitives == "bounded_polygons"]
    _, panels = seam_study(runs, 30, [1.6, 1.45, 2.0, 2.0], cache)
    return plotting.seam_figure(panels, panels[-1][3], 30)


def _memory():
    worlds = ["fig1_office", "aaai1994"]
    columns = ["map_bytes", "map_bytes_ours", "map_bytes_compact", "grid_bytes_10cm", "grid_bytes_1cm"]
    memory = pd.DataFrame([{"environment": w, "area_m2": a, **{c: 1000.0 * (i + 1) * a for i, c in enumerate(columns)}}
                           for w, a in [*zip(worlds, [100.0, 700.0]), ("aaai1994", 180.0), ("aaai1994", 2900.0)]])
    return plotting.memory_figure(memory, worlds, "aaai1994", [0.5, 2.0])


def _exploration():
    rows = [{"world": world, "controller": controller, "seed": seed, "points": points, "travelled": 3.0 * points,
             "coverage_percent": min(100.0, points / 10), "primitives": points // 10 + seed}
            for world in ["fig1_office", "aaai1994"] for controller in ["random", "wall", "explore"]
            for seed in [0, 1] for points in [100, 300, 600]]
    return plotting.exploration_figure(pd.DataFrame(rows), 95.0, 2)


def _exploration_map(cache):
    from cmaplib.replication.sweep import run_result

    settings = _small_run(controller="random")
    rows, model, stream = run_result(settings, cache)
    return plotting.exploration_map_figure(settings, rows, model, stream)


def _gap_anatomy():
    metrics = ["primitives", "f_err", "coverage_percent", "truth_primitives", "truth_f_err", "truth_coverage_percent",
               "points_per_metre"]
    anatomy = _summary({"environment": ["aaai1994"], "contact_model": ["stepping", "exact"], "alpha": [0.002, 0.01],
                        "refine": [0, 500], "points": [250, 500, 1000]}, metrics)
    anatomy["points_per_metre_mean"] = anatomy["points"] / 340.0
    ceiling = pd.DataFrame([{"environment": "aaai1994", "contact_model": c, "points": n, "points_per_metre": n / 340,
                             "coverage_ceiling_percent": 100 - 5000 / n} for c in ["stepping", "exact"]
                            for n in [500, 1000, 2000]])
    paper = {"points": 4000, "primitives": 197, "coverage_percent": 99.3, "figure": "Fig. 3"}
    return plotting.gap_anatomy_figure(anatomy, ceiling, ["aaai1994"], [paper])


def _real_building_curves():
    settings = [("random", "random, alpha 0.01, eps 0.01"), ("explore", "explore, alpha 0.01, eps 0.01"),
                ("explore", "explore, alpha 0.05, eps 0.05")]
    return pd.DataFrame([{"setting": s, "controller": c, "points": n, "travelled": 2.0 * n + i,
                          "coverage_percent": n / 40 + 10 * i, "primitives": n // 5, "map_bytes_compact": 12.0 * n}
                         for i, (c, s) in enumerate(settings) for n in [1000, 2000, 3000]])


def _real_buildings():
    grids = pd.DataFrame([{"resolution_m": r, "bits_bytes": b, "png_bytes": p}
                          for r, b, p in [(0.1, 40000.0, 15000.0), (0.05, 150000.0, 20000.0)]])
    return plotting.real_building_figure(_real_building_curves(), grids, "willow-full", seed=0)


def _passages():
    final = _real_building_curves().groupby("setting", sort=False).tail(1).set_index("setting")
    passages = pd.DataFrame({"passage_width_m": [0.0, 0.1, 0.2], "reach_percent": [100.0, 70.0, 40.0]})
    return plotting.passages_figure(passages, final, 0.25, "willow-full", seed=0)


def _step():
    from cmaplib.replication.interactive import identify_recorded, show_step

    return show_step(identify_recorded("fig1_office", "random", "stepping", 30, 0, "lines+arcs", "E", 0.002, 0.1),
                     25)[0]


def _planning(cache):
    from cmaplib.replication.sweep import run_result

    run = _small_run()
    _, model, _ = run_result(run, cache)
    line = np.array([[1.0, 1.0], [2.0, 3.0], [4.0, 3.5]])
    paths = {name: types.SimpleNamespace(points=line + shift, length=3.0 + shift)
             for shift, name in enumerate(["map (gap 0 m)", "map + discs (gap 0 m)", "grid 0.05 m", "optimum"])}
    figures = plotting.planning_figures({"fig1_office, random, alpha 0.01": (run, model, paths),
                                         "fig1_office, explore, alpha 0.01": (run, model, paths)})
    assert list(figures) == ["planning", "planning_02_fig1_office_explore_alpha_0.01"]
    return figures["planning"]


def _range_sensor(cache):
    from cmaplib.replication.experiment import RunSettings
    from cmaplib.replication.range_sensor_study import sensor_comparison

    settings = RunSettings("fig1_office", points=60, seed=0)
    table, maps = sensor_comparison(settings, scan_every=2.0)
    assert list(table["budget"]) == ["its own", "same points", "same distance"]
    return plotting.range_sensor_figure({"fig1_office": settings.space()},
                                        {("fig1_office", *key): value for key, value in maps.items()}, table, 0.002)


FIGURES = {"environment": lambda cache: _environment(), "range_sensor": _range_sensor,
           "false_joining": _false_joining, "map_study": _map_study,
           "map_study_wide": _map_study_wide, "primitive_sets": lambda cache: _primitive_sets(),
           "operation_sets": lambda cache: _operation_sets(), "alpha": lambda cache: _alpha(),
           "beta": lambda cache: _beta(), "wall_following": _wall_following,
           "wall_following_curves": lambda cache: _wall_following_curves(),
           "three_dof_curves": lambda cache: _three_dof_curves(), "three_dof_map": _three_dof_map, "seam": _seam,
           "memory": lambda cache: _memory(), "exploration": lambda cache: _exploration(),
           "exploration_map": _exploration_map, "gap_anatomy": lambda cache: _gap_anatomy(),
           "real_buildings": lambda cache: _real_buildings(), "passages": lambda cache: _passages(),
           "step": lambda cache: _step(), "planning": _planning}


def test_every_figure_function_is_checked():
    functions = {name for name in plotting.__all__ if name.endswith(("_figure", "_figures"))}
    checked = {"environment_figure", "range_sensor_figure", "false_joining_figure", "map_study_figure",
               "primitive_sets_figure",
               "operation_sets_figure", "alpha_figure", "beta_figure", "wall_following_figure",
               "wall_following_curves_figure", "three_dof_curves_figure", "three_dof_map_figure", "seam_figure",
               "memory_figure", "exploration_figure", "exploration_map_figure", "gap_anatomy_figure",
               "real_building_figure", "passages_figure", "step_figure", "planning_figure", "planning_figures"}
    assert functions == checked


@pytest.mark.parametrize("name", list(FIGURES))
def test_the_figure_is_readable_as_the_report_shows_it(name, cache, tmp_path):
    fig = FIGURES[name](cache)
    try:
        labelled = check_figure(fig, tmp_path, name)
        assert labelled, f"{name}: no mark has a key"
    finally:
        plt.close(fig)


def test_the_checks_fail_on_the_faults_they_look_for(tmp_path):
    # a legend over the data, an axis without its unit, a mark without a key, red for two things, a tall figure
    def broken(fault):
        fig, ax = plt.subplots(figsize=(8, 5 if fault != "tall" else 13), layout="constrained")
        ax.plot([0, 1], [0, 1], color="tab:red", label="arc")
        ax.plot([0, 1], [1, 0], color="tab:red" if fault == "colour" else "tab:blue", label="path")
        ax.set(xlabel="x [m]", ylabel="y" if fault == "unit" else "y [m]")
        if fault == "key":
            ax.plot([0.5], [0.5], "k*", label="start")
            fig.legend(*[h[:2] for h in ax.get_legend_handles_labels()], loc="outside lower center")
        elif fault == "over":
            ax.legend(loc="center")
        else:
            fig.legend(loc="outside lower center")
        return fig

    for fault, said in [("over", "covers the data"), ("unit", "no unit"), ("key", "without a key"),
                        ("colour", "drawn alike"), ("tall", "taller than")]:
        fig = broken(fault)
        with pytest.raises(AssertionError, match=said):
            check_figure(fig, tmp_path, fault)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(14, 5))  # (too wide: its text shrinks on the page)
    ax.set(xlabel="x [m]", ylabel="y [m]")
    with pytest.raises(AssertionError, match="px wide"):
        check_figure(fig, tmp_path, "wide")
    plt.close(fig)
