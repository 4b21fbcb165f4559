"""`cleansweep household-report`: the household's experiments (modes, people and pets, batteries) as a report."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from cleansweep.cli.common import nonneg_int, require

NAME = "household-report"


def add_parser(sub) -> None:
    p = sub.add_parser(
        "household-report",
        help="measure the household: operating modes, people and pets, battery sizes",
        description=(
            "Run fast_everywhere, careful_everywhere and household on the bundled flat and dining_room (operating modes on "
            "and off), the same three on flat and flat_busy (people, pets and clutter off and "
            "on), and household with batteries of several sizes, over --seeds seeds each; write a Markdown report with "
            "medians, 95% confidence intervals and plots. Needs the `report` extra (SciPy)."
        ),
    )
    p.add_argument("--seeds", type=nonneg_int("--seeds"), default=30, help="seeds per table row (default 30)")
    p.add_argument(
        "--out", default="household-results.md", help="the report (default household-results.md here; the project's copy is docs/household-results.md)"
    )
    p.add_argument("--img-dir", help="where the plots go (default: img/ beside the report)")
    p.add_argument("--threads", type=nonneg_int("--threads"), default=0, help="worker threads (default: every core)")
    p.add_argument("--force", action="store_true", help="replace an existing report")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    require("household-report", "report", "scipy")
    from cleansweep.household_report import household_report

    t0 = time.time()
    progress = (lambda m: None) if a.quiet else print
    out = household_report(a.seeds, Path(a.out), Path(a.img_dir) if a.img_dir else None, force=a.force, threads=a.threads, progress=progress)
    print(f"wrote {out} in {time.time() - t0:.0f} s")
    return 0
