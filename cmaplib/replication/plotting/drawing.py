"""Figures: worlds, constraints, models and the curves of the paper's figures.

The simulator never draws; notebooks call these. Every function takes an
``ax`` (a new one is made when omitted) and returns it.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import shapely

from ...sim.car import THETA_SCALE

__all__ = ["plot_gap_anatomy", "plot_world", "plot_constraints", "plot_model", "plot_points", "plot_path", "plot_map",
           "plot_summary", "plot_polygons", "KIND_COLOURS", "METRIC_LABELS"]

#: Axis labels of the quality numbers.
METRIC_LABELS = {
    "primitives": "number of primitives (qual_num)",
    "coverage_percent": "coverage [%] (qual_cov)",
    "precision_percent": "precision [%]",
    "map_bytes": "map size [bytes]",
    "false_joins": "false joins",
    "forced_splits": "forced splits",
}

#: Colour of each primitive kind.
KIND_COLOURS = {"line": "tab:blue", "arc": "tab:red", "cubic": "tab:green", "polygon": "tab:purple",
                "polygon_bounded": "tab:orange"}


def _axes(ax):
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 6))
    ax.set_aspect("equal")
    return ax


def _draw(ax, geometry, **style):
    for part in shapely.get_parts(geometry):
        if part.geom_type == "Polygon":
            for ring in (part.exterior, *part.interiors):
                ax.plot(*np.asarray(ring.coords).T, **style)
        elif part.geom_type in ("LineString", "LinearRing"):
            ax.plot(*np.asarray(part.coords).T, **style)
        elif part.geom_type == "Point":
            ax.plot(*part.coords[0], marker=".", **style)
        else:
            _draw(ax, part, **style)


def plot_world(world, ax=None, **style):
    """The obstacles: the boundary's walls and the obstacles (black, as in Figs. 3(a), 4(a))."""
    ax = _axes(ax)
    style = {"color": "black", "linewidth": 1.2, **style}
    _draw(ax, world.boundary, **style)
    if not world.obstacles.is_empty:
        for part in shapely.get_parts(world.obstacles):
            if part.geom_type.endswith("Polygon"):
                for poly in shapely.get_parts(part):
                    ax.fill(*np.asarray(poly.exterior.coords).T, color="0.75", zorder=0)
            _draw(ax, part, **style)
    if world.start is not None:
        ax.plot(*world.start.coords[0], marker="*", color="gold", markeredgecolor="black", markersize=12)
    return ax


def plot_constraints(space, ax=None, **style):
    """The actual constraints on the robot's centre (dashed grey, as in Fig. 1)."""
    ax = _axes(ax)
    _draw(ax, space.constraints, **{"color": "0.45", "linestyle": "--", "linewidth": 0.9, **style})
    return ax


def plot_model(model, ax=None, linewidth=2.0, label_kinds=True):
    """The identified primitives, coloured by kind.

    One artist per kind (a line collection, and the one-point primitives as
    markers): a fragmented model of thousands of primitives draws in a
    fraction of a second, where an artist per primitive took seconds.
    """
    from matplotlib.collections import LineCollection

    ax = _axes(ax)
    curves, points = {}, {}
    for primitive in model.primitives:
        geometry = primitive.geometry
        if geometry.geom_type == "Point":
            points.setdefault(primitive.kind, []).append(geometry.coords[0])
        else:
            curves.setdefault(primitive.kind, []).append(np.asarray(geometry.coords))
    for kind in dict.fromkeys([*curves, *points]):  # (kinds in the order they first appear)
        colour = KIND_COLOURS.get(kind, "black")
        label = kind if label_kinds else None
        if kind in curves:
            ax.add_collection(LineCollection(curves[kind], colors=colour, linewidths=linewidth, label=label))
            label = None
        if kind in points:
            xy = np.asarray(points[kind])
            ax.plot(xy[:, 0], xy[:, 1], linestyle="none", marker=".", color=colour, markersize=3, label=label)
    ax.autoscale_view()
    if (curves or points) and label_kinds:
        ax.legend(loc="best", fontsize="small")
    return ax


