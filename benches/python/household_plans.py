"""The default behavior on household plans imported from the formats people have: the five HouseExpo plans and the ROS
map of docs/examples (tools/make_example_plans.py writes them), and the bundled world files, over seeds 0..N-1.

    .venv/bin/python benches/python/household_plans.py [--seeds 30] [--markdown]

For each world: how many runs finished, the median time to clean in lower bounds with its 95% bootstrap interval (SciPy),
the median time to 99%, and the median time in minutes at the world's scale. `--markdown` prints the table of
docs/worlds.md.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import cleansweep
from cleansweep.reproduce import median_ci as ci
from cleansweep.units import duration

ROOT = Path(__file__).resolve().parent.parent.parent
PLANS = sorted((ROOT / "docs/examples/houseexpo").glob("*.json")) + [ROOT / "docs/examples/ros/two_bed_flat.yaml"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    rows = []
    worlds = [(p.relative_to(ROOT).as_posix(), cleansweep.load_world(p)) for p in PLANS]
    worlds += [(n, cleansweep.load_world(n)) for n in ("hallway", "dining_room", "flat", "office")]
    for label, w in worlds:
        t0 = time.perf_counter()
        out = cleansweep.run_batch(range(a.seeds), world=w, max_steps=200_000)
        took = time.perf_counter() - t0
        done = [s for s in out if s["completed"]]
        ratios = [s["ratio_to_lower_bound"] if s["completed"] else float("inf") for s in out]
        p99 = [s["milestones"]["0.99"] / s["lower_bound"] if s["milestones"]["0.99"] else float("inf") for s in out]
        m, lo, hi = ci(ratios) if len(done) == len(out) else (statistics.median(ratios), float("nan"), float("nan"))
        r0 = cleansweep.run(world=w, seed=0, max_steps=10)
        minutes = duration(statistics.median([s["time_to_clean"] or s["steps"] for s in out]), r0.world)
        rows.append((label, w.describe(), len(done), m, lo, hi, statistics.median(p99), minutes, took))
        if not a.markdown:
            print(
                f"{label:45s} {len(done):2d}/{len(out)} clean, median {m:.2f} LB [{lo:.2f}, {hi:.2f}], 99% at "
                f"{statistics.median(p99):.2f} LB, {minutes} ({took:.1f} s)"
            )
    if a.markdown:
        print("| world | size (units) | clean | time to clean, median [95% CI] (lower bounds) | 99% at | median time |")
        print("|---|---|---|---|---|---|")
        for label, d, n, m, lo, hi, p, minutes, _ in rows:
            print(f"| `{label}` | {d['width']:g} x {d['height']:g} | {n}/{a.seeds} | {m:.2f} [{lo:.2f}, {hi:.2f}] | {p:.2f} | {minutes} |")


if __name__ == "__main__":
    main()
