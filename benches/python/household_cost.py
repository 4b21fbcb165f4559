"""What people, pets and clutter cost: the bundled flat_busy (three people, a dog, eight pieces of clutter) run
with and without its cast, the same seeds and behavior, one robot; agent-steps per second of each and their
ratio (issue 12: at most 1.5).

    .venv/bin/python benches/python/household_cost.py [--seeds 30] [--rounds 5]
"""

from __future__ import annotations

import argparse
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
WORLD = ROOT / "python/cleansweep/worlds/flat_busy.toml"


def cost(behavior: str, seeds: int, rounds: int) -> tuple[float, float, float, str]:
    """Both sides' agent-steps/s and the cost, from runs interleaved seed by seed (the worlds bench's
    `--cast-cost`): the machine's drifting speed touches both sides alike."""
    cmd = [
        "cargo",
        "run",
        "--release",
        "-q",
        "-p",
        "cleansweep-bench",
        "--bin",
        "worlds",
        "--",
        "--world",
        str(WORLD),
        "--behavior",
        str(ROOT / f"python/cleansweep/behaviors/{behavior}.sweep"),
        "--steps",
        "200000",
        "--seeds",
        str(seeds),
        "--cast-cost",
        str(rounds),
    ]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=ROOT).stdout
    get = lambda key: re.search(key + r"\s+([\d.]+)", out)  # noqa: E731
    with_, without, ratio = get("with cast"), get("without cast"), get("cost")
    rounds_line = re.search(r"cost per round\s+(.*)", out)
    assert with_ and without and ratio and rounds_line, out
    return float(without.group(1)), float(with_.group(1)), float(ratio.group(1)), rounds_line.group(1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--rounds", type=int, default=5)
    a = ap.parse_args()
    print(f"flat_busy, one robot, seeds 0-{a.seeds - 1}, each run to the end (trace off), {a.rounds} rounds")
    print(f"{'behavior':<22}{'without cast':>16}{'with cast':>14}{'cost':>8}   per round")
    for b in ("household", "vacuum_planned", "careful_everywhere"):
        off, on, ratio, per_round = cost(b, a.seeds, a.rounds)
        print(f"{b:<22}{off:>16,.0f}{on:>14,.0f}{ratio:>7.2f}x   {per_round}")


if __name__ == "__main__":
    main()
