"""What counts as reproduced: every verdict rule as data, the one source the code and the docs read.

A claim of the paper is judged by one rule of :data:`RULES`: what is compared,
the tolerance, and why that tolerance. The summary notebook writes the table
(:func:`rules_table`) to ``results/tables/rules.csv``; the docs page of the
rules and the site's claim pages are generated from it, so that a rule is
written once. Each verdict function below reads its tolerance from its rule.

Claims are judged on one main setting, :data:`MAIN_CONTACT_MODEL`: the
paper simulates "the robot motion in steps of 0.01 m and, hence, the robot
positioning error is eps = 0.01 m" (Section 4.2), which is the stepping
contact model (the last free step before the wall, 0 to 1 cm off the
constraint). The other contact models are a sensitivity, beside it.

>>> rule("count").tolerance
0.25
>>> count_verdict(246, 197), count_verdict(247, 197)
('reproduced', 'differs')
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

__all__ = ["Rule", "RULES", "rule", "rules_table", "MAIN_CONTACT_MODEL", "MAIN_CONTACT_REASON", "CONTACT_MODELS",
           "REPRODUCED", "DIFFERS", "NOT_MEASURED", "NOT_COMPARABLE", "VERDICTS", "verdict", "count_verdict",
           "percent_verdict", "below_verdict", "range_verdict", "at_least_verdict", "fig5_verdict", "fig6_verdict"]

REPRODUCED, DIFFERS, NOT_MEASURED, NOT_COMPARABLE = "reproduced", "differs", "not measured", "not comparable"
#: The verdicts, in the order the report counts them.
VERDICTS = (REPRODUCED, DIFFERS, NOT_COMPARABLE, NOT_MEASURED)

#: The contact model every claim is judged on, and why.
MAIN_CONTACT_MODEL = "stepping"
MAIN_CONTACT_REASON = ("the paper simulates the robot's motion in steps of 0.01 m and takes eps = 0.01 m from it "
                       "(Section 4.2): the constrained point is the last free step, 0 to 1 cm off the constraint")
#: The contact models, main first (the glossary defines each).
CONTACT_MODELS = ("stepping", "half_step", "exact")


@dataclass(frozen=True)
class Rule:
    """One verdict rule: its name, what it compares, its tolerance and why that tolerance.

    Attributes
    ----------
    name : str
        How a claim names it.
    compares : str
        What is compared, in words.
    tolerance : float or None
        The rule's number (None when the rule has none).
    unit : str
        The tolerance's unit.
    why : str
        Why that tolerance.
    """

    name: str
    compares: str
    tolerance: float | None
    unit: str
    why: str


#: Every rule, in the order the docs list them.
RULES = (
    Rule("count", "a count (primitives, polygons) against the paper's, relatively", 0.25, "of the paper's count",
         "our worlds are redrawn from the paper's figures and our seeds are not its seeds: the spread of the counts "
         "over seeds is 1-23% of the mean (Figs. 3-4), so a quarter separates a different regime from noise"),
    Rule("percent", "a coverage against the paper's", 2.0, "percentage points",
         "the spread of coverage over seeds is 1-7 points on our maps (Figs. 3-4); 2 points of coverage are 7 m of "
         "aaai1994's 346 m of constraints, about one wall"),
    Rule("wall follower percent", "the wall follower's coverage against the paper's 62%", 5.0, "percentage points",
         "one deterministic path over a redrawn world: a wall a few metres long moves it by several points"),
    Rule("below", "a size the paper bounds (\"less than 14k\") against the bound", None, "",
         "the paper states a bound, not a value: ours must be below it"),
    Rule("range", "a value against the paper's range (closed)", None, "",
         "the paper states a range: ours must lie in it"),
    Rule("little difference", "Fig. 5: the primitives with arcs against lines only", 0.20, "of lines only",
         "\"little difference\" and \"slightly decrease\": arcs must not add primitives and remove at most a fifth"),
    Rule("dramatic difference", "Fig. 6: the primitives with arcs against lines only, and with cubics against "
         "lines and arcs", 0.10, "removed by arcs (cubics within 0.15)",
         "\"dramatically reducing\": arcs remove at least a tenth; \"little difference\" for cubics: within 15%"),
    Rule("complete", "a model's coverage against 'complete' (Section 5.3)", 95.0, "% coverage",
         "the paper does not define a complete model: 95% is our choice, stated so that a reader can apply "
         "another to the coverage the tables give"),
    Rule("knee", "Fig. 8: the paper's alpha against the knee of coverage over alpha (the smallest alpha whose "
         "coverage is 95% of the best)", 0.95, "of the best coverage",
         "below the knee the model fragments and coverage falls; a good trade-off is at or above it"),
    Rule("knee in Eq. (8)", "Eq. (8): the knee of coverage over alpha against 0.1 eps <= alpha <= eps", None, "",
         "the paper's range of good alpha: the knee must lie in it"),
    Rule("many times faster", "the exploring controller against the random one: the random controller's points "
         "to the goal coverage over the explorer's, on every seed and on both of the paper's worlds", 3.0,
         "times fewer points, at least, on every seed", "\"many times faster\": at least three times, everywhere"),
    Rule("facilitates planning", "paths planned on the map, checked against the true free space", 99.0,
         "% valid, length within 1.02 of the optimum",
         "a map that facilitates planning gives paths the robot can drive: all but one in a hundred, near-shortest"),
    Rule("considerably less memory", "the 5 cm occupancy grid's bytes over the map's with its planning graph", 2.0,
         "times, at least", "\"considerably less memory\": at most half the grid's"),
    Rule("without changing the results", "the range sensor's map against the bumper's, in the same world with the "
         "same settings, at the same number of constrained points and at the same distance travelled", 0.25,
         "of the bumper's primitives (coverage within 2 points)",
         "the results are Figs. 3-4's numbers: the same count rule and coverage rule as the paper's own claims"),
    Rule("another measure", "a number of the paper's that counts what our runs do not (one run's corrected false "
         "joins)", None, "", "not comparable: the row says what we count instead"),
    Rule("equal", "an arithmetic or accounting check against the paper's number", None, "",
         "the paper's number follows from its definitions: ours must be the same"),
)


def rule(name: str) -> Rule:
    """The rule called ``name``; a KeyError names the rules that exist."""
    for found in RULES:
        if found.name == name:
            return found
    raise KeyError(f"no verdict rule {name!r}; the rules: {', '.join(r.name for r in RULES)}")


def rules_table() -> pd.DataFrame:
    """:data:`RULES` as a table (``results/tables/rules.csv``): rule, compares, tolerance, unit, why."""
    return pd.DataFrame([{"rule": r.name, "compares": r.compares, "tolerance": r.tolerance, "unit": r.unit,
                          "why": r.why} for r in RULES])


def verdict(ok) -> str:
    """``reproduced`` when ``ok``, else ``differs``."""
    return REPRODUCED if ok else DIFFERS


def count_verdict(ours: float, paper: float, tolerance: float | None = None) -> str:
    """Rule ``count``: ours within the tolerance of the paper's count, relatively."""
    tolerance = rule("count").tolerance if tolerance is None else tolerance
    return verdict(abs(ours - paper) <= tolerance * paper)


