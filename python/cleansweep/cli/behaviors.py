"""`cleansweep behaviors`: the behaviors that ship with the package, a line each."""

from __future__ import annotations

import argparse
import json

NAME = "behaviors"


def add_parser(sub) -> None:
    b = sub.add_parser(
        "behaviors",
        help="list the bundled behaviors (usable by name wherever a behavior file is)",
        description=(
            "List the behavior files that ship with cleansweep. Each name works wherever a behavior file does: "
            '`cleansweep run --behavior mop_floor`, `cleansweep show vacuum`, `behavior = ["tuned"]` in an experiment.'
        ),
    )
    b.add_argument("--json", action="store_true", help="as JSON: name, path and the file's first line")
    b.add_argument("--paths", action="store_true", help="also print where each file is installed")
    b.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.bundled import bundled_behaviors, first_line

    rows = [(name, str(entry), first_line(entry.read_text(encoding="utf-8"))) for name, entry in bundled_behaviors().items()]
    if a.json:
        print(json.dumps([{"name": n, "path": p, "summary": s} for n, p, s in rows], indent=2))
        return 0
    width = max(len(n) for n, _, _ in rows)
    for n, p, s in rows:
        print(f"{n:<{width}}  {s}")
        if a.paths:
            print(f"{'':<{width}}  {p}")
    return 0
