"""The figures of the studies beyond the paper: memory, exploration, the gap anatomy, real buildings, one step.

Each function returns the matplotlib Figure; the notebook writes it with
:func:`cmaplib.replication.outputs.save_figure`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .drawing import plot_gap_anatomy, plot_map, plot_path, plot_points, plot_polygons, plot_world

__all__ = ["memory_figure", "exploration_figure", "exploration_map_figure", "gap_anatomy_figure",
           "real_building_figure", "passages_figure", "step_figure", "planning_figure"]

#: The controllers' colours in the exploration figures.
CONTROLLER_COLOURS = {"random": "tab:blue", "wall": "tab:green", "explore": "tab:red"}


def memory_figure(memory, environments, scaled_environment: str, scales):
    """Map size per world (geometric maps against grids), and against the area of a world scaled up (Section 1)."""
    scaled = memory.iloc[len(environments):]
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    ax = axes[0]
    x = np.arange(len(environments))
    for offset, column, label in [(-0.32, "map_bytes", "geometric map (paper's bytes)"),
                                  (-0.16, "map_bytes_ours", "geometric map (ours)"),
                                  (0.0, "map_bytes_compact", "geometric map (compact, eps / 4)"),
                                  (0.16, "grid_bytes_10cm", "grid, 0.1 m"), (0.32, "grid_bytes_1cm", "grid, 0.01 m")]:
        ax.bar(x + offset, memory[column].iloc[: len(environments)], width=0.16, label=label)
    ax.set_xticks(x, environments)
    ax.set_yscale("log")
    ax.set_ylabel("bytes")
    ax.legend(fontsize="small")
    ax.set_title("map size per world")
    ax = axes[1]
    for column, label in [("map_bytes", "geometric map (paper's bytes)"),
                          ("map_bytes_compact", "geometric map (compact, eps / 4)"), ("grid_bytes_10cm", "grid, 0.1 m"),
                          ("grid_bytes_1cm", "grid, 0.01 m")]:
        ax.plot(scaled["area_m2"], scaled[column], "o-", label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("world area [m^2]")
    ax.set_ylabel("bytes")
    ax.set_title(f"{scaled_environment} scaled by {scales}")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def exploration_figure(curves, goal: float, worlds: int):
    """Coverage against points and distance, and primitives against points, per world and controller (each seed)."""
    fig, axes = plt.subplots(worlds, 3, figsize=(18, 4.5 * worlds), squeeze=False)
    for row, name in zip(axes, curves["world"].unique()):
        for controller, group in curves[curves["world"] == name].groupby("controller"):
            colour = CONTROLLER_COLOURS[controller]
            for k, (_, run) in enumerate(group.groupby("seed")):
                label = controller if k == 0 else None
                row[0].plot(run["points"], run["coverage_percent"], color=colour, alpha=0.7, label=label)
                row[1].plot(run["travelled"] / 1000, run["coverage_percent"], color=colour, alpha=0.7, label=label)
                row[2].plot(run["points"], run["primitives"], color=colour, alpha=0.7, label=label)
        for ax, xlabel in zip(row[:2], ["constrained points", "distance travelled [km]"]):
            ax.axhline(goal, color="grey", linestyle=":")
            ax.set(xlabel=xlabel, ylabel="coverage [%]", title=f"{name}: coverage", ylim=(0, 100))
            ax.legend()
        row[1].set_xscale("log")
        row[2].set(xlabel="constrained points", ylabel="primitives", title=f"{name}: primitives")
        row[2].legend()
    fig.tight_layout()
    return fig


def exploration_map_figure(settings, rows, model, stream):
    """The exploring controller's path and map of one run."""
    fig, ax = plt.subplots(figsize=(14, 10))
    plot_path(stream.paths, ax)
    plot_map(settings.space(), model, ax,
             f"exploring controller, {settings.environment}, seed {settings.seed}: "
             f"{rows[-1]['primitives']} primitives, "
             f"{rows[-1]['coverage_percent']:.1f}% coverage after {rows[-1]['points']} points, "
             f"{rows[-1]['travelled']:.0f} m")
    return fig


def gap_anatomy_figure(anatomy, ceiling, environments, papers):
    """The gap anatomy per world (:func:`plot_gap_anatomy`); ``papers``: ``paper_map`` of each world."""
    fig, axes = plt.subplots(len(environments), 3, figsize=(18, 5 * len(environments)), squeeze=False)
    for row, (environment, paper) in enumerate(zip(environments, papers)):
        plot_gap_anatomy(anatomy, ceiling, environment, axes[row], paper)
    fig.tight_layout()
    return fig


