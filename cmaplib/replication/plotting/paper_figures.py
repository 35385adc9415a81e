"""The paper's figures, each one call: Figs. 1-12 as the notebooks draw them from their tables and runs.

Each function returns the matplotlib Figure (or a dict of them by file
name); the notebook writes it with
:func:`cmaplib.replication.outputs.save_figure`. One style for all
(:func:`.drawing.styled`): :data:`.drawing.FIGURE_WIDTH` wide, axes in their
units, every mark in a legend outside the data, each panel saying which seed
or which mean it shows.
"""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from ...paper import PAPER
from ..experiment import RunSettings
from ..sweep import run_result
from .drawing import (
    AXIS_LABELS,
    METRIC_LABELS,
    PAPER_COLOUR,
    SERIES_COLOURS,
    label_map,
    legend_below,
    log_axis,
    map_panels,
    new_figure,
    plot_constraints,
    plot_map,
    plot_path,
    plot_polygons,
    plot_summary,
    plot_world,
    styled,
)

__all__ = ["range_sensor_figure",
           "environment_figure", "false_joining_figure", "map_study_figure", "primitive_sets_figure",
           "operation_sets_figure", "alpha_figure", "beta_figure", "wall_following_figure",
           "wall_following_curves_figure", "three_dof_curves_figure", "three_dof_map_figure", "seam_figure",
           "seeds_said"]


#: The paper's figure of each world's primitive sets.
PRIMITIVE_SETS_FIGURE = {"aaai1994": 5, "nmah": 6}


def seeds_said(summary, runs_of: str = "seeds") -> str:
    """What a summary's means are over, for a panel's title: "mean ± sd of 3 seeds" (``runs``, its fewest).

    ``runs_of``: what its runs differ in, plural ("seeds"; Fig. 10's "first headings").
    """
    if "runs" not in summary or not len(summary):
        return f"mean over {runs_of}"
    runs = int(summary["runs"].min())
    return f"one {runs_of[:-1]}" if runs == 1 else f"mean ± sd of {runs} {runs_of}"


def _measure(metric: str) -> str:
    """A measure's name for a panel's title: its axis label without the unit."""
    return METRIC_LABELS.get(metric, metric).split(" [")[0]


@styled
def environment_figure(name: str, world, space, robot_radius: float):
    """A world's obstacles and the constraints they put on a disc of ``robot_radius`` (Figs. 1, 3(a), 4(a))."""
    fig, (ax,), _ = map_panels(world.bounds, 1, title_lines=1)
    plot_world(world, ax)
    plot_constraints(space, ax)
    label_map(ax).set_title(f"{name}: obstacles and the constraints on a robot of radius {robot_radius:g} m")
    legend_below(fig)
    return fig


@styled
def false_joining_figure(base: RunSettings, alphas, alpha_labels, cache):
    """Fig. 2: the maps of ``base`` at each alpha (a row), without and with forced splits (the sweep's runs)."""
    space = base.space()
    fig, axes, spare = map_panels(space.world.bounds, 2 * len(alphas), title_lines=2, columns=2)
    for i, (alpha, level) in enumerate(zip(alphas, alpha_labels)):
        for j, forced in enumerate([False, True]):
            settings = RunSettings(base.environment, points=base.points, beta=base.beta,
                                   contact_model=base.contact_model, alpha=alpha, forced_split=forced, seed=base.seed)
            rows, model, stream = run_result(settings, cache)  # the sweep's run, not identified again
            r = rows[-1]
            plot_map(space, model, axes[2 * i + j],
                     f"seed {base.seed}, {level} alpha {alpha:g} m, forced split {'on' if forced else 'off'}\n"
                     f"{r['primitives']} primitives, false joins: {r['false_joins']}, "
                     f"{r['precision_percent']:.1f}% precision", legend=False)
    legend_below(fig, spare=spare)
    return fig


@styled
def map_study_figure(base: RunSettings, alpha: float, contact_models, cache):
    """Figs. 3(b) and 4(b): the greedy's map of ``base`` (one seed) at ``alpha``, one panel a contact model."""
    space = base.space()
    fig, axes, spare = map_panels(space.world.bounds, len(contact_models), title_lines=2)
    for ax, contact_model in zip(axes, contact_models):
        settings = RunSettings(base.environment, points=base.points, alpha=alpha, beta=base.beta, eps=base.eps,
                               primitives=base.primitives, operations=base.operations, contact_model=contact_model,
                               seed=base.seed)  # (the greedy's)
        rows, model, stream = run_result(settings, cache)  # the sweep's run, not identified again
        r = rows[-1]
        plot_map(settings.space(), model, ax,
                 f"seed {base.seed}, alpha {alpha:g} m, {contact_model} contacts, {r['points']} points\n"
                 f"{r['primitives']} primitives, {r['coverage_percent']:.1f}% coverage, "
                 f"{r['map_bytes'] / 1000:.1f} kB", legend=False)
    legend_below(fig, spare=spare)
    return fig


