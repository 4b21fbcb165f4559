"""Write the example household plans of docs/worlds.md: five homes as HouseExpo JSON (docs/examples/houseexpo/) and one
of them as a ROS occupancy grid (docs/examples/ros/), in the formats WORLDS.md documents, flaws included.

    .venv/bin/python tools/make_example_plans.py

A plan is an outer outline (metres, counter-clockwise) and interior walls, each a 0.1 m slit cut into the outline
from one of its edges (HouseExpo's way: the floor is one polygon); a wall stops short of the opposite side, and that
gap is the door. Room boxes are rough on purpose, as HouseExpo's are: they overlap and reach past the walls. Each
home carries one of HouseExpo's real flaws: a repeated vertex, near-equal coordinates, a closing vertex repeated, a
tiny self-crossing kink.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SLIT = 0.1


def wall(at: float, length: float, left: list | None = None, right: list | None = None) -> dict:
    """A wall cut into whatever it stands on (an outline edge or another wall's side), `at` metres along it, reaching
    `length` metres in; `left` / `right`: walls standing on its two sides (positions measured from its base)."""
    return {"at": at, "length": length, "left": left or [], "right": right or []}


def _side(a: np.ndarray, b: np.ndarray, walls: list[dict], out: list) -> None:
    """Walk from a to b (the floor on the left), cutting each wall standing on this side into the outline."""
    d = (b - a) / np.linalg.norm(b - a)
    n = np.array([-d[1], d[0]])  # into the floor
    out.append(list(a))
    for w in sorted(walls, key=lambda w: w["at"]):
        p0, p1 = a + d * (w["at"] - SLIT / 2), a + d * (w["at"] + SLIT / 2)
        t0, t1 = p0 + n * w["length"], p1 + n * w["length"]
        # up the wall's first side (its `left` walls: the floor is on our left, away from the wall), across its tip,
        # and back down its second side (positions along it counted from the base)
        _side(p0, t0, w["left"], out)
        out.append(list(t0))
        _side(t1, p1, [dict(v, at=w["length"] - v["at"]) for v in w["right"]], out)
        out.append(list(p1))


def trace(outline: list[tuple[float, float]], walls: dict[int, list[dict]]) -> list[list[float]]:
    """The floor polygon: `outline` (counter-clockwise) with the walls standing on each edge cut in as 0.1 m slits."""
    out: list = []
    n = len(outline)
    for k in range(n):
        _side(np.array(outline[k], float), np.array(outline[(k + 1) % n], float), walls.get(k, []), out)
    pts = [[round(float(x), 3), round(float(y), 3)] for x, y in out]
    return [p for i, p in enumerate(pts) if i == 0 or p != pts[i - 1]]


# a wall's `at` is measured from its edge's start; outline edges run counter-clockwise: for a box (0,0)-(W,H), edge 0 is
# the bottom (left to right), 1 the right side (upwards), 2 the top (right to left), 3 the left side (downwards)
HOMES = {
    # a studio: one room, a bathroom in a corner behind a door, a kitchen niche
    "studio": dict(
        outline=[(0, 0), (7, 0), (7, 5.5), (0, 5.5)],
        walls={0: [wall(2.4, 2.3)], 3: [wall(3.2, 1.4)], 1: [wall(3.0, 1.4)]},
        rooms={"Bathroom": [[0, 0, 2.5, 2.3]], "Living_Room": [[0, 0, 7.2, 5.6]], "Kitchen": [[4.6, 2.8, 7.0, 5.5]]},
        flaw="repeat",
    ),
    # a two-bedroom flat: a hall along the bottom, two bedrooms and a living room above it
    "two_bed_flat": dict(
        outline=[(0, 0), (12, 0), (12, 8), (0, 8)],
        walls={2: [wall(4.0, 5.0), wall(8.0, 5.0)], 3: [wall(5.8, 3.1)], 1: [wall(2.2, 3.1)]},
        rooms={
            "Hallway": [[0, 0, 12, 2.3]],
            "Bedroom": [[0, 2.1, 4.1, 8.0], [7.9, 2.1, 12.2, 8.1]],
            "Living_Room": [[3.9, 2.0, 8.1, 8.0]],
            "Dining_Room": [[3.9, 2.0, 8.1, 8.0]],
        },
        flaw="near_equal",
    ),
    # an L-shaped house: living, dining and kitchen in the long arm, two bedrooms in the short one
    "l_house": dict(
        outline=[(0, 0), (14, 0), (14, 6), (6, 6), (6, 12), (0, 12)],
        walls={0: [wall(6.0, 4.8), wall(10.0, 4.8)], 5: [wall(3.0, 5.1), wall(6.0, 4.8)]},
        rooms={
            "Living_Room": [[0, 0, 6.1, 6.1]],
            "Dining_Room": [[5.9, 0, 10.1, 6.0]],
            "Kitchen": [[9.9, 0, 14, 6.2]],
            "Bedroom": [[0, 6.0, 6.0, 9.1], [0, 8.9, 6.2, 12.1]],
        },
        flaw="closed",
    ),
    # a flat off a long corridor: four rooms with doors onto it
    "corridor_flat": dict(
        outline=[(0, 0), (18, 0), (18, 7), (0, 7)],
        walls={0: [wall(x, 4.3, left=[wall(4.25, 1.4)], right=[wall(4.25, 1.4)]) for x in (4.5, 9.0, 13.5)], 3: [wall(7 - 4.3, 2.0)], 1: [wall(4.3, 2.0)]},
        rooms={
            "Bedroom": [[0, 0, 4.6, 4.3], [4.4, 0, 9.1, 4.3]],
            "Bathroom": [[8.9, 0, 13.6, 4.4]],
            "Kitchen": [[13.4, 0, 18.0, 4.3]],
            "Corridor": [[0, 4.0, 18, 7.0]],
        },
        flaw="kink",
    ),
    # a bigger house: three rooms on each side of a hall
    "big_house": dict(
        outline=[(0, 0), (16, 0), (16, 12), (0, 12)],
        walls={
            0: [wall(x, 4.5, left=[wall(4.45, 1.5)], right=[wall(4.45, 1.5)]) for x in (5.5, 11.0)],
            2: [wall(16 - x, 4.5, left=[wall(4.45, 1.5)], right=[wall(4.45, 1.5)]) for x in (5.0, 10.5)],
            3: [wall(12 - 7.5, 2.5), wall(12 - 4.5, 2.5)],
            1: [wall(4.5, 2.5), wall(7.5, 2.5)],
        },
        rooms={
            "Living_Room": [[0, 0, 5.6, 4.5]],
            "Dining_Room": [[5.4, 0, 11.1, 4.6]],
            "Kitchen": [[10.9, 0, 16, 4.5]],
            "Bedroom": [[0, 7.4, 5.1, 12], [4.9, 7.4, 10.6, 12.2]],
            "Bathroom": [[10.4, 7.4, 16, 12]],
            "Hallway": [[0, 4.4, 16.1, 7.6]],
        },
        flaw="repeat",
    ),
}


def with_flaw(verts: list[list[float]], flaw: str) -> list[list[float]]:
    v = [list(p) for p in verts]
    if flaw == "repeat":  # a vertex repeated (in place, and later as a spike out and back: zero area)
        v.insert(3, list(v[3]))
        k = len(v) // 2
        v[k + 1 : k + 1] = [list(v[k - 1]), list(v[k])]
    elif flaw == "near_equal":  # a corner off by a few micrometres
        v[1][0] += 4e-6
        v[2][0] -= 3e-6
    elif flaw == "closed":  # the first vertex repeated at the end
        v.append(list(v[0]))
    elif flaw == "kink":  # a tiny bow tie on the bottom edge: the outline crosses itself
        x = v[1][0] / 2
        k = [[x, 0.0], [x + 0.05, -0.03], [x + 0.05, 0.0], [x, -0.03], [x + 0.1, 0.0]]
        v[1:1] = [list(p) for p in k]
    return v


def plan(name: str, spec: dict) -> dict:
    verts = with_flaw(trace(spec["outline"], spec["walls"]), spec["flaw"])
    xs, ys = [p[0] for p in verts], [p[1] for p in verts]
    return {
        "id": name,
        "room_num": sum(len(b) for b in spec["rooms"].values()),
        "bbox": {"min": [min(xs), min(ys)], "max": [max(xs), max(ys)]},
        "verts": verts,
        "room_category": spec["rooms"],
    }


def rasterise(p: dict, res: float = 0.05) -> np.ndarray:
    """The plan as a ROS map image: free inside the floor, walls 0.1 m around it, unknown beyond, a little noise."""
    from matplotlib.path import Path as MPath

    v = np.array(p["verts"])
    x0, y0 = v.min(0) - 0.5
    x1, y1 = v.max(0) + 0.5
    nx, ny = math.ceil((x1 - x0) / res), math.ceil((y1 - y0) / res)
    xs = x0 + (np.arange(nx) + 0.5) * res
    ys = y1 - (np.arange(ny) + 0.5) * res  # row 0 at the top
    X, Y = np.meshgrid(xs, ys)
    inside = MPath(v).contains_points(np.column_stack([X.ravel(), Y.ravel()])).reshape(ny, nx)
    img = np.full((ny, nx), 205, np.uint8)  # unknown
    grown = inside.copy()
    for dy in (-2, -1, 0, 1, 2):
        for dx in (-2, -1, 0, 1, 2):
            grown |= np.roll(np.roll(inside, dy, 0), dx, 1)
    img[grown] = 0  # walls
    img[inside] = 254
    rng = np.random.default_rng(7)  # scan noise: a few stray occupied pixels on the floor, a few unknown
    speck = rng.random(img.shape) < 0.0008
    img[speck & inside] = 0
    return img


def main() -> None:
    for name, spec in HOMES.items():
        p = plan(name, spec)
        (ROOT / "docs/examples/houseexpo" / f"{name}.json").write_text(json.dumps(p, indent=1) + "\n")
    img = rasterise(plan("two_bed_flat", HOMES["two_bed_flat"]))
    ros = ROOT / "docs/examples/ros"
    (ros / "two_bed_flat.pgm").write_bytes(f"P5\n{img.shape[1]} {img.shape[0]}\n255\n".encode() + img.tobytes())
    (ros / "two_bed_flat.yaml").write_text(
        "image: two_bed_flat.pgm\nresolution: 0.05\norigin: [-3.25, -1.5, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
    )
    print("wrote", ", ".join(HOMES), "and docs/examples/ros/two_bed_flat.yaml")


if __name__ == "__main__":
    main()
