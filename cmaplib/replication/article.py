"""The report's words, generated from the claims, checks and rules tables: the abstract, the front page's
claims, the page of what does not reproduce, and the page of the rules.

Every number comes from ``summary.csv`` (the claims), ``checks.csv`` (the arithmetic) and ``rules.csv`` (the
rules); the studies' sentences come from their modules (:mod:`cmaplib.replication.studies`).
"""

from __future__ import annotations

import html

import pandas as pd

from .rules import DIFFERS, MAIN_CONTACT_MODEL, MAIN_CONTACT_REASON, NOT_COMPARABLE, NOT_MEASURED, REPRODUCED, VERDICTS

__all__ = ["ALPHAS", "verdict_counts", "abstract", "claims_section", "checks_section", "not_reproduced_page",
           "rules_page", "badge", "cell", "GLOSSARY"]

#: The claims table's verdict columns, and how the pages name each alpha.
ALPHAS = {"verdict at the paper's alpha": "at the paper's alpha (0.002)",
          "verdict at alpha = eps": "at alpha = eps (0.01)"}
OURS_LOW, VERDICT_LOW = "ours at the paper's alpha", "verdict at the paper's alpha"
#: The glossary page (docs/glossary.md) and its anchors, for the first use of each term.
GLOSSARY = "glossary.md"


def term(word: str, anchor: str | None = None) -> str:
    """``word`` linked to its glossary entry (MyST)."""
    return f"[{word}]({GLOSSARY}#{anchor or word.replace(' ', '-').replace('_', '-').lower()})"


def verdict_counts(summary: pd.DataFrame) -> dict:
    """For each alpha's verdict column, how many claims have each verdict of ``VERDICTS``."""
    return {column: {v: int((summary[column] == v).sum()) for v in VERDICTS} for column in ALPHAS}


def badge(verdict: str) -> str:
    """A verdict as a coloured badge (HTML)."""
    return f'<span class="verdict {verdict.replace(" ", "-")}">{html.escape(verdict)}</span>'


def cell(value, markup: bool = True) -> str:
    """A table cell: numbers to the digits that mean something, nothing for a missing value; escaped for HTML
    (``markup``) or plain markdown."""
    if value is None or (isinstance(value, float) and value != value):
        return ""
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = None
    if number is not None and number == number and not isinstance(value, bool):
        value = f"{int(number)}" if number.is_integer() and abs(number) < 1e7 else f"{number:.4g}"
    return html.escape(str(value)).replace("|", "&#124;") if markup else str(value).replace("|", "\\|")


def _names(rows: pd.DataFrame) -> str:
    return ", ".join(f"{r['where']} ({r['the paper says']})" for _, r in rows.iterrows())


def _counted(counts: dict) -> str:
    return ", ".join(f"{n} {v}" for v, n in counts.items() if n)


def _claims(n: int) -> str:
    return f"{n} claim" + ("" if n == 1 else "s")


