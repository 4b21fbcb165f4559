"""Running a sweep: every (combination, seed) not yet in the database, on the embedded executor (threads
in this process, each whole run in Rust with the GIL released) or on Ray. Results are written by this
process only, one transaction per run, as runs finish."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from cleansweep.sweep.executors import EmbeddedExecutor, Executor
from cleansweep.sweep.experiment import Experiment
from cleansweep.sweep.jobs import behavior_for, curve, run_job
from cleansweep.sweep.store import Store

__all__ = ["behavior_for", "curve", "run_job", "sweep"]


def make_executor(name: str, workers: int, address: str | None = None) -> Executor:
    """The executor called `name` (embedded or ray)."""
    if name == "embedded":
        return EmbeddedExecutor(workers)
    if name == "ray":
        from cleansweep.sweep.ray_executor import RayExecutor

        return RayExecutor(address=address, workers=workers)
    raise ValueError(f"unknown executor `{name}` (executors: embedded, ray)")


def _progress(total: int, done: int, quiet: bool):
    if quiet:
        return None, None
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    p = Progress(
        TextColumn("[bold]sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[rate]:>8} runs/s"),
        TextColumn("left"),
        TimeRemainingColumn(),
    )
    task = p.add_task("runs", total=total, completed=done, rate="-")
    return p, task


def sweep(
    exp: Experiment,
    out: Path,
    executor: str = "embedded",
    workers: int = 0,
    address: str | None = None,
    new: bool = False,
    quiet: bool = False,
    opened: Callable[[], None] | None = None,
) -> dict:
    """Run what is missing; returns counts and timings. `opened` is called once the folder is the sweep's (its lock
    held, its database open), before anything runs: a refused sweep says nothing before its error."""
    import os

    store = Store.open(out, exp, new=new)
    if opened is not None:
        try:
            opened()
        except BaseException:
            store.close()
            raise
    done = store.done()
    total = exp.count()
    # the runs left are made as the executor asks for them (never listed: there may be millions)
    seeds = set(exp.seeds)
    combos = {c.id for c in exp.combos}
    left = total - sum(1 for c, s in done if c in combos and s in seeds)
    jobs = ((c, s) for c, s in exp.jobs() if (c.id, s) not in done)
    workers = workers or os.cpu_count() or 1
    # compile each behavior once before anything runs, so a bad override fails early and clearly
    for c in {c.id: c for c in exp.combos}.values():
        behavior_for(c)
    prog, task = _progress(total, total - left, quiet)
    t0 = time.perf_counter()
    run_seconds = 0.0
    finished = 0
    try:
        if prog:
            prog.start()
        with make_executor(executor, workers=workers, address=address) as ex:
            in_flight: dict[int, tuple] = {}

            def args() -> Iterator[tuple]:
                for k, (c, s) in enumerate(jobs):
                    in_flight[k] = (c, s)
                    yield json.dumps(c.settings()), c.behavior_text, s, c.world_text

            for k, (summary, cv, dt) in ex.map_unordered(run_job, args()):
                c, s = in_flight.pop(k)
                store.add(c.id, s, summary, cv, dt)
                run_seconds += dt
                finished += 1
                if prog:
                    el = time.perf_counter() - t0
                    prog.update(task, advance=1, rate=f"{finished / el:.0f}" if el > 0 else "-")
    finally:
        if prog:
            prog.stop()
        store.close()
    wall = time.perf_counter() - t0
    return {"total": total, "ran": finished, "skipped": total - left, "wall_seconds": wall, "run_seconds": run_seconds, "workers": workers}
