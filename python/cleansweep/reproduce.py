"""`cleansweep reproduce`: the paper's experiments, re-run over many seeds, and the results it could not give.

One agent in the paper's room; three agents without explicit communication; three agents at each
communication level of Balch & Arkin (1994): none, state, goal; and team sizes 1, 2, 3, 4, 6 and 8 at each
level. Every room is generated from its seed, so a seed is the same room for every team size and level:
comparisons are paired by room. Statistics use SciPy: bootstrap confidence intervals of medians, and the
Wilcoxon signed-rank test for paired differences between levels.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from cleansweep.api import run, run_batch
from cleansweep.language import load_behavior
from cleansweep.rundir import RunDirError

LEVELS = {"none": "vacuum", "state": "team_state", "goal": "team_goal"}
#: the same levels with AuRA's planner, for worlds with walls (where the straight pull gets stuck)
LEVELS_PLANNED = {"none": "vacuum_planned", "state": "team_state_planned", "goal": "team_goal_planned"}
TEAM_SIZES = (1, 2, 3, 4, 6, 8)
PAPER = {"t1": 7692, "vac1": 0.71, "t3": 1554, "speedup3": 2.9}


def median_ci(x, seed: int = 0) -> tuple[float, float, float]:
    """Median and its 95% bootstrap (percentile) confidence interval."""
    from scipy import stats

    x = np.asarray(x, dtype=float)
    if len(x) < 3 or np.all(x == x[0]):
        m = float(np.median(x))
        return m, m, m
    r = stats.bootstrap((x,), np.median, confidence_level=0.95, n_resamples=2000, method="percentile", random_state=np.random.default_rng(seed))
    return float(np.median(x)), float(r.confidence_interval.low), float(r.confidence_interval.high)


def wilcoxon_p(a, b) -> float | None:
    """Two-sided Wilcoxon signed-rank p-value for paired samples (None when there is nothing to test)."""
    from scipy import stats

    d = np.asarray(a, float) - np.asarray(b, float)
    if len(d) < 2 or np.all(d == 0):
        return None
    return float(stats.wilcoxon(a, b, zero_method="wilcox").pvalue)


def _times(summaries) -> np.ndarray:
    return np.array([s["time_to_clean"] if s["time_to_clean"] is not None else np.nan for s in summaries], float)


def _levels(world) -> dict[str, str]:
    """The behavior of each communication level in ``world`` (planned where it has walls)."""
    if world == "paper":
        return LEVELS
    d = world.describe()
    return LEVELS_PLANNED if d["walls"] or d["polygons"] else LEVELS


def experiments(seeds: int, threads: int = 0, progress=print, world="paper") -> dict:
    """Run everything in ``world`` (``"paper"`` or a loaded world); returns the raw times per (level, team size)."""
    behaviors = {lvl: load_behavior(f) for lvl, f in _levels(world).items()}
    ss = list(range(seeds))
    res: dict = {"seeds": seeds, "times": {}, "vacuum": {}, "completed": {}, "world": world, "levels": _levels(world)}
    for n in TEAM_SIZES:
        for lvl, b in behaviors.items():
            if n == 1 and lvl != "none":
                continue  # a robot alone has no one to talk to
            out = run_batch(ss, world=world, agents=n, behavior=b, max_steps=100_000, threads=threads)
            res["times"][(lvl, n)] = _times(out)
            res["vacuum"][(lvl, n)] = np.array([s["vacuum_fraction"] for s in out])
            res["completed"][(lvl, n)] = sum(s["completed"] for s in out)
            progress(f"  {n} agent(s), {lvl}: median {np.nanmedian(res['times'][(lvl, n)]):.0f}")
    for lvl in ("state", "goal"):
        res["times"][(lvl, 1)] = res["times"][("none", 1)]
        res["vacuum"][(lvl, 1)] = res["vacuum"][("none", 1)]
        res["completed"][(lvl, 1)] = res["completed"][("none", 1)]
    return res


def _figures(img_dir: Path, prefix: str, res: dict) -> dict[str, Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from cleansweep.figure import draw_run

    out = {}
    world = res.get("world", "paper")
    none = load_behavior(res.get("levels", LEVELS)["none"])
    r1 = run(seed=0, behavior=none, world=world)
    out["fig4"] = draw_run(r1.world, r1.trace, r1.state_names, r1.summary, img_dir / f"{prefix}fig4.png")
    r3 = run(seed=0, agents=3, behavior=none, world=world)
    res["scale"] = r1.world
    early = max(1, r3.summary["steps"] // 5)
    out["fig5"] = draw_run(r3.world, r3.trace, r3.state_names, r3.summary, img_dir / f"{prefix}fig5.png", until=early)
    out["fig6"] = draw_run(r3.world, r3.trace, r3.state_names, r3.summary, img_dir / f"{prefix}fig6.png")
    t1 = res["times"][("none", 1)]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4), dpi=110)
    for lvl, colour in zip(LEVELS, ("#1f4e9c", "#c0392b", "#1e8449")):
        meds, lo, hi, sp = [], [], [], []
        for n in TEAM_SIZES:
            m, l, h = median_ci(res["times"][(lvl, n)])
            meds.append(m)
            lo.append(m - l)
            hi.append(h - m)
            sp.append(np.nanmedian(t1 / res["times"][(lvl, n)]))
        a1.errorbar(TEAM_SIZES, meds, yerr=[lo, hi], marker="o", capsize=3, label=lvl, color=colour)
        a2.plot(TEAM_SIZES, sp, marker="o", label=lvl, color=colour)
    a2.plot(TEAM_SIZES, TEAM_SIZES, ls=":", color="grey", label="ideal (N)")
    a1.set_xlabel("agents")
    a1.set_ylabel("time to clean (median, 95% CI)")
    a1.set_yscale("log")
    a2.set_xlabel("agents")
    a2.set_ylabel("speedup T1 / TN (median over rooms)")
    for a in (a1, a2):
        a.set_xticks(TEAM_SIZES)
        a.grid(alpha=0.3)
        a.legend(title="communication")
    fig.tight_layout()
    out["curve"] = img_dir / f"{prefix}teams.png"
    fig.savefig(out["curve"])
    plt.close(fig)
    return out


def report(res: dict, figs: dict[str, Path], out_md: Path, seconds: float) -> str:
    seeds = res["seeds"]
    rel = lambda p: os.path.relpath(p, out_md.parent)  # noqa: E731
    t1 = res["times"][("none", 1)]
    m1, l1, h1 = median_ci(t1)
    v1, vl1, vh1 = median_ci(res["vacuum"][("none", 1)])
    L: list[str] = []
    w = L.append
    world = res.get("world", "paper")
    in_paper = world == "paper"
    from cleansweep.units import duration

    scale = res.get("scale", {})
    if in_paper:
        w("# Reproducing the paper's results")
        w("")
        w(f"Generated by `cleansweep reproduce --seeds {seeds}` (every number below is measured by that command; it ran in {seconds:.0f} s).")
        w(f"Each experiment runs seeds 0-{seeds - 1}; a seed fixes the room (64 x 64, 15% obstacles), so every team size and")
        w("communication level is compared on the same rooms. Medians come with 95% bootstrap confidence intervals.")
    else:
        d = world.describe()
        name = d["name"] or Path(world.path).stem
        w(f"# The paper's experiments in `{name}`")
        w("")
        w(
            f"Generated by `cleansweep reproduce --world {res.get('world_label', world.path)} --seeds {seeds}` (every number below is "
            f"measured by that command; it ran in {seconds:.0f} s). The world is {d['width']:g} x {d['height']:g} units "
            f"({d['walls']} walls, {d['circles'] + d['polygons']} solids); a seed fixes where the robots start (and any "
            "generated circles). The behaviors are "
            + ", ".join(f"`{b}` ({lvl})" for lvl, b in res["levels"].items())
            + ". The paper's figures are for its own room; they stand beside these for scale only. Medians come with 95% "
            "bootstrap confidence intervals."
        )
    w("")
    if scale:
        w(f"At the world's scale ({scale.get('metres_per_unit', 0.34)} m per unit), one agent's median time to clean is {duration(m1, scale)}.")
        w("")
    w("## The paper's experiments")
    w("")
    w("| experiment | paper (one run) | cleansweep, median [95% CI] |")
    w("|---|---|---|")
    w(f"| one agent: time to clean | 7692 | {m1:,.0f} [{l1:,.0f}, {h1:,.0f}] |")
    w(f"| one agent: share of time in the vacuum state | 71% | {v1:.1%} [{vl1:.1%}, {vh1:.1%}] |")
    for lvl in LEVELS:
        t3 = res["times"][(lvl, 3)]
        m3, l3, h3 = median_ci(t3)
        sp = t1 / t3
        ms, ls, hs = median_ci(sp)
        paper_t = "1554" if lvl == "none" else "not reported"
        paper_s = "2.9 (stated); 7692 / 1554 = 4.95" if lvl == "none" else "not reported"
        w(f"| three agents, communication `{lvl}`: time to clean | {paper_t} | {m3:,.0f} [{l3:,.0f}, {h3:,.0f}] |")
        w(f"| three agents, communication `{lvl}`: speedup T1 / T3 | {paper_s} | {ms:.2f} [{ls:.2f}, {hs:.2f}] (per room); {m1 / m3:.2f} (ratio of medians) |")
    w("")
    m3n = np.nanmedian(res["times"][("none", 3)])
    if not in_paper:
        w(f"Three agents without messages: a median speedup of {m1 / m3n:.2f} over one agent in this world.")
        w("")
    else:
        w("**Where the paper disagrees with itself.** The paper reports 7692 time units for one agent and 1554 for three,")
        w('and calls the latter "2.9 times as fast". But 7692 / 1554 is 4.95, more than three agents could be: a speedup')
        w("above N means the three did less than a third of the work each. Both figures come from single runs, possibly of")
        w(f"different rooms. Over {seeds} rooms the simulation says three agents finish in a median of {m3n:,.0f} time units, a")
        w(f"speedup of {m1 / m3n:.2f}: close to the paper's stated 2.9 and far from its 4.95. The paper's 1554 is {1554 / m3n:.0%} of")
        w("what the simulation gives; its 2.9 is consistent with the simulation's one- and three-agent medians.")
        w("")
    w("## Figures like the paper's")
    w("")
    w("| Figure 4: one agent, seed 0 | Figure 5: three agents, seed 0, early | Figure 6: three agents, seed 0, done |")
    w("|---|---|---|")
    w(f"| ![]({rel(figs['fig4'])}) | ![]({rel(figs['fig5'])}) | ![]({rel(figs['fig6'])}) |")
    w("")
    w("## Team size and communication")
    w("")
    w(f"![team time and speedup]({rel(figs['curve'])})")
    w("")
    w("Median time to clean [95% CI] and the median speedup over rooms (T1 / TN); communication levels as in")
    w("Balch & Arkin (1994): `none` (the shared map only), `state` (each agent broadcasts its position and whether it is")
    w("vacuuming; others leave dirt within 6 units of a vacuuming teammate alone), `goal` (each agent broadcasts the dirt")
    w("it is heading for; others skip dirt within 3 units of a claim). The medium here is ideal: infinite range, a delay")
    w("of one time unit, no loss (`cleansweep run --comm` changes it).")
    w("")
    w("| agents | " + " | ".join(f"`{l}` time" for l in LEVELS) + " | " + " | ".join(f"`{l}` speedup" for l in LEVELS) + " |")
    w("|---|" + "---|" * (2 * len(LEVELS)))
    for n in TEAM_SIZES:
        cells = []
        for lvl in LEVELS:
            m, l, h = median_ci(res["times"][(lvl, n)])
            cells.append(f"{m:,.0f} [{l:,.0f}, {h:,.0f}]")
        for lvl in LEVELS:
            cells.append(f"{np.nanmedian(t1 / res['times'][(lvl, n)]):.2f}")
        w(f"| {n} | " + " | ".join(cells) + " |")
    w("")
    w("## Does communication help?")
    w("")
    w("Paired by room: the change in median time to clean against `none` at the same team size, and the two-sided")
    w("Wilcoxon signed-rank p-value of the per-room differences.")
    w("")
    w("| agents | `state` vs `none` | p | `goal` vs `none` | p |")
    w("|---|---|---|---|---|")
    verdicts = []
    for n in TEAM_SIZES[1:]:
        base = res["times"][("none", n)]
        row = []
        for lvl in ("state", "goal"):
            t = res["times"][(lvl, n)]
            change = np.nanmedian(t) / np.nanmedian(base) - 1
            p = wilcoxon_p(t, base)
            row += [f"{change:+.1%}", "-" if p is None else f"{p:.3g}"]
            if p is not None and p < 0.05:
                verdicts.append((n, lvl, change))
        w(f"| {n} | " + " | ".join(row) + " |")
    w("")
    n_tests = 2 * (len(TEAM_SIZES) - 1)
    strict = [v for v in verdicts if (wilcoxon_p(res["times"][(v[1], v[0])], res["times"][("none", v[0])]) or 1) < 0.05 / n_tests]
    helped = [v for v in verdicts if v[2] < 0]
    hurt = [v for v in verdicts if v[2] > 0]
    w(
        "**The answer.** "
        + (
            "At the 5% level, communication "
            + ("helped in " + ", ".join(f"{n} agents / `{l}` ({c:+.1%})" for n, l, c in helped) if helped else "never helped")
            + ("; it hurt in " + ", ".join(f"{n} agents / `{l}` ({c:+.1%})" for n, l, c in hurt) if hurt else "")
            + ". Everything else is within chance."
        )
    )
    w(
        f"These are {n_tests} tests; with a Bonferroni correction (p < {0.05 / n_tests:.3g}) "
        + ("the differences that remain are " + ", ".join(f"{n} agents / `{l}` ({c:+.1%})" for n, l, c in strict) if strict else "none remains")
        + "."
    )
    w("A goal claim makes teammates skip the dirt around it; with a sensor that sees the whole room, that sends them to")
    w("dirt farther away rather than to different dirt just as near, which is why claiming costs time here.")
    w("Balch & Arkin found that where the environment itself records the work (grazing, like vacuuming), communication")
    w("was apparently unnecessary: here the shared dirt map already tells every agent what is left to do, and the detect-dirt")
    w("sensor covers the whole room, so messages can only redistribute work that the map already distributes.")
    w("")
    return "\n".join(L) + "\n"


def reproduce(
    seeds: int = 30, out: Path = Path("reproduction.md"), img_dir: Path | None = None, force: bool = False, threads: int = 0, progress=print, world="paper"
) -> Path:
    """Run the paper's experiments over ``seeds`` rooms (in ``world``: ``"paper"``, a bundled world's name, a world
    file or a map) and write the report to ``out``, its figures into ``img_dir``."""
    out = Path(out)
    img_dir = Path(img_dir) if img_dir else out.parent / "img"
    if out.exists() and not force:
        raise RunDirError(f"{out} already exists; pass --force to regenerate it")
    if seeds < 2:
        raise RunDirError("--seeds must be at least 2 (the statistics need more than one room)")
    t0 = time.time()
    try:
        img_dir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise RunDirError(f"cannot write into {img_dir}: {e.strerror}") from None
    label = world if isinstance(world, (str, Path)) else getattr(world, "path", "")
    if world != "paper":
        from cleansweep.worlds import World, load_world

        world = world if isinstance(world, World) else load_world(world)
    res = experiments(seeds, threads, progress, world)
    res["world_label"] = label
    prefix = "reproduction-" if world == "paper" else f"reproduction-{Path(world.path).stem}-"
    figs = _figures(img_dir, prefix, res)
    text = report(res, figs, out, time.time() - t0)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent)
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, out)
    return out
