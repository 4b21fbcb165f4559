"""Recompute a run's figures from world.json and trace.csv alone, and compare them with summary.json.

This is the run directory's promise (SIMULATION.md): coverage, time to clean, milestones, the time in
each state, path length, and the absence of collisions (no overlap, no step faster than the maximum
speed) all follow from the two files. The cleaning test repeats the engine's float operations in the
same order (see ``cleansweep_world::geometry::segment_dist2``), so the recomputed coverage is exact.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cleansweep.records import MILESTONES, RunDir, RunDirError, Trace, load_actors, load_cleaning, load_run_dir, load_trace

__all__ = ["MILESTONES", "RunDir", "RunDirError", "load_run_dir", "load_trace", "recompute", "verify_run_dir"]


def _edges(world: dict) -> list[tuple[tuple[float, float], tuple[float, float], float]]:
    """Every wall segment (with half its thickness) and polygon side (with none) of a world.json."""
    out = []
    for w in world.get("walls", []):
        pts = w["points"]
        out += [(tuple(pts[k]), tuple(pts[k + 1]), w["thickness"] / 2) for k in range(len(pts) - 1)]
    for poly in world.get("polygons", []):
        pts = poly["points"]
        out += [(tuple(pts[k]), tuple(pts[(k + 1) % len(pts)]), 0.0) for k in range(len(pts))]
    return out


def _kd_tree():
    """SciPy's k-d tree (the `report` extra) if installed; without it, the direct tests (slower for big runs)."""
    try:
        from scipy.spatial import cKDTree
    except ImportError:
        return None
    return cKDTree


class Overlaps:
    """Agent positions that overlap something: how many, and the first (the earliest time unit, then the lowest
    agent) as `(t, agent, what it overlaps, by how much)`."""

    def __init__(self) -> None:
        self.count = 0
        self.first: tuple[int, int, str, float | None] | None = None

    def add(self, mask: np.ndarray, depth: np.ndarray | None, what: str) -> None:
        """The positions of `mask` (time units x agents) overlap `what`, each by `depth` units (if known)."""
        n = int(mask.sum())
        if not n:
            return
        self.count += n
        t, a = (int(v) for v in np.argwhere(mask)[0])
        self.note(t, a, what, None if depth is None else float(depth[t, a]))

    def note(self, t: int, a: int, what: str, depth: float | None) -> None:
        """One overlapping position: kept if it is the first so far."""
        if self.first is None or (t, a) < self.first[:2]:
            self.first = (t, a, what, depth)

    def describe(self) -> str:
        msg = f"{self.count} agent positions overlap a wall, an obstacle or another agent"
        if self.first is not None:
            t, a, what, depth = self.first
            by = "" if depth is None else f" by {depth:.3g} units"
            msg += f"; the first: agent {a} at t {t} overlaps {what}{by}"
        return msg


# The most positions put to the k-d tree at once.
KD_BLOCK = 1 << 20


