"""What people, pets and clutter cost: the bundled flat_busy (three people, a dog, eight pieces of clutter) run
with and without its cast, the same seeds and behavior, one robot; agent-steps per second of each and their
ratio (issue 12: at most 1.5).

    .venv/bin/python benches/python/household_cost.py [--seeds 30] [--passes 5]
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
WORLD = ROOT / "python/cleansweep/worlds/flat_busy.toml"


def rate(behavior: str, seeds: int, without: bool) -> float:
    cmd = ["cargo", "run", "--release", "-q", "-p", "cleansweep-bench", "--bin", "worlds", "--", "--world", str(WORLD),
           "--behavior", str(ROOT / f"python/cleansweep/behaviors/{behavior}.sweep"), "--steps", "200000", "--seeds", str(seeds)]
    out = subprocess.run(cmd + (["--without-cast"] if without else []), capture_output=True, text=True, check=True, cwd=ROOT).stdout
    m = re.search(r"agent-steps/s\s+(\d+)", out)
    assert m, out
    return float(m.group(1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--passes", type=int, default=5)
    a = ap.parse_args()
    print(f"flat_busy, one robot, seeds 0-{a.seeds - 1}, each run to the end (trace off)")
    print(f"{'behavior':<22}{'without cast':>16}{'with cast':>14}{'cost':>8}   per pass: median (range)")
    for b in ("household", "vacuum_planned", "careful_everywhere"):
        # the two one right after the other, pass after pass: the machine's speed drifts, a pair's ratio less so
        pairs = [(rate(b, a.seeds, True), rate(b, a.seeds, False)) for _ in range(a.passes)]
        ratios = sorted(off / on for off, on in pairs)
        off, on = max(p[0] for p in pairs), max(p[1] for p in pairs)
        # the cost is the ratio of the fastest passes (the machine's noise only ever slows a pass)
        print(f"{b:<22}{off:>16,.0f}{on:>14,.0f}{off / on:>7.2f}x   {statistics.median(ratios):.2f}x ({ratios[0]:.2f}-{ratios[-1]:.2f})")


if __name__ == "__main__":
    main()
