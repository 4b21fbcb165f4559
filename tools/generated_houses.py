"""Generated two-room houses, and how the household behaviors fare in them (docs/household.md, "Generated houses").

    .venv/bin/python tools/generated_houses.py [--houses 60] [--seeds 8] [--before OLD.sweep] [--keep DIR]

Each house is drawn from its number (Python's random): a wall with a door 1.6 to 3 units wide (thickness 0.2, 0.3
or 0.5), a region of a random kind on each side, up to eight circles, boxes and triangles (half of them fragile),
up to four people walking within a room or through the door, up to three pets, up to three kinds of clutter and,
seven times in ten, a dock. Houses the world checker refuses are reported and left out. Every house is run with
`household`, `fast_everywhere` and `careful_everywhere` (and `--before`, an older household file, for instance
`git show 59052b1:python/cleansweep/behaviors/household.sweep`) over seeds 0 to `--seeds` - 1, at most 200,000
time units each, and the medians are compared: fragile impact energy against `fast_everywhere`'s, time to clean
against `careful_everywhere`'s, and the houses with a seed never cleaned. `--keep DIR` writes the world files.
"""

from __future__ import annotations

import argparse
import multiprocessing
import random
import statistics
import sys
import tempfile
from pathlib import Path

import cleansweep

KINDS = ["hallway", "dining_room", "kitchen", "living_room", "bedroom", "bathroom", "office"]


def house(number: int) -> str:
    """House `number` as a world file."""
    r = random.Random(number)
    width, height = r.randint(14, 50), r.randint(10, 36)
    out = ["format = 1", f'name = "generated house {number}"', f"width = {width}", f"height = {height}"]
    xs = r.uniform(0.35, 0.65) * width
    door = r.uniform(1.6, 3.0)
    dy = r.uniform(1.0, height - door - 1.0)
    th = r.choice([0.3, 0.2, 0.5])
    out += ["[[wall]]", f"points = [[{xs:.3f}, 0], [{xs:.3f}, {dy:.3f}]]", f"thickness = {th}"]
    out += ["[[wall]]", f"points = [[{xs:.3f}, {dy + door:.3f}], [{xs:.3f}, {height}]]", f"thickness = {th}"]
    door_at = (xs, dy + door / 2)
    rooms = [(0.0, 0.0, xs, float(height)), (xs, 0.0, float(width), float(height))]
    for k, (x0, y0, x1, y1) in enumerate(rooms):
        out += ["[[region]]", f'name = "room{k}"', f'kind = "{r.choice(KINDS)}"', f"box = [{x0:.3f}, {y0:.3f}, {x1:.3f}, {y1:.3f}]"]
    solids: list[tuple[float, float, float]] = []

    def free(x: float, y: float, rad: float) -> bool:
        if x - rad < 0.2 or y - rad < 0.2 or x + rad > width - 0.2 or y + rad > height - 0.2:
            return False
        if abs(x - xs) < rad + th / 2 + 1.6:
            return False
        return all((a - x) ** 2 + (b - y) ** 2 >= (c + rad + 1.3) ** 2 for a, b, c in solids)

    for _ in range(r.randint(0, 8)):
        x, y = r.uniform(0, width), r.uniform(0, height)
        shape = r.choice(["circle", "box", "polygon"])
        s = r.uniform(0.15, 2.0)
        if not free(x, y, s * 1.5):
            continue
        solids.append((x, y, s * 1.5))
        out.append("[[obstacle]]")
        if shape == "circle":
            out.append(f"circle = [{x:.3f}, {y:.3f}, {s:.3f}]")
        elif shape == "box":
            out.append(f"box = [{x - s:.3f}, {y - s / 2:.3f}, {x + s:.3f}, {y + s / 2:.3f}]")
        else:
            out.append(f"polygon = [[{x - s:.3f}, {y - s:.3f}], [{x + s:.3f}, {y - s:.3f}], [{x:.3f}, {y + s:.3f}]]")
        out.append(f'kind = "{r.choice(["chair_leg", "table", "vase", "sofa"])}"')
        if r.random() < 0.5:
            out.append("fragile = true")

    def point_in(room: int, pad: float) -> tuple[float, float] | None:
        x0, y0, x1, y1 = rooms[room]
        for _ in range(200):
            x, y = r.uniform(x0 + pad, x1 - pad), r.uniform(y0 + pad, y1 - pad)
            if free(x, y, pad):
                return (x, y)
        return None

    if r.random() < 0.7:
        p = point_in(0, 0.9)
        if p:
            out += ["[dock]", f"x = {p[0]:.3f}", f"y = {p[1]:.3f}"]
    for k in range(r.randint(0, 4)):
        rad = r.uniform(0.4, 0.75)
        a, b = point_in(0, rad + 0.3), point_in(1, rad + 0.3)
        if not a or not b:
            continue
        d1, d2 = (door_at[0] - 1.2, door_at[1]), (door_at[0] + 1.2, door_at[1])
        if r.random() < 0.5:
            pts = [a, d1, d2, b, d2, d1]
        else:
            c = point_in(0, rad + 0.3)
            if not c:
                continue
            pts = [a, c]
        out += [
            "[[person]]",
            f'name = "p{k}"',
            f"radius = {rad:.3f}",
            f"speed = {r.uniform(1.0, 3.8):.3f}",
            "route = [" + ", ".join(f"[{x:.3f}, {y:.3f}]" for x, y in pts) + "]",
            f"pause = [0, {r.randint(0, 120)}]",
        ]
    for k in range(r.randint(0, 3)):
        out += [
            "[[pet]]",
            f'name = "pet{k}"',
            f'kind = "{r.choice(["dog", "cat"])}"',
            f"radius = {r.uniform(0.3, 0.6):.3f}",
            f"speed = {r.uniform(1.0, 3.0):.3f}",
        ]
    for _ in range(r.randint(0, 3)):
        out += clutter(r, ["shoe", "toy"], 6, (0.2, 0.5), (1, 2000), (50, 500, 1000), ["room0", "room1"])
    return "\n".join(out) + "\n"


