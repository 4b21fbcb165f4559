"""Whole runs from Python. The loop runs in Rust with the GIL released; Python never steps robots."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from cleansweep import _core
from cleansweep._core import ConfigError
from cleansweep.builder import Behavior, _dotted
from cleansweep.records import Trace

if TYPE_CHECKING:
    from cleansweep.worlds import World

# the engine's limits (one source: the Rust constants)
LIMITS = _core.limits()
WORLDS: tuple[str, ...] = tuple(LIMITS["worlds"])
MAX_SEED: int = LIMITS["max_seed"]
MAX_STEPS: int = LIMITS["max_steps"]
MAX_AGENTS: int = LIMITS["max_agents"]
MAX_THREADS: int = LIMITS["max_threads"]


def _int(name: str, v, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise ConfigError(f"{name} must be a whole number, got {v!r}")
    if not lo <= int(v) <= hi:
        raise ConfigError(f"{name} must be in {lo}..={hi}, got {v}")
    return int(v)


def _world(world) -> Any:
    """The engine's world for `world`: None for the paper's room, else a world file's (a path or a loaded one)."""
    from cleansweep.worlds import World, load_world

    if isinstance(world, World):
        return world.raw
    if isinstance(world, str) and world in WORLDS:
        return None
    if isinstance(world, (str, Path)):
        return load_world(world).raw
    raise ConfigError(f"a world is `paper`, a bundled world's name or a world file's path, got {world!r}")


def _check(agents, seed, max_steps) -> tuple[int, int, int]:
    return (
        _int("agents", agents, 1, MAX_AGENTS),
        _int("seed", seed, 0, MAX_SEED),
        _int("max_steps", max_steps, 1, MAX_STEPS),
    )


class Run:
    """A finished run: ``summary`` (the dict of summary.json), ``world`` (world.json), ``trace``, ``coverage``."""

    def __init__(self, raw, trace_file: Path | None = None):
        self._raw = raw
        # a run streamed into a run directory keeps its trace there, not here
        self.trace_file = trace_file
        self.summary: dict = json.loads(raw.summary_json())
        self.world: dict = json.loads(raw.world_json())
        self.state_names: list[str] = raw.state_names()
        self._trace: Trace | None = None

    @property
    def trace(self) -> Trace:
        if self._trace is None and self.trace_file is not None:
            from cleansweep.records import load_trace

            self._trace, _ = load_trace(self.trace_file, self.state_names)
        if self._trace is None:
            self._trace = Trace(**self._raw.trace())
        return self._trace

    @property
    def goals(self) -> dict:
        """With ``record_goals=True``: arrays ``t``, ``agent``, ``cell`` of every dirt target chosen."""
        return self._raw.goals()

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


BehaviorLike = Behavior | str | Path
"""A compiled behavior, a bundled behavior's name (``"mop_floor"``) or a behavior file's path."""


def _compiled(b: BehaviorLike) -> Behavior:
    if isinstance(b, (str, Path)):
        from cleansweep.language import load_behavior

        return load_behavior(b)
    return b


def _team(behavior: BehaviorLike | Sequence[BehaviorLike] | None, agents: int) -> tuple[Behavior | None, list[Behavior]]:
    """A single behavior for everyone, or a list of one per agent (a heterogeneous team)."""
    if behavior is None:
        return None, []
    if isinstance(behavior, (Behavior, str, Path)):
        return _compiled(behavior), []
    if not isinstance(behavior, Sequence):
        raise ConfigError(f"a behavior is a Behavior, a bundled behavior's name or a behavior file's path (or a list of them, one per agent), got {behavior!r}")
    if len(behavior) == 1:
        return _compiled(behavior[0]), []
    if len(behavior) != agents:
        raise ConfigError(f"{len(behavior)} behaviors for {agents} agents: give one behavior for all, or one per agent")
    return None, [_compiled(b) for b in behavior]


def _comm(comm: Mapping[str, float] | None) -> dict[str, float]:
    if comm is not None and not isinstance(comm, Mapping):
        raise ConfigError(f"comm is a mapping of the medium's parameters (range, delay, loss) to numbers, got {comm!r}")
    out = {}
    for k, v in (comm or {}).items():
        try:
            out[str(k)] = float(v)
        except (TypeError, ValueError):
            raise ConfigError(f"communication parameter `{k}` must be a number, got {v!r}") from None
    return out


def run(
    world: str | Path | World = "paper",
    agents: int = 1,
    seed: int = 0,
    max_steps: int = 100_000,
    behavior: BehaviorLike | Sequence[BehaviorLike] | None = None,
    preset: str = "paper",
    params: Mapping[str, float] | None = None,
    record_trace: bool = True,
    starts: Sequence[tuple[float, float]] | None = None,
    comm: Mapping[str, float] | None = None,
    record_goals: bool = False,
    record_vectors: bool = False,
    battery: float | None = None,
    threads: int = 0,
) -> Run:
    """Run the vacuuming task (or ``behavior``) in ``world`` and return the finished :class:`Run`.

    ``params`` overrides the preset's task parameters by name (``cleansweep params`` lists them).
    ``behavior`` is a compiled behavior, a bundled behavior's name (``"mop_floor"``) or a file's path,
    or a list with one of these per agent (a heterogeneous team). ``starts`` gives the
    agents' start positions (default: drawn from the seed). ``comm`` sets the message medium: ``range``
    (units, default infinite), ``delay`` (time units, default 1) and ``loss`` (probability, default 0).
    ``battery`` gives the robots batteries of that many time units of running (docs/household.md).
    ``threads`` is how many threads sense and decide for a large team (0: every core); the run is the same
    bytes on any number.
    """
    args = run_args(world, agents, seed, max_steps, behavior, preset, params, starts, comm, record_trace, record_goals, record_vectors, battery, threads)
    return Run(_core.run(args))


