"""`cleansweep check`: every problem of behavior files, compiler style."""

from __future__ import annotations

import argparse
import json
import sys

NAME = "check"


def add_parser(sub) -> None:
    c = sub.add_parser(
        "check",
        help="check behavior files and report every problem",
        description=(
            "Parse and check behavior files (or bundled behaviors by name). Exit 0 when every file is sound; otherwise "
            "print every problem, in the compiler style (code, message, file:line:column, the source line, a hint), and exit 1."
        ),
    )
    c.add_argument("files", nargs="+", metavar="FILE|NAME")
    c.add_argument("--json", action="store_true", help="one JSON record per file, with structured diagnostics")
    c.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep import _core
    from cleansweep.bundled import resolve_behavior

    bad = 0
    for f in a.files:
        src = resolve_behavior(f)
        behavior, recs, rendered, root = _core.compile_behavior(src.text, src.path)
        if a.json:
            print(json.dumps({"path": f, "ok": behavior is not None, "root": root, "diagnostics": json.loads(recs)}))
        elif behavior is None:
            sys.stderr.write(rendered)
        else:
            print(f"{f}: ok (runs `{root}`; states: {', '.join(behavior.states())})")
        if behavior is None:
            bad += 1
    return 1 if bad else 0
