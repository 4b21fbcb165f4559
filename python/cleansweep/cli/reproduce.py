"""`cleansweep reproduce`: the paper's experiments over many seeds, written as a report."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from cleansweep.cli.common import nonneg_int, require

NAME = "reproduce"


def add_parser(sub) -> None:
    rp = sub.add_parser(
        "reproduce",
        help="re-run the paper's experiments over many seeds and write the report",
        description=(
            "Run one agent, three agents without communication and at each communication level (none, state, goal), and "
            "teams of 1, 2, 3, 4, 6 and 8 at each level, over --seeds rooms; write a Markdown report with tables beside the "
            "paper's figures, confidence intervals, significance tests and figures like the paper's 4, 5 and 6. "
            "Needs the `report` extra (SciPy)."
        ),
    )
    rp.add_argument(
        "--world",
        default="paper",
        metavar="NAME|FILE",
        help="where to run them: paper (default), a bundled world, a world file or a map; worlds with walls use the planned behaviors",
    )
    rp.add_argument("--seeds", type=nonneg_int("--seeds"), default=30, help="rooms per experiment (default 30)")
    rp.add_argument("--out", default="reproduction.md", help="the report (default reproduction.md here; the project's copy is docs/reproduction.md)")
    rp.add_argument("--img-dir", help="where the figures go (default: img/ beside the report)")
    rp.add_argument("--threads", type=nonneg_int("--threads"), default=0, help="worker threads (default: every core)")
    rp.add_argument("--force", action="store_true", help="replace an existing report")
    rp.add_argument("--quiet", action="store_true", help="no progress lines")
    rp.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    require("reproduce", "report", "scipy")
    from cleansweep.reproduce import reproduce

    t0 = time.time()
    progress = (lambda m: None) if a.quiet else print
    out = reproduce(a.seeds, Path(a.out), Path(a.img_dir) if a.img_dir else None, force=a.force, threads=a.threads, progress=progress, world=a.world)
    print(f"wrote {out} in {time.time() - t0:.0f} s")
    return 0
