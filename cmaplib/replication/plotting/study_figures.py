"""The figures of the studies beyond the paper: memory, exploration, gap anatomy, real buildings, planning, a step.

Each function returns the matplotlib Figure (or a dict of them by file
name); the notebook writes it with
:func:`cmaplib.replication.outputs.save_figure`. The style is
:mod:`.drawing`'s: one width, units on every axis, legends outside the data.
"""

from __future__ import annotations

import re

import numpy as np
from matplotlib.lines import Line2D

from .drawing import (
    AXIS_LABELS,
    METRIC_LABELS,
    SERIES_COLOURS,
    kilobytes,
    label_map,
    legend_below,
    log_axis,
    map_panels,
    new_figure,
    plot_gap_anatomy,
    plot_map,
    plot_path,
    plot_points,
    plot_polygons,
    plot_world,
    styled,
)

__all__ = ["memory_figure", "exploration_figure", "exploration_map_figure", "gap_anatomy_figure",
           "real_building_figure", "passages_figure", "step_figure", "planning_figure", "planning_figures",
           "CONTROLLER_COLOURS", "PLANNER_COLOURS", "MEMORY_SERIES"]

#: The controllers' colours in the exploration figures.
CONTROLLER_COLOURS = {"random": "tab:blue", "wall": "tab:green", "explore": "tab:red"}

#: The memory figure's series: column, name and colour (the same in both panels).
MEMORY_SERIES = [("map_bytes", "geometric map, the paper's bytes", "tab:blue"),
                 ("map_bytes_ours", "geometric map, our bytes", "tab:cyan"),
                 ("map_bytes_compact", "geometric map, compact encoding (eps / 4)", "tab:green"),
                 ("grid_bytes_10cm", "occupancy grid, 0.1 m cells", "tab:orange"),
                 ("grid_bytes_1cm", "occupancy grid, 0.01 m cells", "tab:purple")]


@styled
def memory_figure(memory, environments, scaled_environment: str, scales):
    """Map size per world (geometric maps against grids), and against the area of a world scaled up (Section 1)."""
    scaled = memory.iloc[len(environments):]
    fig, axes = new_figure(4.0, 1, 2)
    ax = axes[0, 0]
    x = np.arange(len(environments))
    width = 0.8 / len(MEMORY_SERIES)
    for i, (column, label, colour) in enumerate(MEMORY_SERIES):
        ax.bar(x + (i - (len(MEMORY_SERIES) - 1) / 2) * width, kilobytes(memory[column].iloc[: len(environments)]),
               width=width, color=colour, label=label)
    ax.set_xticks(x, environments)
    ax.set_xlabel("world")
    ax.set_ylabel(METRIC_LABELS["map_bytes"])
    log_axis(ax, "y")
    ax.set_title("map size per world, one seed")
    ax = axes[0, 1]
    for column, label, colour in MEMORY_SERIES:
        if column != "map_bytes_ours":
            ax.plot(scaled["area_m2"], kilobytes(scaled[column]), "o-", color=colour, label=label)
    log_axis(ax, "x")
    log_axis(ax, "y")
    ax.set_xlabel("world area [m²]")
    ax.set_ylabel(METRIC_LABELS["map_bytes"])
    ax.set_title(f"{scaled_environment} scaled by {', '.join(f'{s:g}' for s in scales)}, one seed")
    legend_below(fig, ncols=2)
    return fig


@styled
def exploration_figure(curves, goal: float, worlds: int):
    """Coverage against points and distance, and primitives against points, per world and controller (each seed)."""
    fig, axes = new_figure(2.45 * worlds + 0.6, worlds, 3)
    for row, name in zip(axes, curves["world"].unique()):
        for controller, group in curves[curves["world"] == name].groupby("controller"):
            colour = CONTROLLER_COLOURS[controller]
            for k, (_, run) in enumerate(group.groupby("seed")):
                label = f"{controller} controller" if k == 0 else None
                row[0].plot(run["points"], run["coverage_percent"], color=colour, alpha=0.7, label=label)
                row[1].plot(run["travelled"], run["coverage_percent"], color=colour, alpha=0.7, label=label)
                row[2].plot(run["points"], run["primitives"], color=colour, alpha=0.7, label=label)
        world = name if len(str(name)) <= 24 else f"…{str(name)[-22:]}"
        for ax in row[:2]:
            ax.axhline(goal, color="0.4", linestyle=":", label=f"the goal: {goal:g}% coverage")
            ax.set(ylabel=METRIC_LABELS["coverage_percent"], title=f"{world}: coverage, a line a seed", ylim=(0, 100))
        row[0].set_xlabel(AXIS_LABELS["points"])
        row[1].set_xlabel("distance travelled [m]")
        log_axis(row[1], "x")
        row[2].set(xlabel=AXIS_LABELS["points"], ylabel=METRIC_LABELS["primitives"],
                   title=f"{world}: primitives, a line a seed")
    legend_below(fig)
    return fig


