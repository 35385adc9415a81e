"""The 3-D view of the car's constraint surface: its samples, its faces, plotly's script once per page."""

import numpy as np
import pytest

from cmaplib.evaluation.quality3d import covered_samples_3d
from cmaplib.method.model import ConstraintModel
from cmaplib.method.primitives import PlanarPolygon
from cmaplib.replication.plotting import View3D, polygon_mesh, surface_view

pytest.importorskip("plotly")


def _model():
    square = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.5], [0.0, 0.0, 0.5], [0.5, 0.0, 0.25]])
    pentagon = np.array([[2.0, 0.0, 0.0], [3.0, 0.0, 0.0], [3.2, 0.5, 0.0], [2.5, 1.0, 0.0], [1.8, 0.5, 0.0]])
    segment = np.array([[5.0, 5.0, 0.0], [6.0, 5.0, 0.0]])
    return ConstraintModel(tuple(PlanarPolygon.from_points(p) for p in (square, pentagon, segment)), 0.01, 0.1)


def test_the_mesh_is_a_fan_of_each_planar_polygon():
    model = _model()
    vertices, triangles = polygon_mesh(model)
    assert len(vertices) == 4 + 5 and len(triangles) == 2 + 3  # the segment has no face
    # the fans' areas are the polygons': 1 x 0.5, and the pentagon's by the shoelace (0 + 1.5 + 1.95 - 0.55 - 1) / 2
    a, b, c = vertices[triangles[:, 0]], vertices[triangles[:, 1]], vertices[triangles[:, 2]]
    areas = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    assert areas[:2].sum() == pytest.approx(0.5) and areas[2:].sum() == pytest.approx(0.95)


def test_the_view_colours_the_samples_as_eq9_covers_them():
    model = _model()
    samples = np.array([[0.5, 0.0, 0.1], [0.5, 0.005, 0.2], [0.5, 0.5, 0.2], [2.5, 0.5, 0.001], [9.0, 9.0, 1.0]])
    figure = surface_view(model, samples, eps=0.01)
    covered, uncovered, mesh = figure.data
    expected = covered_samples_3d(model, samples, 0.01)
    assert expected.tolist() == [True, True, False, True, False]
    assert len(covered.x) == 3 and len(uncovered.x) == 2
    assert np.allclose(uncovered.z, np.degrees(samples[~expected, 2] * 2.0))  # theta / 2 drawn as theta, degrees
    assert len(mesh.i) == 5


def test_a_page_embeds_plotlys_script_once():
    view, figure = View3D(), surface_view(_model(), np.array([[0.5, 0.0, 0.1]]), eps=0.01)
    first, second = view.html(figure), view.html(figure)
    assert len(first) > 1_000_000 > len(second)  # the bundle (several MB) inline in the first only
    assert "cmaplib-view3d-1" in first and "cmaplib-view3d-2" in second and "https://" not in second
