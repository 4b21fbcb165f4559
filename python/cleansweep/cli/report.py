"""`cleansweep report`: tables, comparisons and plots of a sweep's results."""

from __future__ import annotations

import argparse
from pathlib import Path

from cleansweep.cli.common import fail, require

NAME = "report"


def add_parser(sub) -> None:
    rpt = sub.add_parser(
        "report",
        help="tables and plots of a sweep's results",
        description=(
            "Summarize a sweep: per combination the runs, completed runs, median and mean time to clean with 95% bootstrap "
            "confidence intervals, vacuum share, coverage milestones and the ratio to the lower bound; in the terminal, as "
            "DIR/report.md and DIR/report.csv, with plots in DIR/plots. Every combination is compared with the first "
            "(Cliff's delta, Mann-Whitney U). Needs the `report` extra (pandas, SciPy)."
        ),
    )
    rpt.add_argument("dir", metavar="DIR")
    rpt.add_argument("--compare", nargs=2, type=int, metavar=("A", "B"), help="compare two combinations by index")
    rpt.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    require("report", "report", "pandas", "scipy")
    import numpy as np

    from cleansweep.sweep.report import compare, load_frame, markdown_table, plots, summarize

    df = load_frame(Path(a.dir))
    if df.empty:
        return fail(f"{a.dir}: no finished runs yet")
    t = summarize(df)
    out = Path(a.dir)
    md = out / "report.md"
    csv = out / "report.csv"
    t.to_csv(csv, index=False)
    files = plots(df, t, out / "plots")
    lines = [f"# Sweep report: {a.dir}", "", f"{len(df)} runs in {len(t)} combinations.", "", markdown_table(t)]
    if len(t) > 1:
        base = int(t.combo.iloc[0])
        lines += [
            "",
            f"## Against combination {base}",
            "",
            "| combination | median | baseline median | Cliff's delta | Mann-Whitney p |",
            "|---|---|---|---|---|",
        ]
        from cleansweep.sweep import StoreError as _SE

        for c in t.combo.iloc[1:]:
            try:
                r = compare(df, int(c), base)
            except _SE:
                lines.append(f"| {int(c)} | - | - | - | - (no finished runs) |")
                continue
            lines.append(f"| {int(c)} | {r['median_a']:,.0f} | {r['median_b']:,.0f} | {r['cliffs_delta']:+.2f} | {r['mann_whitney_p']:.3g} |")
    lines += ["", "## Plots", ""] + [f"![{f.stem}](plots/{f.name})" for f in files]
    md.write_text("\n".join(lines) + "\n")
    if a.compare:
        r = compare(df, a.compare[0], a.compare[1])
        print(
            f"combination {r['a']} vs {r['b']}: medians {r['median_a']:,.0f} vs {r['median_b']:,.0f}, Cliff's delta {r['cliffs_delta']:+.2f}, Mann-Whitney p = {r['mann_whitney_p']:.3g}"
        )
    from rich.console import Console
    from rich.table import Table

    tab = Table(title=f"{a.dir}: {len(df)} runs")
    for col in t.columns:
        tab.add_column(str(col), justify="right")
    for _, r in t.iterrows():
        tab.add_row(
            *[
                (
                    "-"
                    if isinstance(v, float) and np.isnan(v)
                    else f"{v:.1%}"
                    if c == "vacuum_share"
                    else f"{v:,.0f}"
                    if isinstance(v, float) and abs(v) >= 100
                    else f"{v:.3g}"
                    if isinstance(v, float)
                    else str(v)
                )
                for c, v in r.items()
            ]
        )
    Console(width=200).print(tab)
    print(f"wrote {md}, {csv} and {len(files)} plots in {out / 'plots'}")
    return 0