@styled
def exploration_map_figure(settings, rows, model, stream):
    """The exploring controller's path and map of one run."""
    fig, (ax,), _ = map_panels(settings.world().bounds, 1, title_lines=2)
    plot_path(stream.paths, ax)
    plot_map(settings.space(), model, ax,
             f"exploring controller, {settings.environment}, seed {settings.seed}\n"
             f"{rows[-1]['primitives']} primitives, "
             f"{rows[-1]['coverage_percent']:.1f}% coverage after {rows[-1]['points']} points, "
             f"{rows[-1]['travelled']:.0f} m travelled", legend=False)
    legend_below(fig)
    return fig


@styled
def gap_anatomy_figure(anatomy, ceiling, environments, papers):
    """The gap anatomy per world (:func:`plot_gap_anatomy`); ``papers``: ``paper_map`` of each world.

    A colour is a contact model and alpha, a line style what was measured
    (the greedy, the ground-truth model, refined); means over the seeds.
    """
    fig, axes = new_figure(2.9 * len(environments) + 1.3, len(environments), 3)
    colours = {}
    for row, (environment, paper) in enumerate(zip(environments, papers)):
        colours.update(plot_gap_anatomy(anatomy, ceiling, environment, axes[row], paper))
    runs = anatomy["runs"].min() if "runs" in anatomy else None
    if runs is not None:
        fig.suptitle(f"mean ± sd of {runs} seeds" if runs > 1 else "one seed")
    refined = "refine" in anatomy and (anatomy["refine"] > 0).any()
    keys = [Line2D([], [], color=colour, linewidth=2.5, label=f"{contact_model} contacts, alpha {alpha:g} m")
            for (contact_model, alpha), colour in colours.items()]
    keys += [Line2D([], [], color="black", marker="o", markersize=3, label="the greedy (the paper's method)"),
             Line2D([], [], color="black", linestyle="--", marker="x", markersize=4,
                    label="the ground-truth model of the same points")]
    if refined:
        keys.append(Line2D([], [], color="black", linestyle=":", marker="s", markersize=3,
                           label="refined (beyond the paper)"))
    legend_below(fig, extra=keys)
    return fig


@styled
def real_building_figure(curves, grids, source: str, seed: int | None = None):
    """Coverage, primitives and compact kB against points and distance, each setting, beside the grids' kB."""
    fig, axes = new_figure(6.6, 2, 3)
    colours = {setting: SERIES_COLOURS[i % len(SERIES_COLOURS)]
               for i, setting in enumerate(dict.fromkeys(curves["setting"]))}
    said = "" if seed is None else f", seed {seed}"
    for setting, run in curves.groupby("setting", sort=False):
        style = "-" if run["controller"].iloc[0] == "explore" else "--"
        for row, x, xlabel in ((axes[0], "points", AXIS_LABELS["points"]),
                               (axes[1], "travelled", "distance travelled [m]")):
            row[0].plot(run[x], run["coverage_percent"], style, marker=".", color=colours[setting], label=setting)
            row[1].plot(run[x], run["primitives"], style, marker=".", color=colours[setting], label=setting)
            row[2].plot(run[x], kilobytes(run["map_bytes_compact"]), style, marker=".", color=colours[setting],
                        label=setting)
            for ax, ylabel, what in zip(row, (METRIC_LABELS["coverage_percent"], METRIC_LABELS["primitives"],
                                              "map size, compact encoding [kB]"),
                                        ("coverage", "primitives", "map size")):
                ax.set(xlabel=xlabel, ylabel=ylabel, title=f"{what}{said}")
    for row in axes:
        row[0].set_ylim(0, 100)
        for _, grid in grids.iterrows():
            for column, colour, kind in (("bits_bytes", "0.55", "a bit a cell"), ("png_bytes", "0.15", "PNG")):
                row[2].axhline(kilobytes(grid[column]), color=colour, lw=1,
                               linestyle=":" if grid["resolution_m"] == 0.1 else "-.",
                               label=f"grid of {grid['resolution_m']:g} m cells, {kind}")
        log_axis(row[2], "y")
    fig.suptitle(f"{source}: random (dashed) and exploring (solid) controllers")
    legend_below(fig, ncols=2)
    return fig


