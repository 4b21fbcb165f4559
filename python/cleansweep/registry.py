"""The schema and operator registry, read from the engine (one source for the CLI and the docs)."""

from __future__ import annotations

import functools
import json

from cleansweep import _core


@functools.cache
def _registry() -> dict:
    return json.loads(_core.registry_json())


def schemas() -> list[dict]:
    """Every perceptual and motor schema: name, paper name, class, parameters, inputs, doc, source."""
    return _registry()["schemas"]


def operators() -> list[dict]:
    """Every coordination operator: name, class (cooperative or competitive), doc, source."""
    return _registry()["operators"]


def task_parameters() -> list[dict]:
    """The vacuuming task's named parameters, with their ranges, the paper preset's values and the override
    path each is an alias of in ``behaviors/vacuum.sweep`` (``path``; None for ``fsa.lost_goal``)."""
    return [{"name": n, "doc": d, "min": lo, "max": hi, "whole": w, "paper": v, "path": path} for n, d, lo, hi, w, v, path in _core.task_parameters()]


def suggest_name(wrong: str, names) -> str:
    """` (did you mean `x`?)` for the closest of `names` (the engine's own suggestion), or nothing."""
    m = _core.suggest(wrong, [str(n) for n in names])
    return f" (did you mean `{m}`?)" if m else ""