@styled
def primitive_sets_figure(summary, environment: str, alphas, refines):
    """Fig. 5 (aaai1994) or 6 (nmah): primitives and coverage against points, per primitive set (refined dashed).

    A row per measure, a column per alpha, for one world; means and standard
    deviations over the seeds.
    """
    figure = PRIMITIVE_SETS_FIGURE.get(environment, "5-6")
    part_of_world = summary[summary["environment"] == environment]
    fig, axes = new_figure(6.2, 2, len(alphas))
    styles = ["-", "--", ":"]  # the paper's greedy solid, refined dashed
    for a, alpha in enumerate(alphas):
        part = part_of_world[part_of_world["alpha"] == alpha]
        for row, metric in enumerate(["primitives", "coverage_percent"]):
            ax = axes[row, a]
            for refine, style in zip(refines, styles):
                plot_summary(part[part["refine"] == refine], "points", metric, hue="primitive_set", ax=ax,
                             linestyle=style, legend=False, labels=refine == refines[0])
            ax.set_title(f"Fig. {figure}({'ab'[row]}): {environment}, alpha {alpha:g} m, {seeds_said(part)}")
    keys = [Line2D([], [], color="black", linestyle=style, label="the paper's greedy" if not refine
                   else f"refined every {refine} points (beyond the paper)")
            for refine, style in zip(refines, styles)]
    legend_below(fig, extra=keys)
    return fig


@styled
def operation_sets_figure(summary, alphas, operation_sets, title: str):
    """Fig. 7: primitives and coverage of each operation set (the paper's greedy), bars per alpha."""
    fig, axes = new_figure(3.6, 1, 2)
    width = 0.8 / len(alphas)
    greedy = summary[summary["refine"] == 0]  # (the paper's greedy)
    for ax, metric in zip(axes[0], ["primitives", "coverage_percent"]):
        for i, alpha in enumerate(alphas):
            part = greedy[greedy["alpha"] == alpha]
            x = np.arange(len(part)) + (i - (len(alphas) - 1) / 2) * width
            ax.bar(x, part[f"{metric}_mean"], width, yerr=part[f"{metric}_std"], capsize=3,
                   color=SERIES_COLOURS[i], label=f"alpha {alpha:g} m")
        ax.set_xticks(np.arange(len(operation_sets)), operation_sets)
        ax.set_xlabel("operation set (Table 1)")
        ax.set_ylabel(METRIC_LABELS[metric])
        ax.set_title(f"{_measure(metric)}, {seeds_said(greedy)}")
        ax.grid(alpha=0.3, axis="y")
    axes[0, 1].axhline(PAPER["fig7_coverage_DE"]["value"], color=PAPER_COLOUR, linestyle="--",
                       label="the paper: sets D and E")
    fig.suptitle(title)
    legend_below(fig)
    return fig


@styled
def alpha_figure(summary, eps: float, title: str):
    """Fig. 8: primitives and coverage against alpha, per contact model, with Eq. (8)'s range and the paper's 0.002."""
    fig, axes = new_figure(3.8, 1, 2)
    for ax, metric in zip(axes[0], ["primitives", "coverage_percent"]):
        plot_summary(summary, "alpha", metric, hue="contact_model", ax=ax, legend=False, label=" contacts")
        ax.axvspan(0.1 * eps, eps, color="tab:green", alpha=0.08, label="Eq. (8): 0.1 eps to eps")
        ax.axvline(0.002, color=PAPER_COLOUR, linestyle=":", label="the paper's alpha")
        log_axis(ax, "x")
        ax.set_title(f"{_measure(metric)}, {seeds_said(summary)}")
    log_axis(axes[0, 0], "y")
    fig.suptitle(title)
    legend_below(fig)
    return fig


