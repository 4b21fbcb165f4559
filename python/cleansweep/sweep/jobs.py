"""One sweep job: a (combination, seed) run in Rust, returning what the store keeps. A leaf of the sweep
package: the runner and every executor (threads here, Ray tasks elsewhere) call :func:`run_job`."""

from __future__ import annotations

import json
import time

from cleansweep.sweep.experiment import Combination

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
        from cleansweep.language import BehaviorFileError, _records, override_list

        b, recs, rendered, _root, unused = _core.compile_behavior_with(c.behavior_text, c.behavior, override_list(c.overrides))
        if b is None:
            raise BehaviorFileError(rendered, _records(recs))
        _compiled[key] = b
    return b


_worlds: dict = {}


def world_for(c: Combination):
    """The combination's world: `paper`, or its world file read once per process."""
    if not c.world_text:
        return c.world
    w = _worlds.get(c.world_text)
    if w is None:
        from cleansweep.worlds import parse_world

        w = _worlds[c.world_text] = parse_world(c.world_text, c.world)
    return w


def run_job(settings_json: str, behavior_text: str, seed: int, world_text: str = ""):
    """One run (also the Ray task's body): returns (summary, curve, seconds)."""
    from cleansweep.api import run

    s = json.loads(settings_json)
    c = Combination(
        s["behavior"], behavior_text, s["world"], s["agents"], s["comm"], s["overrides"], s["max_steps"], world_text=world_text, battery=s.get("battery")
    )
    t0 = time.perf_counter()
    r = run(world=world_for(c), agents=c.agents, seed=seed, max_steps=c.max_steps, behavior=behavior_for(c), comm=c.comm, record_trace=False, battery=c.battery)
    dt = time.perf_counter() - t0
    return r.summary, curve(r._raw.clean_counts(), r.summary["cleanable_cells"]), dt