def abstract(summary: pd.DataFrame, checks: pd.DataFrame | None, studies: list[tuple[str, str]]) -> str:
    """One paragraph a reader can quote: which claims hold and at which alpha, which do not and their first
    measured cause, the arithmetic, and the studies beyond the paper (``studies``: (title, page) each)."""
    counts = verdict_counts(summary)
    low, high = "verdict at the paper's alpha", "verdict at alpha = eps"
    held_low = summary[summary[low] == REPRODUCED]
    held_high_only = summary[(summary[high] == REPRODUCED) & (summary[low] != REPRODUCED)]
    differ = summary[(summary[low] == DIFFERS) & (summary[high] != REPRODUCED)]
    causes = differ["cause"].str.split("; ").str[0].value_counts()
    # (the claims measured at alpha = eps only, on real laser logs: not at the paper's alpha, whose eps is 0.01)
    differ_high_only = summary[(summary[low] == NOT_MEASURED) & (summary[high] == DIFFERS)]
    text = [f"We re-implemented the method of *Geometric Constraint Identification and Mapping for Mobile Robots* "
            f"and re-ran its experiments on our reconstructions of its worlds. Of its {_claims(len(summary))}, "
            f"judged on the {term(MAIN_CONTACT_MODEL)} contact model (the paper's robot moves in steps of 0.01 m), "
            f"{counts[low][REPRODUCED]} reproduce at the paper's alpha = 0.002 and {counts[high][REPRODUCED]} at "
            f"alpha = eps = 0.01, the top of its own Eq. (8)."]
    if len(held_low):
        text.append(f"At the paper's alpha: {_names(held_low)}.")
    if len(held_high_only):
        text.append(f"At alpha = eps only: {_names(held_high_only)}.")
    if len(differ):
        one = len(differ) == 1
        text.append(f"{_claims(len(differ))} {'differs' if one else 'differ'} at the paper's alpha and "
                    f"{'does' if one else 'do'} not reproduce at alpha = eps; the largest measured cause of each: "
                    + ", ".join(f"{term(c)} ({n})" for c, n in causes.items()) + ".")
    if len(differ_high_only):
        one = len(differ_high_only) == 1
        each = [f"{r['where']} ({r['the paper says']}), cause {term(r['cause'].split('; ')[0])}"
                for _, r in differ_high_only.iterrows()]
        text.append(f"{_claims(len(differ_high_only))}, measured at alpha = eps only, "
                    f"{'differs' if one else 'differ'}: " + "; ".join(each) + ".")
    if checks is not None and len(checks):
        counted = checks["verdict"].value_counts()
        text.append(f"Of the paper's {len(checks)} arithmetic and accounting statements: "
                    + ", ".join(f"{n} {'check' if v == REPRODUCED else v}" for v, n in counted.items()) + ".")
    if studies:
        text.append("Beyond the paper, where it names future work or its motivation: "
                    + "; ".join(f"[{title}]({page})" for title, page in studies)
                    + " (the discussion below gives what each measured).")
    return " ".join(text)


def _ours(value) -> str:
    """Our number, or a dash where it was not measured (the badge says so)."""
    return "—" if value == NOT_MEASURED else cell(value)


def claims_section(summary: pd.DataFrame, pages: dict) -> list[str]:
    """The front page's claims table: one row a claim, in the paper's order, its rule and both verdicts."""
    lines = ["| where | the paper says | paper | rule | ours at alpha 0.002 | ours at alpha = eps | cause |",
             "|---|---|---|---|---|---|---|"]
    for _, r in summary.iterrows():
        said = cell(r["the paper says"])
        if str(r["page"]) in pages:
            said = f"[{said}]({r['page']}.ipynb)"
        lines.append(f"| {cell(r['where'])} | {said} | {cell(r['paper'])} | [{cell(r['rule'])}](verdict-rules.md) | "
                     f"{_ours(r[OURS_LOW])} {badge(r[VERDICT_LOW])} | "
                     f"{_ours(r['ours at alpha = eps'])} {badge(r['verdict at alpha = eps'])} | {cell(r['cause'])} |")
    return lines


def checks_section(checks: pd.DataFrame) -> list[str]:
    """The arithmetic and accounting checks, a table of their own."""
    lines = ["| where | the paper says | ours | verdict | note |", "|---|---|---|---|---|"]
    for _, r in checks.iterrows():
        lines.append(f"| {cell(r['where'])} | {cell(r['the paper says'])} | {cell(r['ours'])} | "
                     f"{badge(r['verdict'])} | {cell(r['why'])} |")
    return lines


