"""Running a sweep: every (combination, seed) not yet in the database, on the embedded executor (threads
in this process, each whole run in Rust with the GIL released) or on Ray. Results are written by this
process only, one transaction per run, as runs finish."""

from __future__ import annotations

import json
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from pathlib import Path

from cleansweep.sweep.experiment import Combination, Experiment
from cleansweep.sweep.store import Store

CURVE_POINTS = 101


def curve(counts, total: int) -> list:
    """Coverage at 101 evenly spaced times from 0 to the run's end (the band in `report`'s coverage plot)."""
    n = len(counts)
    idx = [round(k * (n - 1) / (CURVE_POINTS - 1)) for k in range(CURVE_POINTS)]
    return [[int(i), float(counts[i]) / max(total, 1)] for i in idx]


_compiled: dict = {}


def behavior_for(c: Combination):
    """The combination's behavior, compiled once per process (overrides applied)."""
    key = (c.behavior_text, tuple(sorted(c.overrides.items())))
    b = _compiled.get(key)
    if b is None:
        from cleansweep import _core
        from cleansweep.language import BehaviorFileError, _records

        b, recs, rendered, _root, unused = _core.compile_behavior_with(c.behavior_text, c.behavior, list(c.overrides.items()))
        if b is None:
            raise BehaviorFileError(rendered, _records(recs))
        _compiled[key] = b
    return b


def run_job(settings_json: str, behavior_text: str, seed: int):
    """One run (also the Ray task's body): returns (summary, curve, seconds)."""
    from cleansweep.api import run

    s = json.loads(settings_json)
    c = Combination(s["behavior"], behavior_text, s["world"], s["agents"], s["comm"], s["overrides"], s["max_steps"])
    t0 = time.perf_counter()
    r = run(world=c.world, agents=c.agents, seed=seed, max_steps=c.max_steps, behavior=behavior_for(c), comm=c.comm, record_trace=False)
    dt = time.perf_counter() - t0
    return r.summary, curve(r._raw.clean_counts(), r.summary["cleanable_cells"]), dt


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


def sweep(exp: Experiment, out: Path, executor: str = "embedded", workers: int = 0, address: str | None = None, new: bool = False, quiet: bool = False) -> dict:
    """Run what is missing; returns counts and timings."""
    import os

    store = Store.open(out, exp, new=new)
    done = store.done()
    jobs = [(c, s) for c, s in exp.jobs() if (c.id, s) not in done]
    total = len(exp.jobs())
    workers = workers or os.cpu_count() or 1
    # compile each behavior once before anything runs, so a bad override fails early and clearly
    for c in {c.id: c for c, _ in jobs}.values():
        behavior_for(c)
    prog, task = _progress(total, total - len(jobs), quiet)
    t0 = time.perf_counter()
    run_seconds = 0.0
    finished = 0
    try:
        if prog:
            prog.start()
        if executor == "embedded":
            pending = {}
            it = iter(jobs)
            with ThreadPoolExecutor(max_workers=workers) as pool:
                for _ in range(workers * 2):
                    job = next(it, None)
                    if job is None:
                        break
                    c, s = job
                    pending[pool.submit(run_job, json.dumps(c.settings()), c.behavior_text, s)] = job
                while pending:
                    ready, _ = wait(pending, return_when=FIRST_COMPLETED)
                    for f in ready:
                        c, s = pending.pop(f)
                        summary, cv, dt = f.result()
                        store.add(c.id, s, summary, cv, dt)
                        run_seconds += dt
                        finished += 1
                        job = next(it, None)
                        if job is not None:
                            pending[pool.submit(run_job, json.dumps(job[0].settings()), job[0].behavior_text, job[1])] = job
                    if prog:
                        el = time.perf_counter() - t0
                        prog.update(task, advance=len(ready), rate=f"{finished / el:.0f}" if el > 0 else "-")
        elif executor == "ray":
            from cleansweep.sweep.ray_executor import run_on_ray

            def sink(c, s, summary, cv, dt):
                nonlocal run_seconds, finished
                store.add(c.id, s, summary, cv, dt)
                run_seconds += dt
                finished += 1
                if prog:
                    el = time.perf_counter() - t0
                    prog.update(task, advance=1, rate=f"{finished / el:.0f}" if el > 0 else "-")

            run_on_ray(jobs, sink, address=address, workers=workers)
        else:
            raise ValueError(executor)
    finally:
        if prog:
            prog.stop()
        store.close()
    wall = time.perf_counter() - t0
    return {"total": total, "ran": finished, "skipped": total - len(jobs), "wall_seconds": wall, "run_seconds": run_seconds, "workers": workers}