@styled
def beta_figure(summary, title: str):
    """Fig. 9: primitives, coverage and precision against beta, per alpha, with the paper's good range."""
    fig, axes = new_figure(3.6, 1, 3)
    labelled = summary.assign(alpha_m=[f"alpha {a:g} m" for a in summary["alpha"]])
    for ax, metric in zip(axes[0], ["primitives", "coverage_percent", "precision_percent"]):
        plot_summary(labelled, "beta", metric, hue="alpha_m", ax=ax, legend=False)
        ax.axvspan(0.05, 0.15, color="tab:green", alpha=0.1, label="the paper's good range")
        log_axis(ax, "x")
        ax.set_title(f"{_measure(metric)}, {seeds_said(summary)}")
    fig.suptitle(title)
    legend_below(fig)
    return fig


@styled
def wall_following_figure(settings: RunSettings, rows, model, stream, title: str):
    """Fig. 10: the wall follower's path and map of one run."""
    fig, (ax,), _ = map_panels(settings.world().bounds, 1, title_lines=2)
    plot_path(stream.paths, ax)
    plot_map(settings.space(), model, ax,
             f"{title}\n{rows[-1]['primitives']} primitives, {rows[-1]['coverage_percent']:.1f}% coverage after "
             f"{rows[-1]['points']} points", legend=False)
    legend_below(fig)
    return fig


@styled
def wall_following_curves_figure(summary):
    """Fig. 10's numbers: primitives and coverage against points, per alpha and contact spacing, beside the paper's."""
    fig, axes = new_figure(4.2, 1, 2)
    labelled = summary.assign(run=[f"alpha {a:g} m, contacts every {s:g} m"
                                   for a, s in zip(summary["alpha"], summary["wall_spacing"])])
    at = PAPER["fig10_points"]["value"]
    for ax, metric in zip(axes[0], ["primitives", "coverage_percent"]):
        plot_summary(labelled, "points", metric, hue="run", ax=ax, legend=False)
        ax.axvline(at, color=PAPER_COLOUR, linestyle=":", label="the paper's points")
        paper_value = PAPER["fig10_primitives" if metric == "primitives" else "fig10_coverage"]["value"]
        ax.plot([at], [paper_value], linestyle="none", marker="*", color=PAPER_COLOUR, markersize=11,
                label="the paper")
        ax.set_title(f"{_measure(metric)}, {seeds_said(summary, 'first headings')}")
    legend_below(fig)
    return fig


@styled
def three_dof_curves_figure(summary, metrics):
    """Section 5.3 against points (log scale), the paper's 350 and 500 dotted: each metric, then f_err.

    The coverage panel adds the 3-D coverage ceiling (black dash-dot, of the
    longest 3-D configuration: it depends on the streams and eps only), the
    f_err panel each 3-D configuration's ground-truth model (dashed, its colour).
    """
    rows = (len(metrics) + 2) // 2
    fig, axes = new_figure(3.0 * rows + 1.6, rows, 2)
    axes = axes.ravel()
    three = summary[summary["configuration"].str.startswith("3-D")]
    # (one colour a configuration in every panel: the f_err panel draws the 3-D ones only)
    colours = {name: SERIES_COLOURS[i % len(SERIES_COLOURS)]
               for i, name in enumerate(dict.fromkeys(summary["configuration"]))}
    keys = []
    for ax, metric in zip(axes, [*metrics, "f_err"]):
        shown = three if metric == "f_err" else summary
        for name, group in shown.groupby("configuration", sort=False):
            group = group.sort_values("points")
            ax.errorbar(group["points"], group[f"{metric}_mean"], yerr=group[f"{metric}_std"], marker="o",
                        markersize=3, capsize=2, color=colours[name], label=name)
            if metric == "f_err" and "truth_f_err_mean" in group:
                ax.plot(group["points"], group["truth_f_err_mean"], color=colours[name], linestyle="--")
        if metric == "f_err" and "truth_f_err_mean" in shown:
            keys.append(Line2D([], [], color="black", linestyle="--", label="dashed: its ground-truth model"))
        if metric == "coverage_percent" and "coverage_ceiling_percent_mean" in three:
            longest = three.loc[three["points"].idxmax(), "configuration"]
            ceiling = three[three["configuration"] == longest].sort_values("points")
            ax.plot(ceiling["points"], ceiling["coverage_ceiling_percent_mean"], color="black", linestyle="-.",
                    label="3-D coverage ceiling")
        for key in ("room3dof_points_2d", "room3dof_points_3d"):
            ax.axvline(PAPER[key]["value"], color=PAPER_COLOUR, linestyle=":", label="the paper's 350 and 500 points")
        log_axis(ax, "x")
        ax.set_xlabel(AXIS_LABELS["points"])
        ax.set_ylabel(METRIC_LABELS.get(metric, metric))
        ax.set_title(f"{_measure(metric)}, {seeds_said(shown)}")
        ax.grid(alpha=0.3)
    log_axis(axes[0], "y")
    for ax in axes[len(metrics) + 1:]:
        ax.axis("off")
    fig.suptitle("room3dof: the 2-D disc against the 3-D rectangle")
    legend_below(fig, extra=keys, ncols=2)
    return fig


