"""Random search for the "paper" preset (docs/paper-preset.md explains it).

Draws parameter sets around the lab's known values, scores each on tuning seeds (1000-1029, not the
evaluation seeds 0-29) by how far its median time to clean and median vacuum share are from the
paper's 7692 and 71%, in units of the issue's tolerances (15% and 5 points), and prints the best.

    .venv/bin/python tools/search_paper_preset.py --trials 300 --out docs/data/paper-search.csv
"""

import argparse
import csv
import json
import random
import statistics
import sys

import cleansweep._core as core

SPACE = {
    "noise.persistence": ("int", 5, 120),
    "noise.forage": ("real", 0.3, 1.5),
    "noise.acquire": ("real", 0.0, 0.6),
    "noise.vacuum": ("real", 0.0, 0.6),
    "goal.gain": ("real", 0.8, 6.0),
    "probe.gain": ("real", 0.6, 2.5),
    "probe.sphere": ("real", 0.3, 2.0),
    "avoid.gain": ("real", 0.1, 1.5),
    "avoid.sphere": ("real", 0.1, 1.5),
    "over_dirt.ahead": ("real", 0.5, 10.0),
    "dirt.give_up": ("int", 20, 300),
    "dirt.ignore_for": ("int", 0, 600),
    "dirt.visible_only": ("int", 0, 1),
}


# Where the search starts: the lab's values as SCHEMAS.md collects them (MissionLab/TeamBots gains, noise
# ~1 while wandering and ~0.2 while pursuing) with the prototype's saturating goal and probe gains.
START = {
    "obstacle.range": 1.0,
    "avoid.gain": 0.4,
    "avoid.sphere": 0.4,
    "avoid.safety": 0.0,
    "noise.persistence": 10,
    "noise.forage": 1.0,
    "noise.acquire": 0.2,
    "noise.vacuum": 0.1,
    "goal.gain": 4.5,
    "probe.gain": 1.5,
    "probe.sphere": 1.0,
    "dirt.range": 91.0,
    "dirt.visible_only": 1,
    "dirt.give_up": 200,
    "dirt.ignore_for": 300,
    "over_dirt.ahead": 6.0,
    "fsa.lost_goal": 1,
}


def score(params, seeds):
    out = [json.loads(s) for s in core.run_batch(seeds, 1, 60000, params=params)]
    ttc = statistics.median([s["time_to_clean"] or 10**9 for s in out])
    vac = statistics.median([s["vacuum_fraction"] for s in out])
    p99 = statistics.median([(s["milestones"]["0.99"] or 10**9) / s["lower_bound"] for s in out])
    return max(abs(ttc / 7692 - 1) / 0.15, abs(vac - 0.71) / 0.05), ttc, vac, p99


def draw(rng, base):
    p = dict(base)
    for k, (kind, lo, hi) in SPACE.items():
        if rng.random() < 0.5:  # perturb about half of the parameters each time
            p[k] = rng.randint(lo, hi) if kind == "int" else round(rng.uniform(lo, hi), 3)
    return p


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    seeds = list(range(1000, 1030))
    base = dict(START)
    best = (score(base, seeds), base)
    rows = []
    print("start", best[0], flush=True)
    for trial in range(a.trials):
        # half the draws explore around the best so far, half around the lab's starting point
        p = draw(rng, best[1] if trial % 2 else base)
        s = score(p, seeds)
        rows.append({**p, "score": s[0], "median_ttc": s[1], "median_vacuum": s[2], "median_p99_lb": s[3]})
        if s[0] < best[0][0]:
            best = (s, p)
            print(trial, s, json.dumps(p), flush=True)
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    print("best", best[0], json.dumps(best[1]))


if __name__ == "__main__":
    sys.exit(main())