def _obstacle_overlaps(X: np.ndarray, Y: np.ndarray, obstacles: list[dict], r: float, tol: float, found: Overlaps | None = None) -> int:
    """Positions (of every agent at every time unit) that overlap a circle, added to `found` with the first.
    Many circles (a big room): a k-d tree (SciPy's) proposes the circles near each position and the same test
    as the direct one decides; few: the direct test against each circle."""
    found = Overlaps() if found is None else found
    before = found.count
    cKDTree = _kd_tree()
    if len(obstacles) <= 64 or X.size == 0 or cKDTree is None:
        for k, o in enumerate(obstacles):
            gap = np.hypot(X - o["x"], Y - o["y"]) - o["r"] - r
            found.add(gap < -tol, -gap, f"obstacle {k} at ({o['x']:g}, {o['y']:g})")
        return found.count - before

    cx = np.array([o["x"] for o in obstacles], dtype=float)
    cy = np.array([o["y"] for o in obstacles], dtype=float)
    cr = np.array([o["r"] for o in obstacles], dtype=float)
    px, py = X.ravel(), Y.ravel()
    tree, reach = cKDTree(np.column_stack([cx, cy])), float(cr.max()) + r
    # a block of positions at a time: the tree answers each position with a Python list (about 100 bytes), so
    # ten million at once took gigabytes
    for lo in range(0, len(px), KD_BLOCK):
        bx, by = px[lo : lo + KD_BLOCK], py[lo : lo + KD_BLOCK]
        near = tree.query_ball_point(np.column_stack([bx, by]), reach)
        counts = np.fromiter((len(c) for c in near), dtype=np.int64, count=len(near))
        pos = np.repeat(np.arange(len(near)), counts)
        circ = np.fromiter((k for c in near for k in c), dtype=np.int64, count=int(counts.sum()))
        del near
        gap = np.hypot(bx[pos] - cx[circ], by[pos] - cy[circ]) - cr[circ] - r
        hit = np.flatnonzero(gap < -tol)
        if len(hit):
            found.count += len(hit)
            j = hit[np.argmin(pos[hit])]  # positions run time-major: the lowest is the first
            t, a = divmod(lo + int(pos[j]), X.shape[1])
            k = int(circ[j])
            found.note(t, a, f"obstacle {k} at ({cx[k]:g}, {cy[k]:g})", float(-gap[j]))
    return found.count - before


def _robot_overlaps(X: np.ndarray, Y: np.ndarray, r: float, tol: float, found: Overlaps | None = None) -> int:
    """Pairs of robots that overlap, summed over the time units, added to `found` with the first. A big team:
    per time unit, a k-d tree proposes the pairs within reach and the same test as the direct one decides; a
    small team: every pair directly."""
    found = Overlaps() if found is None else found
    before = found.count
    agents = X.shape[1] if X.ndim == 2 else 0
    cKDTree = _kd_tree()
    if agents <= 32 or cKDTree is None:
        for a in range(agents):
            for b in range(a + 1, agents):
                gap = np.hypot(X[:, a] - X[:, b], Y[:, a] - Y[:, b]) - 2 * r
                hit = np.flatnonzero(gap < -tol)
                if len(hit):
                    found.count += len(hit)
                    found.note(int(hit[0]), a, f"agent {b}", float(-gap[hit[0]]))
        return found.count - before

    for t in range(X.shape[0]):
        pairs = cKDTree(np.column_stack([X[t], Y[t]])).query_pairs(2 * r, output_type="ndarray")
        if len(pairs):
            pairs = np.sort(pairs, axis=1)
            lo, hi = pairs[:, 0], pairs[:, 1]
            gap = np.hypot(X[t, lo] - X[t, hi], Y[t, lo] - Y[t, hi]) - 2 * r
            hit = np.flatnonzero(gap < -tol)
            if len(hit):
                found.count += len(hit)
                j = hit[np.lexsort((hi[hit], lo[hit]))[0]]
                found.note(t, int(lo[j]), f"agent {int(hi[j])}", float(-gap[j]))
    return found.count - before


