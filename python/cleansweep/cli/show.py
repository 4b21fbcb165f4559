"""`cleansweep show`: a behavior's assemblage as a tree or as Graphviz dot."""

from __future__ import annotations

import argparse
import sys

NAME = "show"


def add_parser(sub) -> None:
    sh = sub.add_parser("show", help="print a behavior's assemblage as a tree or as Graphviz dot", description=(
        "Print the assemblage a behavior file (or bundled behavior) compiles to, as an indented tree, or with --dot in "
        "Graphviz's dot language (`cleansweep show vacuum --dot | dot -Tpng > fig3.png` draws the paper's Figure 3)."))
    sh.add_argument("file", metavar="FILE|NAME")
    sh.add_argument("--dot", action="store_true", help="Graphviz dot instead of a tree")
    sh.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.language import load_behavior

    b = load_behavior(a.file)
    sys.stdout.write(b.to_dot() if a.dot else b.tree())
    return 0
