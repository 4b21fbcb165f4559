"""The random search behind vacuum_planned's values (docs/worlds.md, "The default behavior in houses").

    .venv/bin/python tools/search_household.py [--trials 80]

Starts from the paper's task with the planner and detect-dirt by path, draws `--trials` parameter sets uniformly from
the ranges below (Python's random, seed 1), and scores each by its worst median time to clean (in lower bounds) over
the bundled worlds hallway, dining_room, flat and office on seeds 1000-1019: seeds and plans that the reported figures
(seeds 0-29, the example plans of docs/examples) never use. Prints every improvement and the best set.
"""

from __future__ import annotations

import argparse
import random
import statistics

import cleansweep

TRAIN = ("hallway", "dining_room", "flat", "office")
SEEDS = range(1000, 1020)
BASE = {"dd.by_path": 1, "dd.range": 10000}
SPACE = {
    "A_v.b4.gain": (0.5, 3.0),
    "A_v.b2.gain": (0.0, 0.4),
    "od.ahead": (1.0, 8.0),
    "A_a.b3.gain": (2.0, 8.0),
    "b2.persistence": (5, 150),
    "A_a.b2.gain": (0.0, 0.5),
    "b1.gain": (0.3, 1.2),
}


def score(overrides: dict, worlds) -> tuple[float, list[float]]:
    b = cleansweep.load_behavior("vacuum_planned", overrides)
    meds = []
    for w in worlds:
        out = cleansweep.run_batch(SEEDS, world=w, behavior=b, max_steps=100_000)
        meds.append(statistics.median([s["ratio_to_lower_bound"] or 50.0 for s in out]))
    return max(meds), meds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=80)
    a = ap.parse_args()
    worlds = [cleansweep.load_world(n) for n in TRAIN]
    rng = random.Random(1)
    best = None
    for k in range(a.trials):
        ov = dict(BASE)
        for p, (lo, hi) in SPACE.items():
            v = lo + (hi - lo) * rng.random()
            ov[p] = round(v) if p == "b2.persistence" else round(v, 2)
        worst, meds = score(ov, worlds)
        if best is None or worst < best[0]:
            best = (worst, ov)
            print(f"trial {k}: worst median {worst:.2f} LB ({', '.join(f'{n} {m:.2f}' for n, m in zip(TRAIN, meds))}): {ov}", flush=True)
    print("best:", best)


if __name__ == "__main__":
    main()
