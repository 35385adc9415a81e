"""Writing result tables and figures atomically, where the report expects them."""

from __future__ import annotations

import io
from pathlib import Path

from ..atomic import atomic_write_text

__all__ = ["save_table", "save_figure", "tables_dir", "figures_dir", "in_notebook", "for_readers", "READER_OPTIONS"]

#: How a notebook shows its tables to a reader (pandas' display options; the CSV keeps every digit and column).
READER_OPTIONS = {"display.precision": 3, "display.max_columns": 14, "display.max_rows": 40,
                  "display.max_colwidth": 80}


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


def save_table(table, out_dir, name: str, float_format: str | None = None) -> Path:
    """Write ``table`` (a DataFrame) to ``out_dir/tables/name.csv`` atomically; in a notebook, link it.

    The link, ``../tables/name.csv``, holds from the executed notebook
    (``out_dir/notebooks``) and from its page in the report (``out_dir/report``).
    """
    path = tables_dir(out_dir) / f"{name}.csv"
    atomic_write_text(path, table.to_csv(index=False, float_format=float_format))
    if in_notebook():
        from IPython.display import HTML, display

        display(HTML(f'<p>The whole table, every column and digit: <a href="../tables/{name}.csv">{name}.csv</a></p>'))
    return path


def save_figure(figure, out_dir, name: str, dpi: int = 110, show: bool = True) -> Path:
    """Write a matplotlib figure to ``out_dir/figures/name.png`` atomically; in a notebook, show that PNG.

    With ``show`` and a notebook's kernel (Jupyter, papermill), the cell
    shows the PNG just written and the figure is closed: the inline backend
    would otherwise draw it a second time, the same picture (a notebook's
    ``plt.show()`` after it shows nothing more). Elsewhere the figure stays
    open, for the caller.
    """
    path = figures_dir(out_dir) / f"{name}.png"
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    atomic_write_text(path, buffer.getvalue())
    if show and in_notebook():
        import matplotlib.pyplot as plt
        from IPython.display import Image, display

        display(Image(data=buffer.getvalue(), format="png"))
        plt.close(figure)
    return path


def in_notebook() -> bool:
    """Whether this process is a notebook's kernel (an IPython kernel, not a terminal or a script)."""
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = get_ipython()
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"
