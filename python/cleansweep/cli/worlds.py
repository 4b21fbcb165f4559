"""`cleansweep worlds`: the worlds a run can name (the paper's room and the bundled world files)."""

from __future__ import annotations

import argparse
import json

NAME = "worlds"


def add_parser(sub) -> None:
    w = sub.add_parser(
        "worlds",
        help="list the worlds a run can name (`--world NAME`)",
        description=(
            "List the worlds: `paper` (the paper's room, generated from the seed) and the world files that ship with "
            "cleansweep. Each name works wherever a world file does: `cleansweep run --world flat`."
        ),
    )
    w.add_argument("--json", action="store_true", help="as JSON: name, size, counts and the file's path")
    w.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.bundled import bundled_worlds, first_line
    from cleansweep.worlds import parse_world

    rows: list[dict] = [{"name": "paper", "summary": "the paper's room: 64 x 64 units, 15% covered by circles placed from the seed", "path": None}]
    for name, entry in bundled_worlds().items():
        text = entry.read_text(encoding="utf-8")
        d = parse_world(text, str(entry)).describe()
        rows.append(
            {
                "name": name,
                "path": str(entry),
                "width": d["width"],
                "height": d["height"],
                "walls": d["walls"],
                "solids": d["circles"] + d["polygons"],
                "regions": [r["kind"] for r in d["regions"]],
                "summary": first_line(text),
            }
        )
    if a.json:
        print(json.dumps(rows, indent=2))
        return 0
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        size = "" if r["path"] is None else f"{r['width']:g} x {r['height']:g}, {r['walls']} walls, {r['solids']} solids: "
        print(f"{r['name']:<{width}}  {size}{r['summary']}")
    return 0