def _segment_dist(X: np.ndarray, Y: np.ndarray, a, b) -> np.ndarray:
    """Distance from every (X, Y) to the segment a-b."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    l2 = dx * dx + dy * dy
    s = np.zeros_like(X) if l2 == 0 else np.clip(((X - a[0]) * dx + (Y - a[1]) * dy) / l2, 0.0, 1.0)
    return np.hypot(a[0] + s * dx - X, a[1] + s * dy - Y)


def _inside(X: np.ndarray, Y: np.ndarray, pts) -> np.ndarray:
    """Even-odd test of every (X, Y) against a polygon."""
    inside = np.zeros(X.shape, dtype=bool)
    n = len(pts)
    for i in range(n):
        (xi, yi), (xj, yj) = pts[i], pts[i - 1]
        if yi == yj:
            continue
        crosses = (yi > Y) != (yj > Y)
        xc = (xj - xi) * (Y - yi) / (yj - yi) + xi
        inside ^= crosses & (X < xc)
    return inside


#: At most this many (move, cell) candidates are tested at once while replaying the cleaning (a few tens of MB).
CANDIDATES = 1 << 21


def _cleaning(world: dict, X: np.ndarray, Y: np.ndarray, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cleaning replayed from the trace: each cell's clean time (row-major; -1 for a cell that is not cleanable,
    steps + 1 for one never cleaned) and the clean count at every time unit. Every vacuuming move from t - 1 to t
    cleans each cleanable cell whose centre lies within half a swath of it, the distance computed with the engine's
    operations in its order (``cleansweep_world::geometry::segment_dist2``); a cell's time is the first move's that
    reaches it. The moves are tested a block at a time,
    each against the cells of its box, as arrays."""
    W, H = int(world["width"]), int(world["height"])
    cleanable = np.array([[ch == "1" for ch in row] for row in world["cleanable"]], dtype=bool).reshape(H, W)
    steps = X.shape[0] - 1
    half = world["swath_width"] / 2.0
    h2 = half * half
    tt, aa = np.nonzero(V[1:])
    tt = tt + 1
    ax, ay, bx, by = X[tt - 1, aa], Y[tt - 1, aa], X[tt, aa], Y[tt, aa]
    i0 = np.maximum(np.floor(np.minimum(ax, bx) - half - 0.5), 0).astype(np.int64)
    i1 = np.minimum(np.ceil(np.maximum(ax, bx) + half - 0.5).astype(np.int64) + 1, W)
    j0 = np.maximum(np.floor(np.minimum(ay, by) - half - 0.5), 0).astype(np.int64)
    j1 = np.minimum(np.ceil(np.maximum(ay, by) + half - 0.5).astype(np.int64) + 1, H)
    first = np.full(W * H, steps + 1, dtype=np.int64)

    def block(m: slice) -> None:
        wide, high = int(np.max(i1[m] - i0[m], initial=0)), int(np.max(j1[m] - j0[m], initial=0))
        n = len(tt[m])
        if wide <= 0 or high <= 0 or n == 0:
            return
        if n > 1 and n * wide * high > CANDIDATES:
            mid = m.start + n // 2
            block(slice(m.start, mid))
            block(slice(mid, m.stop))
            return
        I = i0[m, None, None] + np.arange(wide)[None, :, None]
        J = j0[m, None, None] + np.arange(high)[None, None, :]
        inside = (I < i1[m, None, None]) & (J < j1[m, None, None])
        I, J = np.minimum(I, W - 1), np.minimum(J, H - 1)
        cx, cy = I + 0.5, J + 0.5
        # segment_dist2, elementwise: the same operations in the same order
        px0, py0, dx, dy = ax[m, None, None], ay[m, None, None], (bx - ax)[m, None, None], (by - ay)[m, None, None]
        l2 = dx * dx + dy * dy
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.where(l2 > 0.0, np.minimum(np.maximum(((cx - px0) * dx + (cy - py0) * dy) / l2, 0.0), 1.0), 0.0)
        px = px0 + s * dx - cx
        py = py0 + s * dy - cy
        hit = inside & (px * px + py * py <= h2) & cleanable[J, I]
        cell = (J * W + I)[hit]
        when = np.broadcast_to(tt[m, None, None], hit.shape)[hit]
        np.minimum.at(first, cell, when)

    block(slice(0, len(tt)))
    first[~cleanable.ravel()] = -1
    cleaned = first[(first >= 1) & (first <= steps)]
    counts = np.cumsum(np.bincount(cleaned, minlength=steps + 1)[: steps + 1])
    return first, counts


