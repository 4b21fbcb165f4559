"""`cleansweep params`: the vacuuming task's named parameters and the paper preset."""

from __future__ import annotations

import argparse
import json

NAME = "params"


def add_parser(sub) -> None:
    pa = sub.add_parser(
        "params",
        help="list the vacuuming task's parameters and the paper preset",
        description="List the named parameters of the vacuuming task, their ranges and the paper preset's values.",
    )
    pa.add_argument("--json", action="store_true", help="as JSON")
    pa.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.registry import task_parameters

    ps = task_parameters()
    if a.json:
        print(json.dumps(ps, indent=2))
        return 0
    from rich.console import Console
    from rich.table import Table

    t = Table(title="vacuuming task parameters (cleansweep run --set NAME=VALUE)")
    t.add_column("name")
    t.add_column("paper preset", justify="right")
    t.add_column("range")
    t.add_column("meaning")
    for p in ps:
        t.add_row(p["name"], f"{p['paper']:g}", f"[{p['min']:g}, {p['max']:g}]" + (" whole" if p["whole"] else ""), p["doc"])
    Console().print(t)
    return 0
