"""`cleansweep report DIR`: tables and plots of a sweep's results.

pandas holds the runs (one row each, the combination's settings as columns); SciPy gives bootstrap
confidence intervals of medians and means, and the Mann-Whitney U test for comparisons; Cliff's delta is
the effect size (the probability that a run of A is slower than one of B, minus the reverse).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from cleansweep.sweep.store import DB_NAME, StoreError, check_ours


def load_frame(out: Path):
    import pandas as pd

    path = Path(out) / DB_NAME
    if not path.exists():
        if Path(out).name == DB_NAME and Path(out).is_file():
            raise StoreError(f"{out} is the store itself: give the sweep's folder, `{Path(out).parent}`")
        raise StoreError(f"{out}: no {DB_NAME} here (is it a sweep's folder?)")
    con = check_ours(path)
    combos = {c: (i, json.loads(s)) for c, i, s in con.execute("SELECT combo, idx, settings FROM combos")}
    rows = []
    for combo, seed, summary, curve, seconds in con.execute("SELECT combo, seed, summary, curve, seconds FROM runs"):
        idx, st = combos[combo]
        s = json.loads(summary)
        row = {
            "combo": combo,
            "combo_index": idx,
            "behavior": Path(st["behavior"]).name,
            "world": st["world"],
            "agents": st["agents"],
            "battery": st.get("battery", "none"),
            **{f"comm.{k}": v for k, v in st["comm"].items()},
            **{k: v for k, v in st["overrides"].items()},
            "seed": seed,
            "completed": s["completed"],
            "time_to_clean": s["time_to_clean"] if s["time_to_clean"] is not None else np.nan,
            "vacuum_fraction": s["vacuum_fraction"],
            "lower_bound": s["lower_bound"],
            "ratio_to_lower_bound": s["ratio_to_lower_bound"] if s["ratio_to_lower_bound"] is not None else np.nan,
            "p90": s["milestones"]["0.9"] if s["milestones"]["0.9"] is not None else np.nan,
            "p99": s["milestones"]["0.99"] if s["milestones"]["0.99"] is not None else np.nan,
            "coverage": s["coverage"],
            "path_length": s["path_length"],
            "collisions": s["collisions"],
            "turns": s.get("turns", 0),
            "fragile_impacts": (s.get("impacts") or {}).get("fragile_count", 0),
            "fragile_energy": (s.get("impacts") or {}).get("fragile_energy", 0.0),
            "contacts": (s.get("actors") or {}).get("contacts", 0),
            "time_personal": (s.get("actors") or {}).get("time_personal", 0),
            "ran_out": bool((s.get("battery") or {}).get("ran_out", False)),
            "steps": s["steps"],
            "seconds": seconds,
            "curve": json.loads(curve),
        }
        rows.append(row)
    con.close()
    df = pd.DataFrame(rows)
    if len(df):
        df = df.sort_values(["combo_index", "seed"]).reset_index(drop=True)
    return df


def _ci(x, stat, seed=0):
    from scipy import stats

    x = np.asarray(x, float)
    x = x[~np.isnan(x)]
    if len(x) == 0:
        return np.nan, np.nan, np.nan
    v = float(stat(x))
    if len(x) < 3 or np.all(x == x[0]):
        return v, v, v
    r = stats.bootstrap((x,), stat, confidence_level=0.95, n_resamples=2000, method="percentile", random_state=np.random.default_rng(seed))
    return v, float(r.confidence_interval.low), float(r.confidence_interval.high)


def varying_columns(df) -> list[str]:
    """The settings that differ between combinations."""
    fixed = {
        "combo",
        "combo_index",
        "seed",
        "completed",
        "time_to_clean",
        "vacuum_fraction",
        "lower_bound",
        "ratio_to_lower_bound",
        "p90",
        "p99",
        "coverage",
        "steps",
        "seconds",
        "curve",
    }
    return [c for c in df.columns if c not in fixed and df[c].astype(str).nunique() > 1]


def summarize(df):
    """One row per combination: runs, completed, median and mean time to clean with 95% CIs, vacuum share,
    milestones and the ratio to the lower bound."""
    import pandas as pd

    var = varying_columns(df)
    out = []
    for combo, g in df.groupby("combo_index", sort=True):
        med, mlo, mhi = _ci(g["time_to_clean"], np.median)
        mean, nlo, nhi = _ci(g["time_to_clean"], np.mean)
        out.append(
            {
                "combo": combo,
                **{c: g[c].iloc[0] for c in var},
                "runs": len(g),
                "completed": int(g["completed"].sum()),
                "median_time": med,
                "median_lo": mlo,
                "median_hi": mhi,
                "mean_time": mean,
                "mean_lo": nlo,
                "mean_hi": nhi,
                "vacuum_share": float(np.median(g["vacuum_fraction"])),
                "p90": float(np.nanmedian(g["p90"])) if g["p90"].notna().any() else np.nan,
                "p99": float(np.nanmedian(g["p99"])) if g["p99"].notna().any() else np.nan,
                "ratio_lb": float(np.nanmedian(g["ratio_to_lower_bound"])) if g["ratio_to_lower_bound"].notna().any() else np.nan,
            }
        )
    return pd.DataFrame(out)


def cliffs_delta(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    a, b = a[~np.isnan(a)], b[~np.isnan(b)]
    if len(a) == 0 or len(b) == 0:
        return np.nan
    gt = (a[:, None] > b[None, :]).sum()
    lt = (a[:, None] < b[None, :]).sum()
    return float((gt - lt) / (len(a) * len(b)))


def compare(df, a: int, b: int) -> dict:
    from scipy import stats

    ta = df[df.combo_index == a]["time_to_clean"].dropna().to_numpy()
    tb = df[df.combo_index == b]["time_to_clean"].dropna().to_numpy()
    if len(ta) == 0 or len(tb) == 0:
        raise StoreError(f"combination {a if len(ta) == 0 else b} has no finished runs to compare")
    p = float(stats.mannwhitneyu(ta, tb, alternative="two-sided").pvalue) if len(ta) > 1 and len(tb) > 1 else np.nan
    return {"a": a, "b": b, "median_a": float(np.median(ta)), "median_b": float(np.median(tb)), "cliffs_delta": cliffs_delta(ta, tb), "mann_whitney_p": p}


def _fmt(v, kind=""):
    if isinstance(v, float):
        if np.isnan(v):
            return "-"
        if kind == "pct":
            return f"{v:.1%}"
        return f"{v:,.0f}" if abs(v) >= 100 else f"{v:.3g}"
    return str(v)


def markdown_table(t) -> str:
    cols = list(t.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in t.iterrows():
        lines.append("| " + " | ".join(_fmt(r[c], "pct" if c == "vacuum_share" else "") for c in cols) + " |")
    return "\n".join(lines) + "\n"


def plots(df, summary, out_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    files = []
    combos = sorted(df.combo_index.unique())
    labels = [str(c) for c in combos]
    # time-to-clean distributions
    fig, ax = plt.subplots(figsize=(max(5, len(combos) * 0.6 + 2), 4), dpi=110)
    ax.boxplot([df[df.combo_index == c]["time_to_clean"].dropna() for c in combos], tick_labels=labels)
    ax.set_xlabel("combination")
    ax.set_ylabel("time to clean")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    files.append(out_dir / "time_to_clean.png")
    fig.savefig(files[-1])
    plt.close(fig)
    # coverage against time, median and interquartile band over seeds
    fig, ax = plt.subplots(figsize=(6, 4), dpi=110)
    for c in combos[:12]:
        curves = df[df.combo_index == c]["curve"]
        tmax = max(pt[-1][0] for pt in curves)
        grid = np.linspace(0, tmax, 200)
        ys = np.array([np.interp(grid, [p[0] for p in cv], [p[1] for p in cv], right=1.0) for cv in curves])
        ax.plot(grid, np.median(ys, axis=0), label=str(c))
        ax.fill_between(grid, np.percentile(ys, 25, axis=0), np.percentile(ys, 75, axis=0), alpha=0.2)
    ax.set_xlabel("time units")
    ax.set_ylabel("coverage (median, interquartile band)")
    ax.legend(title="combination", fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    files.append(out_dir / "coverage.png")
    fig.savefig(files[-1])
    plt.close(fig)
    var = varying_columns(df)
    if "agents" in var:
        fig, ax = plt.subplots(figsize=(5, 4), dpi=110)
        others = [v for v in var if v != "agents"]
        groups = df.groupby(others) if others else [((), df)]
        for key, g in groups:
            med = g.groupby("agents")["time_to_clean"].median()
            if 1 in med.index:
                ax.plot(med.index, med.loc[1] / med.values, marker="o", label=str(key))
        ax.plot(sorted(df.agents.unique()), sorted(df.agents.unique()), ls=":", color="grey", label="ideal")
        ax.set_xlabel("agents")
        ax.set_ylabel("speedup T1 / TN (medians)")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        files.append(out_dir / "speedup.png")
        fig.savefig(files[-1])
        plt.close(fig)
    for p in var:
        if p in ("agents", "behavior", "world") or not np.issubdtype(df[p].dtype, np.number):
            continue
        fig, ax = plt.subplots(figsize=(5, 4), dpi=110)
        ax.scatter(df[p], df["time_to_clean"], s=8, alpha=0.4)
        med = df.groupby(p)["time_to_clean"].median()
        if len(med) <= 20:
            ax.plot(med.index, med.values, marker="o", color="black", label="median")
            ax.legend()
        ax.set_xlabel(p)
        ax.set_ylabel("time to clean")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        files.append(out_dir / f"effect-{p.replace('.', '_')}.png")
        fig.savefig(files[-1])
        plt.close(fig)
    return files