def recompute(world: dict, trace: Trace, state_names: list[str]) -> dict:
    """The run's figures from the world and the trace alone."""
    W, H = int(world["width"]), int(world["height"])
    total = sum(row.count("1") for row in world["cleanable"])
    agents = int(trace.agent.max()) + 1
    steps = int(trace.t.max())
    n = len(trace)
    if n != (steps + 1) * agents:
        raise RunDirError(f"trace.csv: expected {(steps + 1) * agents} rows for {agents} agents over t = 0..{steps}, got {n}")
    X, Y = trace.x.reshape(steps + 1, agents), trace.y.reshape(steps + 1, agents)
    V = trace.vacuum.reshape(steps + 1, agents)
    S = trace.state.reshape(steps + 1, agents)
    clean_time, counts_arr = _cleaning(world, X, Y, V)
    clean = int(counts_arr[-1])
    milestones = {}
    for key, pct in MILESTONES:
        hit = np.flatnonzero(counts_arr * 100 >= pct * total)
        milestones[key] = int(hit[0]) if len(hit) else None
    by_state = {name: int((S[1:] == k).sum()) for k, name in enumerate(state_names)}
    steps_total = steps * agents
    # the share of agent time units with the vacuum on (the paper's task: its vacuum state's share)
    vac_frac = int(V[1:].sum()) / steps_total if steps_total else 0.0
    # sqrt(dx * dx + dy * dy), the operations in place (a few arrays the trace's size fewer at once)
    step_len = np.diff(X, axis=0)
    step_len *= step_len
    dy = np.diff(Y, axis=0)
    dy *= dy
    step_len += dy
    del dy
    np.sqrt(step_len, out=step_len)
    # no overlap with walls, obstacles or other robots at any time unit
    r = world["robot_radius"]
    found = Overlaps()
    tol = 1e-9
    # how far past the room's walls, the farthest of the four (in place, as above)
    out = r - X
    np.maximum(out, r - Y, out=out)
    np.maximum(out, X - (W - r), out=out)
    np.maximum(out, Y - (H - r), out=out)
    found.add(out > tol, out, "the room's wall")
    del out
    _obstacle_overlaps(X, Y, world["obstacles"], r, tol, found)
    # walls (polylines with a thickness) and solid polygons (WORLDS.md), as edges grown by the robot radius
    for ea, eb, half in _edges(world):
        gap = _segment_dist(X, Y, ea, eb) - half - r
        found.add(gap < -tol, -gap, f"the edge ({ea[0]:g}, {ea[1]:g})-({eb[0]:g}, {eb[1]:g})")
    for k, poly in enumerate(world.get("polygons", [])):
        found.add(_inside(X, Y, poly["points"]), None, f"the inside of polygon {k}")
    _robot_overlaps(X, Y, r, tol, found)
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
        "overlaps": found.count,
        "first_overlap": found.describe() if found.count else None,
        "clean_counts": counts_arr,
        "clean_time": clean_time.tolist(),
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
        bad.append(rec["first_overlap"])
    if rec["max_step"] > max_speed + 1e-9:
        bad.append(f"a step of {rec['max_step']} units exceeds the maximum speed {max_speed}")
    return bad


def regions_of(world: dict, trace: Trace, rec: dict) -> dict:
    """Per region of world.json: cleanable and clean cells (by each cell centre's region, the first listed
    that contains it), the time all were clean, and agent-time units with a robot's centre in it (t >= 1)."""
    regions = world.get("regions", [])
    W, H = int(world["width"]), int(world["height"])
    ci, cj = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    cell_region = np.full((H, W), -1)
    pos_region = np.full(len(trace), -1)
    later = trace.t >= 1
    for k in reversed(range(len(regions))):  # the first listed region wins
        pts = regions[k]["points"]
        cell_region[_inside(ci, cj, pts)] = k
        pos_region[_inside(trace.x, trace.y, pts)] = k
    times = np.array(rec["clean_time"]).reshape(H, W)
    never = rec["steps"] + 1
    out = {}
    for k, reg in enumerate(regions):
        mine = (cell_region == k) & (times >= 0)
        cleaned = mine & (times != never)
        done = bool(mine.any()) and int(cleaned.sum()) == int(mine.sum())
        out[reg["name"]] = {
            "kind": reg["kind"],
            "cleanable_cells": int(mine.sum()),
            "clean_cells": int(cleaned.sum()),
            "time_to_clean": int(times[mine].max()) if done else None,
            "agent_time": int(((pos_region == k) & later).sum()),
        }
    return out


