"""The paper's figures, each one call: Figs. 1-12 as the notebooks draw them from their tables and runs.

Each function returns the matplotlib Figure; the notebook writes it with
:func:`cmaplib.replication.outputs.save_figure`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...paper import PAPER
from ..experiment import RunSettings
from ..sweep import run_result
from .drawing import plot_constraints, plot_map, plot_path, plot_polygons, plot_summary, plot_world

__all__ = ["environment_figure", "false_joining_figure", "map_study_figure", "primitive_sets_figure",
           "operation_sets_figure", "alpha_figure", "beta_figure", "wall_following_figure", "three_dof_curves_figure",
           "three_dof_map_figure", "seam_figure"]


def environment_figure(name: str, world, space, robot_radius: float):
    """A world's obstacles and the constraints they put on a disc of ``robot_radius`` (Figs. 1, 3(a), 4(a))."""
    minx, miny, maxx, maxy = world.bounds
    fig, ax = plt.subplots(figsize=(min(14, 0.35 * (maxx - minx) + 4), 0.35 * (maxy - miny) + 2.5))
    plot_world(world, ax)
    plot_constraints(space, ax)
    ax.set_title(f"{name}: obstacles (black) and constraints for a robot of radius {robot_radius} m (dashed)")
    return fig


def false_joining_figure(base: RunSettings, alphas, alpha_labels, cache):
    """Fig. 2: the maps of ``base`` at each alpha, without and with forced splits (the sweep's runs, from ``cache``)."""
    fig, axes = plt.subplots(2, len(alphas), figsize=(5.2 * len(alphas), 8))
    for row, forced in enumerate([False, True]):
        for col, alpha in enumerate(alphas):
            settings = RunSettings(base.environment, points=base.points, beta=base.beta,
                                   contact_model=base.contact_model, alpha=alpha, forced_split=forced, seed=base.seed)
            rows, model, stream = run_result(settings, cache)  # the sweep's run, not identified again
            r = rows[-1]
            plot_map(settings.space(), model, axes[row, col],
                     f"{alpha_labels[col]} alpha = {alpha}, forced split {'on' if forced else 'off'}\n"
                     f"{r['primitives']} primitives, {r['false_joins']} false joins, "
                     f"precision {r['precision_percent']:.1f}%")
    fig.tight_layout()
    return fig


def map_study_figure(base: RunSettings, alphas, contact_models, cache):
    """Figs. 3(b) and 4(b): the greedy's map of ``base`` at each alpha and contact model (from ``cache``)."""
    fig, axes = plt.subplots(len(alphas), len(contact_models), figsize=(7 * len(contact_models), 6 * len(alphas)),
                             squeeze=False)
    for ax, (alpha, contact_model) in zip(axes.flat, [(a, m) for a in alphas for m in contact_models]):
        settings = RunSettings(base.environment, points=base.points, alpha=alpha, beta=base.beta, eps=base.eps,
                               primitives=base.primitives, operations=base.operations, contact_model=contact_model,
                               seed=base.seed)  # (the greedy's)
        rows, model, stream = run_result(settings, cache)  # the sweep's run, not identified again
        r = rows[-1]
        plot_map(settings.space(), model, ax,
                 f"alpha {alpha:g}, contact {contact_model}: {r['primitives']} primitives, "
                 f"{r['coverage_percent']:.1f}% coverage, {r['map_bytes'] / 1000:.1f} kB")
    fig.tight_layout()
    return fig