@styled
def passages_figure(passages, final, robot_radius: float, source: str, seed: int | None = None):
    """The constraint reachable through passages of each width, beside the exploring runs' final coverage.

    Each setting in the colour :func:`real_building_figure` gives it (its place in ``final``'s index).
    """
    fig, axes = new_figure(4.2)
    ax = axes[0, 0]
    ax.plot(passages["passage_width_m"], passages["reach_percent"], "o-", color="black",
            label="reachable through passages at least this wide")
    for i, (setting, row) in enumerate(final.iterrows()):
        if row["controller"] == "explore":
            ax.axhline(row["coverage_percent"], color=SERIES_COLOURS[i % len(SERIES_COLOURS)], linestyle=":",
                       label=f"{setting}: final coverage")
    ax.axvline(0.2 * robot_radius, color="0.4", linestyle="--", label="the explorer's planning cell")
    ax.set(xlabel="passage width in the configuration space [m]", ylabel="constraint length [%]", ylim=(0, 102),
           title=f"{source}, robot radius {robot_radius:g} m" + ("" if seed is None else f", runs of seed {seed}"))
    ax.grid(alpha=0.3)
    legend_below(fig, ncols=2)
    return fig


@styled
def step_figure(space, model, points, record, seed: int | None = None):
    """One step of an identification: the model after it, the points so far, the new point starred.

    The car's (3-D) model is drawn as Fig. 11 draws it: its polygons projected on x-y.
    ``seed``: the stream's, named above the axes.
    """
    fig, (ax,), _ = map_panels(space.world.bounds, 1, title_lines=2)
    if seed is not None:
        fig.suptitle(f"{space.world.name}, seed {seed}")
    title = f"after point {record.step}: {record.operation}, m = {record.m}, f_err = {record.f_err:.5f} m"
    if space.dimension == 3:
        plot_world(space.world, ax, color="0.55", linewidth=0.8)
        plot_points(points[:, :2], ax, label="constrained point", color="black", markersize=1.5)
        plot_polygons(model, ax)
        label_map(ax).set_title(title + " (x-y projection)")
    else:
        plot_map(space, model, ax, title, points=points, legend=False)
    ax.plot(*points[-1, :2], linestyle="none", marker="*", color="tab:pink", markeredgecolor="black", markersize=14,
            label="the newest point")
    legend_below(fig)
    return fig


#: Colours of the planners' paths in the planning figures (none a primitive kind's).
PLANNER_COLOURS = {"map": "tab:orange", "map + discs": "tab:purple", "grid": "tab:cyan", "optimum": "black"}


@styled
def planning_figure(label: str, example, shown=("map (gap 0 m)", "map + discs (gap 0 m)", "grid 0.05 m", "optimum")):
    """One map: the world, the identified map and the paths of one start / goal pair by each planner.

    ``example``: (run, model, paths), one of :func:`cmaplib.replication.planning_study.study`'s examples.
    """
    run, model, paths = example
    space = run.space()
    fig, (ax,), _ = map_panels(space.world.bounds, 1, title_lines=1)
    plot_map(space, model, ax, f"{label}, seed {run.seed}: one start / goal pair", legend=False)
    for name in shown:
        path = paths.get(name)
        if path is not None:
            colour = PLANNER_COLOURS[name.split(" (")[0].split(" 0")[0]]
            ax.plot(*path.points.T, color=colour, linewidth=2.2 if name == "optimum" else 1.6,
                    linestyle="--" if name == "optimum" else "-", label=f"path, {name}: {path.length:.2f} m")
    ends = next((paths[name].points for name in shown if paths.get(name) is not None), None)
    if ends is not None:
        ax.plot(*ends[0], linestyle="none", marker="o", color="black", markerfacecolor="white", markersize=8,
                label="the pair's start", zorder=5)
        ax.plot(*ends[-1], linestyle="none", marker="X", color="black", markersize=9, label="the pair's goal",
                zorder=5)
    legend_below(fig)
    return fig


def planning_figures(examples, name: str = "planning") -> dict:
    """One figure a map (:func:`planning_figure`), by file name: ``name`` then each map's, numbered in order.

    The first, the paper's first world, keeps ``name`` alone (the report's thumbnail of the page).
    """
    figures = {}
    for i, (label, example) in enumerate(examples.items()):
        slug = re.sub(r"[^a-z0-9.]+", "_", label.lower()).strip("_")
        figures[name if i == 0 else f"{name}_{i + 1:02d}_{slug}"] = planning_figure(label, example)
    return figures
