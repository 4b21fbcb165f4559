"""The learning environments' throughput: one environment through Python, and the vector environment.

The single environment is measured with Gymnasium's own helper (`gymnasium.utils.performance.benchmark_step`:
random actions, resets included). That helper expects one environment, so the vector environment is timed
with the same loop written for a batch: a random batch action each step, next-step autoresets included.
Env-steps/s counts every sub-environment's step. Best of `--repeat` rounds (the machine is shared).

    python benches/python/learn_env.py --out docs/data/learn.md
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import gymnasium
from gymnasium.utils.performance import benchmark_step

import cleansweep.gym  # noqa: F401 (registers cleansweep/Vacuum-v0)


def vector_rate(num_envs: int, seconds: float, threads: int, action: str) -> float:
    env = gymnasium.make_vec("cleansweep/Vacuum-v0", num_envs=num_envs, threads=threads, action=action)
    env.reset(seed=0)
    env.action_space.seed(0)
    steps = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        env.step(env.action_space.sample())
        steps += 1
    return steps * num_envs / (time.perf_counter() - start)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", help="write a markdown table here")
    args = ap.parse_args()
    rows = []
    for action in ("select", "gains", "velocity"):
        single = max(benchmark_step(gymnasium.make("cleansweep/Vacuum-v0", action=action), target_duration=args.seconds, seed=0) for _ in range(args.repeat))
        rows.append((f"single env, `{action}`, through Python (benchmark_step)", single, "20,000"))
    for threads, n in ((0, 64), (1, 64), (0, 256)):
        rate = max(vector_rate(n, args.seconds, threads, "select") for _ in range(args.repeat))
        label = f"vector env, {n} envs, {'every core' if threads == 0 else '1 thread'}, `select`"
        rows.append((label, rate, "200,000" if (n, threads) == (64, 0) else ""))
    lines = [
        f"Measured by `benches/python/learn_env.py` on {platform.machine()} with {os.cpu_count()} cores, the default observation "
        "(11 x 11 patches, heading, 4 percepts), the paper's room, best of "
        f"{args.repeat} rounds of {args.seconds:g} s.",
        "",
        "| what | env-steps/s | target |",
        "|---|---|---|",
    ]
    lines += [f"| {w} | {r:,.0f} | {t} |" for w, r, t in rows]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
