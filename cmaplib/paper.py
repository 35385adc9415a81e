"""Every number the paper states, in one place: its settings (the defaults everywhere) and its results."""

from __future__ import annotations

__all__ = ["PAPER", "PAPER_MAPS", "DEFAULTS", "DIMENSION_DEFAULTS", "paper_map"]

#: The paper's numbers by key. Values are as printed; "max" means "less than".
PAPER = {
    "range_sensor": {"where": "Section 2", "value": "without changing the results",
                     "text": "a range sensor with a minimum distance requirement could be used instead of the bumper "
                             "without changing the results"},
    "n_combinations_20": {"where": "Eq. (5)", "value": 3.23e11, "text": "3.23e11 combinations for 20 points"},
    "bytes_line": {"where": "Section 4.2", "value": 48, "text": "48 bytes per line segment"},
    "bytes_arc": {"where": "Section 4.2", "value": 56, "text": "56 bytes per arc segment"},
    "bytes_cubic": {"where": "Section 4.2", "value": 72, "text": "72 bytes per cubic segment"},
    "aaai_points": {"where": "Fig. 3", "value": 4000, "text": "4000 random constrained points"},
    "aaai_primitives": {"where": "Fig. 3", "value": 197, "text": "197 primitives"},
    "aaai_coverage": {"where": "Fig. 3", "value": 99.3, "text": "99.3% coverage"},
    "aaai_bytes": {"where": "Fig. 3", "max": 14000, "text": "less than 14 kB"},
    "aaai_samples": {"where": "Section 4.2", "value": 595, "text": "595 coverage samples"},
    "nmah_points": {"where": "Fig. 4", "value": 3500, "text": "3500 random constrained points"},
    "nmah_primitives": {"where": "Fig. 4", "value": 125, "text": "125 primitives"},
    "nmah_coverage": {"where": "Fig. 4", "value": 98.6, "text": "98.6% coverage"},
    "nmah_bytes": {"where": "Fig. 4", "max": 9000, "text": "less than 9 kB"},
    "nmah_samples": {"where": "Section 4.2", "value": 509, "text": "509 coverage samples"},
    "alpha": {"where": "Section 4.2", "value": 0.002, "text": "alpha = 0.002"},
    "beta": {"where": "Section 4.2", "value": 0.1, "text": "beta = 0.1"},
    "eps": {"where": "Section 4.2", "value": 0.01, "text": "eps = 0.01 m (0.01 m steps)"},
    "robot_diameter": {"where": "Section 4.2", "value": 1.0, "text": "robot diameter 1 m"},
    "step": {"where": "Section 4.2", "value": 0.01, "text": "robot motion simulated in steps of 0.01 m"},
    "alpha_range": {"where": "Eq. (8)", "value": (0.1, 1.0), "text": "0.1 eps <= alpha <= eps"},
    "beta_rule": {"where": "Eq. (14)", "value": 50, "text": "beta ~ 50 alpha"},
    "fig5": {"where": "Fig. 5", "value": "little difference; arcs slightly fewer",
             "text": "aaai1994: primitive sets make little difference; arcs slightly fewer primitives"},
    "fig6": {"where": "Fig. 6", "value": "arcs dramatically fewer; cubics no change",
             "text": "nmah: arcs dramatically fewer primitives; cubics make little difference"},
    "fig7_points": {"where": "Fig. 7", "value": 1500, "text": "operation sets A-E, lines only, 1500 points"},
    "fig7_coverage_DE": {"where": "Fig. 7", "value": 93.8, "text": "sets D and E reach 93.8% coverage"},
    "fig7_false_joins": {"where": "Fig. 7", "value": 7, "text": "7 false joins corrected by set E's splits"},
    "fig8": {"where": "Fig. 8", "value": 0.002, "text": "alpha ~ 0.002 is a good trade-off (eps = 0.01)"},
    "fig9": {"where": "Fig. 9", "value": (0.05, 0.15), "text": "good beta: 0.05 < beta < 0.15 (alpha = 0.002)"},
    "fig10_points": {"where": "Fig. 10", "value": 969, "text": "wall following, 969 points"},
    "fig10_coverage": {"where": "Fig. 10", "value": 62.0, "text": "62% coverage"},
    "fig10_primitives": {"where": "Fig. 10", "value": 42, "text": "42 primitives"},
    "explore_faster": {"where": "Sections 4.2.8 and 6", "value": "many times faster",
                       "text": "a controller that explores with the constraints should map accurately many times "
                               "faster than the random controller"},
    "grid_3dof_factor": {"where": "Section 1", "value": 36, "text": "10 degree steps: 36 x the memory of 2-D"},
    "room3dof_points_3d": {"where": "Section 5.3", "value": 500, "text": "3-D model after 500 points"},
    "room3dof_points_2d": {"where": "Section 5.3", "value": 350, "text": "complete 2-D model after 350 points"},
    "planning_facilitated": {"where": "Abstract, Section 1", "value": "facilitates path planning",
                             "text": "geometric maps are a compact alternative to grids which facilitates path "
                                     "planning"},
    "compact_real": {"where": "Section 1", "value": "much more compact",
                     "text": "geometric maps are a much more compact representation of the environment than grids "
                             "(on real laser logs)"},
    "planning_real": {"where": "Abstract, Section 1", "value": "facilitates path planning",
                      "text": "geometric maps are a compact alternative to grids which facilitates path planning "
                              "(on real laser logs)"},
    "planning_less_computation": {"where": "Section 6", "value": "considerably less memory",
                                  "text": "considerably less memory and hence less computation for path planning "
                                          "than a grid"},
}

#: The paper's settings (Section 4.2), the one place they are written: the defaults of the identifier
#: (``ConstraintIdentifier``), of a run (``RunSettings``) and of the command line.
DEFAULTS = {"alpha": PAPER["alpha"]["value"], "beta": PAPER["beta"]["value"], "eps": PAPER["eps"]["value"],
            "robot_radius": PAPER["robot_diameter"]["value"] / 2.0, "step": PAPER["step"]["value"]}

#: The primitive set and the operation set by degrees of freedom, side by side: the circular robot's (x, y) of
#: Section 4 (lines, arcs and cubics, Table 1's set E) and the car's (x, y, theta / 2) of Section 5 (planar
#: polygons, Table 2). The identifier, the runs, the command line and the interactive step read them here.
DIMENSION_DEFAULTS = {2: {"primitives": "lines+arcs+cubics", "operations": "E"},
                      3: {"primitives": "polygons", "operations": "table2"}}

#: The worlds of the paper's two maps (Figs. 3 and 4) and the prefix of their keys in ``PAPER``.
PAPER_MAPS = {"aaai1994": "aaai", "nmah": "nmah"}


def paper_map(environment: str) -> dict | None:
    """What the paper states of its map of ``environment``: figure, points, primitives, coverage [%], bytes (max).

    None for a world the paper has no map of.
    """
    prefix = PAPER_MAPS.get(environment)
    if prefix is None:
        return None
    return {"figure": PAPER[f"{prefix}_points"]["where"], "points": PAPER[f"{prefix}_points"]["value"],
            "primitives": PAPER[f"{prefix}_primitives"]["value"],
            "coverage_percent": PAPER[f"{prefix}_coverage"]["value"],
            "map_bytes_max": PAPER[f"{prefix}_bytes"]["max"]}
