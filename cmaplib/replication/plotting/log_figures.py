"""The figures of the real-log study: each log's map over its returns, the paper's map beside the recipe's, growth.

Each function returns a matplotlib Figure; the notebook writes it with
:func:`cmaplib.replication.outputs.save_figure`. The style is :mod:`.drawing`'s.
"""

from __future__ import annotations

import numpy as np

from .drawing import (
    SERIES_COLOURS,
    label_map,
    legend_below,
    map_panels,
    new_figure,
    plot_model,
    plot_points,
    styled,
)

__all__ = ["log_maps_figure", "log_fragments_figure", "log_growth_figure", "DRAWN_RETURNS"]

#: The most returns a panel draws (every k-th of the log's, k the least that keeps to it).
DRAWN_RETURNS = 60000


def _title(name, row) -> str:
    return (f"{name}: {row['primitives']:,.0f} primitives, {row['map_bytes_compact'] / 1000:.1f} kB\n"
            f"inliers {row['inliers_percent']:.1f}%, support {row['support_percent']:.1f}%, "
            f"false walls {row['false_walls_percent']:.1f}%")


def _returns(ax, endpoints, label="the log's returns"):
    plot_points(endpoints[:: max(1, -(-len(endpoints) // DRAWN_RETURNS))], ax, label=label, color="0.6",
                markersize=0.6)


@styled
def log_maps_figure(maps: dict, endpoints: dict, rows: dict):
    """Each log's map (the recipe's) over its returns (grey, at most :data:`DRAWN_RETURNS` drawn), a log a panel.

    ``maps``, ``endpoints``, ``rows``: log -> its model, its returns (k, 2) [m], its row of the table.
    """
    names = list(maps)
    bounds = np.array([[*e.min(axis=0), *e.max(axis=0)] for e in endpoints.values()])
    widest = (bounds[:, 2:] - bounds[:, :2]).max(axis=0)
    fig, axes, spare = map_panels((0.0, 0.0, *widest), len(names), title_lines=3, columns=2 if len(names) > 1 else 1)
    for ax, name in zip(axes, names):
        _returns(ax, endpoints[name])
        plot_model(maps[name], ax, linewidth=0.7, legend=False)
        ax.set_title(_title(name, rows[name]))
        label_map(ax)
    legend_below(fig, spare=spare)
    return fig


@styled
def log_fragments_figure(models: dict, endpoints: np.ndarray, rows: dict, window, log: str):
    """A window of one log: the paper's map beside the recipe's, over the returns in the window.

    ``models``, ``rows``: setting -> its model, its row; ``window`` (x0, y0, x1, y1) [m].
    """
    x0, y0, x1, y1 = window
    inside = endpoints[(endpoints[:, 0] >= x0) & (endpoints[:, 0] <= x1) & (endpoints[:, 1] >= y0)
                       & (endpoints[:, 1] <= y1)]
    fig, axes, spare = map_panels(window, len(models), title_lines=3, columns=1)
    for ax, (setting, model) in zip(axes, models.items()):
        plot_points(inside, ax, label="the log's returns", color="0.6", markersize=0.8)
        plot_model(model, ax, linewidth=1.0, legend=False)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_title(f"{log}, {setting}: " + _title("whole log", rows[setting]).split(": ", 1)[1])
        label_map(ax)
    legend_below(fig, spare=spare)
    return fig


@styled
def log_growth_figure(curves: dict, walls: dict):
    """The primitives against the log's returns integrated, a setting a line, beside the wall seen so far.

    ``curves``: (log, setting) -> ``[(points, endpoints, primitives), ...]``; ``walls``: log -> ``[(endpoints,
    occupied cells seen so far), ...]``, drawn on the right axis as the growth a map that follows the walls
    would have.
    """
    logs = list(dict.fromkeys(log for log, _ in curves))
    fig, axes = new_figure(3.0 * len(logs), len(logs), 1)
    settings = list(dict.fromkeys(setting for _, setting in curves))
    for ax, log in zip(axes[:, 0], logs):
        for colour, setting in zip(SERIES_COLOURS, settings):
            if (log, setting) in curves:
                curve = np.asarray(curves[(log, setting)], dtype=float)
                ax.plot(curve[:, 1] / 1000, curve[:, 2], color=colour, label=setting)
        ax.set_xlabel("the log's returns integrated [thousands]")
        ax.set_ylabel("primitives [count]")
        ax.set_title(log)
        if log in walls:
            twin = ax.twinx()
            wall = np.asarray(walls[log], dtype=float)
            twin.plot(wall[:, 0] / 1000, wall[:, 1], color="0.5", linestyle=":", label="wall cells seen (right axis)")
            twin.set_ylabel("5 cm cells hit so far [count]")
            twin.set_ylim(bottom=0)
        ax.set_ylim(bottom=0)
    legend_below(fig)
    return fig