def plot_points(points, ax=None, **style):
    """Constrained points."""
    ax = _axes(ax)
    points = np.reshape(points, (-1, 2))
    ax.plot(points[:, 0], points[:, 1], linestyle="none", **{"marker": ".", "markersize": 2, "color": "k", **style})
    return ax


def plot_path(paths, ax=None, **style):
    """The path the robot travelled (the grey line of Fig. 10)."""
    ax = _axes(ax)
    path = np.vstack([np.reshape(p, (-1, 2)) for p in paths])
    ax.plot(path[:, 0], path[:, 1], **{"color": "0.6", "linewidth": 0.6, **style})
    return ax


def plot_map(space, model=None, ax=None, title=None, points=None):
    """A world in grey, its constraints dashed and, if given, a model and points on top (Figs. 3(b), 4(b))."""
    ax = plot_world(space.world, ax, color="0.55", linewidth=0.8)
    plot_constraints(space, ax, color="0.7")
    if points is not None:
        plot_points(points, ax, color="orange", markersize=1)
    if model is not None:
        plot_model(model, ax, linewidth=1.6)
    if title:
        ax.set_title(title)
    return ax


def plot_summary(summary, x, metric, hue=None, ax=None, logx=False, marker="o", linestyle="-", label=""):
    """Mean and standard deviation (error bars) of ``metric`` against ``x``, one line per ``hue``.

    The i-th value of ``hue`` is drawn in colour ``Ci``, so that a second call
    on the same axes (``linestyle="--"``, say, with ``label`` after each
    value's name) draws each value in the colour of the first.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    groups = summary.groupby(hue, sort=False) if hue else [(None, summary)]
    for i, (key, group) in enumerate(groups):
        group = group.sort_values(x)
        ax.errorbar(group[x], group[f"{metric}_mean"], yerr=group[f"{metric}_std"], marker=marker,
                    markersize=4, capsize=3, color=f"C{i}", linestyle=linestyle,
                    label=None if key is None else f"{key}{label}")
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel(METRIC_LABELS.get(metric, metric))
    if hue:
        ax.legend(title=hue, fontsize="small")
    ax.grid(alpha=0.3)
    return ax


def plot_polygons(model, ax=None, axes=(0, 1), period=None, **style):
    """Planar polygons projected on two coordinates: x-y (Fig. 11) or y-theta (Fig. 12).

    Coordinate 2 (theta / 2) is drawn as theta in degrees. With ``period``
    (the identifier's, :mod:`cmaplib.method.periodic`) a polygon that extends past
    the seam is drawn again one period over, so both of its ends show.
    """
    from matplotlib.collections import PolyCollection

    ax = _axes(ax)
    scale = np.array([1.0, 1.0, np.rad2deg(1.0) / THETA_SCALE])[list(axes)]
    shapes = []
    for primitive in model.primitives:
        corners = primitive.vertices
        copies = [corners]
        if period is not None and 2 in axes:
            step = np.asarray(period)
            if corners[:, 2].max() >= step[2]:
                copies.append(corners - step)
            if corners[:, 2].min() < 0:
                copies.append(corners + step)
        shapes.extend(c[:, list(axes)] * scale for c in copies)
    kind = model.primitives[0].kind if model.primitives else "polygon"
    options = {"facecolor": KIND_COLOURS.get(kind, "tab:purple"), "edgecolor": "black", "alpha": 0.5,
               "linewidth": 0.5, **style}
    ax.add_collection(PolyCollection(shapes, closed=True, **options))
    if 2 in axes:
        ax.set_aspect("auto")  # metres against degrees
    ax.autoscale_view()
    return ax


def plot_gap_anatomy(anatomy, ceiling, environment, axes, paper=None):
    """Greedy (solid), ground-truth model (dashed), refined (dotted), coverage ceiling: per points per metre.

    Parameters
    ----------
    anatomy : DataFrame
        ``cmaplib.replication.gap_anatomy.anatomy_table`` rows; those with ``refine`` > 0
        (beyond the paper, :mod:`cmaplib.method.refine`) are drawn dotted, with
        squares, in the colour of the greedy of the same contacts and alpha.
    ceiling : DataFrame
        ``cmaplib.replication.gap_anatomy.ceiling_curve`` rows, averaged over seeds (``coverage_ceiling_percent``).
    environment : str
    axes : three matplotlib Axes
        Primitives, f_err and coverage.
    paper : dict, optional
        ``cmaplib.paper.paper_map`` of the world: its point marked with a star.
    """
    part = anatomy[anatomy["environment"] == environment]
    refined = part[part["refine"] > 0] if "refine" in part else part.iloc[:0]
    part = part[part["refine"] == 0] if "refine" in part else part
    pairs = [("primitives", "truth_primitives"), ("f_err", "truth_f_err"),
             ("coverage_percent", "truth_coverage_percent")]
    colours = {}
    for (contact_model, alpha), group in part.groupby(["contact_model", "alpha"], sort=True):
        colour = colours.setdefault((contact_model, alpha), f"C{len(colours)}")
        group = group.sort_values("points_per_metre_mean")
        x = group["points_per_metre_mean"]
        for ax, (greedy, truth) in zip(axes, pairs):
            ax.errorbar(x, group[f"{greedy}_mean"], yerr=group[f"{greedy}_std"], color=colour, marker="o",
                        markersize=3, capsize=2, label=f"greedy, {contact_model}, alpha {alpha:g}")
            ax.plot(x, group[f"{truth}_mean"], color=colour, linestyle="--", marker="x", markersize=4,
                    label=f"ground truth, {contact_model}, alpha {alpha:g}")
    for (contact_model, alpha, refine), group in refined.groupby(["contact_model", "alpha", "refine"], sort=True):
        colour = colours.setdefault((contact_model, alpha), f"C{len(colours)}")
        group = group.sort_values("points_per_metre_mean")
        for ax, (metric, _) in zip(axes, pairs):
            ax.errorbar(group["points_per_metre_mean"], group[f"{metric}_mean"], yerr=group[f"{metric}_std"],
                        color=colour, linestyle=":", marker="s", markersize=3, capsize=2,
                        label=f"refined {refine}, {contact_model}, alpha {alpha:g}")
    own = ceiling[ceiling["environment"] == environment]
    for i, (contact_model, group) in enumerate(own.groupby("contact_model", sort=True)):
        group = group.sort_values("points_per_metre")
        axes[2].plot(group["points_per_metre"], group["coverage_ceiling_percent"], color="black",
                     linestyle=[":", "-."][i % 2], label=f"ceiling, {contact_model}")
    if paper is not None:  # the paper's points over our world's constraint length
        first = part.iloc[0]
        x = paper["points"] * first["points_per_metre_mean"] / first["points"]
        for ax, value in zip(axes, [paper["primitives"], None, paper["coverage_percent"]]):
            ax.axvline(x, color="tab:red", linestyle=":", linewidth=1)
            if value is not None:
                ax.plot([x], [value], "r*", markersize=12, label=f"paper ({paper['figure']})")
    for ax, label in zip(axes, ["primitives", "f_err (Eq. 4)", "coverage [%]"]):
        ax.set_xscale("log")
        ax.set_xlabel("points per metre of constraint")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_yscale("log")
    axes[0].set_title(f"{environment}: primitives")
    axes[1].set_title(f"{environment}: f_err")
    axes[2].set_title(f"{environment}: coverage")
    axes[2].legend(fontsize="x-small")
    return axes
