"""Beyond the paper: the paper's objective minimised further on the same points (cmaplib.method.refine)."""

from __future__ import annotations

from . import Study

__all__ = ["STUDY"]


def _finding(tables) -> str:
    table = tables("fig03_aaai_map")
    if table is None or "refine" not in table:
        return ""
    exact = table[(table["contact_model"] == "exact") & (table["alpha"] == table["alpha"].min())]
    greedy, refined = exact[exact["refine"] == 0], exact[exact["refine"] > 0]
    if greedy.empty or refined.empty:
        return ""
    g, r = greedy.iloc[0], refined.iloc[0]
    return (f"the paper's objective minimised further on the same points (aaai1994, exact contacts, alpha "
            f"{g['alpha']:g}): {g['primitives_mean']:.0f} primitives and {g['coverage_percent_mean']:.1f}% "
            f"coverage for the greedy, {r['primitives_mean']:.0f} and {r['coverage_percent_mean']:.1f}% refined "
            f"(f_err {g['f_err_mean']:.3f} to {r['f_err_mean']:.3f}); never above the greedy's f_err.")


def _doc_table(table) -> str:
    means = table.groupby(["environment", "contact_model", "alpha", "method"], sort=False).mean(numeric_only=True)
    lines = ["| world, contact, alpha | greedy m / f_err / coverage | refined m / f_err / coverage "
             "| ground truth m / f_err / coverage | refined points/s |", "|---|---|---|---|---|"]
    for world, contact, alpha in table.groupby(["environment", "contact_model", "alpha"]).groups:
        g, r = means.loc[(world, contact, alpha, "greedy")], means.loc[(world, contact, alpha, "refined")]
        cells = [f"{m.primitives:.0f} / {m.f_err:.3f} / {m.coverage_percent:.1f}%" for m in (g, r)]
        cells.append(f"{g.truth_primitives:.0f} / {g.truth_f_err:.3f} / {g.truth_coverage_percent:.1f}%")
        lines.append(f"| {world}, {contact}, {alpha:g} | {' | '.join(cells)} | {r.points_per_second:.0f} |")
    return "\n".join(lines)


STUDY = Study(name="refinement", title="Beyond the paper: refinement of the greedy's model", order=21.5,
              finding=_finding, doc_page="refinement",
              doc_tables={"refinement": ("refinement.md", "refine_goals.csv", _doc_table)})