def primitive_sets_figure(summary, environments, alphas, refines):
    """Figs. 5 and 6: primitives and coverage against points, per primitive set (refined runs dashed)."""
    fig, axes = plt.subplots(len(environments), 2 * len(alphas),
                             figsize=(6 * 2 * len(alphas), 4.2 * len(environments)), squeeze=False)
    for row, environment in enumerate(environments):
        for a, alpha in enumerate(alphas):
            part = summary[(summary["environment"] == environment) & (summary["alpha"] == alpha)]
            for col, metric in enumerate(["primitives", "coverage_percent"]):
                for refine, style in zip(refines, ["-", "--", ":"]):  # the paper's greedy solid, refined dashed
                    plot_summary(part[part["refine"] == refine], "points", metric, hue="primitive_set",
                                 ax=axes[row, 2 * a + col], linestyle=style,
                                 label=f", refined {refine}" if refine else "")
                axes[row, 2 * a + col].set_title(f"Fig. {5 + row}({'ab'[col]}): {environment}, alpha {alpha:g}")
    fig.tight_layout()
    return fig


def operation_sets_figure(summary, alphas, operation_sets, title: str):
    """Fig. 7: primitives and coverage of each operation set (the paper's greedy), bars per alpha."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    width = 0.8 / len(alphas)
    for ax, metric in zip(axes, ["primitives", "coverage_percent"]):
        for i, alpha in enumerate(alphas):
            part = summary[(summary["alpha"] == alpha) & (summary["refine"] == 0)]  # (the paper's greedy)
            x = np.arange(len(part)) + (i - (len(alphas) - 1) / 2) * width
            ax.bar(x, part[f"{metric}_mean"], width, yerr=part[f"{metric}_std"], capsize=3, label=f"alpha {alpha:g}")
        ax.set_xticks(np.arange(len(operation_sets)), operation_sets)
        ax.set_xlabel("operation set")
        ax.set_ylabel(metric)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend()
    axes[1].axhline(PAPER["fig7_coverage_DE"]["value"], color="tab:red", linestyle="--", label="paper: D, E")
    axes[1].legend()
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def alpha_figure(summary, eps: float, title: str):
    """Fig. 8: primitives and coverage against alpha, per contact model, with Eq. (8)'s range and the paper's 0.002."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, metric in zip(axes, ["primitives", "coverage_percent"]):
        plot_summary(summary, "alpha", metric, hue="contact_model", ax=ax, logx=True)
        ax.axvspan(0.1 * eps, eps, color="tab:green", alpha=0.08, label="Eq. (8) range")
        ax.axvline(0.002, color="tab:red", linestyle=":", label="paper: 0.002")
    axes[0].set_yscale("log")
    axes[1].legend(fontsize="small")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def beta_figure(summary, title: str):
    """Fig. 9: primitives, coverage and precision against beta, per alpha, with the paper's good range."""
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.2))
    for ax, metric in zip(axes, ["primitives", "coverage_percent", "precision_percent"]):
        plot_summary(summary, "beta", metric, hue="alpha", ax=ax, logx=True)
        ax.axvspan(0.05, 0.15, color="tab:green", alpha=0.1, label="paper: good range")
    axes[0].legend(fontsize="small")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def wall_following_figure(settings: RunSettings, rows, model, stream, summary, title: str):
    """Fig. 10: the wall follower's path and map, and its primitives and coverage against points beside the paper's."""
    fig = plt.figure(figsize=(16, 9))
    ax_map = fig.add_subplot(2, 1, 1)
    plot_path(stream.paths, ax_map)
    plot_map(settings.space(), model, ax_map,
             f"{title}: {rows[-1]['primitives']} primitives, {rows[-1]['coverage_percent']:.1f}% coverage after "
             f"{rows[-1]['points']} points")
    for i, metric in enumerate(["primitives", "coverage_percent"]):
        ax = fig.add_subplot(2, 2, 3 + i)
        labelled = summary.assign(run=[f"alpha {a:g}, every {s:g} m"
                                       for a, s in zip(summary["alpha"], summary["wall_spacing"])])
        plot_summary(labelled, "points", metric, hue="run", ax=ax)
        ax.axvline(PAPER["fig10_points"]["value"], color="tab:red", linestyle=":")
        paper_value = PAPER["fig10_primitives" if metric == "primitives" else "fig10_coverage"]["value"]
        ax.plot([PAPER["fig10_points"]["value"]], [paper_value], "r*", markersize=12, label="paper")
        ax.legend()
    fig.tight_layout()
    return fig


