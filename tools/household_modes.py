"""The operating-modes trade-off of docs/household.md: fast_everywhere, careful_everywhere and household on the
bundled flat and dining_room over seeds 0..N-1, with 95% bootstrap confidence intervals of the medians (SciPy).

    .venv/bin/python tools/household_modes.py [--seeds 30] > docs/household.md   (the table part; see the page)
"""

from __future__ import annotations

import argparse

import numpy as np

import cleansweep
from cleansweep.reproduce import median_ci as ci

BEHAVIORS = ("fast_everywhere", "careful_everywhere", "household")
WORLDS = ("flat", "dining_room")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=30)
    a = ap.parse_args()
    print("| world | behavior | clean | time to clean, median [95% CI] | fragile impact energy, median [95% CI] | fragile impacts (median) | time in careful states |")
    print("|---|---|---|---|---|---|---|")
    med: dict = {}
    for w in WORLDS:
        for b in BEHAVIORS:
            out = cleansweep.run_batch(range(a.seeds), world=w, behavior=cleansweep.load_behavior(b), max_steps=200_000)
            ttc = [s["time_to_clean"] if s["completed"] else np.inf for s in out]
            fe = [s["impacts"]["fragile_energy"] for s in out]
            fc = [s["impacts"]["fragile_count"] for s in out]
            careful = np.median([sum(v for k, v in s["time_by_state"].items() if k.startswith("careful")) / max(1, s["steps"]) for s in out])
            t, tl, th = ci(ttc)
            e, el, eh = ci(fe)
            med[(w, b)] = (t, e)
            share = f"{careful:.0%}" if b == "household" else ("100%" if b.startswith("careful") else "0%")
            print(f"| `{w}` | `{b}` | {sum(s['completed'] for s in out)}/{a.seeds} | {t:,.0f} [{tl:,.0f}, {th:,.0f}] | "
                  f"{e:.2f} [{el:.2f}, {eh:.2f}] | {np.median(fc):.0f} | {share} |")
    print()
    for w in WORLDS:
        (tf, ef), (tc, _), (th, eh) = med[(w, "fast_everywhere")], med[(w, "careful_everywhere")], med[(w, "household")]
        print(f"- `{w}`: household's fragile energy is {eh / ef:.0%} of fast_everywhere's (target: at most 50%); it finishes "
              f"{1 - th / tc:+.0%} sooner than careful_everywhere (target: at least 10%) and takes {th / tf - 1:+.0%} longer than fast_everywhere.")


if __name__ == "__main__":
    main()
