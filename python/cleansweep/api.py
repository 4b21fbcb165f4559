"""Whole runs from Python. The loop runs in Rust with the GIL released; Python never steps robots."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from cleansweep import _core
from cleansweep._core import ConfigError
from cleansweep.builder import Behavior, _dotted

WORLDS = ("paper",)
MAX_SEED = 2**64 - 1
MAX_STEPS = 100_000_000


def _int(name: str, v, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise ConfigError(f"{name} must be a whole number, got {v!r}")
    if not lo <= int(v) <= hi:
        raise ConfigError(f"{name} must be in {lo}..={hi}, got {v}")
    return int(v)


def _check(world: str, agents, seed, max_steps) -> tuple[int, int, int]:
    if world not in WORLDS:
        raise ConfigError(f"unknown world `{world}` (worlds: {', '.join(WORLDS)})")
    return (
        _int("agents", agents, 1, 10_000),
        _int("seed", seed, 0, MAX_SEED),
        _int("max_steps", max_steps, 1, MAX_STEPS),
    )


@dataclass(frozen=True)
class Trace:
    """The per-tick trace, one entry per agent per time unit, in (t, agent) order."""

    t: np.ndarray
    agent: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    state: np.ndarray  # index into Run.state_names
    vacuum: np.ndarray

    def __len__(self) -> int:
        return len(self.t)


class Run:
    """A finished run: ``summary`` (the dict of summary.json), ``world`` (world.json), ``trace``, ``coverage``."""

    def __init__(self, raw):
        self._raw = raw
        self.summary: dict = json.loads(raw.summary_json())
        self.world: dict = json.loads(raw.world_json())
        self.state_names: list[str] = raw.state_names()
        self._trace: Trace | None = None

    @property
    def trace(self) -> Trace:
        if self._trace is None:
            self._trace = Trace(**self._raw.trace())
        return self._trace

    @property
    def coverage(self) -> np.ndarray:
        """Coverage (clean cleanable cells / cleanable cells) at each time unit from 0."""
        counts = self._raw.clean_counts().astype(float)
        return counts / max(self.summary["cleanable_cells"], 1)

    def save(self, out: str | Path, force: bool = False, figure: bool = True) -> Path:
        """Write the run directory (world.json, trace.csv, summary.json, figure.png); see cleansweep.rundir."""
        from cleansweep.rundir import write_run_dir

        return write_run_dir(self, Path(out), force=force, figure=figure)

    def __repr__(self) -> str:
        s = self.summary
        return f"<Run seed={s['seed']} agents={s['agents']} time_to_clean={s['time_to_clean']} coverage={s['coverage']:.4f}>"


def run(
    world: str = "paper",
    agents: int = 1,
    seed: int = 0,
    max_steps: int = 100_000,
    behavior: Behavior | None = None,
    preset: str = "paper",
    params: Mapping[str, float] | None = None,
    record_trace: bool = True,
) -> Run:
    """Run the vacuuming task (or ``behavior``) in ``world`` and return the finished :class:`Run`.

    ``params`` overrides the preset's task parameters by name (``cleansweep params`` lists them).
    """
    agents, seed, max_steps = _check(world, agents, seed, max_steps)
    raw = _core.run(seed, agents, max_steps, behavior, preset, _dotted(params), record_trace)
    return Run(raw)


def run_batch(
    seeds: Sequence[int],
    world: str = "paper",
    agents: int = 1,
    max_steps: int = 100_000,
    behavior: Behavior | None = None,
    preset: str = "paper",
    params: Mapping[str, float] | None = None,
    threads: int = 0,
) -> list[dict]:
    """Run one seed each on every core (``threads=0``) and return the summaries, in seed order.

    Results do not depend on ``threads``. The batch goes to the engine in chunks so that Ctrl-C is
    honoured between chunks.
    """
    seeds = [_check(world, agents, s, max_steps)[1] for s in seeds]
    out: list[dict] = []
    chunk = 64
    for k in range(0, len(seeds), chunk):
        part = _core.run_batch(seeds[k : k + chunk], agents, max_steps, behavior, preset, _dotted(params), threads)
        out.extend(json.loads(s) for s in part)
    return out
