"""The car's constraint surface in 3-D (Section 5.3): a view that rotates, in JupyterLab and in the offline report.

A :mod:`plotly` figure of the surface samples in (x, y, theta) coloured by
whether the model covers them (Eq. 9 on the surface,
:func:`cmaplib.evaluation.quality3d.covered_samples_3d`) and the model's
polygons as translucent faces. :class:`View3D` writes the figures of one page
as HTML: plotly's script is embedded in the first only, so that a page holds
it once whatever the number of figures, and the page needs no network.
"""

from __future__ import annotations

import numpy as np

from ...evaluation.quality3d import covered_samples_3d
from ...sim.car import THETA_SCALE

__all__ = ["surface_view", "polygon_mesh", "View3D"]

#: Colours of covered and uncovered samples, and of the polygons.
COVERED, UNCOVERED, POLYGONS = "#2ca02c", "#d62728", "#1f77b4"


def polygon_mesh(model) -> tuple[np.ndarray, np.ndarray]:
    """The planar polygons of ``model`` as one triangle mesh: vertices (v, 3) and triangles (t, 3).

    Each convex polygon of k vertices is a fan of k - 2 triangles from its
    first vertex; polygons without a plane (a segment, a point) have no face.
    """
    vertices, triangles, at = [], [], 0
    for primitive in model.primitives:
        if not primitive.is_planar:
            continue
        k = len(primitive.vertices)
        vertices.append(primitive.vertices)
        triangles.append(at + np.c_[np.zeros(k - 2, dtype=int), np.arange(1, k - 1), np.arange(2, k)])
        at += k
    if not vertices:
        return np.empty((0, 3)), np.empty((0, 3), dtype=int)
    return np.vstack(vertices), np.vstack(triangles)


def surface_view(model, samples: np.ndarray, eps: float, title: str = ""):
    """A plotly figure: the surface samples (covered / not covered by ``model``) and its polygons.

    Parameters
    ----------
    model : ConstraintModel
        Polygons in identification coordinates (x, y, theta / 2).
    samples : ndarray, shape (n, 3)
        Samples on the constraint surface, the same coordinates
        (:func:`cmaplib.sim.cspace3d.constraint_surface_samples`).
    eps : float
        Eq. (9)'s distance [m].

    Returns
    -------
    plotly.graph_objects.Figure
        theta drawn in degrees.
    """
    import plotly.graph_objects as go

    covered = covered_samples_3d(model, samples, eps)
    degrees = np.degrees(1.0 / THETA_SCALE)
    traces = []
    for name, colour, rows in (("covered", COVERED, covered), ("not covered", UNCOVERED, ~covered)):
        traces.append(go.Scatter3d(x=samples[rows, 0], y=samples[rows, 1], z=samples[rows, 2] * degrees,
                                   mode="markers", marker={"size": 1.5, "color": colour},
                                   name=f"surface samples {name} ({int(rows.sum())})"))
    vertices, triangles = polygon_mesh(model)
    traces.append(go.Mesh3d(x=vertices[:, 0], y=vertices[:, 1], z=vertices[:, 2] * degrees,
                            i=triangles[:, 0], j=triangles[:, 1], k=triangles[:, 2], color=POLYGONS,
                            opacity=0.35, flatshading=True, name=f"polygons ({model.m})", showlegend=True))
    figure = go.Figure(traces)
    figure.update_layout(
        title=title or f"{model.m} polygons, {100.0 * covered.mean():.1f}% of {len(samples)} samples covered",
        scene={"xaxis_title": "x [m]", "yaxis_title": "y [m]", "zaxis_title": "theta [deg]",
               "aspectmode": "manual", "aspectratio": {"x": 1.0, "y": 1.0, "z": 1.0}},
        width=900, height=720, margin={"l": 0, "r": 0, "t": 80, "b": 0}, title_font_size=14,
        legend={"itemsizing": "constant", "y": 0.9})
    return figure


class View3D:
    """The 3-D figures of one page as HTML, plotly's script embedded in the first only.

    ``View3D().show(figure)`` in a notebook displays it (JupyterLab runs the
    script of a trusted output; nbconvert keeps it in the rendered page).
    """

    def __init__(self):
        self.figures = 0

    def html(self, figure) -> str:
        """The figure's HTML (a div and its script); plotly.js inline in the page's first."""
        self.figures += 1
        return figure.to_html(full_html=False, include_plotlyjs=self.figures == 1,
                              div_id=f"cmaplib-view3d-{self.figures}")

    def show(self, figure):
        """Display the figure in the notebook (:meth:`html`)."""
        from IPython.display import HTML, display

        display(HTML(self.html(figure)))
