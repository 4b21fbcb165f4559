"""`cleansweep compare`: behaviors x worlds x seeds, ranked against the lower bound."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from cleansweep.cli.common import UsageError, nonneg_int, require

NAME = "compare"


def add_parser(sub) -> None:
    p = sub.add_parser(
        "compare",
        help="rank behaviors on worlds against the lower bound (baselines, planners, the paper's robot)",
        description=(
            "Run every behavior (bundled names or files) in every world (paper, bundled worlds, world files, maps) over "
            "--seeds seeds, through the sweep machinery (DIR/results.sqlite, resumable), and write DIR/compare.md: per "
            "world the time to 90, 99 and 100% coverage in lower bounds with 95% confidence intervals, the coverage "
            "planners' own path in lower bounds (the limit of a perfect follower), path length, collisions, turns and "
            "fragile impacts; and a plot per world of coverage against time with Koopman's random-search curve. "
            "Needs the `report` extra (pandas, SciPy)."
        ),
    )
    p.add_argument("behaviors", nargs="+", metavar="BEHAVIOR", help="bundled behavior names or behavior files")
    p.add_argument("--world", action="append", metavar="NAME|FILE", help="a world (repeat for more; default: paper)")
    p.add_argument("--seeds", type=nonneg_int("--seeds"), default=30, help="seeds per behavior and world (default 30)")
    p.add_argument("--max-steps", type=nonneg_int("--max-steps"), default=100_000, help="time units at most per run")
    p.add_argument("--out", required=True, metavar="DIR", help="where the store, the report and the plots go")
    p.add_argument("--report", metavar="FILE", help="where the report goes (default DIR/compare.md; the project's copy is docs/baselines.md)")
    p.add_argument("--img-dir", help="where the plots go (default: img/ beside the report)")
    p.add_argument("--workers", type=nonneg_int("--workers"), default=0, help="parallel runs (default: every core)")
    p.add_argument("--force", action="store_true", help="replace another comparison already in DIR")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def _check(behaviors: list[str], worlds: list[str]) -> None:
    """Every behavior and world is a file or a bundled name; say which is not, before anything is written."""
    from cleansweep.api import WORLDS
    from cleansweep.bundled import NotFound, bundled_worlds, resolve_behavior
    from cleansweep.registry import suggest_name

    for b in behaviors:
        try:
            resolve_behavior(b)
        except NotFound as e:
            raise UsageError(f"behavior `{b}`: no such file, nor a bundled behavior{e.hint} (bundled: {', '.join(e.bundled)})") from None
    names = sorted(set(WORLDS) | set(bundled_worlds()))
    for w in worlds:
        if not Path(w).exists() and w not in names:
            raise UsageError(f"--world {w}: no such world file or map, nor a bundled world{suggest_name(w, names)} (worlds: {', '.join(names)})")


def main(a: argparse.Namespace) -> int:
    require("compare", "report", "scipy")
    from cleansweep.compare import compare

    _check(a.behaviors, a.world or ["paper"])
    t0 = time.time()
    out = compare(
        a.behaviors,
        a.world or ["paper"],
        a.seeds,
        Path(a.out),
        max_steps=a.max_steps,
        force=a.force,
        workers=a.workers,
        quiet=a.quiet,
        report=Path(a.report) if a.report else None,
        img_dir=Path(a.img_dir) if a.img_dir else None,
    )
    print(f"wrote {out} in {time.time() - t0:.0f} s")
    return 0