def compare_regions(summary: dict, world: dict, trace: Trace, rec: dict) -> list[str]:
    """Where summary.json's regions and the recomputation disagree (collisions cannot be seen in the trace)."""
    if not world.get("regions"):
        return []
    mine = regions_of(world, trace, rec)
    bad = []
    for name, want in mine.items():
        got = (summary.get("regions") or {}).get(name)
        if got is None:
            bad.append(f"regions: summary.json has no region `{name}`")
            continue
        for k, v in want.items():
            if got.get(k) != v:
                bad.append(f"regions.{name}.{k}: summary.json says {got.get(k)!r}, the trace gives {v!r}")
    return bad


def check_impacts(summary: dict, world: dict) -> list[str]:
    """What summary.json's impacts must satisfy (their speeds are the commanded moves', which the trace does not
    keep): no more impacts than collisions, fragile ones a part of them, no speed above the robot's, energies
    that add up, none fragile in a world with no fragile solid, and the regions' energies within the total."""
    imp = summary.get("impacts")
    if imp is None:
        return ["impacts: summary.json has none"]
    bad = []
    tol = 1e-9 * max(1.0, imp["energy"])
    fragile_world = any(o.get("fragile") for o in world.get("obstacles", []) + world.get("polygons", []))
    rules = [
        (imp["count"] <= summary["collisions"], f"{imp['count']} impacts but {summary['collisions']} collisions"),
        (imp["fragile_count"] <= imp["count"], "more fragile impacts than impacts"),
        (imp["max_speed"] <= world["max_speed"] + 1e-12, f"an impact at {imp['max_speed']}, above the robot's top speed"),
        (imp["energy"] <= imp["count"] * imp["max_speed"] ** 2 + tol, "more energy than count x max_speed squared"),
        (imp["fragile_energy"] <= imp["energy"] + tol, "more fragile energy than energy"),
        (fragile_world or imp["fragile_count"] == 0, "fragile impacts in a world with no fragile solid"),
    ]
    regions = (summary.get("regions") or {}).values()
    rules.append((sum(r.get("impact_energy", 0.0) for r in regions) <= imp["energy"] + tol, "the regions' impact energy exceeds the total"))
    bad += [f"impacts: {why}" for ok, why in rules if not ok]
    return bad


def compare_cleaning(cleaning: dict, rec: dict) -> list[str]:
    """Where cleaning.json and the recomputation disagree."""
    bad = []
    if cleaning["clean_counts"] != rec["clean_counts"].tolist():
        bad.append("cleaning.json: clean_counts differ from the trace's")
    never = rec["steps"] + 1
    mine = [never if c is None else c for c in cleaning["clean_time"]]
    if mine != rec["clean_time"]:
        k = next(i for i, (a, b) in enumerate(zip(mine, rec["clean_time"])) if a != b) if len(mine) == len(rec["clean_time"]) else None
        where = f" (first at cell {k})" if k is not None else f" ({len(mine)} cells, the world has {len(rec['clean_time'])})"
        bad.append(f"cleaning.json: clean_time differs from the trace's{where}")
    return bad


# WORLDS.md's safety zones (metres of clearance) and contact; a cell is under clutter within its radius and
# this much of its centre (the engine's cleansweep_sim::actors::clutter::UNDER)
INTIMATE_M, PERSONAL_M, CONTACT, UNDER = 0.45, 1.2, 0.01, 0.05


