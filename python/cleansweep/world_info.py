"""The world of a run before it runs (for the live viewer, which must draw the room first)."""

from __future__ import annotations

import json


def paper_world(seed: int) -> dict:
    """The paper's room for `seed`, as world.json describes it (obstacles, size)."""
    from cleansweep import _core
    from cleansweep.api import run_args

    r = _core.run(run_args(seed=seed, max_steps=1, record_trace=False))
    w = json.loads(r.world_json())
    return {"width": w["width"], "height": w["height"], "obstacles": w["obstacles"]}