def percent_verdict(ours: float, paper: float, tolerance: float | None = None) -> str:
    """Rule ``percent`` (or ``wall follower percent`` with its tolerance): within that many points."""
    tolerance = rule("percent").tolerance if tolerance is None else tolerance
    return verdict(abs(ours - paper) <= tolerance)


def below_verdict(ours: float, limit: float) -> str:
    """Rule ``below``: a "less than" of the paper's holds below its limit."""
    return verdict(ours < limit)


def range_verdict(value: float, low: float, high: float) -> str:
    """Rule ``range``: ``value`` in the closed range."""
    return verdict(low <= value <= high)


def at_least_verdict(value: float, name: str) -> str:
    """``value`` at least the tolerance of the rule ``name`` (``complete``, ``many times faster``, ...)."""
    return verdict(value >= rule(name).tolerance)


def fig5_verdict(lines: float, lines_arcs: float) -> str:
    """Rule ``little difference`` (Fig. 5): arcs do not add primitives and remove at most the tolerance."""
    return verdict(lines_arcs <= lines and lines - lines_arcs <= rule("little difference").tolerance * lines)


#: Fig. 6's second tolerance: cubics change the count by at most this share.
CUBICS_TOLERANCE = 0.15


def fig6_verdict(lines: float, lines_arcs: float, lines_arcs_cubics: float) -> str:
    """Rule ``dramatic difference`` (Fig. 6): arcs remove at least the tolerance; cubics within 15%."""
    return verdict(lines_arcs < (1 - rule("dramatic difference").tolerance) * lines
                   and abs(lines_arcs_cubics - lines_arcs) <= CUBICS_TOLERANCE * lines_arcs)
