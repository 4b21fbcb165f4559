"""`cleansweep compare`: behaviors x worlds x seeds, ranked against the lower bound (issue 13).

The runs go through the sweep machinery (an experiment written into the output folder, the SQLite store,
resumable), and the report is drawn from the store: per world a table of the time to 90, 99 and 100% coverage
in lower bounds (medians with 95% bootstrap intervals), path length, collisions, turns and fragile impacts; for
the coverage planners their own path's length in lower bounds beside (the limit of a perfect follower); and one
plot per world of coverage against time, with Koopman's random-search curve 1 - exp(-t / T_LB).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

from cleansweep.records import RunDirError
from cleansweep.reproduce import median_ci

PLANNERS = {"boustrophedon": 0, "spanning_tree": 1}


def _experiment_text(behaviors: list[str], worlds: list[str], seeds: int, max_steps: int) -> str:
    q = lambda xs: "[" + ", ".join(json.dumps(x) for x in xs) + "]"  # noqa: E731
    return (
        f'# written by cleansweep compare\n[experiment]\nname = "compare"\nseeds = {seeds}\nmax_steps = {max_steps}\n\n'
        f"[grid]\nbehavior = {q(behaviors)}\nworld = {q(worlds)}\n"
    )


def _resolve(spec: str) -> str:
    """A bundled name stays a name; a file becomes its absolute path (the experiment lives elsewhere)."""
    p = Path(spec)
    return str(p.resolve()) if p.exists() else spec


def plan_length(world: str, behavior: str, seed: int) -> float | None:
    """The length, in lower bounds, of the coverage planner's own path in this world and seed (None for a
    behavior that plans no coverage)."""
    import cleansweep
    from cleansweep import _core

    kind = PLANNERS.get(Path(behavior).stem)
    if kind is None:
        return None
    r = cleansweep.run(world=world, seed=seed, behavior=behavior, max_steps=1)
    x, y = r.world["start"][0]
    length = _core.coverage_plan_length(json.dumps(r.world), kind, x, y)
    return length / r.summary["lower_bound"] if r.summary["lower_bound"] else None


REPORT_TITLE = "# cleansweep compare"


def _starts_with(path: Path, text: str) -> bool:
    """Whether a file begins with ``text`` (reading only that much of it)."""
    with path.open("rb") as f:
        return f.read(len(text.encode())) == text.encode()


def compare(
    behaviors: list[str],
    worlds: list[str],
    seeds: int,
    out: Path,
    max_steps: int = 100_000,
    force: bool = False,
    workers: int = 0,
    quiet: bool = True,
    report: Path | None = None,
    img_dir: Path | None = None,
) -> Path:
    """Run and report; returns the report's path (``report``, by default ``out/compare.md``, its plots in
    ``img_dir``, by default ``img/`` beside it)."""
    from cleansweep.sweep import experiment as ex
    from cleansweep.sweep.report import load_frame
    from cleansweep.sweep.runner import sweep

    out = Path(out)
    if seeds < 2:
        raise RunDirError("--seeds must be at least 2 (the statistics need more than one run)")
    out.mkdir(parents=True, exist_ok=True)
    text = _experiment_text([_resolve(b) for b in behaviors], [_resolve(w) for w in worlds], seeds, max_steps)
    path = out / "compare.toml"
    old = path.read_text() if path.exists() else None
    if old is not None and old != text and not force:
        raise RunDirError(f"{out} holds another comparison ({path}); pass --force to replace it")
    report = Path(report) if report else out / "compare.md"
    if report.is_file() and not force and not _starts_with(report, REPORT_TITLE):
        # the user's own file, not a report this command wrote: checked before anything runs
        raise RunDirError(f"{report} already exists and is not a comparison's report; pass --force to replace it, or choose another --report")
    path.write_text(text)
    exp = ex.parse(text, path)
    sweep(exp, out, new=old is not None and old != text, workers=workers, quiet=quiet)
    df = load_frame(out)
    img = Path(img_dir) if img_dir else report.parent / "img"
    img.mkdir(parents=True, exist_ok=True)
    lines = [
        REPORT_TITLE,
        "",
        f"{len(behaviors)} behaviors x {len(worlds)} worlds x {seeds} seeds (0-{seeds - 1}), at most "
        f"{max_steps:,} time units. Times in lower bounds (the cleanable cells over swath x speed x agents): medians "
        "[95% bootstrap CI]; `never` where half or more did not get there. Plan: the coverage planner's own path "
        "over the speed, in lower bounds (what a perfect follower of the plan would take).",
        "",
    ]
    for w in worlds:
        rows = df[df.world == _resolve(w)] if (df.world == _resolve(w)).any() else df[df.world == w]
        lines += _world_section(rows, behaviors, w, seeds)
        fig_path = _curves(rows, behaviors, w, img)
        lines += ["", f"![coverage against time in {w}]({os.path.relpath(fig_path, report.parent)})", ""]
        lines += _koopman_note(rows)
    text_md = "\n".join(lines) + "\n"
    fd, tmp = tempfile.mkstemp(prefix=".compare.", dir=report.parent)
    with os.fdopen(fd, "w") as f:
        f.write(text_md)
    os.replace(tmp, report)
    return report


def _fmt_lb(x: float) -> str:
    return "never" if not np.isfinite(x) else f"{x:.2f}"


def _world_section(rows, behaviors: list[str], world: str, seeds: int) -> list[str]:
    """One world's table (a row per behavior) and its ranking by the time to 99%."""
    lines = [
        f"## `{world}`",
        "",
        "| behavior | clean | 90% | 99% | 100% | plan | path length | collisions | turns | fragile impacts |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    ranking = []
    for b in behaviors:
        g = rows[rows.behavior == Path(_resolve(b)).name]
        if g.empty:
            continue
        lb = g.lower_bound.to_numpy()
        times = {col: np.where(np.isnan(g[col].to_numpy()), np.inf, g[col].to_numpy()) / lb for col in ("p90", "p99", "time_to_clean")}
        cells = []
        for v in times.values():
            with np.errstate(invalid="ignore"):
                m, lo, hi = median_ci(v)
            cells.append(f"{_fmt_lb(m)} [{_fmt_lb(lo)}, {_fmt_lb(hi)}]")
        covered = float(np.median([cv[-1][1] for cv in g.curve]))
        ranking.append((float(np.median(times["p99"])), -covered, b))
        plan = [p for p in (plan_length(_resolve(world), _resolve(b), s) for s in range(min(seeds, 5))) if p is not None]
        plan_s = f"{np.median(plan):.2f}" if plan else "-"
        lines.append(
            f"| `{b}` | {int(g.completed.sum())}/{len(g)} | {cells[0]} | {cells[1]} | {cells[2]} | {plan_s} | "
            f"{np.median(g.path_length):,.0f} | {np.median(g.collisions):,.0f} | {np.median(g.turns):,.0f} | "
            f"{np.median(g.fragile_impacts):,.0f} |"
        )
    ranking.sort()

    def ranked(r: float, covered: float, b: str) -> str:
        return f"`{b}` {_fmt_lb(r)}" + (f" ({-covered:.0%} covered)" if not np.isfinite(r) else "")

    lines += [
        "",
        "Ranked by the median time to 99% (those that never get there by the median coverage they reach): " + ", ".join(ranked(*k) for k in ranking) + ".",
    ]
    return lines


def _median_curve(g, grid: np.ndarray) -> np.ndarray:
    lb = g.lower_bound.to_numpy()
    ys = np.array([np.interp(grid, [p[0] / l for p in cv], [p[1] for p in cv], right=cv[-1][1]) for cv, l in zip(g.curve, lb)])
    return np.median(ys, axis=0)


def _koopman_note(rows) -> list[str]:
    """random_bounce's median coverage beside Koopman's 1 - exp(-t / T_LB) at 1, 2, 3 and 5 lower bounds."""
    g = rows[rows.behavior == "random_bounce"]
    if g.empty:
        return []
    ts = np.array([1.0, 2.0, 3.0, 5.0])
    got, want = _median_curve(g, ts), koopman(ts)
    cells = ", ".join(f"t = {t:g}: {a:.2f} against {b:.2f}" for t, a, b in zip(ts, got, want))
    return [f"`random_bounce` against Koopman's random search (median coverage against 1 - exp(-t / T_LB), t in lower bounds): {cells}.", ""]


def koopman(t_over_lb: np.ndarray) -> np.ndarray:
    """Koopman's random-search coverage after t (in lower bounds): 1 - exp(-t / T_LB)."""
    return 1.0 - np.exp(-t_over_lb)


def _curves(rows, behaviors: list[str], world: str, img: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4), dpi=110)
    tmax = 0.0
    for b in behaviors:
        g = rows[rows.behavior == Path(_resolve(b)).name]
        if g.empty:
            continue
        lb = g.lower_bound.to_numpy()
        top = max(cv[-1][0] / l for cv, l in zip(g.curve, lb))
        grid = np.linspace(0, min(top, 12.0), 300)
        ax.plot(grid, _median_curve(g, grid), label=b)
        tmax = max(tmax, grid[-1])
    grid = np.linspace(0, tmax or 1.0, 300)
    ax.plot(grid, koopman(grid), ls=":", color="black", label="Koopman 1 - exp(-t / T_LB)")
    ax.set_xlabel("time (lower bounds)")
    ax.set_ylabel("coverage (median over seeds)")
    ax.set_title(world, fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = img / f"compare-{Path(world).stem}.png"
    fig.savefig(path)
    plt.close(fig)
    return path
