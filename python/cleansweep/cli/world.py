"""`cleansweep world check`: world files read with every problem reported, compiler style."""

from __future__ import annotations

import argparse
import json
import sys

NAME = "world"


def add_parser(sub) -> None:
    w = sub.add_parser(
        "world",
        help="check and draw world files (rooms with walls, furniture, regions and starts)",
        description=(
            "Work with world files (TOML, format = 1; docs/worlds.md): `cleansweep world show FILE|NAME` draws one; `cleansweep world check FILE...` reads each and reports "
            "every problem at once in the compiler style (code, message, file:line:column, the line, a hint); exit 0 when all "
            "are sound, 1 otherwise. Run in one with `cleansweep run --world FILE`."
        ),
    )
    ws = w.add_subparsers(dest="world_command", metavar="SUBCOMMAND")
    ws.required = True
    c = ws.add_parser(
        "check",
        help="read world files and report every problem",
        description=("Read world files and report every problem at once, compiler style. Exit 0 when every file is sound, 1 otherwise."),
    )
    c.add_argument("files", nargs="+", metavar="FILE")
    c.add_argument("--json", action="store_true", help="one JSON record per file, with structured diagnostics")
    c.set_defaults(func=check)
    s = ws.add_parser(
        "show",
        help="draw a world: regions, solids, starts and the cleanable cells",
        description=(
            "Draw a world file (or a bundled world by name) as a PNG: regions coloured with a legend, walls and solids in "
            "black, the cells no robot from the starts can clean in grey, the starts marked."
        ),
    )
    s.add_argument("file", metavar="FILE|NAME")
    s.add_argument("--out", metavar="PNG", help="the picture to write (default: NAME.png here)")
    s.add_argument("--force", action="store_true", help="replace the picture if it exists")
    s.set_defaults(func=show)
    i = ws.add_parser(
        "import",
        help="turn a map (ROS map.yaml, HouseExpo .json, a floor-plan image) into a world file",
        description=(
            "Read a map people already have and write it as a world file: a ROS occupancy grid (map.yaml with its PGM or PNG), "
            "a HouseExpo plan (.json; its rooms become regions), or a plain image (.png, .pgm) with --resolution. The floor is "
            "the largest connected free area; everything else becomes solid. The file's header says where the world's (0, 0) "
            "lies in the map. Runs take the map directly too: `cleansweep run --world map.yaml`."
        ),
    )
    i.add_argument("src", metavar="SRC", help="map.yaml, plan.json, or an image with --resolution")
    i.add_argument("--out", metavar="FILE.toml", required=True, help="the world file to write")
    i.add_argument("--resolution", type=float, metavar="M", help="metres per pixel of a plain image (a map.yaml says its own)")
    i.add_argument("--metres-per-unit", type=float, default=0.34, metavar="M", help="how many metres one unit (the robot's diameter) is (default 0.34)")
    i.add_argument(
        "--threshold", type=float, default=0.5, metavar="P", help="a plain image's pixel is solid when 1 - brightness is at least this (default 0.5)"
    )
    i.add_argument(
        "--despeckle",
        type=float,
        default=0.0,
        metavar="M2",
        help="make floor of the specks of solid inside the floor of at most this many square metres: the noise a scan leaves "
        "(a table's or chair's legs can look the same; default 0: keep every speck)",
    )
    i.add_argument("--force", action="store_true", help="replace FILE.toml if it exists")
    i.set_defaults(func=import_)


def show(a: argparse.Namespace) -> int:
    from pathlib import Path

    from cleansweep.api import run_args
    from cleansweep.cli.common import out_file, warn
    from cleansweep.figure import draw_world
    from cleansweep.world_info import world_of
    from cleansweep.worlds import load_world

    w = load_world(a.file)
    warn(w.notes)
    out = out_file(a.out if a.out else Path(a.file).stem + ".png", a.force, ".png")
    d = w.describe()
    starts = d["starts"] or None
    full = world_of(run_args(world=w, agents=max(1, len(d["starts"])), starts=starts))
    draw_world(full, d["regions"], out, title=f"{d['name']}: " if d["name"] else "")
    print(out)
    return 0


def import_(a: argparse.Namespace) -> int:
    import time

    from cleansweep.cli.common import out_file, warn
    from cleansweep.worlds import WorldFileError, import_map

    out = out_file(a.out, a.force)
    t0 = time.perf_counter()
    try:
        w = import_map(a.src, resolution=a.resolution, metres_per_unit=a.metres_per_unit, threshold=a.threshold, despeckle=a.despeckle)
    except WorldFileError as e:
        sys.stderr.write(e.rendered)
        return 1
    took = time.perf_counter() - t0
    warn(w.notes)
    assert w.text is not None
    tmp = out.with_name(out.name + ".part")
    tmp.write_text(w.text, encoding="utf-8")
    tmp.replace(out)
    d = w.describe()
    print(f"{out}: {d['width']:g} x {d['height']:g} units, {d['polygons']} solids, {len(d['regions'])} regions (imported in {took:.2f} s)")
    return 0


def check(a: argparse.Namespace) -> int:
    from dataclasses import asdict

    from cleansweep.cli.common import warn
    from cleansweep.worlds import WorldFileError, load_world

    bad = 0
    for f in a.files:
        try:
            w = load_world(f)
        except WorldFileError as e:
            bad += 1
            if a.json:
                print(json.dumps({"path": f, "ok": False, "diagnostics": [asdict(d) for d in e.diagnostics]}))
            else:
                sys.stderr.write(e.rendered)
            continue
        d = w.describe()
        if a.json:
            print(json.dumps({"path": f, "ok": True, "world": d, "diagnostics": [], "warnings": list(w.notes)}))
        else:
            warn(w.notes)
            print(
                f"{f}: ok ({d['width']:g} x {d['height']:g} units, {d['walls']} walls, {d['circles']} circles, "
                f"{d['polygons']} polygons, {len(d['regions'])} regions, {len(d['starts'])} starts)"
            )
    return 1 if bad else 0
