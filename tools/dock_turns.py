"""A team at the one dock: how often a team of household robots runs out of charge, by team size and battery
(docs/household.md, "A team at the one dock").

    .venv/bin/python tools/dock_turns.py [--world flat] [--behavior household] [--seeds 30]
        [--robots 1 2 3 4 6] [--batteries 800 600] [--steps 8000]

Every (battery, robots, seed) is one run, `cleansweep.run(world=W, behavior=B, agents=N, seed=s, battery=T,
max_steps=steps)`, seeds 0 to S - 1. The table gives, per battery and team size, the runs in which some robot ran
out, the runs that cleaned the floor, their median time to clean, and the charging sessions begun over all the
runs. `--behavior` takes a bundled name or a file, so that an older household (say `git show
8deec2d:python/cleansweep/behaviors/household.sweep > old.sweep`) can be set beside the current one.
"""

from __future__ import annotations

import argparse
import statistics
import sys

import cleansweep


def table(world: str, behavior: str, seeds: int, robots: list[int], batteries: list[int], steps: int) -> str:
    rows = [
        f"`{behavior}` in `{world}`, seeds 0-{seeds - 1}, at most {steps:,} time units:",
        "",
        "| battery | robots | ran out | clean | median time to clean | charges |",
        "|---|---|---|---|---|---|",
    ]
    for battery in batteries:
        for n in robots:
            out = clean = charges = 0
            times = []
            for seed in range(seeds):
                s = cleansweep.run(world=world, behavior=behavior, agents=n, seed=seed, battery=battery, max_steps=steps).summary
                out += bool(s["battery"]["ran_out"])
                charges += s["battery"]["charges"]
                if s["completed"]:
                    clean += 1
                    times.append(s["time_to_clean"])
            median = f"{statistics.median(times):,.0f}" if times else "-"
            rows.append(f"| {battery} | {n} | {out}/{seeds} | {clean}/{seeds} | {median} | {charges:,} |")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="flat", help="a bundled world's name or a world file (default: flat)")
    ap.add_argument("--behavior", default="household", help="a bundled behavior's name or a .sweep file")
    ap.add_argument("--seeds", type=int, default=30, help="seeds 0 to S - 1 (default: 30)")
    ap.add_argument("--robots", type=int, nargs="+", default=[1, 2, 3, 4, 6], help="team sizes")
    ap.add_argument("--batteries", type=int, nargs="+", default=[800, 600], help="batteries (time units)")
    ap.add_argument("--steps", type=int, default=8000, help="the most time units of a run (default: 8000)")
    a = ap.parse_args(argv)
    if a.seeds < 1 or a.steps < 1 or min(a.robots) < 1 or min(a.batteries) < 1:
        ap.error("--seeds, --steps, --robots and --batteries must be at least 1")
    try:
        print(table(a.world, a.behavior, a.seeds, a.robots, a.batteries, a.steps))
    except cleansweep.CleansweepError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
