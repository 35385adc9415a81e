"""Figures: worlds, constraints, models and the curves of the paper's figures, in one style.

The simulator never draws; notebooks call these. Every ``plot_*`` function
takes an ``ax`` (a new one is made when omitted) and returns it. The
figures of :mod:`.paper_figures` and :mod:`.study_figures` share
:data:`STYLE` (:func:`styled`), the width :data:`FIGURE_WIDTH`, one colour a
primitive kind (:data:`KIND_COLOURS`) and a legend outside the data
(:func:`legend_below`, or an empty panel of :func:`map_panels`).
"""

from __future__ import annotations

import functools
import math

import matplotlib.pyplot as plt
import numpy as np
import shapely
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from ...sim.car import THETA_SCALE

__all__ = ["plot_gap_anatomy", "plot_world", "plot_constraints", "plot_model", "plot_points", "plot_path", "plot_map",
           "plot_summary", "plot_polygons", "KIND_COLOURS", "KIND_NAMES", "METRIC_LABELS", "AXIS_LABELS", "STYLE",
           "FIGURE_WIDTH", "MAX_HEIGHT", "SERIES_COLOURS", "PAPER_COLOUR", "PATH_COLOUR", "styled", "new_figure",
           "map_panels", "legend_below", "label_map", "log_axis", "kilobytes"]

#: The figures' width [in]: 946 px at the 110 dpi they are saved at, shown unscaled in a page column of 960 px.
FIGURE_WIDTH = 8.6
#: The tallest a figure may be [in]: 1.45 times its width (a taller one is split).
MAX_HEIGHT = 1.45 * FIGURE_WIDTH

#: The shared style (matplotlib rcParams): 8-10 pt text is 12-15 px at 110 dpi on the page.
STYLE = {"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "xtick.labelsize": 8, "ytick.labelsize": 8,
         "legend.fontsize": 8, "legend.title_fontsize": 8, "figure.titlesize": 10, "lines.markersize": 4,
         "errorbar.capsize": 2, "axes.titlelocation": "center", "legend.frameon": False}

#: Colour of each primitive kind, in every figure.
KIND_COLOURS = {"line": "tab:blue", "arc": "tab:red", "cubic": "tab:green", "polygon": "tab:purple",
                "polygon_bounded": "tab:orange"}
#: How a legend names each kind.
KIND_NAMES = {"line": "line", "arc": "arc", "cubic": "cubic", "polygon": "polygon (Eq. 18 distance)",
              "polygon_bounded": "bounded polygon"}

#: Colours of the series of a curve figure, in order: matplotlib's ten without red, which marks the paper's numbers.
SERIES_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive",
                  "tab:cyan", "tab:gray", "navy", "darkgoldenrod", "teal"]
#: The paper's numbers (stars and dotted lines).
PAPER_COLOUR = "tab:red"
#: The robot's path on a map (no primitive kind's colour).
PATH_COLOUR = "burlywood"

#: Axis labels of the quality numbers, with their units.
METRIC_LABELS = {
    "primitives": "primitives [count]",
    "coverage_percent": "coverage [%]",
    "precision_percent": "precision [%]",
    "map_bytes": "map size [kB]",
    "false_joins": "false joins [count]",
    "forced_splits": "forced splits [count]",
    "f_err": "f_err, Eq. (4) [m]",
}
#: Axis labels of the swept settings, with their units.
AXIS_LABELS = {"points": "constrained points [count]", "alpha": "alpha [m]", "beta": "beta [unitless]",
               "points_per_metre": "points per metre of constraint [1/m]"}


def styled(draw):
    """Make a figure function draw in :data:`STYLE`; what it returns (a figure, or a dict of them) is unchanged.

    Tick labels are made when a figure is drawn, maybe after the style is
    left: their size is fixed on each axes before returning.
    """
    @functools.wraps(draw)
    def in_style(*args, **kwargs):
        with plt.rc_context(STYLE):
            drawn = draw(*args, **kwargs)
        for figure in drawn.values() if isinstance(drawn, dict) else [drawn]:
            for ax in figure.axes:
                ax.tick_params(labelsize=STYLE["xtick.labelsize"])
        return drawn
    return in_style


def new_figure(height: float, rows: int = 1, columns: int = 1, **options):
    """A figure :data:`FIGURE_WIDTH` wide and ``height`` [in] tall, its axes (a 2-D array) laid out by matplotlib."""
    return plt.subplots(rows, columns, figsize=(FIGURE_WIDTH, min(height, MAX_HEIGHT)), layout="constrained",
                        squeeze=False, **options)