def clutter_cover(world: dict, steps: int) -> tuple[list[np.ndarray], list[tuple[int, int | None]]]:
    """Per piece of world.json's clutter, the mask of cleanable cells under it, and when it was present."""
    W, H = int(world["width"]), int(world["height"])
    cleanable = np.array([[ch == "1" for ch in row] for row in world["cleanable"]])
    ci, cj = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    masks, times = [], []
    for c in world.get("clutter", []):
        reach = c["r"] + UNDER
        masks.append(cleanable & ((ci - c["x"]) ** 2 + (cj - c["y"]) ** 2 < reach * reach))
        times.append((int(c["appear"]), None if c["remove"] is None else int(c["remove"])))
    return masks, times


def recompute_completion(world: dict, rec: dict) -> dict:
    """With clutter (WORLDS.md): the run is complete at the first time every cleanable cell is clean or under
    a piece present then; occluded_at_end counts the cleanable cells under clutter at the end."""
    steps = rec["steps"]
    W, H = int(world["width"]), int(world["height"])
    masks, times = clutter_cover(world, steps)
    clean_time = np.array(rec["clean_time"]).reshape(H, W)
    dirty_after = lambda t: (clean_time > t) & (clean_time != -1)  # noqa: E731
    present = lambda t: [m for m, (a, r) in zip(masks, times) if a <= t and (r is None or t < r)]  # noqa: E731
    done = None
    # the count of dirty cells only falls between the events of the clutter, so test every time unit
    for t in range(steps + 1):
        left = dirty_after(t)
        if not left.any():
            done = t
            break
        cover = np.zeros((H, W), dtype=bool)
        for m in present(t):
            cover |= m
        if not (left & ~cover).any():
            done = t
            break
    end_cover = np.zeros((H, W), dtype=bool)
    for m in present(steps):
        end_cover |= m
    return {"time_to_clean": done, "completed": done is not None, "occluded_at_end": int(end_cover.sum())}


def recompute_actors(world: dict, trace: Trace, track: np.ndarray) -> tuple[dict, list[str]]:
    """From actors.csv and trace.csv: no robot overlaps an actor, no actor overlaps a solid's disc or another
    actor or steps faster than its max_speed; and the safety figures (measured at every time unit from 1)."""
    actors = world["actors"]
    r = world["robot_radius"]
    agents = int(trace.agent.max()) + 1
    steps = int(trace.t.max())
    bad = []
    if track.shape[0] != steps + 1:
        return {}, [f"actors.csv: {track.shape[0]} time units, trace.csv has {steps + 1}"]
    X, Y = trace.x.reshape(steps + 1, agents), trace.y.reshape(steps + 1, agents)
    radii = np.array([a["radius"] for a in actors])
    tol = 1e-9
    # clearance[t, robot, actor]
    clear = np.hypot(X[:, :, None] - track[None, :, :, 0].transpose(1, 0, 2), Y[:, :, None] - track[None, :, :, 1].transpose(1, 0, 2))
    clear = clear - radii[None, None, :] - r
    if (clear < -tol).any():
        t, a, k = np.argwhere(clear < -tol)[0]
        bad.append(f"actors: robot {a} overlaps {actors[k]['name']} at t = {t} (clearance {clear[t, a, k]:.3g})")
    step = np.hypot(*np.diff(track, axis=0).transpose(2, 0, 1))
    for k, a in enumerate(actors):
        if step.size and step[:, k].max() > a["max_speed"] + 1e-9:
            bad.append(f"actors: {a['name']} moved {step[:, k].max():.4g} units in a time unit, above its max_speed {a['max_speed']}")
    for j in range(len(actors)):
        for k in range(j):
            d = np.hypot(*(track[:, j] - track[:, k]).T) - radii[j] - radii[k]
            if (d < -tol).any():
                bad.append(f"actors: {actors[j]['name']} and {actors[k]['name']} overlap at t = {int(np.argmax(d < -tol))}")
    for o in world["obstacles"]:
        d = np.hypot(track[..., 0] - o["x"], track[..., 1] - o["y"]) - o["r"] - radii[None, :]
        if (d < -tol).any():
            bad.append(f"actors: an actor overlaps the obstacle at ({o['x']}, {o['y']})")
    later = clear[1:]
    mpu = world.get("metres_per_unit", 0.34)
    least = later.min(axis=2) if later.size else np.zeros((0, agents))
    figures = {
        "contacts": int((later <= CONTACT).sum()),
        "min_clearance": float(later.min()) if later.size else None,
        "time_intimate": int((least <= INTIMATE_M / mpu).sum()),
        "time_personal": int((least <= PERSONAL_M / mpu).sum()),
    }
    return figures, bad