@styled
def three_dof_map_figure(shown, seam_box, figure_points: int):
    """Fig. 11: each model's polygons projected on x-y, the box of Fig. 12 dashed.

    ``shown``: (title, settings, row, model) of each panel (``three_dof.model_after``'s row and model).
    """
    world = shown[0][1].world()
    fig, axes, spare = map_panels(world.bounds, len(shown), title_lines=3, columns=min(2, len(shown)))
    for ax, (title, settings, row, model) in zip(axes, shown):
        plot_world(settings.world(), ax)
        plot_polygons(model, ax)
        x0, y0, x1, y1 = seam_box
        ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], color="black", linestyle="--", linewidth=1,
                label="the box of Fig. 12")
        ceiling = row.get("coverage_ceiling_percent")
        bound = "" if ceiling is None or not np.isfinite(ceiling) else f" (ceiling {ceiling:.1f}%)"
        label_map(ax).set_title(f"seed {settings.seed}, {title}\n{row['primitives']} polygons after {figure_points} "
                                f"points\n{row['coverage_percent']:.1f}% coverage{bound}, "
                                f"{row['precision_percent']:.1f}% precision")
    fig.suptitle("Fig. 11: the polygons in (x, y, theta / 2) projected on x-y")
    legend_below(fig, spare=spare)
    return fig


@styled
def seam_figure(panels, run: RunSettings, figure_points: int):
    """Fig. 12: the polygons of the box projected on y-theta, theta in [0, 2 pi) against periodic.

    ``panels``: (periodic, the boxed model, the polygons across the seam, the run) for each panel
    (:func:`cmaplib.replication.three_dof.seam_study`).
    """
    fig, axes = new_figure(4.0, 1, 2, sharey=True)
    for ax, (periodic, boxed, crossing, settings) in zip(axes[0], panels):
        plot_polygons(boxed, ax, axes=(2, 1), period=settings.period)
        ax.axvline(0, color=PAPER_COLOUR, linestyle=":", label="the seam: theta = 0 = 360 deg")
        ax.axvline(360, color=PAPER_COLOUR, linestyle=":", label="the seam: theta = 0 = 360 deg")
        ax.set_xlim(-30, 390)
        ax.set_xlabel("theta [deg]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"seed {settings.seed}, {'periodic theta' if periodic else 'theta in [0, 2 pi), the paper'}\n"
                     f"{boxed.m} polygons in the box, {crossing} across the seam")
    fig.suptitle(f"Fig. 12: the polygons of the dashed box projected on y-theta ({run.primitives}, "
                 f"alpha {run.alpha:g} m, {figure_points} points)")
    legend_below(fig)
    return fig


@styled
def range_sensor_figure(spaces: dict, maps: dict, table, alpha: float):
    """Section 2: the bumper's map beside the range sensor's at the same points, a world a row (one seed).

    ``spaces``: world -> its space; ``maps``: (world, sensor, budget) -> (model, stream); ``table`` the
    comparison's rows (:func:`cmaplib.replication.range_sensor_study.sensor_comparison`), for the titles.
    """
    panels = [(world, sensor, budget) for world in spaces
              for sensor, budget in (("bumper", "its own"), ("range sensor", "same points"))]
    bounds = np.array([space.world.bounds for space in spaces.values()])
    fig, axes, spare = map_panels((*bounds[:, :2].min(axis=0), *bounds[:, 2:].max(axis=0)), len(panels),
                                  title_lines=2, columns=2)
    for ax, (world, sensor, budget) in zip(axes, panels):
        model, _ = maps[(world, sensor, budget)]
        r = table[(table["environment"] == world) & (table["sensor"] == sensor) & (table["budget"] == budget)
                  & np.isclose(table["alpha"], alpha)].iloc[0]
        plot_map(spaces[world], model, ax, f"{world}, {sensor}, seed {r['seed']}, alpha {alpha:g} m, "
                 f"{r['points']} points\n{r['primitives']} primitives, {r['coverage_percent']:.1f}% coverage, "
                 f"{r['map_bytes'] / 1000:.1f} kB", legend=False)
    legend_below(fig, spare=spare)
    return fig
