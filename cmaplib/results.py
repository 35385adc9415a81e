"""Writing result tables and figures atomically, where the report expects them."""

from __future__ import annotations

import io
from pathlib import Path

from .stream import atomic_write_text

__all__ = ["save_table", "save_figure", "tables_dir", "figures_dir"]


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


def save_table(table, out_dir, name: str, float_format: str | None = None) -> Path:
    """Write ``table`` (a DataFrame) to ``out_dir/tables/name.csv`` atomically."""
    path = tables_dir(out_dir) / f"{name}.csv"
    atomic_write_text(path, table.to_csv(index=False, float_format=float_format))
    return path


def save_figure(figure, out_dir, name: str, dpi: int = 110) -> Path:
    """Write a matplotlib figure to ``out_dir/figures/name.png`` atomically."""
    path = figures_dir(out_dir) / f"{name}.png"
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    temporary = path.with_name(f".{path.name}.tmp")
    temporary.write_bytes(buffer.getvalue())
    temporary.replace(path)
    return path
