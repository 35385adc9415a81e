"""Beyond the paper: a real building's floor plan (Willow Garage's map), its map against its occupancy grid."""

from __future__ import annotations

from . import Study

__all__ = ["STUDY"]

NOTEBOOK = "real_buildings"


def _finding(tables) -> str:
    table = tables("real_buildings_bytes")
    if table is None:
        return ""
    covered = table[table["coverage_percent"] >= 90]
    if covered.empty:
        return ""
    best = covered.loc[covered["map_bytes_compact"].idxmin()]
    return (f"on Willow Garage's map the smallest map at 90% coverage or more ({best['setting']}: "
            f"{best['coverage_percent']:.1f}%, {best['primitives']:.0f} primitives) takes "
            f"{best['map_bytes_compact'] / 1000:.1f} kB in the compact encoding, {best['compact_over_png_5cm']:.2f} "
            "times the 5 cm grid's PNG.")


def _doc_table(table) -> str:
    final = table.groupby("setting", sort=False).tail(1)
    lines = ["| setting | points | coverage | precision | primitives | kB: paper's accounting / compact |",
             "|---|---|---|---|---|---|"]
    for r in final.itertuples():
        lines.append(f"| {r.setting} | {r.points:,.0f} | {r.coverage_percent:.1f}% | "
                     f"{r.precision_percent:.1f}% | {r.primitives:.0f} | {r.map_bytes / 1000:.1f} / "
                     f"{r.map_bytes_compact / 1000:.1f} |")
    return "\n".join(lines)


STUDY = Study(name="real_buildings", title="Beyond the paper: a real building", order=22, notebooks=(NOTEBOOK,),
              finding=_finding, doc_page="real-buildings",
              doc_tables={"real-buildings": ("real-buildings.md", "real_buildings.csv", _doc_table)})
