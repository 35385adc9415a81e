"""Why our numbers differ: the ground-truth model, the optimiser's share and the coverage ceiling on the same points."""

from __future__ import annotations

from ..verdicts import range_text
from . import Study

__all__ = ["STUDY", "gap_anatomy_findings"]

NOTEBOOK = "gap_anatomy"


def gap_anatomy_findings(tables, points: int = 4000) -> list[str]:
    """MyST bullets of what the gap anatomy measured at ``points`` points, a world each (``gap_anatomy*.csv``).

    Per world, at the paper's alpha and at alpha = eps (the smallest and largest alpha of the table): the
    greedy's primitives beside the ground-truth model's of the same points, the greedy's f_err above or
    below that model's (the optimiser's share), and the coverage ceiling; then the density the ceiling
    needs to reach the paper's coverage (``gap_anatomy_density.csv``). Empty when the table is absent or
    has no row at ``points``.
    """
    table = tables(NOTEBOOK)
    if table is None:
        return []
    table = table[(table["points"] == points) & (table.get("refine", 0) == 0)]
    needed = tables("gap_anatomy_density")
    lines = []
    for world, rows in table.groupby("environment", sort=False):
        parts = []
        for alpha, label in ((rows["alpha"].min(), "the paper's alpha"), (rows["alpha"].max(), "alpha = eps")):
            for r in rows[rows["alpha"] == alpha].itertuples():
                excess = r.optimiser_excess_percent_mean
                parts.append(f"{r.contact_model} contacts at {label}: the greedy {r.primitives_mean:.0f} primitives, "
                             f"the ground-truth model {r.truth_primitives_mean:.0f}, the greedy's f_err "
                             f"{abs(excess):.0f}% {'above' if excess > 0 else 'below'} it")
        ceiling = rows["coverage_ceiling_percent_mean"].max()
        line = (f"- *{world}, {points} points:* " + "; ".join(parts)
                + f". The coverage these points allow (the [coverage ceiling](glossary.md#coverage-ceiling)) is at "
                  f"most {ceiling:.1f}%")
        if needed is not None and (needed["environment"] == world).any():
            n = needed[needed["environment"] == world]
            line += (f"; the paper's {n['paper_coverage_percent'].iloc[0]:g}% needs "
                     f"{range_text(n['points_per_metre_needed'], 1)} points per "
                     f"metre, where the paper reports it at {n['paper_points_per_metre'].iloc[0]:.1f}")
        lines.append(line + ".")
    return lines


STUDY = Study(name="gap_anatomy", title="Why our numbers differ: the anatomy of the gap", order=20,
              notebooks=(NOTEBOOK,))