def map_panels(bounds, panels: int, title_lines: int = 2, columns: int | None = None):
    """A figure of ``panels`` maps of a world of ``bounds`` (x0, y0, x1, y1) [m], as large as fits.

    The columns (1-3, or ``columns``) are the fewest that keep the figure
    within :data:`MAX_HEIGHT`. Returns the figure, the maps' axes and the
    axes of an empty last slot, turned off, for the legend (None when the
    grid is full).
    """
    x0, y0, x1, y1 = bounds
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    legend_height = 0.7

    def height(n):  # (the map, its ticks and x label, its title; and the legend's rows)
        rows = math.ceil(panels / n)
        panel = (FIGURE_WIDTH / n - 0.6) * aspect + 0.5 + 0.17 * title_lines
        return rows * panel + (0.0 if rows * n > panels else legend_height)

    if columns is None:
        fitting = [n for n in range(1, min(3, panels) + 1) if height(n) <= MAX_HEIGHT]
        columns = fitting[0] if fitting else min(3, panels)
    fig, axes = new_figure(height(columns), math.ceil(panels / columns), columns)
    axes = list(axes.flat)
    spare = None
    if len(axes) > panels:
        spare = axes[panels]
        for ax in axes[panels:]:
            ax.axis("off")
    return fig, axes[:panels], spare


def _legend_columns(labels, width: float) -> int:
    # (a character is about 0.55 em at the legend's size; the key and the gaps about 4 em)
    per_column = (max(len(label) for label in labels) * 0.55 + 4.0) * STYLE["legend.fontsize"] / 72
    return max(1, min(len(labels), int(width / per_column)))


def legend_below(fig, extra=(), spare=None, ncols=None):
    """One legend for the figure, outside its axes: every labelled artist once, the paper's marks last.

    Parameters
    ----------
    fig : Figure
        Laid out by matplotlib (:func:`new_figure`): the legend goes below the axes.
    extra : sequence of artists
        Keys drawn on no axes (a style that several series share), after the axes' own.
    spare : Axes, optional
        An empty panel (:func:`map_panels`): the legend goes there instead.
    ncols : int, optional
        Columns; by default as many as the figure's width holds.
    """
    found = {}
    for ax in fig.axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            found.setdefault(label, handle)
    for handle in extra:
        found.setdefault(handle.get_label(), handle)
    if not found:
        return None
    # (the paper's marks last, after what was measured)
    found = dict(sorted(found.items(), key=lambda item: item[0].startswith("the paper")))
    if spare is not None:
        return spare.legend(list(found.values()), list(found), loc="center", ncols=ncols or 1)
    ncols = ncols or _legend_columns(list(found), FIGURE_WIDTH)
    return fig.legend(list(found.values()), list(found), loc="outside lower center", ncols=ncols)


def label_map(ax):
    """Label a map's axes in metres."""
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return ax


def log_axis(ax, which: str = "x"):
    """A log scale labelled with plain numbers (100, not 10^2): 1, 2 and 5 a decade when it spans two or fewer."""
    axis = ax.xaxis if which == "x" else ax.yaxis
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    low, high = sorted(abs(v) for v in (ax.get_xlim() if which == "x" else ax.get_ylim()))
    decades = math.log10(high / low) if low > 0 else 3.0
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0) if decades <= 2.2 else (1.0,)))
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    axis.set_minor_formatter(NullFormatter())
    return ax


def kilobytes(values):
    """Bytes as kB (1 kB = 1000 bytes, as the paper's "14k")."""
    return np.asarray(values, dtype=float) / 1000.0


def _axes(ax):
    if ax is None:
        _, ax = plt.subplots(figsize=(FIGURE_WIDTH, 0.7 * FIGURE_WIDTH))
    ax.set_aspect("equal")
    return ax


def _draw(ax, geometry, label=None, **style):
    """Draw every part of ``geometry``; only the first artist carries ``label``. Returns the label left unused."""
    for part in shapely.get_parts(geometry):
        if part.geom_type == "Polygon":
            for ring in (part.exterior, *part.interiors):
                ax.plot(*np.asarray(ring.coords).T, label=label, **style)
                label = None
        elif part.geom_type in ("LineString", "LinearRing"):
            ax.plot(*np.asarray(part.coords).T, label=label, **style)
            label = None
        elif part.geom_type == "Point":
            ax.plot(*part.coords[0], marker=".", label=label, **style)
            label = None
        else:
            label = _draw(ax, part, label, **style)
    return label