def _has_walls(raw_world: Any) -> bool:
    d = json.loads(raw_world.describe())
    return bool(d["walls"] or d["polygons"])


def run_args(
    world: str | Path | World = "paper",
    agents: int = 1,
    seed: int = 0,
    max_steps: int = 100_000,
    behavior: BehaviorLike | Sequence[BehaviorLike] | None = None,
    preset: str = "paper",
    params: Mapping[str, float] | None = None,
    starts: Sequence[tuple[float, float]] | None = None,
    comm: Mapping[str, float] | None = None,
    record_trace: bool = True,
    record_goals: bool = False,
    record_vectors: bool = False,
    battery: float | None = None,
    threads: int = 0,
) -> dict:
    """The engine's description of a run (``RunArgs`` in the binding), checked: one place for every entry point.
    ``battery``: time units of running on a full charge (none: no battery; see docs/household.md).
    ``threads``: threads that sense and decide within the run (0: every core; the result does not depend on it)."""
    # the world first (its errors name the file), read once per call
    raw_world = _world(world)
    agents, seed, max_steps = _check(agents, seed, max_steps)
    if behavior is None and raw_world is not None and preset == "paper" and _has_walls(raw_world):
        # a world file with walls or solid polygons: the paper's task with the planner (the task's parameter
        # names still apply); a room of circles keeps the paper's own robot
        from cleansweep.bundled import DEFAULT_WORLD_BEHAVIOR_NAME
        from cleansweep.language import load_behavior

        behavior, params = load_behavior(DEFAULT_WORLD_BEHAVIOR_NAME, params), None
    one, team = _team(behavior, agents)
    start_points = None
    if starts is not None:
        try:
            start_points = [(float(x), float(y)) for x, y in starts]
        except (TypeError, ValueError):
            raise ConfigError("starts must be a list of (x, y) pairs") from None
    return {
        "world": raw_world,
        "seed": seed,
        "agents": agents,
        "max_steps": max_steps,
        "behavior": one,
        "preset": preset,
        "params": _dotted(params),
        "team": team,
        "starts": start_points,
        "comm": _comm(comm),
        "record_trace": record_trace,
        "record_goals": record_goals,
        "record_vectors": record_vectors,
        "battery": None if battery is None else float(battery),
        "threads": _int("threads", threads, 0, MAX_THREADS),
    }


def run_batch(
    seeds: Sequence[int],
    world: str | Path | World = "paper",
    agents: int = 1,
    max_steps: int = 100_000,
    behavior: BehaviorLike | Sequence[BehaviorLike] | None = None,
    preset: str = "paper",
    params: Mapping[str, float] | None = None,
    threads: int = 0,
    comm: Mapping[str, float] | None = None,
    battery: float | None = None,
) -> list[dict]:
    """Run one seed each on every core (``threads=0``) and return the summaries, in seed order.

    Results do not depend on ``threads``. The batch goes to the engine in chunks so that Ctrl-C is
    honoured between chunks.
    """
    # the world file is read (and the behavior compiled) once for the whole batch
    args = run_args(world, agents, 0, max_steps, behavior, preset, params, None, comm, record_trace=False, battery=battery)
    seeds = [_int("seed", s, 0, MAX_SEED) for s in seeds]
    out: list[dict] = []
    chunk = 64
    for k in range(0, len(seeds), chunk):
        part = _core.run_batch(seeds[k : k + chunk], threads, args)
        out.extend(json.loads(s) for s in part)
    return out


#: The file each trace format writes in a run directory (``"none"``: none).
TRACE_FILE_OF: dict[str, str | None] = {"csv": "trace.csv", "parquet": "trace.parquet", "none": None}


def run_into_dir(args: dict, out: str | Path, force: bool = False, figure: bool = True, trace: str = "csv") -> Run:
    """Run ``args`` (see :func:`run_args`) straight into a run directory: the engine streams the trace as it
    goes (``trace``: ``"csv"`` for trace.csv, ``"parquet"`` for trace.parquet, ``"none"`` for no trace and no
    figure), so the run's memory does not grow with its trace. Returns the run (its ``summary`` and
    ``world``; its ``trace`` is read back from the file when asked for)."""
    from cleansweep.rundir import atomic_dir

    if trace not in TRACE_FILE_OF:
        raise ConfigError(f"trace must be one of csv, parquet, none; got {trace!r}")
    name = TRACE_FILE_OF[trace]
    with atomic_dir(Path(out), force) as tmp:
        r = Run(_core.run_to_dir(args, str(tmp), trace), trace_file=None if name is None else Path(out) / name)
        if figure and name is not None:
            from cleansweep.figure import draw_run_dir

            draw_run_dir(tmp)
    return r
