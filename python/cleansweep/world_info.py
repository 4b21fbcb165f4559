"""The world of a run before it runs (for the live viewer, which must draw the room first)."""

from __future__ import annotations

import json


def world_of(args: dict) -> dict:
    """The world that the run `args` (see ``cleansweep.api.run_args``) will run in, as world.json describes it."""
    from cleansweep import _core

    r = _core.run({**args, "max_steps": 1, "record_trace": False})
    w = json.loads(r.world_json())
    return {k: w[k] for k in ("width", "height", "obstacles", "walls", "polygons", "start", "cleanable")}
