"""Experiment files: a TOML description of a grid (and optionally a random search) of runs.

```toml
[experiment]
name = "paper gains"
seeds = 30              # seeds 0..29 (seed_start shifts them)
max_steps = 100000

[grid]
behavior = ["vacuum", "my_vacuum.sweep"]   # bundled names, or files relative to this file
world = ["paper", "flat", "my_house.toml"]   # the paper's room, bundled worlds, world files
agents = [1, 3]

[grid.comm]             # the message medium, each a list (optional)
loss = [0.0, 0.2]

[grid.overrides]        # behavior parameters by path (see `cleansweep sweep --paths FILE`)
"A_f.b2.gain" = [0.5, 1.0]

[search]                # optional: a random search over ranges, on top of the grid
trials = 40
seed = 1
[search.params]
"b1.gain" = [0.2, 2.0]          # uniform in the range
"b2.persistence" = [5, 150]     # whole numbers when both ends are
```

Every combination of the grid's lists (times every search trial) is a *combination*; with every seed it is
the experiment. Errors name the file, the line and what is wrong, before anything runs (tomllib parses; key
lines are found in the text, since TOML parsers do not keep positions).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import random
import re
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import NoReturn

from cleansweep._core import CleansweepError
from cleansweep.api import LIMITS, MAX_AGENTS, MAX_STEPS, WORLDS


class ExperimentError(CleansweepError):
    """An experiment file is malformed."""


COMM_KEYS: tuple[str, ...] = tuple(LIMITS["comm_keys"])


@dataclass
class Combination:
    behavior: str  # path to the behavior file
    behavior_text: str
    world: str
    agents: int
    comm: dict = field(default_factory=dict)
    overrides: dict = field(default_factory=dict)
    max_steps: int = 100_000
    # a world file's text ("" for the paper's room): the run reads the world from it, so a cluster's
    # workers need no copy of the file
    world_text: str = ""
    # time units of running on a full charge (None: no battery)
    battery: float | None = None

    def settings(self) -> dict:
        """What defines the combination (its id is a hash of this)."""
        return {
            "behavior": self.behavior,
            "behavior_sha": hashlib.sha256(self.behavior_text.encode()).hexdigest()[:16],
            "world": self.world,
            "agents": self.agents,
            "comm": dict(sorted(self.comm.items())),
            "overrides": dict(sorted(self.overrides.items())),
            "max_steps": self.max_steps,
            # only for world files, so that the ids of paper-room combinations stay what they were
            **({"world_sha": hashlib.sha256(self.world_text.encode()).hexdigest()[:16]} if self.world_text else {}),
            # only with a battery, likewise
            **({"battery": self.battery} if self.battery is not None else {}),
        }

    @property
    def id(self) -> str:
        return hashlib.sha256(json.dumps(self.settings(), sort_keys=True).encode()).hexdigest()[:16]


@dataclass
class Experiment:
    path: Path
    text: str
    name: str
    seeds: list[int]
    combos: list[Combination]
    #: what the maps among its worlds held that their worlds leave out (warnings, ``path:line:column: warning: ...``)
    notes: list[str] = field(default_factory=list)

    @property
    def sha(self) -> str:
        payload = {"seeds": self.seeds, "combos": [c.settings() for c in self.combos]}
        return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()

    def jobs(self) -> Iterator[tuple[Combination, int]]:
        """Every run, combination by combination, seed by seed: made as they are asked for (a grid of a
        hundred combinations and a million seeds is a hundred million runs)."""
        return ((c, s) for c in self.combos for s in self.seeds)

    def count(self) -> int:
        """How many runs the experiment has."""
        return len(self.combos) * len(self.seeds)


def _line_of(text: str, key: str, table: str | None = None) -> int:
    """The 1-based line where `key` is assigned (inside `[table]` if given); 1 if not found."""
    lines = text.splitlines()
    current = None
    pat = re.compile(r'^\s*("?)' + re.escape(key) + r"\1\s*=")
    for i, line in enumerate(lines, start=1):
        m = re.match(r"^\s*\[([^\]]+)\]", line)
        if m:
            current = m.group(1).strip()
            continue
        if pat.match(line) and (table is None or current == table):
            return i
    return 1


def load(path: str | Path) -> Experiment:
    """An experiment file, or a bundled example by name (``paper_gains``)."""
    from cleansweep.bundled import resolve_experiment

    try:
        src = resolve_experiment(path)
    except CleansweepError as e:
        raise ExperimentError(str(e)) from None
    return parse(src.text, Path(src.path))


class _Refused(Exception):
    """A check that cannot go on (a world file's), said by its message."""


def _refuse(msg: str) -> NoReturn:
    raise _Refused(msg)


def parse(text: str, path: Path = Path("<experiment>")) -> Experiment:
    """The experiment in `text`; every mistake in it is reported at once, each with its line."""
    errors: list[tuple[int, str]] = []

    def fail(msg: str, key: str | None = None, table: str | None = None, line: int | None = None) -> None:
        ln = line if line is not None else (_line_of(text, key, table) if key else 1)
        errors.append((ln, f"{path}:{ln}: {msg}"))

    text = text.removeprefix("\ufeff")  # a byte-order mark is no part of the text
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"line (\d+)", str(e))
        raise ExperimentError(f"{path}:{int(m.group(1)) if m else 1}: not valid TOML: {e}") from None
    except RecursionError:
        raise ExperimentError(f"{path}: not valid TOML: arrays or tables nested too deep to read") from None
    known_top = {"experiment", "grid", "search"}
    for k in doc:
        if k not in known_top:
            fail(f"unknown table or key `{k}` (an experiment has [experiment], [grid] and optionally [search])", key=k, line=_table_line(text, k))
    exp = doc.get("experiment", {})
    for k in exp:
        if k not in ("name", "seeds", "seed_start", "max_steps"):
            fail(f"unknown key `{k}` in [experiment] (known: name, seeds, seed_start, max_steps)", k, "experiment")
    name = exp.get("name", path.stem)
    seeds = exp.get("seeds", 30)
    start = exp.get("seed_start", 0)
    max_steps = exp.get("max_steps", 100_000)
    for key, v, lo, hi in (("seeds", seeds, 1, 1_000_000), ("seed_start", start, 0, 2**63), ("max_steps", max_steps, 1, MAX_STEPS)):
        if not isinstance(v, int) or isinstance(v, bool) or not lo <= v <= hi:
            fail(f"`{key}` must be a whole number in {lo}..={hi}, got {v!r}", key, "experiment")
    grid = doc.get("grid", {})
    for k in grid:
        if k not in ("behavior", "world", "agents", "battery", "comm", "overrides"):
            fail(f"unknown key `{k}` in [grid] (known: behavior, world, agents, battery, comm, overrides)", k, "grid")

    def as_list(key, default, table="grid", src=grid):
        v = src.get(key, default)
        return v if isinstance(v, list) else [v]

    from cleansweep.bundled import DEFAULT_BEHAVIOR_NAME, NotFound, resolve_behavior

    behaviors = as_list("behavior", [DEFAULT_BEHAVIOR_NAME])
    texts = {}
    for b in behaviors:
        if not isinstance(b, str):
            fail(f"`behavior` entries must be bundled names or file paths, got {b!r}", "behavior", "grid")
            continue
        try:
            texts[b] = resolve_behavior(b, base=path.parent).text
        except NotFound as e:
            fail(
                f"behavior file `{b}` not found (looked for {e.looked_for}), nor a bundled behavior{e.hint} (bundled: {', '.join(e.bundled)})",
                "behavior",
                "grid",
            )
        except CleansweepError as e:
            fail(f"behavior `{b}`: {e}", "behavior", "grid")
    worlds = as_list("world", ["paper"])
    world_texts: dict[str, str] = {}
    notes: list[str] = []
    for w in worlds:
        if not isinstance(w, str):
            fail(f"`world` entries must be `paper`, bundled world names or world files' paths, got {w!r}", "world", "grid")
            continue
        if w in WORLDS:
            world_texts[w] = ""
            continue
        try:
            world_texts[w] = _world_text(w, path, _refuse, notes)
        except _Refused as e:
            fail(str(e), "world", "grid")
    agents = as_list("agents", [1])
    for a in agents:
        if not isinstance(a, int) or isinstance(a, bool) or not 1 <= a <= MAX_AGENTS:
            fail(f"`agents` must be whole numbers in 1..={MAX_AGENTS}, got {a!r}", "agents", "grid")
    batteries: list[float | None] = []
    for b in as_list("battery", ["none"]):
        if b == "none":
            batteries.append(None)
        elif isinstance(b, (int, float)) and not isinstance(b, bool) and 1 <= b <= 1e9:
            batteries.append(float(b))
        else:
            fail(f'`battery` entries must be "none" or time units of running on a full charge (1 or more), got {b!r}', "battery", "grid")
    comm = grid.get("comm", {})
    if not isinstance(comm, dict):
        fail("[grid.comm] must be a table of medium parameters", "comm", "grid")
        comm = {}
    for k, v in comm.items():
        if k not in COMM_KEYS:
            fail(f"unknown communication parameter `{k}` (the medium has {', '.join(COMM_KEYS)})", k, "grid.comm")
            continue
        for x in v if isinstance(v, list) else [v]:
            if not isinstance(x, (int, float)) or isinstance(x, bool):
                fail(f"`{k}` values must be numbers, got {x!r}", k, "grid.comm")
    overrides = grid.get("overrides", {})
    if not isinstance(overrides, dict):
        fail("[grid.overrides] must be a table of parameter paths", "overrides", "grid")
        overrides = {}
    search = doc.get("search")
    search_params = {}
    trials, sseed = 0, 1
    if search is not None:
        for k in search:
            if k not in ("trials", "seed", "params", "kind"):
                fail(f"unknown key `{k}` in [search] (known: kind, trials, seed, params)", k, "search")
        if search.get("kind", "random") != "random":
            fail(f"unknown search kind `{search.get('kind')}` (kinds: random)", "kind", "search")
        trials, sseed = search.get("trials", 20), search.get("seed", 1)
        if not isinstance(trials, int) or not 1 <= trials <= 100_000:
            fail(f"`trials` must be a whole number in 1..=100000, got {trials!r}", "trials", "search")
        search_params = search.get("params", {})
        if not isinstance(search_params, dict):
            fail("[search.params] must be a table of parameter paths and ranges", "params", "search")
            search_params = {}
        for k, r in search_params.items():
            if not (isinstance(r, list) and len(r) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in r) and r[0] <= r[1]):
                fail(f"search range for `{k}` must be [low, high] numbers, got {r!r}", k, "search.params")
    # every override path must exist in every behavior file
    from cleansweep import _core
    from cleansweep.registry import task_parameters

    for table, keys in (("grid.overrides", overrides), ("search.params", search_params)):
        for k, v in keys.items():
            if table == "grid.overrides":
                for x in v if isinstance(v, list) else [v]:
                    if not isinstance(x, (int, float)) or isinstance(x, bool):
                        fail(f"override `{k}` values must be numbers, got {x!r}", k, table)
            for b, t in texts.items():
                paths = _core.override_paths(t)
                # the vacuuming task's parameter names are aliases of paths (`avoid.gain` is `b1.gain`)
                paths += [p["name"] for p in task_parameters() if p["path"] in paths]
                if k not in paths:
                    from cleansweep.registry import suggest_name

                    hint = suggest_name(k, paths)
                    fail(f"override path `{k}` matches nothing in {b}{hint} (paths are STATEMENT.param or ASSEMBLAGE.MEMBER.gain)", k, table)
    if errors:
        # in the file's order, as a compiler lists them (the sort keeps a line's errors in the checks' order)
        said = [e for _, e in sorted(errors, key=lambda e: e[0])]
        count = f"\n{path}: {len(errors)} errors" if len(errors) > 1 else ""
        raise ExperimentError("\n".join(said) + count)
    # the grid
    ov_keys = list(overrides)
    ov_lists = [v if isinstance(v, list) else [v] for v in overrides.values()]
    cm_keys = list(comm)
    cm_lists = [v if isinstance(v, list) else [v] for v in comm.values()]
    rng = random.Random(sseed)
    samples: list[dict] = [{}]
    if search_params:
        samples = []
        for _ in range(trials):
            d = {}
            for k, (lo, hi) in search_params.items():
                d[k] = rng.randint(lo, hi) if isinstance(lo, int) and isinstance(hi, int) else round(rng.uniform(lo, hi), 4)
            samples.append(d)
    combos = []
    for b, w, a, bat, cm, ov, sm in itertools.product(
        behaviors, worlds, agents, batteries, itertools.product(*cm_lists), itertools.product(*ov_lists), samples
    ):
        overrides_all = dict(zip(ov_keys, ov))
        overrides_all.update(sm)
        combos.append(Combination(b, texts[b], w, a, dict(zip(cm_keys, cm)), overrides_all, max_steps, world_text=world_texts[w], battery=bat))
    ids = [c.id for c in combos]
    if len(set(ids)) != len(ids):
        raise ExperimentError(f"{path}:1: two combinations are identical (a value is listed twice)")
    return Experiment(path, text, name, list(range(start, start + seeds)), combos, notes)


