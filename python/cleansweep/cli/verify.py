"""`cleansweep verify`: a run directory's figures recomputed from world.json and trace.csv alone."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

NAME = "verify"


def add_parser(sub) -> None:
    v = sub.add_parser(
        "verify",
        help="recompute a run directory's figures from world.json and trace.csv",
        description=(
            "Recompute coverage, time to clean, milestones, time by state and path length from world.json and trace.csv, "
            "check that no position overlaps anything and no step exceeds the maximum speed, and compare with summary.json. "
            "In a household it also replays actors.csv (no robot overlaps a person or pet, actors keep their speeds, contacts, "
            "clearance and time in intimate and personal space as summarized) and the clutter (never overlapped; the run "
            "complete when every cell is clean or under clutter). "
            "Exit 0 when all agree, 1 otherwise."
        ),
    )
    v.add_argument("run_dir", help="a run directory written by `cleansweep run`")
    v.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.verify import verify_run_dir

    rec, bad = verify_run_dir(Path(a.run_dir))
    if bad:
        for b in bad:
            print(f"{a.run_dir}: mismatch: {b}", file=sys.stderr)
        return 1
    print(
        f"{a.run_dir}: ok: coverage {rec['coverage']:.4f}, time to clean {rec['time_to_clean']}, milestones, "
        f"time by state, path length and {rec['agents'] * (rec['steps'] + 1)} positions without overlap "
        + ("(and the people, pets and clutter) " if rec.get("household") else "")
        + "agree with summary.json"
    )
    return 0
