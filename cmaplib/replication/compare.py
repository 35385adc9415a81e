"""Two runs' result tables compared, the timing columns aside: is a fresh clone's ``make reproduce`` the committed one?

``python -m cmaplib.replication.compare RESULTS_A RESULTS_B`` compares every CSV of ``tables/`` in both,
column by column, after dropping the columns that measure time (:func:`timing_columns`: they change from
run to run) and the tables that are all timing (:data:`TIMING_TABLES`). It prints each difference and exits
1 when there is one.

>>> timing_columns(["primitives", "seconds_identify", "query_ms", "grid5_query_over_this", "points_per_second"])
['seconds_identify', 'query_ms', 'grid5_query_over_this', 'points_per_second']
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pandas as pd

__all__ = ["TIMING_PATTERN", "TIMING_TABLES", "timing_columns", "compare_tables", "main"]

#: A column measuring time: seconds, milliseconds, a rate per second, or a ratio of query times.
TIMING_PATTERN = re.compile(r"(^seconds|_seconds$|^seconds_|_ms$|per_second|query_over)")
#: Tables that are all timing (the benchmarks).
TIMING_TABLES = ("benchmarks",)


def timing_columns(columns) -> list[str]:
    """The columns of ``columns`` that measure time (:data:`TIMING_PATTERN`)."""
    return [c for c in columns if TIMING_PATTERN.search(str(c))]


def compare_tables(first, second) -> list[str]:
    """The differences between the tables of two results directories (``tables/*.csv``), timing aside."""
    first, second = Path(first) / "tables", Path(second) / "tables"
    names = sorted({p.stem for p in first.glob("*.csv")} | {p.stem for p in second.glob("*.csv")})
    differences = []
    for name in names:
        if name in TIMING_TABLES:
            continue
        a, b = first / f"{name}.csv", second / f"{name}.csv"
        if not (a.exists() and b.exists()):
            differences.append(f"{name}.csv: only in {a.parent if a.exists() else b.parent}")
            continue
        left, right = pd.read_csv(a), pd.read_csv(b)
        if list(left.columns) != list(right.columns):
            differences.append(f"{name}.csv: columns differ: {sorted(set(left.columns) ^ set(right.columns))}")
            continue
        kept = [c for c in left.columns if c not in timing_columns(left.columns)]
        left, right = left[kept], right[kept]
        if left.shape != right.shape:
            differences.append(f"{name}.csv: {left.shape[0]} rows against {right.shape[0]}")
            continue
        for column in kept:
            x, y = left[column], right[column]
            same = (x == y) | (x.isna() & y.isna())
            if not same.all():
                row = int((~same).to_numpy().argmax())
                differences.append(f"{name}.csv: column {column!r} differs in {int((~same).sum())} rows, the first "
                                   f"row {row}: {x.iloc[row]} against {y.iloc[row]}")
    return differences


def main(argv=None) -> int:
    """``python -m cmaplib.replication.compare A B``: 0 when the tables of A and B agree, timing aside."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print("usage: python -m cmaplib.replication.compare RESULTS_A RESULTS_B", file=sys.stderr)
        return 2
    differences = compare_tables(*argv)
    for line in differences:
        print(line)
    print(f"compare: {len(differences)} differences (timing columns aside)")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
