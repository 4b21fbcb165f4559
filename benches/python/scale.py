"""The engine at scale (issue 14): agent-steps per second against the team's size (1 to 10,000 robots in the
paper's density at 1024 x 1024) on 1 and 2 threads, against the room's size (64 to 1024, about one robot per
1,000 square units), and with the trace off, streamed as CSV or as Parquet; the peak memory of each run.
Writes the tables as Markdown and the cost curve as a plot.

    .venv/bin/python benches/python/scale.py [--quick] [--out docs/data/scale.md] [--plot docs/img/scale.png]

Each configuration runs as its own process (`cargo run --release --bin scale`), so that each peak memory is
its own. `--quick` runs fewer time units (for a look, not for the docs).
"""

from __future__ import annotations

import argparse
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def measure(size: int, agents: int, steps: int, threads: int, trace: str = "none") -> dict:
    cmd = [
        "cargo",
        "run",
        "--release",
        "-q",
        "-p",
        "cleansweep-bench",
        "--bin",
        "scale",
        "--",
        "--size",
        str(size),
        "--agents",
        str(agents),
        "--steps",
        str(steps),
        "--threads",
        str(threads),
        "--trace",
        trace,
    ]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=ROOT).stdout

    def num(key: str) -> float:
        m = re.search(key + r"\s+([\d.]+)", out)
        assert m, out
        return float(m.group(1))

    mb = re.search(r"trace \w+ \(([\d.]+) MB\)", out)
    return {
        "size": size,
        "agents": agents,
        "steps": steps,
        "threads": threads,
        "trace": trace,
        "rate": num("agent-steps/s"),
        "peak": num("peak memory"),
        "built": num("memory after build"),
        "stepping": num("stepping"),
        "build": num("build"),
        "trace_mb": float(mb.group(1)) if mb else None,
        "heap": num("heap peak stepping"),
    }


def steps_for(agents: int, quick: bool) -> int:
    """Enough time units for about two million agent-steps (at least 200, at most 5,000)."""
    n = max(200, min(5000, 2_000_000 // agents))
    return max(50, n // 10) if quick else n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=3, help="rounds of the agents table (the best of each is kept)")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--plot", type=Path)
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "cleansweep-bench", "--bin", "scale"], check=True, cwd=ROOT)
    lines: list[str] = []

    def table(title: str, rows: list[dict], cols: list[tuple[str, str]]) -> None:
        lines.extend([f"### {title}", "", "| " + " | ".join(c for c, _ in cols) + " |", "|" + "---|" * len(cols)])
        for r in rows:
            lines.append("| " + " | ".join(f.format(**r) for _, f in cols) + " |")
        lines.append("")
        print("\n".join(lines[-len(rows) - 3 :]), flush=True)

    teams = [1, 10, 100, 1000, 10000]
    # 1 and 2 threads back to back, best of `--repeat` rounds: the machine's speed drifts, and only the best
    # pass is free of the other load (a team not shared out, `sim::shared_out`, takes the one-thread path
    # either way)
    best: dict[tuple[int, int], dict] = {}
    for _ in range(a.repeat):
        for n in teams:
            for t in (1, 2):
                r = measure(1024, n, steps_for(n, a.quick), t)
                if (n, t) not in best or r["rate"] > best[n, t]["rate"]:
                    best[n, t] = r
    by_team = [best[n, t] for n in teams for t in (1, 2)]
    table(
        f"Agents (1024 x 1024, paper density, trace off; best of {a.repeat})",
        by_team,
        [("agents", "{agents:,}"), ("threads", "{threads}"), ("time units", "{steps:,}"), ("agent-steps/s", "{rate:,.0f}"), ("peak memory (MB)", "{peak:.0f}")],
    )
    sizes = [64, 128, 256, 512, 1024]
    by_size = [measure(s, max(1, s * s // 1000), steps_for(max(1, s * s // 1000), a.quick), 2) for s in sizes]
    table(
        "Room size (about one robot per 1,000 square units, 2 threads)",
        by_size,
        [
            ("room", "{size} x {size}"),
            ("agents", "{agents:,}"),
            ("build (s)", "{build:.2f}"),
            ("agent-steps/s", "{rate:,.0f}"),
            ("peak memory (MB)", "{peak:.0f}"),
        ],
    )
    traces = [measure(1024, 1000, steps_for(1000, a.quick), 2, tr) for tr in ("none", "csv", "parquet")]
    for r in traces:
        r["file"] = "" if r["trace_mb"] is None else f"{r['trace_mb']:.1f} MB"
    table(
        "The trace (1,000 agents, 1024 x 1024, 2 threads)",
        traces,
        [("trace", "{trace}"), ("time units", "{steps:,}"), ("agent-steps/s", "{rate:,.0f}"), ("file", "{file}"), ("peak memory (MB)", "{peak:.0f}")],
    )
    if not a.quick:
        big = measure(1024, 10000, 5000, 2)
        small = measure(1024, 1000, 5000, 2)
        per_agent = (big["peak"] - small["peak"]) * 1024 * 1024 / 9000
        table(
            "The figures of issue 14 (2 threads, 5,000 time units)",
            [small, big],
            [("agents", "{agents:,}"), ("stepping (s)", "{stepping:.1f}"), ("agent-steps/s", "{rate:,.0f}"), ("peak memory (MB)", "{peak:.0f}")],
        )
        heap_per_agent = (big["heap"] - small["heap"]) / 9000
        lines.append(
            f"Memory per agent beyond the world (peak at 10,000 agents less peak at 1,000, over 9,000): "
            f"{per_agent:,.0f} bytes resident, {heap_per_agent:,.0f} bytes of heap.\n"
        )
        print(lines[-1])
    if a.out:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        a.out.write_text("\n".join(lines))
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
        for t, style in ((1, "o-"), (2, "s--")):
            rows = [r for r in by_team if r["threads"] == t]
            ax.plot([r["agents"] for r in rows], [r["rate"] / 1e6 for r in rows], style, label=f"{t} thread{'s' * (t > 1)}")
        ax.set_xscale("log")
        ax.set_xlabel("robots in a 1024 x 1024 room")
        ax.set_ylabel("million agent-steps per second")
        ax.set_title("cleansweep at scale (paper's task, trace off)")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        a.plot.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(a.plot)


if __name__ == "__main__":
    main()
