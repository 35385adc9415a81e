"""Every figure: the drawing of worlds, constraints, models and curves, and each figure of the paper and the studies.

The simulator never draws; the notebooks call these, one call a figure.
:mod:`.drawing` draws onto an ``ax`` (a new one when omitted) and returns it,
and holds the shared style (:data:`~.drawing.STYLE`, one width, one colour a
primitive kind, legends outside the data); :mod:`.paper_figures` and
:mod:`.study_figures` build whole figures and return them; :mod:`.view3d` the
car's surface as a plotly view that rotates.
"""

from .drawing import (
    AXIS_LABELS,
    FIGURE_WIDTH,
    KIND_COLOURS,
    KIND_NAMES,
    METRIC_LABELS,
    STYLE,
    legend_below,
    plot_constraints,
    plot_gap_anatomy,
    plot_map,
    plot_model,
    plot_path,
    plot_points,
    plot_polygons,
    plot_summary,
    plot_world,
    styled,
)
from .paper_figures import (
    alpha_figure,
    beta_figure,
    environment_figure,
    false_joining_figure,
    map_study_figure,
    operation_sets_figure,
    primitive_sets_figure,
    range_sensor_figure,
    seam_figure,
    three_dof_curves_figure,
    three_dof_map_figure,
    wall_following_curves_figure,
    wall_following_figure,
)
from .study_figures import (
    exploration_figure,
    exploration_map_figure,
    gap_anatomy_figure,
    memory_figure,
    passages_figure,
    planning_figure,
    planning_figures,
    real_building_figure,
    step_figure,
)
from .view3d import View3D, polygon_mesh, surface_view

__all__ = ["AXIS_LABELS", "FIGURE_WIDTH", "KIND_COLOURS", "KIND_NAMES", "METRIC_LABELS", "STYLE", "legend_below",
           "plot_constraints", "plot_gap_anatomy", "plot_map", "plot_model", "plot_path", "plot_points",
           "plot_polygons", "plot_summary", "plot_world", "styled", "alpha_figure", "beta_figure",
           "environment_figure", "false_joining_figure", "map_study_figure", "operation_sets_figure",
           "primitive_sets_figure", "range_sensor_figure", "seam_figure", "three_dof_curves_figure",
           "three_dof_map_figure",
           "wall_following_curves_figure", "wall_following_figure", "exploration_figure", "exploration_map_figure",
           "gap_anatomy_figure", "memory_figure", "passages_figure", "planning_figure", "planning_figures",
           "real_building_figure", "step_figure", "View3D", "polygon_mesh", "surface_view"]
