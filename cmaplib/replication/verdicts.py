"""What counts as reproduced, and why a number differs: the summary's rules, beside ``PAPER``.

Every number the paper states gets two verdicts, at the paper's alpha (0.002)
and at alpha = eps (0.01, the top of Eq. 8), and, where the paper-alpha
verdict is "differs", a cause from ``CAUSES`` decided from measurements of
the same runs (``cmaplib.evaluation.ground_truth``):

- ``objective``: the ground-truth model of the same points leaves pieces as
  single points: Eq. (3)-(4) itself prices them lower than one primitive;
- ``optimiser``: the greedy's f_err is more than ``OPTIMISER_TOLERANCE``
  above the ground-truth model's (a cheaper model of the same points exists);
- ``density``: the coverage ceiling is below the paper's value (the points
  do not reach enough of the constraints), or pieces of constraint received
  no point at all;
- ``reconstruction``: our world differs from the paper's (with the number);
- ``trace spacing`` (the exploring controller, beyond the paper): its goal
  is met at another of the spacings the exploration notebook compares
  (``exploration_spacing``), not at its default;
- ``not explained``: what the measured causes leave of the difference.

For a coverage the difference splits exactly into shares, paper - ours =
(paper - ceiling) [density] + (ceiling - ground truth) [objective] +
(ground truth - greedy) [optimiser]; for a count, ours - paper = (greedy -
ground truth) [optimiser] + (ground truth - pieces reached) [objective] +
(pieces reached - pieces) [density] + (pieces - paper) [reconstruction].
A share is a cause when its condition holds and it carries at least
``SHARE_OF_GAP`` of the difference, in the difference's direction; causes
are listed largest first; ``not explained`` is added when the causes found
carry less than half the difference. docs/decisions.md gives the reasons.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..paper import PAPER, paper_map
from .summaries import knee

__all__ = ["CAUSES", "TOLERANCES", "OPTIMISER_TOLERANCE", "SHARE_OF_GAP", "PAPER_ALPHA", "ALPHA_EPS",
           "count_verdict", "percent_verdict", "below_verdict", "range_verdict", "fig5_verdict", "fig6_verdict",
           "coverage_causes", "count_causes", "trend_cause", "describe_causes", "summary_table", "SUMMARY_COLUMNS",
           "real_building_verdict", "REAL_BUILDING_COVERAGE"]

#: The fixed list of causes, in the order the module docstring defines them.
CAUSES = ("objective", "optimiser", "density", "reconstruction", "trace spacing", "not explained")
#: The paper's alpha (Section 4.2) and alpha = eps (the top of Eq. 8, eps = 0.01).
PAPER_ALPHA, ALPHA_EPS = PAPER["alpha"]["value"], PAPER["eps"]["value"]
#: What counts as reproduced.
TOLERANCES = {
    "count": 0.25,  # a count within 25% of the paper's
    "percent": 2.0,  # a percentage within 2 points of the paper's
    "fig10_percent": 5.0,  # the wall follower's coverage: one path, within 5 points
    "fig5_arcs": 0.2,  # aaai1994, "little difference": arcs change the count by at most 20%, and not upwards
    "fig6_arcs": 0.1,  # nmah, "dramatically fewer": arcs remove at least 10%
    "fig6_cubics": 0.15,  # "cubics make little difference": within 15%
    "complete_coverage": 95.0,  # "a complete model": 95% coverage (the paper does not define it)
}
#: The greedy's f_err above the ground-truth model's by more than this share is the optimiser's.
OPTIMISER_TOLERANCE = 0.02
#: A share of the difference is a cause when it carries at least this much of it.
SHARE_OF_GAP = 0.1

#: The summary's columns.
SUMMARY_COLUMNS = ["where", "paper says", "paper", "ours (paper's alpha)", "ours (alpha = eps)", "notebook",
                   "verdict_paper_alpha", "verdict_alpha_eps", "cause", "why"]


#: The verdict of a row whose number rests on something the paper does not state (its own number beside).
NOT_COMPARABLE = "not comparable"


def _verdict(ok) -> str:
    return "reproduced" if ok else "differs"


def count_verdict(ours: float, paper: float, tolerance: float = TOLERANCES["count"]) -> str:
    """A count is reproduced within ``tolerance`` of the paper's, relatively."""
    return _verdict(abs(ours - paper) <= tolerance * paper)


def percent_verdict(ours: float, paper: float, tolerance: float = TOLERANCES["percent"]) -> str:
    """A percentage is reproduced within ``tolerance`` points of the paper's."""
    return _verdict(abs(ours - paper) <= tolerance)


def below_verdict(ours: float, limit: float) -> str:
    """A "less than" of the paper's is reproduced below its limit."""
    return _verdict(ours < limit)


def range_verdict(value: float, low: float, high: float) -> str:
    """A range of the paper's is reproduced when ``value`` lies in it (closed)."""
    return _verdict(low <= value <= high)


def fig5_verdict(lines: float, lines_arcs: float) -> str:
    """Fig. 5 (aaai1994): the primitive sets make little difference; arcs slightly fewer primitives."""
    return _verdict(lines_arcs <= lines and lines - lines_arcs <= TOLERANCES["fig5_arcs"] * lines)


def fig6_verdict(lines: float, lines_arcs: float, lines_arcs_cubics: float) -> str:
    """Fig. 6 (nmah): arcs dramatically fewer primitives; cubics make little difference."""
    return _verdict(lines_arcs < (1 - TOLERANCES["fig6_arcs"]) * lines
                    and abs(lines_arcs_cubics - lines_arcs) <= TOLERANCES["fig6_cubics"] * lines_arcs)


def _mean_of(row, key) -> float:
    """``key_mean`` of a summary row, or ``key`` of a run row."""
    value = row.get(f"{key}_mean", row.get(key))
    return float("nan") if value is None else float(value)


def _applied(shares, gap: float) -> list[tuple[str, float]]:
    """The shares that are causes (see the module docstring), largest first, with ``not explained`` if needed."""
    if not np.isfinite(gap) or gap == 0:
        return []
    found = [(name, size) for name, size, condition in shares
             if condition and np.isfinite(size) and size * np.sign(gap) >= SHARE_OF_GAP * abs(gap)]
    found.sort(key=lambda item: -abs(item[1]))
    carried = sum(size for _, size in found) * np.sign(gap)
    if carried < 0.5 * abs(gap):
        found.append(("not explained", float(gap - sum(size for _, size in found))))
    return found


def _optimiser_loses(row) -> bool:
    return _mean_of(row, "f_err") > (1 + OPTIMISER_TOLERANCE) * _mean_of(row, "truth_f_err")


def coverage_causes(paper: float, row) -> list[tuple[str, float]]:
    """The causes of ``paper - coverage`` and their shares [coverage points], largest first.

    ``row`` holds ``coverage_percent``, ``truth_coverage_percent``,
    ``coverage_ceiling_percent``, ``f_err``, ``truth_f_err`` and
    ``truth_single_points`` (means of a summary, ``_mean``, or one run's).
    """
    greedy, truth, ceiling = (_mean_of(row, k) for k in ("coverage_percent", "truth_coverage_percent",
                                                      "coverage_ceiling_percent"))
    shares = [("density", paper - ceiling, ceiling < paper),
              ("objective", ceiling - truth, _mean_of(row, "truth_single_points") > 0),
              ("optimiser", truth - greedy, _optimiser_loses(row))]
    return _applied(shares, paper - greedy)


def count_causes(paper: float, row) -> list[tuple[str, float]]:
    """The causes of ``primitives - paper`` and their shares [primitives], largest first.

    ``row`` holds ``primitives``, ``truth_primitives``, ``pieces_reached``,
    ``constraint_pieces``, ``f_err``, ``truth_f_err`` and ``truth_single_points``.
    """
    greedy, truth, reached, pieces = (_mean_of(row, k) for k in ("primitives", "truth_primitives", "pieces_reached",
                                                              "constraint_pieces"))
    shares = [("optimiser", greedy - truth, _optimiser_loses(row)),
              ("objective", truth - reached, _mean_of(row, "truth_single_points") > 0),
              ("density", reached - pieces, reached < pieces),
              ("reconstruction", pieces - paper, True)]
    return _applied(shares, greedy - paper)


def trend_cause(holds_for_ground_truth: bool) -> list[tuple[str, float]]:
    """A trend the greedy misses: the optimiser's if the ground-truth models of the same points show it,
    else the objective's."""
    return [("optimiser" if holds_for_ground_truth else "objective", float("nan"))]


def describe_causes(causes, unit: str = "") -> tuple[str, str]:
    """The ``cause`` cell (names, largest first) and a ``why`` text with each share."""
    names = "; ".join(name for name, _ in causes)
    shares = [f"{name} {size:+.1f}{unit}" for name, size in causes if np.isfinite(size)]
    return names, ", ".join(shares)


# -- the summary table -------------------------------------------------------------------------


class _Rows:
    """The summary's rows as they are added."""

    def __init__(self):
        self.rows = []

    def add(self, key, ours, ours_eps, notebook, verdict, verdict_eps, causes=(), why="", unit="", explains=None):
        """One row; ``causes`` explain the ``explains`` verdict (the paper alpha's unless given)."""
        paper = PAPER[key]
        cause, shares = describe_causes(causes, unit) if (explains or verdict) == "differs" else ("", "")
        self.rows.append({
            "where": paper["where"], "paper says": paper["text"],
            "paper": paper.get("value", f"< {paper['max']}" if "max" in paper else ""),
            "ours (paper's alpha)": ours, "ours (alpha = eps)": ours_eps, "notebook": notebook,
            "verdict_paper_alpha": verdict, "verdict_alpha_eps": verdict_eps, "cause": cause,
            "why": "; ".join(t for t in (shares, why) if t),
        })


def _rows_at(table: pd.DataFrame, alpha: float, **where) -> pd.DataFrame:
    """The rows of ``table`` at ``alpha`` (to rounding) whose columns hold the values of ``where``."""
    mask = np.isclose(table["alpha"], alpha)
    for column, value in where.items():
        mask &= table[column] == value
    return table[mask]


def _row_at(table, alpha, **where):
    """The first of :func:`_rows_at` as a dict; None when there is none."""
    part = _rows_at(table, alpha, **where)
    return None if part.empty else part.iloc[0].to_dict()


def _mean_std_text(row, key, digits=0):
    """``mean ± std`` of ``key`` in a summary row, to ``digits`` decimals."""
    return f"{_mean_of(row, key):.{digits}f} ± {row.get(f'{key}_std', 0.0):.{digits}f}"


def _map_rows(rows: _Rows, table: pd.DataFrame, environment: str, notebook: str) -> None:
    """Figs. 3 and 4: primitives, coverage and bytes per contact model at both alphas."""
    paper = paper_map(environment)
    prefix = {"aaai1994": "aaai", "nmah": "nmah"}[environment]
    table = _greedy(table)
    for contact_model in table["contact_model"].unique():
        low = _row_at(table, PAPER_ALPHA, contact_model=contact_model)
        high = _row_at(table, ALPHA_EPS, contact_model=contact_model)
        if low is None:
            continue
        label = f" ({contact_model})"

        def eps_text(f, high=high, label=label):
            return f(high) + label if high is not None else "not measured"

        def verdict_eps(v, high=high):
            return v(high) if high is not None else "not measured"

        count = count_causes(paper["primitives"], low)
        rows.add(f"{prefix}_primitives", _mean_std_text(low, "primitives") + label,
                 eps_text(lambda r: _mean_std_text(r, "primitives")),
                 notebook, count_verdict(_mean_of(low, "primitives"), paper["primitives"]),
                 verdict_eps(lambda r: count_verdict(_mean_of(r, "primitives"), paper["primitives"])), count,
                 _ground_truth_text(low), " primitives")
        rows.add(f"{prefix}_coverage", _mean_std_text(low, "coverage_percent", 1) + label,
                 eps_text(lambda r: _mean_std_text(r, "coverage_percent", 1)), notebook,
                 percent_verdict(_mean_of(low, "coverage_percent"), paper["coverage_percent"]),
                 verdict_eps(lambda r: percent_verdict(_mean_of(r, "coverage_percent"), paper["coverage_percent"])),
                 coverage_causes(paper["coverage_percent"], low), _ground_truth_text(low), " points")
        rows.add(f"{prefix}_bytes", f"{_mean_of(low, 'map_kB'):.1f} kB{label}",
                 eps_text(lambda r: f"{_mean_of(r, 'map_kB'):.1f} kB"), notebook,
                 below_verdict(1000 * _mean_of(low, "map_kB"), paper["map_bytes_max"]),
                 verdict_eps(lambda r: below_verdict(1000 * _mean_of(r, "map_kB"), paper["map_bytes_max"])), count,
                 "the bytes follow the primitives (48, 56, 72 a primitive): the primitives' causes", " primitives")


def _ground_truth_text(row) -> str:
    return (f"ground-truth model {_mean_of(row, 'truth_primitives'):.0f} primitives, "
            f"f_err {_mean_of(row, 'truth_f_err'):.3f} "
            f"(greedy {_mean_of(row, 'f_err'):.3f}), coverage {_mean_of(row, 'truth_coverage_percent'):.1f}%, ceiling "
            f"{_mean_of(row, 'coverage_ceiling_percent'):.1f}%, {_mean_of(row, 'pieces_reached'):.0f} of "
            f"{_mean_of(row, 'constraint_pieces'):.0f} pieces reached")


def _last_checkpoint(table: pd.DataFrame) -> pd.DataFrame:
    """The rows at each environment's last checkpoint (its most points)."""
    return table[table["points"] == table.groupby("environment")["points"].transform("max")]


def _primitive_set_rows(rows: _Rows, table: pd.DataFrame) -> None:
    """Figs. 5 and 6: the primitive-set trends at the last checkpoint, both alphas (the greedy's rows)."""
    final = _last_checkpoint(_greedy(table))

    def counts(environment, alpha, column="primitives_mean"):
        part = _rows_at(final, alpha, environment=environment).set_index("primitive_set")
        return [part.loc[s, column] if s in part.index else np.nan
                for s in ("lines", "lines+arcs", "lines+arcs+cubics")]

    for key, environment, rule in [("fig5", "aaai1994", lambda c: fig5_verdict(c[0], c[1])),
                                   ("fig6", "nmah", lambda c: fig6_verdict(*c))]:
        if environment not in set(final["environment"]):
            continue
        text = lambda c: f"lines {c[0]:.0f}, +arcs {c[1]:.0f}, +cubics {c[2]:.0f} primitives"  # noqa: E731
        low, high = counts(environment, PAPER_ALPHA), counts(environment, ALPHA_EPS)
        truth = counts(environment, PAPER_ALPHA, "truth_primitives_mean")
        verdict = rule(low)
        rows.add(key, text(low), text(high) if np.isfinite(high).all() else "not measured", "fig05_06_primitive_sets",
                 verdict, rule(high) if np.isfinite(high).all() else "not measured",
                 trend_cause(rule(truth) == "reproduced"),
                 f"the same rule on the ground-truth models of the same points: {text(truth)}, {rule(truth)}")


def _greedy(table: pd.DataFrame) -> pd.DataFrame:
    """The rows of the paper's method: the verdicts are its (refined rows, beyond the paper, stand beside them)."""
    return table[table["refine"] == 0] if "refine" in table else table


def _operation_set_rows(rows: _Rows, table: pd.DataFrame) -> None:
    table = _greedy(table)
    paper = PAPER["fig7_coverage_DE"]["value"]
    for key in ("D", "E"):
        low, high = _row_at(table, PAPER_ALPHA, operation_set=key), _row_at(table, ALPHA_EPS, operation_set=key)
        if low is None:
            continue
        rows.add("fig7_coverage_DE", f"set {key}: {_mean_std_text(low, 'coverage_percent', 1)}",
                 f"set {key}: {_mean_std_text(high, 'coverage_percent', 1)}" if high else "not measured",
                 "fig07_operation_sets",
                 percent_verdict(_mean_of(low, "coverage_percent"), paper),
                 percent_verdict(_mean_of(high, "coverage_percent"), paper) if high else "not measured",
                 coverage_causes(paper, low), _ground_truth_text(low), " points")
    low, high = _row_at(table, PAPER_ALPHA, operation_set="E"), _row_at(table, ALPHA_EPS, operation_set="E")
    if low is not None:
        text = lambda r: (f"set E: {_mean_of(r, 'forced_splits'):.1f} forced splits, "  # noqa: E731
                          f"{_mean_of(r, 'false_joins'):.1f} false joins left")
        rows.add("fig7_false_joins", text(low), text(high) if high else "not measured", "fig07_operation_sets",
                 "differs", "differs", [("not explained", float("nan"))],
                 "a different count: the paper's 7 is one run's corrected joins; we count forced splits and the "
                 "false joins left (a primitive farther than 3 eps from every constraint)")


def _alpha_rows(rows: _Rows, study: pd.DataFrame, sweep: pd.DataFrame | None) -> None:
    """Fig. 8 and Eq. (8): where the trade-off turns, for each contact model."""
    eps = PAPER["eps"]["value"]
    low_eq8, high_eq8 = PAPER["alpha_range"]["value"]
    for _, r in study.iterrows():
        contact_model = r["contact_model"]
        verdict = _verdict(bool(r["paper_alpha_at_or_above_knee"]))
        causes, why = [("not explained", float("nan"))], ""
        if sweep is not None and "truth_coverage_percent_mean" in sweep:
            part = sweep[sweep["contact_model"] == contact_model]
            truth_knee = knee(part["alpha"], part["truth_coverage_percent_mean"])
            causes = trend_cause(PAPER_ALPHA >= truth_knee)
            at = part[np.isclose(part["alpha"], PAPER_ALPHA)]
            single = float(at["truth_single_points_mean"].iloc[0]) if len(at) else float("nan")
            why = (f"the ground-truth models' coverage turns at alpha = {truth_knee:g}; at 0.002 they leave "
                   f"{single:.0f} points single (mean over seeds)")
        rows.add("fig8", f"knee at alpha = {r['knee_alpha']:g} ({contact_model}); "
                 f"rule: alpha = {r['alpha_rule_mean']:.4f}, coverage {r['coverage_with_rule']:.1f}% "
                 f"vs {r['coverage_at_0.002']:.1f}% at 0.002",
                 f"alpha = eps {'at or above' if eps >= r['knee_alpha'] else 'below'} the knee ({contact_model})",
                 "fig08_alpha", verdict, _verdict(eps >= r["knee_alpha"]), causes, why)
        in_range = _verdict(low_eq8 * eps <= r["knee_alpha"] <= high_eq8 * eps)
        knee_text = f"knee {r['knee_alpha']:g} ({contact_model})"
        rows.add("alpha_range", knee_text, knee_text, "fig08_alpha", in_range, in_range, causes, why)


def _beta_rows(rows: _Rows, table: pd.DataFrame) -> None:
    low_beta, high_beta = PAPER["fig9"]["value"]

    def best(alpha, column="coverage_percent_mean"):
        part = _rows_at(table, alpha)
        return None if part.empty else float(part.loc[part[column].idxmax(), "beta"])

    low, high, truth = best(PAPER_ALPHA), best(ALPHA_EPS), best(PAPER_ALPHA, "truth_coverage_percent_mean")
    if low is None:
        return
    rows.add("fig9", f"best coverage at beta = {low:g}",
             f"best coverage at beta = {high:g}" if high else "not measured",
             "fig09_beta", range_verdict(low, low_beta, high_beta),
             range_verdict(high, low_beta, high_beta) if high else "not measured",
             trend_cause(low_beta <= truth <= high_beta),
             f"the ground-truth models' coverage is best at beta = {truth:g}")


def _wall_rows(rows: _Rows, table: pd.DataFrame) -> None:
    points = PAPER["fig10_points"]["value"]
    at = table[table["points"] == table.loc[(table["points"] - points).abs().idxmin(), "points"]]
    for key, metric, verdict, causes, unit in [
            ("fig10_coverage", "coverage_percent",
             lambda r: percent_verdict(_mean_of(r, "coverage_percent"), 62.0, TOLERANCES["fig10_percent"]),
             lambda r: coverage_causes(PAPER["fig10_coverage"]["value"], r), " points"),
            ("fig10_primitives", "primitives", lambda r: count_verdict(_mean_of(r, "primitives"), 42),
             lambda r: count_causes(PAPER["fig10_primitives"]["value"], r), " primitives")]:
        spacing = at["wall_spacing"].max()
        low, high = _row_at(at, PAPER_ALPHA, wall_spacing=spacing), _row_at(at, ALPHA_EPS, wall_spacing=spacing)
        if low is None:
            continue
        digits = 1 if metric == "coverage_percent" else 0

        def text(r, metric=metric, digits=digits, spacing=spacing):
            return f"{_mean_std_text(r, metric, digits)} at {int(r['points'])} points (contacts every {spacing:g} m)"
        rows.add(key, text(low), text(high) if high else "not measured", "fig10_wall_following", verdict(low),
                 verdict(high) if high else "not measured", causes(low), _ground_truth_text(low), unit)


def _three_dof_rows(rows: _Rows, compare: pd.DataFrame, curves: pd.DataFrame | None) -> None:
    done_col = [c for c in compare.columns if c.startswith("ours: points to")][0]
    goal = PAPER["room3dof_points_2d"]["value"]
    two = compare[compare["configuration"].str.startswith("2-D")]
    for contact_model in ("stepping", "exact"):
        pair = {alpha: two[two["configuration"].str.contains(f"{contact_model} contact, alpha {alpha:g}", regex=False)]
                for alpha in (PAPER_ALPHA, ALPHA_EPS)}
        if pair[PAPER_ALPHA].empty:
            continue
        def text(r):
            done = f"{int(r[done_col])} points" if pd.notna(r[done_col]) else "not complete"
            return (f"{r['configuration']}: {done} ({done_col[len('ours: points to '):]}); "
                    f"{r['coverage_percent']:.1f}% at {int(r['ours: at points'])}")

        def verdict(r):
            return _verdict(pd.notna(r[done_col]) and r[done_col] <= goal)
        low = pair[PAPER_ALPHA].iloc[0]
        high = pair[ALPHA_EPS].iloc[0] if not pair[ALPHA_EPS].empty else None
        causes, why = _curve_causes(curves, low["configuration"], goal)
        rows.add("room3dof_points_2d", text(low), text(high) if high is not None else "not measured",
                 "fig11_12_three_dof", verdict(low), verdict(high) if high is not None else "not measured",
                 causes, why, " points")
    three = compare[compare["configuration"].str.startswith("3-D")]
    goal_3d = PAPER["room3dof_points_3d"]["value"]
    for _, r in three.iterrows():
        ok = _verdict(r["coverage_percent"] >= TOLERANCES["complete_coverage"])
        paper_alpha = f"alpha {PAPER_ALPHA:g}," in r["configuration"]
        text = (f"{r['configuration']}: {r['primitives']:.0f} polygons, {r['coverage_percent']:.1f}% coverage, "
                f"{r['precision_percent']:.1f}% precision at {int(r['ours: at points'])}")
        causes, why = _curve_causes(curves, r["configuration"], goal_3d)
        rows.add("room3dof_points_3d", text if paper_alpha else "not measured", "not measured" if paper_alpha else text,
                 "fig11_12_three_dof", ok if paper_alpha else "not measured", "not measured" if paper_alpha else ok,
                 causes, why, " points", explains=ok)  # (a configuration runs at one alpha: its causes are its own)


def _curve_causes(curves: pd.DataFrame | None, configuration: str, points: int):
    """The coverage causes of a Section 5.3 configuration at the checkpoint nearest ``points``, and their text."""
    if curves is None:
        return [("not explained", float("nan"))], ""
    run = curves[curves["configuration"] == configuration]
    run = run.loc[(run["points"] - points).abs().sort_values().index[:1]]
    if not len(run) or "truth_coverage_percent_mean" not in run or run["truth_coverage_percent_mean"].isna().all():
        return [("not explained", float("nan"))], ""
    row = run.iloc[0].to_dict()
    joins = f", {_mean_of(row, 'false_joins'):.0f} false joins" if np.isfinite(_mean_of(row, "false_joins")) else ""
    return (coverage_causes(TOLERANCES["complete_coverage"], row),
            _ground_truth_text(row) + joins + f" at {int(row['points'])} points")


def _exploration_rows(rows: _Rows, table: pd.DataFrame, spacing: pd.DataFrame | None = None) -> None:
    for _, r in table.iterrows():
        if r["bound"] == "unreached":
            ours = (f"{r['world']}: neither reaches {r['goal']:.0f}% in its budget; final coverage explore "
                    f"{r['explore_final_coverage_mean']:.1f}% at {r['explore_points_mean']:.0f} points, random "
                    f"{r['random_final_coverage_mean']:.1f}% at {r['random_points_mean']:.0f}, {int(r['seeds'])} seeds")
        else:
            ours = (f"{r['world']}: {r['bound']} {r['points_ratio_mean']:.1f}x fewer points "
                    f"(min {r['points_ratio_min']:.1f}), "
                    f"{r['bound']} {r['travelled_ratio_mean']:.1f}x less distance, to {r['goal']:.0f}% coverage, "
                    f"{int(r['seeds'])} seeds")
        causes, why = [("not explained", float("nan"))], \
            "the exploring controller does not reach the goal, or not 3x sooner, on every seed"
        others = None if spacing is None else spacing[(spacing["world"] == r["world"]) & spacing["goal_met"]]
        if not r["goal_met"] and others is not None and len(others):
            other = others.iloc[0]
            causes = [("trace spacing", float("nan"))]
            why += (f"; with contacts at most {other['trace_spacing']:g} robot radii apart (not its default, for real "
                    f"buildings' doors) it is met: {other['points_ratio_mean']:.1f}x fewer points (min "
                    f"{other['points_ratio_min']:.1f}), {other['travelled_ratio_mean']:.1f}x less distance "
                    "(exploration_spacing)")
        rows.add("explore_faster", ours, "not measured", "exploration", _verdict(bool(r["goal_met"])), "not measured",
                 causes, why)


def _planning_rows(rows: _Rows, table: pd.DataFrame) -> None:
    """Beyond the paper's figures: its planning claims, on the maps of ``planning`` (the default planner's rows)."""
    ours = table[table["planner"].str.startswith("map + discs")]
    text, verdicts = {}, {}
    for alpha, at in ((PAPER_ALPHA, "paper"), (ALPHA_EPS, "eps")):
        maps = ours[np.isclose(ours["alpha"], alpha)]
        if not len(maps):
            text[at], verdicts[at] = ("not measured", "not measured"), ("not measured", "not measured")
            continue
        valid, over = maps["valid_within_eps_percent"].min(), maps["length_over_optimum"].max()
        faster, smaller = maps["grid5_query_over_this"].min(), maps["grid5_bytes_over_this"].min()
        text[at] = (f"valid (within eps) {valid:.0f}-{maps['valid_within_eps_percent'].max():.0f}% of paths, length "
                    f"<= {over:.3f} x the optimum, on maps of {maps['coverage_percent'].min():.0f}-"
                    f"{maps['coverage_percent'].max():.0f}% coverage",
                    f"A* on the 5 cm grid over ours: query time {faster:.1f}-{maps['grid5_query_over_this'].max():.1f}"
                    f" x, bytes {smaller:.1f}-{maps['grid5_bytes_over_this'].max():.1f} x (the map and its graph)")
        verdicts[at] = (_verdict(valid >= 99 and over <= 1.02), _verdict(faster >= 1 and smaller >= 1))
    why = ("paths through the map's gaps (coverage below 100%) and cut corners leave the true free space: the "
           "planner takes the map's primitives, and the discs behind them, for all the constraints")
    rows.add("planning_facilitated", text["paper"][0], text["eps"][0], "planning", verdicts["paper"][0],
             verdicts["eps"][0], [("density", float("nan"))], why,
             explains="differs" if "differs" in (verdicts["paper"][0], verdicts["eps"][0]) else None)
    rows.add("planning_less_computation", text["paper"][1], text["eps"][1], "planning", verdicts["paper"][1],
             verdicts["eps"][1], [("not explained", float("nan"))],
             "the map with its graph and its crossing test's grid of edges outweighs the 5 cm grid where the map "
             "holds many primitives (the paper's alpha on random contacts; Willow's map, planning.csv)",
             explains="differs" if "differs" in (verdicts["paper"][1], verdicts["eps"][1]) else None)


def summary_table(tables_dir) -> pd.DataFrame:
    """Every number the paper states beside ours, with both verdicts and the measured causes.

    Reads the tables the notebooks wrote into ``tables_dir``; a table that is
    missing leaves its rows out.
    """
    from ..method.model import n_combinations
    from ..method.primitives import ArcSegment, CubicSegment, LineSegment

    tables_dir = Path(tables_dir)

    def load(name):
        path = tables_dir / f"{name}.csv"
        return pd.read_csv(path) if path.exists() else None

    rows = _Rows()
    n20 = f"{n_combinations(20):.3e}"
    rows.add("n_combinations_20", n20, n20, "tests/test_model.py", _verdict(n20.startswith("3.23")),
             _verdict(n20.startswith("3.23")))
    for key, cls in [("bytes_line", LineSegment), ("bytes_arc", ArcSegment), ("bytes_cubic", CubicSegment)]:
        primitive = cls.from_points([[0, 0], [1, 0.2], [2, 0]])
        text = f"{primitive.paper_nbytes} (paper's accounting); {primitive.nbytes} ours"
        verdict = _verdict(primitive.paper_nbytes == PAPER[key]["value"])
        rows.add(key, text, text, "cmaplib.method.model.map_bytes", verdict, verdict)
    environments = load("environments")
    if environments is not None:
        for key, name in [("aaai_samples", "aaai1994"), ("nmah_samples", "nmah")]:
            row = environments[environments["environment"] == name].iloc[0]
            length, samples = float(row["constraint_length_m"]), int(row["coverage_samples"])
            spacing, matching = length / samples, length / PAPER[key]["value"]  # (the paper gives no spacing)
            rows.add(key, samples, samples, "environments", NOT_COMPARABLE, NOT_COMPARABLE, (),
                     f"the paper does not give its samples' spacing; ours is {spacing:.2f} m along our {name}'s "
                     f"{length:.1f} m of constraints, and {PAPER[key]['value']} samples would "
                     f"mean one every {matching:.2f} m")
    for environment, notebook in [("aaai1994", "fig03_aaai_map"), ("nmah", "fig04_museum_map")]:
        table = load(notebook)
        if table is not None:
            _map_rows(rows, table, environment, notebook)
    for name, build in [("fig05_06_primitive_sets", _primitive_set_rows), ("fig07_operation_sets", _operation_set_rows),
                        ("fig09_beta", _beta_rows), ("fig10_wall_following", _wall_rows)]:
        table = load(name)
        if table is not None:
            build(rows, table)
    study = load("fig08_alpha_study")
    if study is not None:
        _alpha_rows(rows, study, load("fig08_alpha"))
    if load("memory") is not None:
        rows.add("grid_3dof_factor", "36 x (computed the same way: 360 / 10 orientation cells)", "the same", "memory",
                 "reproduced", "reproduced")
    compare = load("fig11_12_paper_comparison")
    if compare is not None:
        _three_dof_rows(rows, compare, load("fig11_12_three_dof"))
    exploration = load("exploration")
    if exploration is not None:  # beyond the paper: its "future work" controller
        _exploration_rows(rows, exploration, load("exploration_spacing"))
    planning = load("planning")
    if planning is not None:  # beyond the paper's figures: its motivation
        _planning_rows(rows, planning)
    return pd.DataFrame(rows.rows, columns=SUMMARY_COLUMNS)


#: The coverage [%] at which a real building's map is compared with its grid (the claim of Section 1).
REAL_BUILDING_COVERAGE = 90.0


def real_building_verdict(bytes_table: pd.DataFrame, grids: pd.DataFrame, source: str,
                          coverage: float = REAL_BUILDING_COVERAGE) -> str:
    """Whether a geometric map of a real building is smaller than its occupancy grid (the paper's Section 1).

    The smallest map (compact encoding) of the settings that reach
    ``coverage``; when none does, the most covering one, scaled to every
    constraint at its own bytes per covered sample (an estimate). Against the
    5 cm grid: the claim holds against the compressed grid when the map is
    no larger than its PNG, against an uncompressed grid when no larger than
    one bit a cell, and not at all otherwise.

    Parameters
    ----------
    bytes_table : DataFrame
        One row per setting (its name the index): ``points``,
        ``coverage_percent``, ``map_bytes``, ``map_bytes_compact``
        (:func:`cmaplib.replication.real_buildings.bytes_table`).
    grids : DataFrame
        ``resolution_m`` (0.1 and 0.05), ``png_bytes``, ``bits_bytes``, ``bytes``
        (:func:`cmaplib.evaluation.quality.occupancy_grid_storage`).
    source : str
        The building, for the sentence.
    """
    by_resolution = grids.set_index("resolution_m")
    five, ten = by_resolution.loc[0.05], by_resolution.loc[0.1]
    covering = bytes_table[bytes_table["coverage_percent"] >= coverage]
    reached = len(covering) > 0
    best = (covering.sort_values("map_bytes_compact").iloc[[0]] if reached
            else bytes_table.sort_values("coverage_percent").iloc[[-1]])
    name, row = best.index[0], best.iloc[0]
    # a map short of full coverage, scaled to all the constraints at its own bytes per covered sample (an estimate)
    full = row["map_bytes_compact"] / (row["coverage_percent"] / 100.0)
    grids_text = (f"the 5 cm grid takes {five['png_bytes']:.0f} bytes as a PNG, {five['bits_bytes']:.0f} at one bit "
                  f"a cell and {five['bytes']:.0f} at one byte ({ten['png_bytes']:.0f}, {ten['bits_bytes']:.0f} and "
                  f"{ten['bytes']:.0f} at 10 cm)")
    verdict = (f"{source}: " + (f"the smallest map at >= {coverage:g}% coverage" if reached
                                else f"no setting reached {coverage:g}% coverage; the most covering")
               + f" is {name}: {row['map_bytes_compact']:.0f} bytes (compact encoding; {row['map_bytes']:.0f} in the "
               f"paper's accounting) at {row['coverage_percent']:.1f}% coverage after {row['points']:.0f} points; "
               f"{grids_text}. ")
    size = row["map_bytes_compact"] if reached else full
    if not reached:
        verdict += f"Scaled to every constraint at its bytes per covered sample, about {full:.0f} bytes (an estimate). "
    if size <= five["png_bytes"]:
        verdict += "The claim holds against the compressed grid too: the map is no larger than the 5 cm grid's PNG."
    elif size <= five["bits_bytes"]:
        verdict += ("The claim holds against an uncompressed grid, not against its PNG: a compressed grid of a real "
                    "building is smaller than its geometric map" + ("." if reached else " would be."))
    else:
        verdict += "The claim does not hold here: the grid is smaller, even uncompressed."
    return verdict
