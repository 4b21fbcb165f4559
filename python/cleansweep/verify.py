"""Recompute a run's figures from world.json and trace.csv alone, and compare them with summary.json.

This is the run directory's promise (SIMULATION.md): coverage, time to clean, milestones, the time in
each state, path length, and the absence of collisions (no overlap, no step faster than the maximum
speed) all follow from the two files. The cleaning test repeats the engine's float operations in the
same order (see ``cleansweep_world::geometry::segment_dist2``), so the recomputed coverage is exact.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cleansweep.api import Trace
from cleansweep.rundir import RunDirError

MILESTONES = (("0.9", 90), ("0.95", 95), ("0.99", 99), ("1.0", 100))
TRACE_HEADER = ["t", "agent", "x", "y", "heading", "state", "vacuum"]


@dataclass
class RunDir:
    world: dict
    trace: Trace
    state_names: list[str]
    summary: dict


def _json(path: Path) -> dict:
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


def load_trace(path: Path, states: list[str] | None = None) -> tuple[Trace, list[str]]:
    """Read trace.csv; errors name the file and line."""
    names: list[str] = list(states or [])
    cols: dict[str, list] = {k: [] for k in TRACE_HEADER}
    try:
        f = path.open(newline="")
    except FileNotFoundError:
        raise RunDirError(f"{path}: missing (is {path.parent} a run directory?)") from None
    with f:
        rows = csv.reader(f)
        header = next(rows, None)
        if header != TRACE_HEADER:
            raise RunDirError(f"{path}:1: expected the header {','.join(TRACE_HEADER)}, got {','.join(header or [])!r}")
        for lineno, row in enumerate(rows, start=2):
            if len(row) != 7:
                raise RunDirError(f"{path}:{lineno}: expected 7 fields, got {len(row)} (truncated file?)")
            try:
                t, agent = int(row[0]), int(row[1])
                x, y, hd = float(row[2]), float(row[3]), float(row[4])
                vac = {"0": False, "1": True}[row[6]]
            except (ValueError, KeyError):
                raise RunDirError(f"{path}:{lineno}: malformed row {','.join(row)!r}") from None
            if row[5] not in names:
                names.append(row[5])
            for k, v in zip(TRACE_HEADER, (t, agent, x, y, hd, names.index(row[5]), vac)):
                cols[k].append(v)
    tr = Trace(
        t=np.array(cols["t"], dtype=np.uint32),
        agent=np.array(cols["agent"], dtype=np.uint32),
        x=np.array(cols["x"], dtype=float),
        y=np.array(cols["y"], dtype=float),
        heading=np.array(cols["heading"], dtype=float),
        state=np.array(cols["state"], dtype=np.uint16),
        vacuum=np.array(cols["vacuum"], dtype=bool),
    )
    return tr, names


def load_run_dir(d: Path) -> RunDir:
    d = Path(d)
    if not d.is_dir():
        raise RunDirError(f"{d}: not a directory")
    world = _json(d / "world.json")
    for key in ("width", "height", "obstacles", "start", "cleanable", "swath_width", "robot_radius", "max_speed"):
        if key not in world:
            raise RunDirError(f"{d / 'world.json'}: missing field `{key}`")
    summary = _json(d / "summary.json")
    trace, names = load_trace(d / "trace.csv", world.get("states"))
    return RunDir(world, trace, names, summary)


def _dist2(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    # the same operations, in the same order, as cleansweep_world::geometry::segment_dist2
    dx = bx - ax
    dy = by - ay
    l2 = dx * dx + dy * dy
    s = 0.0
    if l2 > 0.0:
        s = ((cx - ax) * dx + (cy - ay) * dy) / l2
        s = min(max(s, 0.0), 1.0)
    px = ax + s * dx - cx
    py = ay + s * dy - cy
    return px * px + py * py


def recompute(world: dict, trace: Trace, state_names: list[str]) -> dict:
    """The run's figures from the world and the trace alone."""
    W, H = int(world["width"]), int(world["height"])
    cleanable = [[ch == "1" for ch in row] for row in world["cleanable"]]
    total = sum(map(sum, cleanable))
    dirty = [row[:] for row in cleanable]
    half = world["swath_width"] / 2.0
    h2 = half * half
    agents = int(trace.agent.max()) + 1
    steps = int(trace.t.max())
    n = len(trace)
    if n != (steps + 1) * agents:
        raise RunDirError(f"trace.csv: expected {(steps + 1) * agents} rows for {agents} agents over t = 0..{steps}, got {n}")
    X, Y = trace.x.reshape(steps + 1, agents), trace.y.reshape(steps + 1, agents)
    V = trace.vacuum.reshape(steps + 1, agents)
    S = trace.state.reshape(steps + 1, agents)
    clean = 0
    counts = [0]
    # the time unit each cell was cleaned: -1 for cells that are not cleanable, steps + 1 for never
    clean_time = [[-1 if not cleanable[j][i] else steps + 1 for i in range(W)] for j in range(H)]
    for t in range(1, steps + 1):
        for a in range(agents):
            if not V[t, a]:
                continue
            ax, ay, bx, by = float(X[t - 1, a]), float(Y[t - 1, a]), float(X[t, a]), float(Y[t, a])
            i0 = max(int(math.floor(min(ax, bx) - half - 0.5)), 0)
            i1 = min(int(math.ceil(max(ax, bx) + half - 0.5)) + 1, W)
            j0 = max(int(math.floor(min(ay, by) - half - 0.5)), 0)
            j1 = min(int(math.ceil(max(ay, by) + half - 0.5)) + 1, H)
            for j in range(j0, j1):
                row = dirty[j]
                for i in range(i0, i1):
                    if row[i] and _dist2(ax, ay, bx, by, i + 0.5, j + 0.5) <= h2:
                        row[i] = False
                        clean += 1
                        clean_time[j][i] = t
        counts.append(clean)
    counts_arr = np.array(counts)
    milestones = {}
    for key, pct in MILESTONES:
        hit = np.flatnonzero(counts_arr * 100 >= pct * total)
        milestones[key] = int(hit[0]) if len(hit) else None
    by_state = {name: int((S[1:] == k).sum()) for k, name in enumerate(state_names)}
    steps_total = steps * agents
    # the share of agent time units with the vacuum on (the paper's task: its vacuum state's share)
    vac_frac = int(V[1:].sum()) / steps_total if steps_total else 0.0
    dx, dy = np.diff(X, axis=0), np.diff(Y, axis=0)
    step_len = np.sqrt(dx * dx + dy * dy)
    # no overlap with walls, obstacles or other robots at any time unit
    r = world["robot_radius"]
    overlaps = 0
    tol = 1e-9
    overlaps += int(((X < r - tol) | (Y < r - tol) | (X > W - r + tol) | (Y > H - r + tol)).sum())
    for o in world["obstacles"]:
        overlaps += int((np.hypot(X - o["x"], Y - o["y"]) < o["r"] + r - tol).sum())
    for a in range(agents):
        for b in range(a + 1, agents):
            overlaps += int((np.hypot(X[:, a] - X[:, b], Y[:, a] - Y[:, b]) < 2 * r - tol).sum())
    return {
        "agents": agents,
        "steps": steps,
        "cleanable_cells": total,
        "coverage": clean / total if total else 1.0,
        "completed": clean == total,
        "time_to_clean": milestones["1.0"],
        "milestones": milestones,
        "time_by_state": by_state,
        "vacuum_fraction": vac_frac,
        "path_length": float(step_len.sum()),
        "max_step": float(step_len.max()) if step_len.size else 0.0,
        "overlaps": overlaps,
        "clean_counts": counts_arr,
        "clean_time": [c for row in clean_time for c in row],
    }


