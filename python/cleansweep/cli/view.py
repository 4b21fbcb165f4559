"""`cleansweep view`: a run directory in the browser, served or exported as one page."""

from __future__ import annotations

import argparse
from pathlib import Path

from cleansweep.cli.common import port_number, positive_int

NAME = "view"


def add_parser(sub) -> None:
    vw = sub.add_parser(
        "view",
        help="watch a run in the browser",
        description=(
            "Serve a run directory on 127.0.0.1 and open it in the browser: the room, the dirt left, each agent's path "
            "(solid while vacuuming), its state, and with --record-vectors runs each motor schema's push; play, pause, "
            "scrub, step. --export writes one self-contained HTML file instead."
        ),
    )
    vw.add_argument("run_dir", metavar="RUN_DIR")
    vw.add_argument("--export", metavar="FILE.html", help="write a self-contained page instead of serving")
    vw.add_argument("--force", action="store_true", help="replace the --export file if it exists")
    vw.add_argument("--port", type=port_number("--port"), default=0, help="the port (default: a free one)")
    vw.add_argument("--no-open", action="store_true", help="do not open a browser")
    vw.add_argument(
        "--every",
        type=positive_int("--every"),
        default=1,
        metavar="N",
        help="show every N-th time unit (and the last): a page N times smaller, for long runs and large teams",
    )
    vw.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.viewer import export_html, serve

    if a.export:
        out = export_html(Path(a.run_dir), Path(a.export), force=a.force, every=a.every)
        print(f"wrote {out} (one self-contained page; open it in any browser)")
        return 0
    serve(Path(a.run_dir), port=a.port, open_browser=not a.no_open, every=a.every)
    return 0
