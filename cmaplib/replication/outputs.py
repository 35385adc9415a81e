"""Writing result tables and figures atomically, where the report expects them."""

from __future__ import annotations

import hashlib
import io
from pathlib import Path

from ..atomic import atomic_write_text

__all__ = ["save_table", "show_table", "reader_table", "save_figure", "figure_bytes", "tables_dir", "figures_dir",
           "in_notebook", "for_readers", "reader_heading", "fixed", "READER_OPTIONS", "SIGNIFICANT_DIGITS"]

#: How a notebook shows its tables to a reader (pandas' display options; the CSV keeps every digit and column).
READER_OPTIONS = {"display.precision": 3, "display.max_columns": 14, "display.max_rows": 40,
                  "display.max_colwidth": 80}

#: The significant digits a reader's table keeps (:func:`reader_table`); percentages keep one decimal.
SIGNIFICANT_DIGITS = 4


def tables_dir(out_dir) -> Path:
    """``out_dir/tables``, created if needed."""
    path = Path(out_dir) / "tables"
    path.mkdir(parents=True, exist_ok=True)
    return path


def figures_dir(out_dir) -> Path:
    """``out_dir/figures``, created if needed."""
    path = Path(out_dir) / "figures"
    path.mkdir(parents=True, exist_ok=True)
    return path


def for_readers() -> None:
    """Show tables as a reader needs them (:data:`READER_OPTIONS`): 3 decimals, at most 14 columns and 40 rows."""
    import pandas as pd

    for option, value in READER_OPTIONS.items():
        pd.set_option(option, value)


def save_table(table, out_dir, name: str, float_format: str | None = None) -> None:
    """Write ``table`` (a DataFrame) to ``out_dir/tables/name.csv`` atomically.

    A notebook shows it with :func:`show_table`, after its figure. Nothing is
    returned, so that a cell ending with the call shows nothing more.
    """
    atomic_write_text(tables_dir(out_dir) / f"{name}.csv", table.to_csv(index=False, float_format=float_format))


def reader_table(table, columns=None):
    """The ``columns`` of ``table`` a reader needs, as text rounded to the digits that mean something.

    A name is a column of ``table``, or a measure that :func:`cmaplib.replication.summaries.summarize`
    wrote as ``NAME_mean`` and ``NAME_std``: shown as one column, ``mean ± std``, the spread to two
    significant digits and the mean to the same decimals (the mean alone when the spread is missing
    or the table's ``runs`` is 1). Without a spread a percentage keeps one decimal, a whole number none and any other
    number :data:`SIGNIFICANT_DIGITS` significant digits.

    Parameters
    ----------
    table : pandas.DataFrame
    columns : list of str, optional
        The columns to show, in order (all of them when omitted).

    Returns
    -------
    pandas.DataFrame
        Text cells, the same rows.

    Raises
    ------
    KeyError
        A name that is neither a column nor a measure's mean, with the columns there are.
    """
    import pandas as pd

    shown = {}
    for name in list(table.columns) if columns is None else columns:
        if name in table.columns:
            shown[name] = [_number(v, _one_decimal(name)) for v in table[name]]
        elif f"{name}_mean" in table.columns:
            spreads = table[f"{name}_std"] if f"{name}_std" in table.columns else [None] * len(table)
            if "runs" in table.columns:  # (one run has no spread: summarize writes 0 for it)
                spreads = [s if runs > 1 else None for s, runs in zip(spreads, table["runs"])]
            shown[name] = [_mean_and_spread(m, s, _one_decimal(name)) for m, s in zip(table[f"{name}_mean"], spreads)]
        else:
            raise KeyError(f"no column {name!r} (nor {name}_mean) in the table; it has: {', '.join(table.columns)}")
    return pd.DataFrame(shown, index=table.index)


def _numeric(values) -> bool:
    import pandas as pd

    return pd.api.types.is_numeric_dtype(values) and not pd.api.types.is_bool_dtype(values)


def _is_number(value) -> bool:
    import numbers

    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def fixed(value: float, decimals: int) -> str:
    """``value`` to ``decimals`` decimals, thousands apart by a space from 10 000 on."""
    text = f"{value:,.{decimals}f}" if abs(value) >= 1e4 else f"{value:.{decimals}f}"
    return text.replace(",", " ")


def _one_decimal(column: str) -> bool:
    """Whether a column keeps one decimal: a percentage, or a size in kB (one rule and one unit across pages)."""
    return "percent" in column or column.endswith("kB")


