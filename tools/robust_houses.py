"""Varied multi-room houses run with every bundled behavior by name, each run replayed by `cleansweep verify`
(docs/household.md, "Robust runs").

    .venv/bin/python tools/robust_houses.py [--houses 80] [--first 0] [--steps 4000] [--battery T] [--keep DIR]
        [--behaviors NAME ...] [--agents N]

Each house is drawn from its number (Python's random; `--first K` draws numbers K to K + N - 1, new houses): two to five rooms side by side above a hallway, each
with a door into the hallway and, half the time, one into the next room (walls 0.1 to 0.5 thick); a region of a
random kind per room (a box or a polygon); up to fourteen circles, boxes, triangles and five-sided polygons,
half of them fragile; up to three starts, a dock three times in four, up to five people walking from the
hallway through a door into a room and back or within a room, up to three dogs and cats, up to four kinds of
clutter, and one time in five `[generate]`'s circles on top. Houses the world checker refuses are reported (its
message) and left out. Every house is run through the command line (`cleansweep run --world F --behavior NAME`)
with every bundled behavior, a different seed each, at most `--steps` time units; a behavior that talks to
teammates runs with `--agents 2`; `--agents N` runs every one with a team of N (`--behaviors household --agents 3
--battery 600`: teams taking turns at the dock). Every run is then checked by `cleansweep verify`. Any run that
fails, hangs (ten minutes), crashes or does not verify is printed, and the exit status is 1; with `--battery` the
last line also counts the runs in which some robot ran out, in houses with a dock and without.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import random
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from cleansweep.bundled import bundled_behaviors
from generated_houses import clutter  # the same tables, from the script's own folder

CLI = [sys.executable, "-m", "cleansweep"]

KINDS = ["hallway", "dining_room", "kitchen", "living_room", "bedroom", "bathroom", "office", "garage", "study"]


def house(n: int) -> str:
    """House `n` as a world file."""
    r = random.Random(1000 + n)
    rooms = r.randint(2, 5)
    rw = [r.uniform(5, 14) for _ in range(rooms)]
    W = float(round(sum(rw)))
    rw = [w * W / sum(rw) for w in rw]
    hh = r.uniform(2.6, 5.0)
    H = float(round(hh + r.uniform(6, 16)))
    th = r.choice([0.1, 0.2, 0.3, 0.5])
    out = ["format = 1", f'name = "stress house {n}"', f"width = {int(W)}", f"height = {int(H)}"]
    if r.random() < 0.3:
        out.append(f"metres_per_unit = {r.uniform(0.1, 0.5):.3f}")
    xs = [0.0]
    for w in rw:
        xs.append(xs[-1] + w)
    doors = []
    # the hallway wall, a polyline with gaps per room
    segs = []
    cur = 0.0
    for k in range(rooms):
        d = r.uniform(1.2, min(3.0, rw[k] - 2))
        dx = r.uniform(xs[k] + 0.8, xs[k + 1] - d - 0.8)
        segs.append((cur, dx))
        cur = dx + d
        doors.append((dx + d / 2, d))
    segs.append((cur, W))
    for a, b in segs:
        if b - a > 0.05:
            out += ["[[wall]]", f"points = [[{a:.3f}, {hh:.3f}], [{b:.3f}, {hh:.3f}]]", f"thickness = {th}"]
    # walls between rooms, sometimes with a door
    for k in range(1, rooms):
        x = xs[k]
        if r.random() < 0.5:
            d = r.uniform(1.2, 2.5)
            dy = r.uniform(hh + 1.0, H - d - 1.0) if H - d - 1.0 > hh + 1.0 else None
            if dy is not None:
                out += ["[[wall]]", f"points = [[{x:.3f}, {hh:.3f}], [{x:.3f}, {dy:.3f}]]", f"thickness = {th}"]
                out += ["[[wall]]", f"points = [[{x:.3f}, {dy + d:.3f}], [{x:.3f}, {H:.3f}]]", f"thickness = {th}"]
                continue
        out += ["[[wall]]", f"points = [[{x:.3f}, {hh:.3f}], [{x:.3f}, {H:.3f}]]", f"thickness = {th}"]
    out += ["[[region]]", 'name = "hall"', 'kind = "hallway"', f"box = [0, 0, {W:.3f}, {hh:.3f}]"]
    for k in range(rooms):
        kind = r.choice(KINDS)
        if r.random() < 0.3:
            out += [
                "[[region]]",
                f'name = "room {k}"',
                f'kind = "{kind}"',
                f"polygon = [[{xs[k]:.3f}, {hh:.3f}], [{xs[k + 1]:.3f}, {hh:.3f}], [{xs[k + 1]:.3f}, {H:.3f}], [{xs[k]:.3f}, {H:.3f}]]",
            ]
        else:
            out += ["[[region]]", f'name = "room {k}"', f'kind = "{kind}"', f"box = [{xs[k]:.3f}, {hh:.3f}, {xs[k + 1]:.3f}, {H:.3f}]"]
    solids = []

    def free(x, y, rad):
        if x - rad < 0.3 or y - rad < 0.3 or x + rad > W - 0.3 or y + rad > H - 0.3:
            return False
        if abs(y - hh) < rad + 2.0:
            return False
        if any(abs(x - xk) < rad + 1.8 for xk in xs[1:-1]):
            return False
        return all((a - x) ** 2 + (b - y) ** 2 >= (c + rad + 1.2) ** 2 for a, b, c in solids)

    for _ in range(r.randint(0, 14)):
        x, y = r.uniform(0, W), r.uniform(hh, H)
        s = r.uniform(0.1, 2.2)
        if not free(x, y, s * 1.5):
            continue
        solids.append((x, y, s * 1.5))
        out.append("[[obstacle]]")
        shape = r.choice(["circle", "box", "polygon", "polygon5"])
        if shape == "circle":
            out.append(f"circle = [{x:.3f}, {y:.3f}, {s:.3f}]")
        elif shape == "box":
            out.append(f"box = [{x - s:.3f}, {y - s / 2:.3f}, {x + s:.3f}, {y + s / 2:.3f}]")
        elif shape == "polygon":
            out.append(f"polygon = [[{x - s:.3f}, {y - s:.3f}], [{x + s:.3f}, {y - s:.3f}], [{x:.3f}, {y + s:.3f}]]")
        else:
            out.append(
                f"polygon = [[{x - s:.3f}, {y - s:.3f}], [{x + s:.3f}, {y - s:.3f}], [{x + s:.3f}, {y + s:.3f}], [{x:.3f}, {y:.3f}], [{x - s:.3f}, {y + s:.3f}]]"
            )
        if r.random() < 0.7:
            out.append(f'kind = "{r.choice(["chair_leg", "table", "vase", "sofa", "plant"])}"')
        if r.random() < 0.5:
            out.append("fragile = true")

    def room_point(k, pad):
        for _ in range(300):
            x, y = r.uniform(xs[k] + pad + 0.3, xs[k + 1] - pad - 0.3), r.uniform(hh + pad + 0.5, H - pad - 0.3)
            if free(x, y, pad):
                return (x, y)
        return None

    nstart = r.choice([0, 0, 1, 1, 2, 3])
    starts: list[tuple[float, float]] = []
    for _ in range(nstart):
        x, y = r.uniform(1, W - 1), r.uniform(0.8, hh - 0.8)
        # two robots (radius 0.5) may not start overlapping: drawn again (the houses whose starts were apart
        # are the same as before this rule)
        while any((x - a) ** 2 + (y - b) ** 2 < 1.05**2 for a, b in starts):
            x, y = r.uniform(1, W - 1), r.uniform(0.8, hh - 0.8)
        starts.append((x, y))
        out += ["[[start]]", f"x = {x:.3f}", f"y = {y:.3f}"]
        if r.random() < 0.5:
            out.append(f"heading = {r.uniform(-3.14, 3.14):.3f}")
    if r.random() < 0.75:
        # a robot (radius 0.5) must fit on the dock, clear of the hallway's wall: drawn again (the houses
        # whose dock fitted are the same as before this rule)
        while True:
            dock = (r.uniform(0.7, W - 0.7), r.uniform(0.7, hh - 0.7))
            if dock[1] <= hh - th / 2 - 0.5 - 0.01:
                break
        out += ["[dock]", f"x = {dock[0]:.3f}", f"y = {dock[1]:.3f}"]
    for p in range(r.randint(0, 5)):
        given = r.random() < 0.7
        rad = r.uniform(0.3, 0.75) if given else 0.75
        k = r.randrange(rooms)
        dxc, dw = doors[k]
        if dw < 2 * rad + th + 0.2:
            continue
        a = room_point(k, rad)
        if a is None:
            continue
        hy = hh / 2
        hx = r.uniform(rad + 0.5, W - rad - 0.5)
        route = [(hx, hy), (dxc, hy), (dxc, hh + rad + 1.0), a, (dxc, hh + rad + 1.0), (dxc, hy)]
        if r.random() < 0.3:
            route = [a, room_point(k, rad) or a]
            if route[0] == route[1]:
                continue
        out += ["[[person]]", f'name = "person {p}"']
        if given:
            out.append(f"radius = {rad:.3f}")
        if r.random() < 0.7:
            out.append(f"speed = {r.uniform(0.5, 3.8):.3f}")
        out.append("route = [" + ", ".join(f"[{x:.3f}, {y:.3f}]" for x, y in route) + "]")
        if r.random() < 0.7:
            out.append(f"pause = [0, {r.randint(0, 200)}]")
    for p in range(r.randint(0, 3)):
        out += ["[[pet]]", f'name = "pet {p}"', f'kind = "{r.choice(["dog", "cat"])}"']
        if r.random() < 0.5:
            out.append(f"radius = {r.uniform(0.25, 0.6):.3f}")
        if r.random() < 0.5:
            out.append(f"speed = {r.uniform(0.5, 3.0):.3f}")
    for _ in range(r.randint(0, 4)):
        names = ["hall"] + [f"room {k}" for k in range(rooms)]
        out += clutter(r, ["shoe", "toy", "sock"], 8, (0.15, 0.5), (0, 3000), (1, 800, 1500), names)
    if r.random() < 0.2:
        out += ["[generate]", f"coverage = {r.uniform(0.02, 0.12):.3f}"]
    return "\n".join(out) + "\n"


def one(job: tuple[str, str, int, int, float | None, int, Path]) -> tuple[str, str, int, str, str]:
    """(house, behavior, seed, "ok" or what went wrong, detail) of one run and its replay."""
    world, behavior, seed, steps, battery, agents, folder = job
    out = folder / f"{Path(world).stem}-{behavior}-{seed}"
    cmd = [*CLI, "run", "--world", world, "--behavior", behavior, "--seed", str(seed), "--out", str(out)]
    cmd += ["--max-steps", str(steps), "--quiet", "--no-figure"]
    if battery is not None:
        cmd += ["--battery", str(battery)]
    if agents > 1:
        cmd += ["--agents", str(agents)]

    def go(extra: list[str]) -> subprocess.CompletedProcess[str] | None:
        try:
            return subprocess.run(cmd + extra, capture_output=True, text=True, timeout=600)
        except subprocess.TimeoutExpired:
            return None

    p = go([])
    if p is not None and p.returncode == 2 and "runs alone" in p.stderr:
        p = go(["--agents", "2"])
    if p is None:
        return (world, behavior, seed, "hang", "no end in ten minutes")
    if p.returncode != 0:
        crashed = "Traceback" in p.stderr or "panicked" in p.stderr
        return (world, behavior, seed, "crash" if crashed else f"exit {p.returncode}", p.stderr.strip()[-800:])
    try:
        v = subprocess.run([*CLI, "verify", str(out)], capture_output=True, text=True, timeout=1200)
    except subprocess.TimeoutExpired:
        return (world, behavior, seed, "verify hang", "")
    if v.returncode != 0:
        return (world, behavior, seed, "verify", (v.stdout + v.stderr).strip()[-800:])
    summary = json.loads((out / "summary.json").read_text())
    shutil.rmtree(out)
    ran_out = " ran out" if summary.get("battery", {}).get("ran_out") else ""
    return (world, behavior, seed, "ok", f"coverage {summary['coverage']:.4f}{ran_out}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--houses", type=int, default=80, help="how many houses (numbers FIRST to FIRST + N - 1)")
    ap.add_argument("--first", type=int, default=0, help="the first house's number (default: 0)")
    ap.add_argument("--steps", type=int, default=4000, help="most time units of a run")
    ap.add_argument("--battery", type=float, help="give the robots batteries of T time units (cleansweep run --battery)")
    ap.add_argument("--keep", type=Path, help="write the world files into this folder and keep them")
    ap.add_argument("--jobs", type=int, default=None, help="runs at once (default: every core)")
    ap.add_argument("--behaviors", nargs="+", metavar="NAME", help="these bundled behaviors (default: every one)")
    ap.add_argument("--agents", type=int, default=1, help="robots in every run (default: 1)")
    a = ap.parse_args()
    if a.houses < 1 or a.steps < 1 or a.agents < 1:
        ap.error("--houses, --steps and --agents must be at least 1")
    if a.first < 0:
        ap.error("--first must be 0 or more")
    unknown = sorted(set(a.behaviors or []) - set(bundled_behaviors()))
    if unknown:
        ap.error(f"no bundled behavior named {', '.join(unknown)}; bundled: {', '.join(sorted(bundled_behaviors()))}")
    if a.battery is not None and not a.battery > 0:
        ap.error("--battery must be positive")
    if a.keep is not None:
        a.keep.mkdir(parents=True, exist_ok=True)
        return sweep(a, a.keep)
    with tempfile.TemporaryDirectory(prefix="robust-houses-") as folder:
        return sweep(a, Path(folder))


def sweep(a: argparse.Namespace, folder: Path) -> int:
    """Write the houses into `folder`, run and replay them all, and print what went wrong."""
    houses = []
    docked: dict[str, int] = {}  # a house's path: 1 if it has a dock
    for n in range(a.first, a.first + a.houses):
        path = folder / f"house{n}.toml"
        text = house(n)
        path.write_text(text)
        docked[str(path)] = int("[dock]" in text)
        c = subprocess.run([*CLI, "world", "check", str(path)], capture_output=True, text=True)
        if c.returncode != 0:
            print(f"house {n} refused (exit {c.returncode}): {(c.stdout + c.stderr).strip().splitlines()[0]}")
            continue
        houses.append(str(path))
    every = sorted(bundled_behaviors())
    behaviors = sorted(a.behaviors) if a.behaviors else every
    runs = folder / "runs"
    jobs = [(h, b, (i * 7 + every.index(b)) % 50, a.steps, a.battery, a.agents, runs) for i, h in enumerate(houses) for b in behaviors]
    bad = 0
    # runs, and runs in which some robot ran out, in houses without a dock [0] and with one [1]
    runs_by_dock, ran_out = [0, 0], [0, 0]
    with multiprocessing.Pool(a.jobs) as pool:
        for house_, behavior, seed, what, detail in pool.imap_unordered(one, jobs):
            if what != "ok":
                bad += 1
                print(f"{Path(house_).name} {behavior} seed {seed}: {what}\n  {detail}", flush=True)
            runs_by_dock[docked[house_]] += 1
            ran_out[docked[house_]] += detail.endswith(" ran out")
    out = ""
    if a.battery is not None:
        out = (
            f"; in {sum(ran_out)} some robot ran out ({ran_out[0]} of the {runs_by_dock[0]} runs in houses without"
            f" a dock, {ran_out[1]} of the {runs_by_dock[1]} with one)"
        )
    print(f"{len(houses)} houses, {len(behaviors)} behaviors, {len(jobs)} runs: {len(jobs) - bad} ran and verified, {bad} did not{out}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
