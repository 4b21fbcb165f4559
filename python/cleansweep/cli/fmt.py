"""`cleansweep fmt`: behavior files in the canonical layout."""

from __future__ import annotations

import argparse
import sys

from cleansweep.cli.common import write_replacing

NAME = "fmt"


def add_parser(sub) -> None:
    fm = sub.add_parser(
        "fmt",
        help="rewrite behavior files in the canonical layout",
        description=(
            "Rewrite behavior files in the canonical layout (comments kept; formatting twice changes nothing). Files with syntax errors are left untouched."
        ),
    )
    fm.add_argument("files", nargs="+", metavar="FILE")
    fm.add_argument("--check", action="store_true", help="change nothing; exit 1 if a file is not in the canonical layout")
    fm.add_argument("--stdout", action="store_true", help="print the formatted text instead of rewriting")
    fm.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.language import format_behavior, read_text

    changed = 0
    for f in a.files:
        text = read_text(f)
        new = format_behavior(text, f)
        if a.stdout:
            sys.stdout.write(new)
            continue
        if new == text:
            continue
        changed += 1
        if a.check:
            print(f"{f}: would be reformatted")
            continue
        write_replacing(f, new)
        print(f"{f}: reformatted")
    return 1 if (a.check and changed) else 0
