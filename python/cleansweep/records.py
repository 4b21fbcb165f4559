"""The run directory's records as Python reads them: the trace type, the reading of world.json,
trace.csv (or trace.parquet), summary.json and cleaning.json, and the error they raise. A leaf module: the API, the
writer, the figure, the verifier and the viewer all import it, and it imports none of them.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cleansweep._core import CleansweepError

RECORD_FILES = ("world.json", "trace.csv", "summary.json", "cleaning.json")
#: the trace files a run directory may hold (`cleansweep run --trace csv|parquet`), the first one found is read
TRACE_FILES = ("trace.csv", "trace.parquet")


class RunDirError(CleansweepError):
    """A run directory cannot be written or read."""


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


MILESTONES = (("0.9", 90), ("0.95", 95), ("0.99", 99), ("1.0", 100))


@dataclass
class RunDir:
    world: dict
    trace: Trace
    state_names: list[str]
    summary: dict


def read_json(path: Path) -> dict:
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise RunDirError(f"{path}: missing (is {path.parent} a run directory?)") from None
    except OSError as e:
        raise RunDirError(f"{path}: cannot read: {e.strerror}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise RunDirError(f"{path}:{e.lineno}:{e.colno}: malformed JSON: {e.msg}") from None
    except RecursionError:
        raise RunDirError(f"{path}: malformed JSON: nested too deep to read") from None


def trace_file(d: Path) -> Path:
    """The run directory's trace: trace.csv or trace.parquet. A directory written with ``--trace none`` has
    neither, and the error says so."""
    for name in TRACE_FILES:
        if (d / name).exists():
            return d / name
    raise RunDirError(f"{d}: no trace.csv or trace.parquet (written with --trace none?); this needs a run with a trace")


def load_trace(path: Path, states: list[str] | None = None) -> tuple[Trace, list[str]]:
    """Read trace.csv or trace.parquet (by the file's suffix), through the engine's readers (ten million rows in
    seconds, as numpy columns); errors name the file and line."""
    from cleansweep._core import read_trace_csv, read_trace_parquet

    read = read_trace_parquet if path.suffix == ".parquet" else read_trace_csv
    if not path.exists():
        raise RunDirError(f"{path}: missing (is {path.parent} a run directory?)")
    try:
        c = read(str(path), list(states or []))
    except ValueError as e:
        raise RunDirError(str(e)) from None
    names = c.pop("state_names")
    return Trace(**c), names


def load_run_dir(d: Path) -> RunDir:
    d = Path(d)
    if not d.is_dir():
        raise RunDirError(f"{d}: not a directory")
    world = read_json(d / "world.json")
    for key in ("width", "height", "obstacles", "start", "cleanable", "swath_width", "robot_radius", "max_speed"):
        if key not in world:
            raise RunDirError(f"{d / 'world.json'}: missing field `{key}`")
    summary = read_json(d / "summary.json")
    trace, names = load_trace(trace_file(d), world.get("states"))
    return RunDir(world, trace, names, summary)


ACTORS_HEADER = ["t", "actor", "x", "y"]


def load_actors(d: Path, world: dict) -> np.ndarray | None:
    """actors.csv as an array of shape (time units, actors, 2), or None for a world without people or pets.
    Errors name the file and line."""
    actors = world.get("actors") or []
    path = Path(d) / "actors.csv"
    if not actors:
        return None
    try:
        lines = path.read_text().splitlines()
    except FileNotFoundError:
        raise RunDirError(f"{path}: missing (world.json lists {len(actors)} actors)") from None
    if not lines or lines[0].split(",") != ACTORS_HEADER:
        raise RunDirError(f"{path}:1: expected the header {','.join(ACTORS_HEADER)}")
    n = len(actors)
    rows = []
    for lineno, line in enumerate(lines[1:], start=2):
        parts = line.split(",")
        try:
            t, a, x, y = int(parts[0]), int(parts[1]), float(parts[2]), float(parts[3])
        except (ValueError, IndexError):
            raise RunDirError(f"{path}:{lineno}: malformed row {line!r}") from None
        k = lineno - 2
        if (t, a) != (k // n, k % n):
            raise RunDirError(f"{path}:{lineno}: expected t = {k // n}, actor = {k % n}, got {t}, {a}")
        rows.append((x, y))
    if len(rows) % n:
        raise RunDirError(f"{path}: {len(rows)} rows is not a whole number of time units for {n} actors")
    return np.array(rows, dtype=float).reshape(-1, n, 2)


def load_battery(d: Path, agents: int) -> np.ndarray | None:
    """battery.csv (a run with --battery) as an array of shape (time units, agents): each agent's charge as a
    share of a full one; None without one."""
    path = Path(d) / "battery.csv"
    if not path.exists():
        return None
    lines = path.read_text().splitlines()
    if not lines or lines[0] != "t,agent,charge":
        raise RunDirError(f"{path}:1: expected the header t,agent,charge")
    try:
        values = [float(line.split(",")[2]) for line in lines[1:]]
    except (ValueError, IndexError):
        raise RunDirError(f"{path}: malformed row") from None
    if agents < 1 or len(values) % agents:
        raise RunDirError(f"{path}: {len(values)} rows is not a whole number of time units for {agents} agents")
    return np.array(values).reshape(-1, agents)


def load_cleaning(d: Path) -> dict:
    """cleaning.json: ``clean_counts`` (clean cells at each time unit) and ``clean_time`` (per cell,
    row-major: -1 not cleanable, None never cleaned, else the time unit it was cleaned)."""
    c = read_json(Path(d) / "cleaning.json")
    for key in ("clean_counts", "clean_time"):
        if key not in c:
            raise RunDirError(f"{Path(d) / 'cleaning.json'}: missing field `{key}`")
    return c