def three_dof_curves_figure(summary, metrics):
    """Section 5.3 against points (log scale), the paper's 350 and 500 dotted: each metric, then f_err.

    The coverage panel adds the 3-D coverage ceiling (black dashed, of the
    longest 3-D configuration: it depends on the streams and eps only), the
    f_err panel each 3-D configuration's ground-truth model (dashed, its colour).
    """
    rows = (len(metrics) + 2) // 2
    fig, axes = plt.subplots(rows, 2, figsize=(16, 5.5 * rows))
    axes = axes.ravel()
    three = summary[summary["configuration"].str.startswith("3-D")]
    for ax, metric in zip(axes, [*metrics, "f_err"]):
        shown = three if metric == "f_err" else summary
        plot_summary(shown, "points", metric, hue="configuration", ax=ax, logx=True)
        if metric == "f_err" and "truth_f_err_mean" in shown:
            plot_summary(shown, "points", "truth_f_err", hue="configuration", ax=ax, logx=True, marker="",
                         linestyle="--", label=": ground-truth model")
            ax.set_ylabel("f_err (Eq. 4)")
        if metric == "coverage_percent" and "coverage_ceiling_percent_mean" in three:
            longest = three.loc[three["points"].idxmax(), "configuration"]
            ceiling = three[three["configuration"] == longest].sort_values("points")
            ax.plot(ceiling["points"], ceiling["coverage_ceiling_percent_mean"], "k--", label="3-D coverage ceiling")
        for key in ("room3dof_points_2d", "room3dof_points_3d"):
            ax.axvline(PAPER[key]["value"], color="tab:red", linestyle=":")
        ax.legend(fontsize="x-small")
    axes[0].set_yscale("log")
    fig.suptitle("room3dof: the 2-D disc against the 3-D rectangle (dotted: the paper's 350 and 500 points; "
                 "dashed: the ground truth and the ceiling)")
    fig.tight_layout()
    return fig


def three_dof_map_figure(shown, seam_box, figure_points: int):
    """Fig. 11: each model's polygons projected on x-y, the seam's box dashed.

    ``shown``: (title, settings, row, model) of each panel (``three_dof.model_after``'s row and model).
    """
    fig, axes = plt.subplots(1, len(shown), figsize=(18, 6))
    for ax, (title, settings, row, model) in zip(axes, shown):
        plot_world(settings.world(), ax)
        plot_polygons(model, ax)
        x0, y0, x1, y1 = seam_box
        ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], "k--", linewidth=1)
        ax.set_title(f"{title}: {row['primitives']} polygons, coverage {row['coverage_percent']:.1f}%\n"
                     f"precision {row['precision_percent']:.1f}% after {figure_points} points (x-y projection)")
    fig.tight_layout()
    return fig


def seam_figure(panels, run: RunSettings, figure_points: int):
    """Fig. 12: the polygons of the box projected on y-theta, theta in [0, 2 pi) against periodic.

    ``panels``: (periodic, the boxed model, the polygons across the seam, the run) for each panel
    (:func:`cmaplib.replication.three_dof.seam_study`).
    """
    fig, axes = plt.subplots(1, 2, figsize=(14, 5), sharey=True)
    for ax, (periodic, boxed, crossing, settings) in zip(axes, panels):
        plot_polygons(boxed, ax, axes=(2, 1), period=settings.period)
        for theta in (0, 360):
            ax.axvline(theta, color="tab:red", linestyle=":")
        ax.set_xlim(-30, 390)
        ax.set_xlabel("theta [degrees]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"{'periodic theta' if periodic else 'theta in [0, 2 pi) (the paper)'}: "
                     f"{boxed.m} polygons in the box, {crossing} across the seam")
    fig.suptitle(f"Fig. 12: polygons of the dashed box projected on y-theta ({run.primitives}, alpha {run.alpha:g}, "
                 f"{figure_points} points)")
    fig.tight_layout()
    return fig