#: For a claim that differs: what would settle it, by its first cause.
SETTLE = {
    "objective": "the paper's own contact points (or its world files) run through Eq. (3)-(4): if its objective "
                 "prices them as one primitive a wall, the difference is our contact model; if not, the paper's "
                 "numbers come from an objective other than the one printed",
    "optimiser": "a model of the same points cheaper in f_err exists (the ground-truth model): the paper's greedy "
                 "order or its operations' details (which we reconstruct) would settle whether it found it",
    "density": "more constrained points per metre of constraint: the gap anatomy gives the density the paper's "
               "coverage needs, to compare with the paper's own run",
    "reconstruction": "the paper's world files: our worlds are redrawn from its figures",
    "trace spacing": "the exploring controller's contacts at the spacing that meets the goal, as its default",
    "sensor": "the range sensor's stream built with the bumper's own offset (its points up to eps off the "
              "constraint) and order: if the maps then agree, the difference is the sensor's, not the method's",
    "planning graph": "a planner that needs no visibility graph (or a graph stored more compactly than ours)",
    "not explained": "a measurement we have not made: the claim's page says what is measured",
}


def not_reproduced_page(summary: pd.DataFrame, titles: dict | None = None) -> str:
    """The page of each claim that differs: its measured cause, and what would settle it (``titles``: each
    notebook page's title, for the links)."""
    titles = titles or {}
    low, high = "verdict at the paper's alpha", "verdict at alpha = eps"
    lines = ["# What does not reproduce", "",
             f"Each claim of the paper that differs at its alpha (0.002), judged on the {term(MAIN_CONTACT_MODEL)} "
             "contact model by the rule it names ([the rules](verdict-rules.md)); its measured "
             f"{term('causes', 'causes')}, largest first, with their shares; and what would settle it. Claims that "
             "reproduce at alpha = eps are marked so.", ""]
    for _, r in summary[summary[low] != REPRODUCED].iterrows():
        if r[low] in (NOT_COMPARABLE, NOT_MEASURED):
            state = f"{r[low]} at the paper's alpha"
        else:
            state = "differs at the paper's alpha" + (", reproduces at alpha = eps" if r[high] == REPRODUCED else
                                                      f", {r[high]} at alpha = eps")
        first = str(r["cause"]).split("; ")[0] if r["cause"] else ""
        lines += [f"## {r['where']}: {r['the paper says']}", "",
                  f"- **Paper:** {cell(r['paper'], False)}. **Ours:** {cell(r[OURS_LOW], False)} "
                  f"({state}; at alpha = eps: {cell(r['ours at alpha = eps'], False)}).",
                  f"- **Rule:** {r['rule']}; judged on {r['judged on']}."
                  + (f" Every seed: {r['every seed']}." if r["every seed"] else ""),
                  f"- **Measured cause:** {r['cause'] or 'none (not comparable)'}"
                  + (f" ({cell(r['why'], False)})" if r["why"] else "") + ".",
                  ]
        if r["other settings"]:
            lines.append(f"- **Other settings:** {cell(r['other settings'], False)}")
        if first in SETTLE:
            lines.append(f"- **What would settle it:** {SETTLE[first]}.")
        lines += [f"- **Page:** [{titles.get(r['page'], r['page'])}]({r['page']}.ipynb)", ""]
    return "\n".join(lines)


def rules_page(rules: pd.DataFrame, summary: pd.DataFrame) -> str:
    """The page of the verdict rules (from ``rules.csv``), each with the claims that use it."""
    lines = ["# The verdict rules", "",
             "Every verdict of the summary follows one of these rules, read by the code from the same table "
             "(`cmaplib.replication.rules.RULES`, written to `results/tables/rules.csv`). Claims are judged on "
             f"the {term(MAIN_CONTACT_MODEL)} contact model: {MAIN_CONTACT_REASON}.", "",
             "| rule | compares | tolerance | why | claims |", "|---|---|---|---|---|"]
    for _, r in rules.iterrows():
        used = list(dict.fromkeys(summary.loc[summary["rule"] == r["rule"], "where"]))
        tolerance = "" if pd.isna(r["tolerance"]) else f"{r['tolerance']:g} {r['unit'] if pd.notna(r['unit']) else ''}"
        lines.append(f"| {r['rule']} | {cell(r['compares'], False)} | {tolerance.strip()} | {cell(r['why'], False)} | "
                     f"{', '.join(used)} |")
    return "\n".join(lines) + "\n"