def compare(summary: dict, rec: dict, max_speed: float) -> list[str]:
    """Where the summary and the recomputation disagree (an empty list when they agree)."""
    bad = []
    for k in ("agents", "steps", "cleanable_cells", "completed", "time_to_clean", "milestones", "time_by_state"):
        if summary.get(k) != rec[k]:
            bad.append(f"{k}: summary.json says {summary.get(k)!r}, the trace gives {rec[k]!r}")
    for k in ("coverage", "vacuum_fraction", "path_length"):
        if not math.isclose(summary.get(k, float("nan")), rec[k], rel_tol=1e-9, abs_tol=1e-9):
            bad.append(f"{k}: summary.json says {summary.get(k)!r}, the trace gives {rec[k]!r}")
    if rec["overlaps"]:
        bad.append(f"{rec['overlaps']} agent positions overlap a wall, an obstacle or another agent")
    if rec["max_step"] > max_speed + 1e-9:
        bad.append(f"a step of {rec['max_step']} units exceeds the maximum speed {max_speed}")
    return bad


def verify_run_dir(d: Path) -> tuple[dict, list[str]]:
    rd = load_run_dir(d)
    rec = recompute(rd.world, rd.trace, rd.state_names)
    return rec, compare(rd.summary, rec, rd.world["max_speed"])
