"""The household's experiments (docs/household-results.md): operating modes on and off, people and pets on and
off, battery sizes; medians with 95% bootstrap confidence intervals (SciPy) and plots.

Each table is a batch of seeds run on every core (:func:`cleansweep.run_batch`); the same seeds give the same
report on every machine.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from cleansweep.records import RunDirError
from cleansweep.reproduce import median_ci

MODES = ("fast_everywhere", "careful_everywhere", "household")
MAX_STEPS = 200_000
# the bundled houses keep the default scale (WORLDS.md: a unit is a 0.34 m robot)
METRES_PER_UNIT = 0.34


def _batch(seeds: int, threads: int, world: str, behavior: str, battery: float | None = None) -> list[dict]:
    import cleansweep

    return cleansweep.run_batch(range(seeds), world=world, behavior=cleansweep.load_behavior(behavior), max_steps=MAX_STEPS, threads=threads, battery=battery)


def _ttc(out: list[dict]) -> np.ndarray:
    return np.array([s["time_to_clean"] if s["completed"] else np.inf for s in out], dtype=float)


def _fmt_ci(x, digits: int = 0) -> str:
    m, lo, hi = median_ci(x)
    f = lambda v: "never" if not np.isfinite(v) else f"{v:,.{digits}f}"
    return f"{f(m)} [{f(lo)}, {f(hi)}]"


def modes(seeds: int, threads: int, progress) -> tuple[list[str], dict]:
    """Operating modes on (household) and off (one configuration everywhere), on flat and dining_room."""
    rows = [
        "| world | behavior | clean | time to clean, median [95% CI] | fragile impact energy, median [95% CI] | "
        "fragile impacts (median) | time in careful states |",
        "|---|---|---|---|---|---|---|",
    ]
    res: dict = {}
    for w in ("flat", "dining_room"):
        for b in MODES:
            progress(f"modes: {b} in {w}")
            out = _batch(seeds, threads, w, b)
            res[(w, b)] = out
            careful = np.median([sum(v for k, v in s["time_by_state"].items() if k.startswith("careful")) / max(1, s["steps"]) for s in out])
            rows.append(
                f"| `{w}` | `{b}` | {sum(s['completed'] for s in out)}/{seeds} | {_fmt_ci(_ttc(out))} | "
                f"{_fmt_ci([s['impacts']['fragile_energy'] for s in out], 2)} | "
                f"{np.median([s['impacts']['fragile_count'] for s in out]):.0f} | "
                f"{careful if b == 'household' else (1.0 if b.startswith('careful') else 0.0):.0%} |"
            )
    notes = []
    for w in ("flat", "dining_room"):
        tf, ef = np.median(_ttc(res[(w, "fast_everywhere")])), np.median([s["impacts"]["fragile_energy"] for s in res[(w, "fast_everywhere")]])
        tc = np.median(_ttc(res[(w, "careful_everywhere")]))
        th, eh = np.median(_ttc(res[(w, "household")])), np.median([s["impacts"]["fragile_energy"] for s in res[(w, "household")]])
        notes.append(
            f"- `{w}`: household's fragile energy is {eh / ef:.0%} of fast_everywhere's (target: at most 50%); it finishes "
            f"{1 - th / tc:+.0%} sooner than careful_everywhere (target: at least 10%) and takes {th / tf - 1:+.0%} "
            "longer than fast_everywhere."
        )
    return rows + [""] + notes, res


def people(seeds: int, threads: int, progress) -> tuple[list[str], dict]:
    """People and pets on (flat_busy: three people, a dog, eight pieces of clutter) and off (flat)."""
    rows = [
        "| world | behavior | clean | time to clean, median [95% CI] | contacts (median, max) | least clearance, median (m) | "
        "time in personal space, median [95% CI] | giving way (median) | under clutter at the end (median) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    res: dict = {}
    for w in ("flat", "flat_busy"):
        for b in MODES:
            progress(f"people: {b} in {w}")
            out = _batch(seeds, threads, w, b)
            res[(w, b)] = out
            act = [s["actors"] for s in out if s.get("actors") is not None]
            if not act:
                people_cols = "- | - | - | -"
            else:
                contacts = [a["contacts"] for a in act]
                least = np.median([a["min_clearance"] for a in act]) * METRES_PER_UNIT
                way = np.median([s["time_by_state"].get("give_way", 0) for s in out])
                people_cols = (
                    f"{np.median(contacts):.0f}, {max(contacts)} | {least:.2f} | {_fmt_ci([a['time_personal'] for a in act])} | {way:.0f}"
                    if b == "household"
                    else f"{np.median(contacts):.0f}, {max(contacts)} | {least:.2f} | {_fmt_ci([a['time_personal'] for a in act])} | -"
                )
            occ = "-" if out[0].get("occluded_at_end") is None else f"{np.median([s['occluded_at_end'] for s in out]):.0f}"
            rows.append(f"| `{w}` | `{b}` | {sum(s['completed'] for s in out)}/{seeds} | {_fmt_ci(_ttc(out))} | {people_cols} | {occ} |")
    return rows, res


def batteries(seeds: int, threads: int, progress) -> tuple[list[str], dict]:
    """household with batteries of several sizes, on flat and flat_busy; fast_everywhere (which never goes home)
    beside it."""
    rows = [
        "| world | behavior | battery | clean | time to clean, median [95% CI] | charges (median) | time charging (median) | ran out |",
        "|---|---|---|---|---|---|---|---|",
    ]
    res: dict = {}
    for w in ("flat", "flat_busy"):
        lb = _batch(1, threads, w, "household")[0]["lower_bound"]
        sizes: list[float | None] = [None, 1200, 600, 300, round(lb)]
        for b in ("household", "fast_everywhere"):
            for size in sizes if b == "household" else [600]:
                progress(f"battery: {b} in {w} with {size}")
                out = _batch(seeds, threads, w, b, size)
                res[(w, b, size)] = out
                bat = [s.get("battery") or {} for s in out]
                label = "none" if size is None else (f"{size:,} (one lower bound)" if size == round(lb) else f"{size:,}")
                cols = (
                    "- | - | -"
                    if size is None
                    else (
                        f"{np.median([x['charges'] for x in bat]):.0f} | {np.median([x['time_charging'] for x in bat]):.0f} | "
                        f"{sum(x['ran_out'] for x in bat)}/{seeds}"
                    )
                )
                rows.append(f"| `{w}` | `{b}` | {label} | {sum(s['completed'] for s in out)}/{seeds} | {_fmt_ci(_ttc(out))} | {cols} |")
    return rows, res


def _plots(img_dir: Path, mres: dict, pres: dict, bres: dict) -> dict[str, Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figs = {}
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    for ax, w in zip(axes, ("flat", "dining_room")):
        for b in MODES:
            out = mres[(w, b)]
            ax.scatter(_ttc(out), [s["impacts"]["fragile_energy"] for s in out], s=12, label=b, alpha=0.8)
        ax.set_title(w, fontsize=9)
        ax.set_xlabel("time to clean (time units)")
        ax.set_ylabel("fragile impact energy")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    figs["modes"] = img_dir / "household-modes.png"
    fig.savefig(figs["modes"], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 3.2))
    names = [f"{b}\n{w}" for w in ("flat", "flat_busy") for b in MODES]
    data = [_ttc(pres[(w, b)]) for w in ("flat", "flat_busy") for b in MODES]
    ax.boxplot([d[np.isfinite(d)] for d in data], tick_labels=names)
    ax.tick_params(labelsize=6)
    ax.set_ylabel("time to clean (time units)")
    ax.set_title("people, pets and clutter off (flat) and on (flat_busy)", fontsize=9)
    fig.tight_layout()
    figs["people"] = img_dir / "household-people.png"
    fig.savefig(figs["people"], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 3.2))
    for w in ("flat", "flat_busy"):
        sizes = sorted(k[2] for k in bres if k[0] == w and k[1] == "household" and k[2] is not None)
        med = [np.median(_ttc(bres[(w, "household", s)])) for s in sizes]
        ax.plot(sizes, med, "o-", label=w)
        none = np.median(_ttc(bres[(w, "household", None)]))
        ax.axhline(none, ls=":", lw=0.8, color=ax.lines[-1].get_color())
    ax.set_xlabel("battery (time units of running)")
    ax.set_ylabel("median time to clean")
    ax.set_title("household with a battery (dotted: without)", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    figs["battery"] = img_dir / "household-battery.png"
    fig.savefig(figs["battery"], dpi=110)
    plt.close(fig)
    return figs


def household_report(
    seeds: int = 30, out: Path = Path("household-results.md"), img_dir: Path | None = None, force: bool = False, threads: int = 0, progress=print
) -> Path:
    """Run the household's experiments over ``seeds`` seeds and write the report to ``out``."""
    out = Path(out)
    img_dir = Path(img_dir) if img_dir else out.parent / "img"
    if out.exists() and not force:
        raise RunDirError(f"{out} already exists; pass --force to regenerate it")
    if seeds < 2:
        raise RunDirError("--seeds must be at least 2 (the statistics need more than one run)")
    try:
        img_dir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise RunDirError(f"cannot write into {img_dir}: {e.strerror}") from None
    t0 = time.time()
    mrows, mres = modes(seeds, threads, progress)
    prows, pres = people(seeds, threads, progress)
    brows, bres = batteries(seeds, threads, progress)
    figs = _plots(img_dir, mres, pres, bres)
    rel = lambda p: os.path.relpath(p, out.parent)  # noqa: E731
    text = "\n".join(
        [
            "# The household, measured",
            "",
            f"Generated by `cleansweep household-report --seeds {seeds}` in {time.time() - t0:.0f} s (seeds 0-{seeds - 1}, at most "
            f"{MAX_STEPS:,} time units; medians with 95% bootstrap confidence intervals; a run that never finishes counts as "
            "never, so a median of never means half or more did not finish). docs/household.md explains what is measured.",
            "",
            "## Operating modes on and off",
            "",
            "`household` switches to the careful configuration in and before the dining room; `fast_everywhere` and "
            "`careful_everywhere` keep one configuration everywhere.",
            "",
            *mrows,
            "",
            f"![fragile impact energy against time to clean]({rel(figs['modes'])})",
            "",
            "## People and pets on and off",
            "",
            "`flat_busy` is `flat` with three people walking their rounds, a dog and eight pieces of clutter (shoes that come "
            "and go in the hallway, toys that stay in the living room). Contacts count (time unit, robot, actor) triples "
            "within 0.01 units; personal space is 1.2 m of clearance; `household` gives way (the `give_way` state) when "
            "someone comes within half a unit.",
            "",
            *prows,
            "",
            f"![time to clean with and without the household]({rel(figs['people'])})",
            "",
            "## Battery sizes",
            "",
            "Running costs 1 unit of charge per time unit, 1.5 with the vacuum on; charging at the dock adds 2% of a full "
            "charge per time unit. One lower bound is the world's lower bound on the time to clean, in time units.",
            "",
            *brows,
            "",
            f"![time to clean against the battery's size]({rel(figs['battery'])})",
            "",
        ]
    )
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent)
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, out)
    return out
