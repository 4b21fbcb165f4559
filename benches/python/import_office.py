"""Import speed: a 100 m x 50 m office as a ROS map at 0.05 m per pixel (2,000 x 1,000 pixels), written here,
then read with `cleansweep.import_map` (best of 5), and the world file it makes read back.

    .venv/bin/python benches/python/import_office.py [--run SEEDS] [--write FILE.toml]

The office: outer walls 0.2 m thick, a 2 m corridor along its length, 2 x 10 offices of 5 m x 24 m with 1 m
doors onto it, desks (1.6 m x 0.8 m) in each office, unknown beyond the walls. `--run N` also runs the
default behavior in it for N seeds and reports time to clean in lower bounds (slow: minutes).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

import cleansweep

RES = 0.05


def office(dir: Path) -> Path:
    px = lambda m: int(round(m / RES))  # noqa: E731
    w, h = px(100), px(50)
    a = np.full((h + 40, w + 40), 205, np.uint8)  # unknown margin of 1 m
    o = 20
    a[o : o + h, o : o + w] = 0
    t = px(0.2)
    a[o + t : o + h - t, o + t : o + w - t] = 254
    # the corridor: rows 24-26 m from the bottom; offices above and below, walls 0.1 m thick
    wall = px(0.1)
    for y_m in (24.0, 26.0):
        r = o + h - px(y_m)
        a[r - wall // 2 : r + wall - wall // 2, o : o + w] = 0
    for k in range(1, 20):
        c = o + px(5 * k)
        a[o : o + h - px(26), c : c + wall] = 0  # upper offices' side walls (image top is y = 50 m)
        a[o + h - px(24) : o + h, c : c + wall] = 0
    for k in range(20):
        x0 = o + px(5 * k + 2)  # doors 1 m wide
        for y_m in (24.0, 26.0):
            r = o + h - px(y_m)
            a[r - wall : r + wall, x0 : x0 + px(1.0)] = 254
        # a desk in each office
        for y_m in (10.0, 40.0):
            r = o + h - px(y_m)
            a[r : r + px(0.8), x0 : x0 + px(1.6)] = 0
    pgm = dir / "office.pgm"
    with open(pgm, "wb") as f:
        f.write(f"P5\n{a.shape[1]} {a.shape[0]}\n255\n".encode() + a.tobytes())
    yaml = dir / "office.yaml"
    yaml.write_text(f"image: office.pgm\nresolution: {RES}\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
    return yaml


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=int, default=0, metavar="SEEDS")
    ap.add_argument("--write", metavar="FILE.toml", help="also write the imported world file here (for the worlds bench)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        yaml = office(Path(d))
        times = []
        for _ in range(5):
            t0 = time.perf_counter()
            w = cleansweep.import_map(yaml)
            times.append(time.perf_counter() - t0)
        desc = w.describe()
        t0 = time.perf_counter()
        assert w.text is not None
        again = cleansweep.parse_world(w.text, "office.toml")
        reread = time.perf_counter() - t0
        assert again.describe()["polygons"] == desc["polygons"]
        if a.write:
            Path(a.write).write_text(w.text)
        print(f"office map          2,040 x 1,040 pixels at {RES} m ({yaml.name})")
        print(f"import              best {min(times):.3f} s, median {statistics.median(times):.3f} s")
        print(
            f"world               {desc['width']:g} x {desc['height']:g} units, {desc['polygons']} boxes; "
            f"world file {len(w.text) / 1e3:.0f} kB, read back in {reread:.3f} s"
        )
        if a.run:
            ratios = []
            for seed in range(a.run):
                s = cleansweep.run(world=w, seed=seed, max_steps=400_000, record_trace=False).summary
                ratios.append(s["ratio_to_lower_bound"] or float("inf"))
                print(f"  seed {seed}: completed {s['completed']}, ratio {ratios[-1]:.2f}")
            print(f"default behavior    median {statistics.median(ratios):.2f} lower bounds over {a.run} seeds")


if __name__ == "__main__":
    main()