def plot_world(world, ax=None, labels: bool = True, **style):
    """The obstacles: the boundary's walls and the obstacles (black, as in Figs. 3(a), 4(a)), the start starred."""
    ax = _axes(ax)
    style = {"color": "black", "linewidth": 1.2, **style}
    wall = _draw(ax, world.boundary, "walls" if labels else None, **style)
    if not world.obstacles.is_empty:
        fill = "obstacle" if labels else None
        for part in shapely.get_parts(world.obstacles):
            if part.geom_type.endswith("Polygon"):
                for poly in shapely.get_parts(part):
                    ax.fill(*np.asarray(poly.exterior.coords).T, color="0.75", zorder=0, label=fill)
                    fill = None
            wall = _draw(ax, part, wall, **style)
    if world.start is not None:
        ax.plot(*world.start.coords[0], linestyle="none", marker="*", color="gold", markeredgecolor="black",
                markersize=12, label="the robot's start" if labels else None)
    return ax


def plot_constraints(space, ax=None, label: str | None = "constraint on the robot's centre", **style):
    """The actual constraints on the robot's centre (dashed grey, as in Fig. 1)."""
    ax = _axes(ax)
    _draw(ax, space.constraints, label, **{"color": "0.45", "linestyle": "--", "linewidth": 0.9, **style})
    return ax