def _number(value, percent: bool) -> str:
    """One cell: blank when missing, one decimal for a percentage, else significant digits."""
    import math

    if value is None or (_is_number(value) and math.isnan(value)):
        return ""
    if not _is_number(value) or math.isinf(value):
        return str(value)
    if percent:
        return fixed(value, 1)
    if value == round(value):
        return fixed(value, 0)
    decimals = max(0, SIGNIFICANT_DIGITS - 1 - math.floor(math.log10(abs(value))))
    text = fixed(value, decimals)
    return text.rstrip("0").rstrip(".") if "." in text else text


def _mean_and_spread(mean, spread, percent: bool) -> str:
    """``mean ± spread``, the spread to two significant digits and the mean to its decimals."""
    import math

    if spread is None or not _is_number(spread) or not math.isfinite(spread) or not _is_number(mean) \
            or not math.isfinite(mean):
        return _number(mean, percent)
    if spread == 0:
        return f"{_number(mean, percent)} ± 0"
    decimals = max(0, 1 - math.floor(math.log10(spread)))
    decimals = min(decimals, 1 if percent else SIGNIFICANT_DIGITS)
    return f"{fixed(mean, decimals)} ± {fixed(spread, decimals)}"


def reader_heading(column: str) -> str:
    """A column's name as a heading: words apart, ``%`` for a percentage (``coverage_percent``: ``coverage %``)."""
    return column.replace("_percent", " %").replace("_", " ")


def show_table(table, name: str | None = None, columns=None) -> None:
    """Show a reader's view of ``table`` (:func:`reader_table`) and link the whole saved table.

    In a notebook's kernel only (elsewhere nothing is shown). ``name`` is the table
    :func:`save_table` wrote; the link, ``../tables/name.csv``, holds from the executed
    notebook (``out_dir/notebooks``) and from its page in the report (``out_dir/report``).
    """
    shown = reader_table(table, columns)
    if not in_notebook():
        return
    from IPython.display import HTML, display

    text = [c for c in shown.columns if c in table.columns and not _numeric(table[c])]
    # (the id that scopes the table's style, from what it shows: the same page each run)
    uid = hashlib.sha1(repr((name, list(shown.columns), shown.shape)).encode()).hexdigest()[:10]
    styled = (shown.rename(columns=reader_heading).style.hide(axis="index").set_uuid(uid)
              .set_table_attributes('class="reader-table"')
              .set_properties(subset=[reader_heading(c) for c in text], **{"text-align": "left",
                                                                            "white-space": "normal"}))
    display(HTML(styled.to_html()))
    if name is not None:
        part = "" if columns is None else f"{shown.shape[1]} columns of {table.shape[1]} shown; "
        display(HTML(f'<p class="table-link">{part}every column and digit: <a href="../tables/{name}.csv">'
                     f'{name}.csv</a></p>'))


def figure_bytes(figure, suffix: str = ".png", dpi: int = 110) -> bytes:
    """``figure`` rendered as a PNG or an SVG (``suffix``), the same bytes every time: no date, no software's name.

    The one place a figure is rendered for a file: :func:`save_figure` (the notebooks) and ``cmap ... --plot``.
    """
    if suffix not in (".png", ".svg"):
        raise ValueError(f"a figure is written as .png or .svg, not {suffix!r}")
    import matplotlib

    buffer = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "cmaplib"}):  # (an SVG's ids from a fixed salt, not at random)
        figure.savefig(buffer, format=suffix[1:], dpi=dpi, bbox_inches="tight",
                       metadata={"Software": None} if suffix == ".png" else {"Date": None})
    return buffer.getvalue()


def save_figure(figure, out_dir, name: str, dpi: int = 110, show: bool = True) -> None:
    """Write a matplotlib figure to ``out_dir/figures/name.png`` atomically; in a notebook, show that PNG.

    With ``show`` and a notebook's kernel (Jupyter, papermill), the cell
    shows the PNG just written and the figure is closed: the inline backend
    would otherwise draw it a second time, the same picture (a notebook's
    ``plt.show()`` after it shows nothing more). Elsewhere the figure stays
    open, for the caller. Nothing is returned (the file is
    ``figures_dir(out_dir) / f"{name}.png"``), as for :func:`save_table`.
    """
    path = figures_dir(out_dir) / f"{name}.png"
    rendered = figure_bytes(figure, ".png", dpi)
    atomic_write_text(path, rendered)
    if show and in_notebook():
        import matplotlib.pyplot as plt
        from IPython.display import Image, display

        display(Image(data=rendered, format="png"))
        plt.close(figure)


def in_notebook() -> bool:
    """Whether this process is a notebook's kernel (an IPython kernel, not a terminal or a script)."""
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = get_ipython()
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"