def check_clutter_overlap(world: dict, trace: Trace) -> list[str]:
    """No robot overlaps a piece of clutter while it is present."""
    r = world["robot_radius"]
    bad = []
    for c in world.get("clutter", []):
        a, rm = int(c["appear"]), c["remove"]
        when = (trace.t >= a) & (trace.t < (rm if rm is not None else np.iinfo(np.int64).max))
        d = np.hypot(trace.x[when] - c["x"], trace.y[when] - c["y"]) - c["r"] - r
        if (d < -1e-9).any():
            bad.append(f"clutter: a robot overlaps the {c['kind']} at ({c['x']}, {c['y']}) while it is there")
    return bad


def compare_household(summary: dict, world: dict, trace: Trace, rec: dict, d: Path) -> list[str]:
    """The household's checks: actors replayed from actors.csv, clutter never overlapped, completion with
    clutter and occluded_at_end."""
    bad = []
    if world.get("actors"):
        track = load_actors(d, world)
        assert track is not None
        mine, problems = recompute_actors(world, trace, track)
        bad += problems
        got = summary.get("actors")
        if got is None:
            bad.append("actors: summary.json has none, but world.json lists actors")
        else:
            for k, v in mine.items():
                same = got.get(k) == v if not isinstance(v, float) else math.isclose(got.get(k) or float("nan"), v, rel_tol=1e-9, abs_tol=1e-12)
                if not same:
                    bad.append(f"actors.{k}: summary.json says {got.get(k)!r}, actors.csv gives {v!r}")
    if world.get("clutter"):
        bad += check_clutter_overlap(world, trace)
    return bad


def verify_run_dir(d: Path) -> tuple[dict, list[str]]:
    """Recompute the run directory's figures and say where its files disagree with them."""
    rd = load_run_dir(d)
    rec = recompute(rd.world, rd.trace, rd.state_names)
    if rd.world.get("clutter") or "occluded_at_end" in rd.summary:
        done = recompute_completion(rd.world, rec)
        rec["time_to_clean"], rec["completed"] = done["time_to_clean"], done["completed"]
        rec["occluded_at_end"] = done["occluded_at_end"]
    bad = compare(rd.summary, rec, rd.world["max_speed"]) + compare_regions(rd.summary, rd.world, rd.trace, rec)
    bad += check_impacts(rd.summary, rd.world)
    bad += compare_household(rd.summary, rd.world, rd.trace, rec, Path(d))
    rec["household"] = bool(rd.world.get("actors") or rd.world.get("clutter"))
    if "occluded_at_end" in rec and rd.summary.get("occluded_at_end") != rec["occluded_at_end"]:
        bad.append(f"occluded_at_end: summary.json says {rd.summary.get('occluded_at_end')!r}, the trace gives {rec['occluded_at_end']!r}")
    if (Path(d) / "cleaning.json").exists():
        bad += compare_cleaning(load_cleaning(d), rec)
    return rec, bad