def real_building_figure(curves, grids, source: str):
    """Coverage, primitives and compact bytes against points and distance, each setting, beside the grids' bytes."""
    fig, axes = plt.subplots(2, 3, figsize=(18, 9))
    for setting, run in curves.groupby("setting", sort=False):
        style = "-" if run["controller"].iloc[0] == "explore" else "--"
        for row, x, xlabel in ((axes[0], "points", "constrained points"),
                               (axes[1], "travelled", "distance travelled [m]")):
            row[0].plot(run[x], run["coverage_percent"], style, marker=".", label=setting)
            row[1].plot(run[x], run["primitives"], style, marker=".", label=setting)
            row[2].plot(run[x], run["map_bytes_compact"], style, marker=".", label=setting)
            for ax, ylabel in zip(row, ("coverage [%]", "primitives", "map bytes (compact encoding)")):
                ax.set(xlabel=xlabel, ylabel=ylabel)
    for row in axes:
        row[0].set_ylim(0, 100)
        for _, grid in grids.iterrows():
            for column, colour in (("bits_bytes", "0.5"), ("png_bytes", "0.2")):
                row[2].axhline(grid[column], color=colour, linestyle=":" if grid["resolution_m"] == 0.1 else "-.",
                               lw=1)
                row[2].annotate(f"{grid['resolution_m'] * 100:.0f} cm grid, {column.split('_')[0]}",
                                (0, grid[column]), xycoords=("axes fraction", "data"), fontsize=8, va="bottom",
                                color=colour)
        row[2].set_yscale("log")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(f"{source}: random (dashed) and exploring (solid) controllers")
    fig.tight_layout()
    return fig


def passages_figure(passages, final, robot_radius: float, source: str):
    """The constraint reachable through passages of each width, beside the exploring runs' final coverage."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(passages["passage_width_m"], passages["reach_percent"], "o-", color="black",
            label="reachable through passages at least this wide")
    for (setting, coverage), colour in zip(final[final["controller"] == "explore"]["coverage_percent"].items(),
                                           ("tab:red", "tab:brown", "tab:orange", "tab:purple")):
        ax.axhline(coverage, color=colour, linestyle=":", label=f"{setting}: final coverage")
    ax.axvline(0.2 * robot_radius, color="grey", linestyle="--", label="the explorer's planning cell")
    ax.set(xlabel="passage width in the configuration space [m]", ylabel="constraint length [%]", ylim=(0, 102),
           title=f"{source}, robot radius {robot_radius} m")
    ax.legend(fontsize=8)
    return fig


def step_figure(space, model, points, record):
    """One step of an identification: the model after it, the points so far, the new point starred.

    The car's (3-D) model is drawn as Fig. 11 draws it: its polygons projected on x-y.
    """
    fig, ax = plt.subplots(figsize=(8, 5.5))
    title = f"after point {record.step}: {record.operation}, m = {record.m}, f_err = {record.f_err:.5f}"
    if space.dimension == 3:
        plot_world(space.world, ax, color="0.55", linewidth=0.8)
        plot_points(points[:, :2], ax, color="orange", markersize=1)
        plot_polygons(model, ax)
        ax.set_title(title + " (x-y projection)")
    else:
        plot_map(space, model, ax, title, points=points)
    ax.plot(*points[-1, :2], "r*", markersize=14)
    return fig


#: Colours of the planners' paths in the planning figure.
PLANNER_COLOURS = {"map": "tab:red", "map + discs": "tab:purple", "grid": "tab:green", "optimum": "black"}


def planning_figure(examples, shown=("map (gap 0 m)", "map + discs (gap 0 m)", "grid 0.05 m", "optimum")):
    """One panel per map: the world, the identified map and the paths of one start / goal pair by each planner."""
    fig, axes = plt.subplots(len(examples), 1, figsize=(12, 7 * len(examples)), squeeze=False)
    for ax, (label, (run, model, paths)) in zip(axes[:, 0], examples.items()):
        plot_map(run.space(), model, ax, label)
        for name in shown:
            path = paths.get(name)
            if path is not None:
                colour = PLANNER_COLOURS[name.split(" (")[0].split(" 0")[0]]
                ax.plot(*path.points.T, color=colour, linewidth=2.2 if name == "optimum" else 1.6,
                        linestyle="--" if name == "optimum" else "-", label=f"{name}: {path.length:.2f} m")
        ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig
