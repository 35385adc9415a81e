"""Why a number differs from the paper's, measured: the causes of a difference and the claim rows.

A claim judged "differs" at the paper's alpha gets causes from ``CAUSES``,
decided from measurements of the same runs (``cmaplib.evaluation.ground_truth``):

- ``objective``: the ground-truth model of the same points leaves pieces as
  single points: Eq. (3)-(4) itself prices them lower than one primitive;
- ``optimiser``: the greedy's f_err is more than ``OPTIMISER_TOLERANCE``
  above the ground-truth model's (a cheaper model of the same points exists);
- ``density``: the coverage ceiling is below the paper's value (the points
  do not reach enough of the constraints), or pieces of constraint received
  no point at all;
- ``reconstruction``: our world differs from the paper's (with the number);
- ``trace spacing`` (the exploring controller, beyond the paper): its goal
  is met at another of the spacings the exploration notebook compares,
  not at its default;
- ``sensor`` (Section 2's range sensor): its points are not the bumper's:
  on the constraint rather than up to eps off it, and along the walls the
  laser sees rather than where the robot bumps;
- ``planning graph`` (planning, beyond the paper): the map's visibility
  graph, which planning on it needs, outweighs the map;
- ``registration`` (real laser logs, beyond the paper): the log's corrected
  poses see one wall a few centimetres apart from two places, so that a
  map within eps of the returns draws a second layer that later beams
  cross (the share of the false walls ending within 4 eps of a piece they
  cross, measured);
- ``unknown space`` (planning on a real log's map, beyond the paper): a map
  of constraints says nothing of the space no beam saw, which its planner
  takes for free and the log's grid does not (the share of the paths that
  only cross unknown cells, measured);
- ``not explained``: what the measured causes leave of the difference.

For a coverage the difference splits exactly into shares, paper - ours =
(paper - ceiling) [density] + (ceiling - best) [objective] + (best - greedy)
[optimiser], best the larger of the ground truth's coverage and the greedy's
(the ceiling bounds both, so the last two shares are never negative; the
first is negative where the points allow more than the paper's coverage); for a count, ours - paper = (greedy -
ground truth) [optimiser] + (ground truth - pieces reached) [objective] +
(pieces reached - pieces) [density] + (pieces - paper) [reconstruction].
A share is a cause when its condition holds and it carries at least
``SHARE_OF_GAP`` of the difference, in the difference's direction; causes
are listed largest first; ``not explained`` is added when the causes found
carry less than half the difference. What counts as reproduced is
:mod:`cmaplib.replication.rules`; docs/decisions.md gives the reasons.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..paper import PAPER
from .rules import CONTACT_MODELS, DIFFERS, MAIN_CONTACT_MODEL, NOT_MEASURED, verdict

__all__ = ["CAUSES", "OPTIMISER_TOLERANCE", "SHARE_OF_GAP", "PAPER_ALPHA", "ALPHA_EPS", "UNEXPLAINED", "ON_MEANS",
           "coverage_causes", "count_causes", "trend_cause", "describe_causes", "mean_of", "mean_std_text",
           "rows_at", "row_at", "range_text", "greedy_rows", "contact_models_of", "judged_models",
           "main_judged_on", "ground_truth_text", "claim_row", "check_row", "CLAIM_COLUMNS",
           "CHECK_COLUMNS", "real_building_verdict", "REAL_BUILDING_COVERAGE"]

#: The fixed list of causes, in the order the module docstring defines them.
CAUSES = ("objective", "optimiser", "density", "reconstruction", "trace spacing", "planning graph", "sensor",
          "registration", "unknown space", "not explained")
#: The paper's alpha (Section 4.2) and alpha = eps (the top of Eq. 8, eps = 0.01).
PAPER_ALPHA, ALPHA_EPS = PAPER["alpha"]["value"], PAPER["eps"]["value"]
#: The greedy's f_err above the ground-truth model's by more than this share is the optimiser's.
OPTIMISER_TOLERANCE = 0.02
#: A share of the difference is a cause when it carries at least this much of it.
SHARE_OF_GAP = 0.1
#: The *every seed* of a claim whose rule compares means over seeds (a trend), not each seed.
ON_MEANS = "the rule compares the means over seeds"
#: How the *why* of a claim whose only cause is ``not explained`` begins.
UNEXPLAINED = "unexplained: "

def mean_of(row, key) -> float:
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
    return mean_of(row, "f_err") > (1 + OPTIMISER_TOLERANCE) * mean_of(row, "truth_f_err")


def coverage_causes(paper: float, row) -> list[tuple[str, float]]:
    """The causes of ``paper - coverage`` and their shares [coverage points], largest first.

    ``row`` holds ``coverage_percent``, ``truth_coverage_percent``,
    ``coverage_ceiling_percent``, ``f_err``, ``truth_f_err`` and
    ``truth_single_points`` (means of a summary, ``_mean``, or one run's).
    """
    greedy, truth, ceiling = (mean_of(row, k) for k in ("coverage_percent", "truth_coverage_percent",
                                                      "coverage_ceiling_percent"))
    best = max(truth, greedy)  # (the greedy may cover more than the ground truth: then the optimiser's share is 0)
    shares = [("density", paper - ceiling, ceiling < paper),
              ("objective", ceiling - best, mean_of(row, "truth_single_points") > 0),
              ("optimiser", best - greedy, _optimiser_loses(row))]
    return _applied(shares, paper - greedy)


def count_causes(paper: float, row) -> list[tuple[str, float]]:
    """The causes of ``primitives - paper`` and their shares [primitives], largest first.

    ``row`` holds ``primitives``, ``truth_primitives``, ``pieces_reached``,
    ``constraint_pieces``, ``f_err``, ``truth_f_err`` and ``truth_single_points``.
    """
    greedy, truth, reached, pieces = (mean_of(row, k) for k in ("primitives", "truth_primitives", "pieces_reached",
                                                              "constraint_pieces"))
    shares = [("optimiser", greedy - truth, _optimiser_loses(row)),
              ("objective", truth - reached, mean_of(row, "truth_single_points") > 0),
              ("density", reached - pieces, reached < pieces),
              ("reconstruction", pieces - paper, True)]
    return _applied(shares, greedy - paper)


def trend_cause(holds_for_ground_truth: bool) -> list[tuple[str, float]]:
    """A trend the greedy misses: the optimiser's if the ground-truth models of the same points show it,
    else the objective's."""
    return [("optimiser" if holds_for_ground_truth else "objective", float("nan"))]


def describe_causes(causes, unit: str = "") -> tuple[str, str]:
    """The ``cause`` cell (names, largest first) and a ``why`` text with each share (a count's whole, a
    coverage's to one decimal)."""
    names = "; ".join(name for name, _ in causes)
    digits = 0 if unit.strip() == "primitives" else 1
    shares = [f"{name} {size:+.{digits}f}{unit}" for name, size in causes if np.isfinite(size)]
    return names, ", ".join(shares)


# -- the rows of the claims and checks tables ------------------------------------------------------

#: The claims table's columns (results/tables/summary.csv): one row per claim of the paper.
CLAIM_COLUMNS = ["claim", "where", "the paper says", "paper", "rule", "judged on", "ours at the paper's alpha",
                 "verdict at the paper's alpha", "ours at alpha = eps", "verdict at alpha = eps", "every seed",
                 "other settings", "cause", "why", "page"]
#: The checks table's columns (results/tables/checks.csv): arithmetic and accounting the paper states.
CHECK_COLUMNS = ["check", "where", "the paper says", "paper", "rule", "ours", "verdict", "why", "page"]


def _paper_value(key: str):
    paper = PAPER[key]
    if "value" in paper:
        return paper["value"]
    return f"< {paper['max']}" if "max" in paper else ""


def claim_row(key: str, rule: str, judged_on: str, page: str, ours, verdict_paper, ours_eps=None,
              verdict_eps=NOT_MEASURED, causes=(), why: str = "", unit: str = "", every_seed: str = "",
              others: str = "", explains: str | None = None) -> dict:
    """One claim of ``PAPER[key]`` judged by ``rule`` on ``judged_on``, with its causes where it differs.

    ``causes`` (name, share) explain the verdict ``explains`` (the paper alpha's unless given; a claim
    measured at alpha = eps only is explained there); their shares open the *why*, then ``why``. A claim
    whose only cause is ``not explained`` has a *why* beginning :data:`UNEXPLAINED`.
    """
    paper = PAPER[key]
    explained = (explains or verdict_paper) == DIFFERS
    cause, shares = describe_causes(causes, unit) if explained else ("", "")
    text = "; ".join(t for t in (shares, why) if t)
    if cause == "not explained" and not text.startswith(UNEXPLAINED):
        text = UNEXPLAINED + (text or "no measured cause accounts for the difference")
    return {"claim": key, "where": paper["where"], "the paper says": paper["text"], "paper": _paper_value(key),
            "rule": rule, "judged on": judged_on, "ours at the paper's alpha": ours,
            "verdict at the paper's alpha": verdict_paper,
            "ours at alpha = eps": NOT_MEASURED if ours_eps is None else ours_eps,
            "verdict at alpha = eps": verdict_eps, "every seed": every_seed, "other settings": others,
            "cause": cause, "why": text, "page": page}


def check_row(key: str, ours, ok, page: str, why: str = "", verdict_text: str | None = None) -> dict:
    """One arithmetic or accounting check of ``PAPER[key]`` (rule ``equal``, or the verdict given)."""
    paper = PAPER[key]
    return {"check": key, "where": paper["where"], "the paper says": paper["text"], "paper": _paper_value(key),
            "rule": "equal", "ours": ours, "verdict": verdict_text or verdict(ok), "why": why, "page": page}


def rows_at(table: pd.DataFrame, alpha: float, **where) -> pd.DataFrame:
    """The rows of ``table`` at ``alpha`` (to rounding) whose columns hold the values of ``where``."""
    mask = np.isclose(table["alpha"], alpha)
    for column, value in where.items():
        mask &= table[column] == value
    return table[mask]


def row_at(table, alpha, **where):
    """The first of :func:`rows_at` as a dict; None when there is none."""
    part = rows_at(table, alpha, **where)
    return None if part.empty else part.iloc[0].to_dict()


def mean_std_text(row, key, digits=0):
    """``mean ± std`` of ``key`` in a summary row, to ``digits`` decimals; the mean alone for one run."""
    if row.get("runs", 2) == 1 or f"{key}_std" not in row:
        return f"{mean_of(row, key):.{digits}f}"
    return f"{mean_of(row, key):.{digits}f} ± {row.get(f'{key}_std', 0.0):.{digits}f}"


def range_text(values, digits: int = 0, unit: str = "") -> str:
    """``low-high`` of ``values`` to ``digits`` decimals and ``unit``, or one number when the two round alike."""
    low, high = f"{float(np.min(values)):.{digits}f}", f"{float(np.max(values)):.{digits}f}"
    return f"{low}{unit}" if low == high else f"{low}-{high}{unit}"


def greedy_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The rows of the paper's method: the verdicts are its (refined rows, beyond the paper, stand beside them)."""
    return table[table["refine"] == 0] if "refine" in table else table


def main_judged_on(what: str) -> str:
    """The *judged on* of a claim measured on the main contact model: ``what`` after the model's name."""
    return f"{MAIN_CONTACT_MODEL} contacts, {what}"


def contact_models_of(table: pd.DataFrame) -> dict:
    """The rows of ``table`` by contact model, the main one first (``rules.CONTACT_MODELS`` order).

    A table without a ``contact_model`` column has no main model: an empty dict, and its claims are not judged.
    """
    if table is None or "contact_model" not in table:
        return {}
    present = set(table["contact_model"])
    return {m: table[table["contact_model"] == m] for m in CONTACT_MODELS if m in present}


def judged_models(table: pd.DataFrame | None) -> dict:
    """:func:`contact_models_of` ``table`` when the main contact model is among them, else ``{}``: a study
    judges its claims on the main model's rows, and a table that lacks them (absent, or run on another model
    only) gives no claim rows."""
    models = contact_models_of(table)
    return models if MAIN_CONTACT_MODEL in models else {}


def ground_truth_text(row) -> str:
    """The ground-truth model's numbers beside the greedy's, for a claim's *why*."""
    return (f"ground-truth model {mean_of(row, 'truth_primitives'):.0f} primitives, "
            f"f_err {mean_of(row, 'truth_f_err'):.3f} "
            f"(greedy {mean_of(row, 'f_err'):.3f}), coverage {mean_of(row, 'truth_coverage_percent'):.1f}%, ceiling "
            f"{mean_of(row, 'coverage_ceiling_percent'):.1f}%, {mean_of(row, 'pieces_reached'):.0f} of "
            f"{mean_of(row, 'constraint_pieces'):.0f} pieces reached")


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
