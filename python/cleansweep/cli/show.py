"""`cleansweep show`: a behavior's assemblage as a tree or as Graphviz dot."""

from __future__ import annotations

import argparse
import sys

NAME = "show"


def add_parser(sub) -> None:
    sh = sub.add_parser(
        "show",
        help="print a behavior's assemblage as a tree or as Graphviz dot",
        description=(
            "Print the assemblage a behavior file (or bundled behavior) compiles to, as an indented tree, or with --dot in "
            "Graphviz's dot language (`cleansweep show vacuum --dot | dot -Tpng > fig3.png` draws the paper's Figure 3)."
        ),
    )
    sh.add_argument("file", metavar="FILE|NAME")
    sh.add_argument("--dot", action="store_true", help="Graphviz dot instead of a tree")
    sh.add_argument("--paths", action="store_true", help="list the behavior's override paths (for `run --set` and experiment files) instead")
    sh.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.language import load_behavior, override_paths

    b = load_behavior(a.file)
    if a.paths:
        from cleansweep.registry import task_parameters

        aliases = {p["path"]: p["name"] for p in task_parameters() if p["path"]}
        for path in override_paths(a.file):
            print(path + (f"  (alias: {aliases[path]})" if a.file in ("vacuum", "vacuum.sweep") and path in aliases else ""))
        return 0
    sys.stdout.write(b.to_dot() if a.dot else b.tree())
    return 0
