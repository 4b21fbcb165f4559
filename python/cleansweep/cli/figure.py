"""`cleansweep figure`: a run directory drawn like the paper's Figure 4 (or up to a time)."""

from __future__ import annotations

import argparse
from pathlib import Path

from cleansweep.cli.common import nonneg_int, out_file

NAME = "figure"


def add_parser(sub) -> None:
    f = sub.add_parser(
        "figure", help="redraw a run directory's figure", description="Draw a run directory like the paper's Figure 4 (or its state at time --until)."
    )
    f.add_argument("run_dir")
    f.add_argument("--out", help="PNG file to write (default RUN_DIR/figure.png)")
    f.add_argument("--until", type=nonneg_int("--until"), help="draw the path up to this time unit")
    f.add_argument("--force", action="store_true", help="replace the PNG if it exists")
    f.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.figure import draw_run_dir

    out = out_file(a.out, a.force, ".png") if a.out else None
    if out is None:
        out_file(Path(a.run_dir) / "figure.png", a.force)
    print(draw_run_dir(Path(a.run_dir), out, until=a.until))
    return 0
