"""`cleansweep sweep`: every combination and seed of an experiment file, resumable, into SQLite."""

from __future__ import annotations

import argparse
from pathlib import Path

from cleansweep.cli.common import nonneg_int, warn

NAME = "sweep"


def add_parser(sub) -> None:
    sw = sub.add_parser(
        "sweep",
        help="run every combination and seed of an experiment file into a results database",
        description=(
            "Run every combination and seed of an experiment (a TOML file, or a bundled example by name: paper_gains, "
            "tune_paper, tune_paper_refine) in parallel, writing each finished run into DIR/results.sqlite at once. Run it "
            "again to resume: only what is missing runs. A changed experiment is refused for that DIR unless --new."
        ),
    )
    sw.add_argument("file", metavar="FILE|NAME", help="the experiment file (TOML) or a bundled experiment's name")
    sw.add_argument("--out", required=True, metavar="DIR", help="the sweep's folder")
    sw.add_argument("--executor", choices=("embedded", "ray"), default="embedded", help="embedded (threads here; default) or ray")
    sw.add_argument("--address", help="an existing Ray cluster's address (with --executor ray; default: start a local one)")
    sw.add_argument("--workers", type=nonneg_int("--workers"), default=0, help="parallel runs (default: every core)")
    sw.add_argument("--new", action="store_true", help="keep an older experiment's results aside and start anew")
    sw.add_argument("--paths", action="store_true", help="list the override paths of the experiment's behaviors and exit")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.sweep import load_experiment
    from cleansweep.sweep.runner import sweep

    exp = load_experiment(a.file)
    warn(exp.notes)
    if a.paths:
        from cleansweep import _core

        for c in {c.behavior: c for c in exp.combos}.values():
            print(f"{c.behavior}:")
            for p in _core.override_paths(c.behavior_text):
                print(f"  {p}")
        return 0
    n = exp.count()

    def plan() -> None:
        # once the folder is this sweep's: a sweep refused (another writing into it, another experiment's results)
        # prints only its error
        if not a.quiet:
            print(f"{exp.name}: {len(exp.combos)} combinations x {len(exp.seeds)} seeds = {n} runs -> {a.out}", flush=True)

    r = sweep(exp, Path(a.out), executor=a.executor, workers=a.workers, address=a.address, new=a.new, quiet=a.quiet, opened=plan)
    if not a.quiet:
        over = r["wall_seconds"] * r["workers"] - r["run_seconds"]
        share = over / max(r["wall_seconds"] * r["workers"], 1e-9)
        print(
            f"ran {r['ran']} runs ({r['skipped']} already done) in {r['wall_seconds']:.1f} s on {r['workers']} workers "
            f"({r['ran'] / max(r['wall_seconds'], 1e-9):.0f} runs/s; executor and database overhead {share:.1%} of the workers' time)"
        )
    return 0