def plot_model(model, ax=None, linewidth=2.0, label_kinds=True, legend=True):
    """The identified primitives, coloured by kind (:data:`KIND_COLOURS`); a primitive of one point a dot.

    One artist per kind (a line collection, and the one-point primitives as
    markers): a fragmented model of thousands of primitives draws in a
    fraction of a second, where an artist per primitive took seconds.
    ``legend``: a legend on the axes (a figure of several panels passes
    False and draws one for all, :func:`legend_below`).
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
        name = KIND_NAMES.get(kind, kind)
        if kind in curves:
            ax.add_collection(LineCollection(curves[kind], colors=colour, linewidths=linewidth,
                                             label=name if label_kinds else None))
        if kind in points:
            xy = np.asarray(points[kind])
            ax.plot(xy[:, 0], xy[:, 1], linestyle="none", marker=".", color=colour, markersize=3,
                    label=f"{name} of a single point" if label_kinds else None)
    ax.autoscale_view()
    if (curves or points) and label_kinds and legend:
        ax.legend(loc="best", fontsize="small")
    return ax


def plot_points(points, ax=None, label=None, **style):
    """Constrained points."""
    ax = _axes(ax)
    points = np.reshape(points, (-1, 2))
    ax.plot(points[:, 0], points[:, 1], linestyle="none", label=label,
            **{"marker": ".", "markersize": 2, "color": "k", **style})
    return ax


def plot_path(paths, ax=None, label: str | None = "the robot's path", **style):
    """The path the robot travelled (a thin line of :data:`PATH_COLOUR`, as Fig. 10's grey one)."""
    ax = _axes(ax)
    path = np.vstack([np.reshape(p, (-1, 2)) for p in paths])
    ax.plot(path[:, 0], path[:, 1], label=label, **{"color": PATH_COLOUR, "linewidth": 0.6, **style})
    return ax


def plot_map(space, model=None, ax=None, title=None, points=None, legend=True):
    """A world in grey, its constraints dashed and, if given, a model and points on top (Figs. 3(b), 4(b)).

    Axes in metres. ``legend``: the model's kinds on the axes (False: the
    caller draws one legend for the figure, :func:`legend_below`).
    """
    ax = plot_world(space.world, ax, color="0.55", linewidth=0.8)
    plot_constraints(space, ax, color="0.7")
    if points is not None:
        plot_points(points, ax, label="constrained point", color="black", markersize=1.5)
    if model is not None:
        plot_model(model, ax, linewidth=1.6, legend=legend)
    if title:
        ax.set_title(title)
    return label_map(ax)


def plot_summary(summary, x, metric, hue=None, ax=None, logx=False, marker="o", linestyle="-", label="",
                 legend=True, labels=True):
    """Mean and standard deviation (error bars) of ``metric`` against ``x``, one line per ``hue``.

    The i-th value of ``hue`` is drawn in colour ``SERIES_COLOURS[i]``, so
    that a second call on the same axes (``linestyle="--"``, say, with
    ``label`` after each value's name) draws each value in the colour of the
    first. ``legend``: a legend on the axes (False: the figure draws one);
    ``labels``: False draws the lines unlabelled (a key elsewhere says what
    their style means).
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(FIGURE_WIDTH / 2, 3.2))
    groups = summary.groupby(hue, sort=False) if hue else [(None, summary)]
    for i, (key, group) in enumerate(groups):
        group = group.sort_values(x)
        ax.errorbar(group[x], group[f"{metric}_mean"], yerr=group[f"{metric}_std"], marker=marker,
                    markersize=3.5, capsize=2, color=SERIES_COLOURS[i % len(SERIES_COLOURS)], linestyle=linestyle,
                    label=None if key is None or not labels else f"{key}{label}")
    if logx:
        log_axis(ax, "x")
    ax.set_xlabel(AXIS_LABELS.get(x, x))
    ax.set_ylabel(METRIC_LABELS.get(metric, metric))
    if hue and legend:
        ax.legend(title=hue, fontsize="small")
    ax.grid(alpha=0.3)
    return ax


def plot_polygons(model, ax=None, axes=(0, 1), period=None, label: bool = True, **style):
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
               "linewidth": 0.5, "label": KIND_NAMES.get(kind, kind) if label and shapes else None, **style}
    ax.add_collection(PolyCollection(shapes, closed=True, **options))
    if 2 in axes:
        ax.set_aspect("auto")  # metres against degrees
    ax.autoscale_view()
    return ax


def plot_gap_anatomy(anatomy, ceiling, environment, axes, paper=None):
    """Greedy (solid), ground-truth model (dashed), refined (dotted), coverage ceiling: per points per metre.

    The lines are unlabelled: a colour is a contact model and alpha, a line
    style what was measured; :func:`gap_anatomy_keys` draws the key.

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

    Returns
    -------
    dict
        The colour of each (contact model, alpha) drawn.
    """
    part = anatomy[anatomy["environment"] == environment]
    refined = part[part["refine"] > 0] if "refine" in part else part.iloc[:0]
    part = part[part["refine"] == 0] if "refine" in part else part
    pairs = [("primitives", "truth_primitives"), ("f_err", "truth_f_err"),
             ("coverage_percent", "truth_coverage_percent")]
    colours = {}
    for (contact_model, alpha), group in part.groupby(["contact_model", "alpha"], sort=True):
        colour = colours.setdefault((contact_model, alpha), SERIES_COLOURS[len(colours) % len(SERIES_COLOURS)])
        group = group.sort_values("points_per_metre_mean")
        x = group["points_per_metre_mean"]
        for ax, (greedy, truth) in zip(axes, pairs):
            ax.errorbar(x, group[f"{greedy}_mean"], yerr=group[f"{greedy}_std"], color=colour, marker="o",
                        markersize=3, capsize=2)
            ax.plot(x, group[f"{truth}_mean"], color=colour, linestyle="--", marker="x", markersize=4)
    for (contact_model, alpha, _), group in refined.groupby(["contact_model", "alpha", "refine"], sort=True):
        colour = colours.setdefault((contact_model, alpha), SERIES_COLOURS[len(colours) % len(SERIES_COLOURS)])
        group = group.sort_values("points_per_metre_mean")
        for ax, (metric, _) in zip(axes, pairs):
            ax.errorbar(group["points_per_metre_mean"], group[f"{metric}_mean"], yerr=group[f"{metric}_std"],
                        color=colour, linestyle=":", marker="s", markersize=3, capsize=2)
    own = ceiling[ceiling["environment"] == environment]
    for i, (contact_model, group) in enumerate(own.groupby("contact_model", sort=True)):
        group = group.sort_values("points_per_metre")
        axes[2].plot(group["points_per_metre"], group["coverage_ceiling_percent"], color="0.35", linewidth=2.2,
                     linestyle=["-", "-."][i % 2], label=f"coverage ceiling, {contact_model} contacts")
    if paper is not None:  # the paper's points over our world's constraint length
        first = part.iloc[0]
        x = paper["points"] * first["points_per_metre_mean"] / first["points"]
        for ax, value in zip(axes, [paper["primitives"], None, paper["coverage_percent"]]):
            ax.axvline(x, color=PAPER_COLOUR, linestyle=":", linewidth=1, label="the paper's density")
            if value is not None:
                ax.plot([x], [value], linestyle="none", marker="*", color=PAPER_COLOUR, markersize=11,
                        label="the paper's number (its figure of the row's world)")
    for ax, metric, what in zip(axes, ["primitives", "f_err", "coverage_percent"],
                                ["primitives", "f_err", "coverage"]):
        log_axis(ax, "x")
        ax.set_xlabel(AXIS_LABELS["points_per_metre"])
        ax.set_ylabel(METRIC_LABELS[metric])
        ax.set_title(f"{environment}: {what}")
        ax.grid(alpha=0.3)
    log_axis(axes[0], "y")
    return colours