def clutter(
    r: random.Random,
    kinds: list[str],
    most: int,
    radius: tuple[float, float],
    appear: tuple[int, int],
    stay: tuple[int, int, int],
    regions: list[str],
) -> list[str]:
    """A `[[clutter]]` table drawn from `r`: one of `kinds`, 1 to `most` pieces, a radius in `radius`, appearing by
    a time drawn from `appear`; six times in ten taken away after `[a, a + b]` (a in `stay[0:2]`, b up to
    `stay[2]`), and half the time kept to one of `regions`."""
    out = [
        "[[clutter]]",
        f'kind = "{r.choice(kinds)}"',
        f"count = {r.randint(1, most)}",
        f"radius = {r.uniform(*radius):.3f}",
        f"appear = [0, {r.randint(*appear)}]",
    ]
    if r.random() < 0.6:
        a = r.randint(stay[0], stay[1])
        out.append(f"stay = [{a}, {a + r.randint(0, stay[2])}]")
    if r.random() < 0.5:
        out.append(f'region = "{r.choice(regions)}"')
    return out


def one(job: tuple[str, str, str, int]) -> tuple[str, str, float | None, float]:
    """(house, behavior, time to clean or None, fragile energy) of one run; a run the engine refuses (its
    people cannot all start) is never cleaned."""
    path, name, behavior, seed = job
    try:
        s = cleansweep.run(world=path, behavior=behavior, seed=seed, max_steps=200_000, record_trace=False).summary
    except cleansweep.CleansweepError:
        return (path, name, None, 0.0)
    return (path, name, s["time_to_clean"], s["impacts"]["fragile_energy"])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--houses", type=int, default=60, help="how many houses (numbers 0 to N-1)")
    ap.add_argument("--seeds", type=int, default=8, help="seeds per house and behavior")
    ap.add_argument("--before", type=Path, help="an older household behavior file to compare with")
    ap.add_argument("--keep", type=Path, help="write the world files into this folder")
    a = ap.parse_args()
    if a.houses < 1 or a.seeds < 1:
        ap.error("--houses and --seeds must be at least 1")
    if a.before is not None and not a.before.is_file():
        ap.error(f"--before: no file {a.before}")
    if a.keep is not None:
        a.keep.mkdir(parents=True, exist_ok=True)
        report(a, a.keep)
    else:
        with tempfile.TemporaryDirectory(prefix="houses-") as folder:
            report(a, Path(folder))
    return 0


def report(a: argparse.Namespace, folder: Path) -> None:
    """Write the houses into `folder`, run them, and print the comparison."""
    houses = []
    for n in range(a.houses):
        path = folder / f"house{n}.toml"
        path.write_text(house(n))
        try:
            cleansweep.load_world(path)
        except cleansweep.CleansweepError as e:
            print(f"house {n} refused: {str(e).splitlines()[0]}")
            continue
        houses.append(str(path))
    behaviors = {"household": "household", "fast": "fast_everywhere", "careful": "careful_everywhere"}
    if a.before is not None:
        behaviors["before"] = str(a.before)
    jobs = [(h, name, b, s) for h in houses for name, b in behaviors.items() for s in range(a.seeds)]
    with multiprocessing.Pool() as pool:
        results = pool.map(one, jobs, chunksize=8)
    by: dict[tuple[str, str], list[tuple[float | None, float]]] = {}
    for h, name, t, e in results:
        by.setdefault((h, name), []).append((t, e))

    def energy(h: str, name: str) -> float:
        return statistics.median(e for _, e in by[(h, name)])

    def time(h: str, name: str) -> float | None:
        ts = [t for t, _ in by[(h, name)] if t is not None]
        return statistics.median(ts) if ts else None

    def unfinished(name: str) -> int:
        return sum(1 for h in houses if any(t is None for t, _ in by[(h, name)]))

    print(f"{len(houses)} houses, {a.seeds} seeds each")
    hit = [h for h in houses if energy(h, "fast") > 0.05]
    print(f"houses where fast_everywhere hits something fragile: {len(hit)}")
    for name in [n for n in ("household", "before") if n in behaviors]:
        half = sum(1 for h in hit if energy(h, name) <= 0.5 * energy(h, "fast"))
        more = sum(1 for h in hit if energy(h, name) > energy(h, "fast"))
        print(f"  {name}: fragile energy at most half of fast_everywhere's in {half}, more than it in {more}")
    for name in behaviors:
        print(f"houses with a seed never cleaned, {name}: {unfinished(name)}")
    both = [h for h in houses if time(h, "household") and time(h, "careful")]
    sooner = sum(1 for h in both if time(h, "household") <= 0.9 * time(h, "careful"))
    print(f"household at least 10% sooner than careful_everywhere: {sooner} of {len(both)}")
    if "before" in behaviors:
        ratios = [time(h, "household") / time(h, "before") for h in houses if time(h, "household") and time(h, "before")]
        if ratios:
            print(f"time to clean, household over before: median {statistics.median(ratios):.2f} ({min(ratios):.2f} to {max(ratios):.2f})")


if __name__ == "__main__":
    sys.exit(main())