def _world_text(w: str, experiment: Path, fail, notes: list[str]) -> str:
    """A world file's text, by bundled name or by path relative to the experiment file; checked. A map's import
    notes are added to ``notes``."""
    from cleansweep.bundled import bundled_worlds
    from cleansweep.worlds import MAP_KINDS, WorldFileError, load_world, parse_world

    p = Path(w) if Path(w).is_absolute() else experiment.parent / w
    if p.exists() and (p.is_dir() or p.suffix.lower() in MAP_KINDS):
        # a map or a run directory's world.json: its world as world-file text, which travels with each job
        try:
            loaded = load_world(p)
        except WorldFileError as e:
            d = e.diagnostics[0]
            fail(f"world `{w}` has {len(e.diagnostics)} error(s), the first {d.path}:{d.line}:{d.column}: {d.code} {d.message}")
        except CleansweepError as e:
            fail(f"world `{w}`: {e}")
        notes.extend(loaded.notes)
        return loaded.text or loaded.raw.to_toml(f"The world of {p}.")
    if p.exists():
        from cleansweep.bundled import read_text_file

        try:
            text, where = read_text_file(p, "world"), str(p)
        except CleansweepError as e:
            fail(f"world `{w}`: {e}")
    elif w.removesuffix(".toml") in bundled_worlds():
        entry = bundled_worlds()[w.removesuffix(".toml")]
        text, where = entry.read_text(encoding="utf-8"), str(entry)
    else:
        from cleansweep.registry import suggest_name

        fail(
            f"unknown world `{w}`: no such world file (looked for {p}), nor a bundled world{suggest_name(w, ['paper', *bundled_worlds()])} (worlds: paper, {', '.join(bundled_worlds())})"
        )
    try:
        parse_world(text, where)
    except WorldFileError as e:
        d = e.diagnostics[0]
        fail(
            f"world `{w}` has {len(e.diagnostics)} error(s), the first {d.path}:{d.line}:{d.column}: {d.code} {d.message} (`cleansweep world check {where}` lists them)"
        )
    return text


def _table_line(text: str, name: str) -> int:
    for i, line in enumerate(text.splitlines(), start=1):
        if re.match(r"^\s*\[" + re.escape(name) + r"[\].]", line) or re.match(r"^\s*" + re.escape(name) + r"\s*=", line):
            return i
    return 1
