"""World files (WORLDS.md): rooms with thick walls, solid circles, boxes and polygons, regions and starts.

>>> import cleansweep
>>> w = cleansweep.parse_world("format = 1\\nwidth = 12\\nheight = 8\\n[[wall]]\\npoints = [[6, 0], [6, 3]]\\n")
>>> w.describe()["walls"]
1

Errors come as :class:`WorldFileError`, whose ``diagnostics`` are structured records (code, message, path,
line, column, hint) and whose text is the rendered, compiler-style report of all of them.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cleansweep import _core
from cleansweep._core import ConfigError, WorldError
from cleansweep.bundled import not_utf8
from cleansweep.language import Diagnostic, _records


class WorldFileError(WorldError):
    """A world file with errors: ``diagnostics`` holds them all, ``rendered`` their report."""

    def __init__(self, rendered: str, diagnostics: list[Diagnostic]):
        super().__init__(rendered.rstrip("\n"))
        self.rendered = rendered
        self.diagnostics = diagnostics


@dataclass(frozen=True)
class World:
    """A world read from a world file, ready to run in (``cleansweep.run(world=...)``)."""

    raw: Any  # _core.World
    path: str
    #: the world file's text, for a world imported from a map (what ``cleansweep world import`` writes)
    text: str | None = None
    #: for a world imported from a map, what the map held that the world leaves out, and why (warnings, each
    #: ``path:line:column: warning: message``; also in ``text``'s header)
    notes: tuple[str, ...] = ()

    def describe(self) -> dict:
        """Its size, counts of walls, circles and polygons, its regions and starts, its units."""
        return json.loads(self.raw.describe())


def parse_world(text: str, path: str = "<string>") -> World:
    """Read world-file text (raises WorldFileError with every problem)."""
    raw, recs, rendered = _core.compile_world(text, path)
    if raw is None:
        raise WorldFileError(rendered, _records(recs))
    return World(raw, path)


def check_world(text: str, path: str = "<string>") -> list[Diagnostic]:
    """Every problem in world-file text (an empty list when it is sound)."""
    _, recs, _ = _core.compile_world(text, path)
    return _records(recs)


#: what each map format's file names end with
MAP_KINDS = {".yaml": "ros", ".yml": "ros", ".json": "houseexpo", ".png": "image", ".pgm": "image", ".ppm": "image", ".pnm": "image"}


def import_map(path: str | Path, *, resolution: float | None = None, metres_per_unit: float = 0.34, threshold: float = 0.5, despeckle: float = 0.0) -> World:
    """Read a map people already have into a world (WORLDS.md): a ROS ``map.yaml`` (with its PGM or PNG),
    a HouseExpo ``.json`` plan, or a plain image (``.png``, ``.pgm``) whose ``resolution`` (metres per pixel)
    is given (dark is solid: occupancy ``1 - brightness`` at or above ``threshold``). ``metres_per_unit``
    converts metres to the engine's units (0.34: a robot vacuum's diameter). ``despeckle`` (square metres,
    for a grid or an image): the specks of solid inside the floor of at most this area become floor (the noise
    a scan leaves; a table's or chair's legs can look the same). The result's ``text`` is the same world as a
    world file."""
    p = Path(path)
    kind = MAP_KINDS.get(p.suffix.lower())
    if kind is None:
        raise WorldError(f"{p}: not a map format cleansweep reads (a ROS map.yaml, a HouseExpo .json, or a .png/.pgm image)")
    if kind == "image" and resolution is None:
        raise ConfigError(
            f"{p}: a plain image needs its scale: give resolution (metres per pixel), e.g. `cleansweep world import {p} --resolution 0.05 --out {p.stem}.toml`"
        )
    if p.is_dir():
        raise WorldError(f"{p}: is a directory, not a map")
    raw, text, recs, rendered, notes = _core.import_map(
        kind, str(p), float(metres_per_unit), None if resolution is None else float(resolution), float(threshold), float(despeckle)
    )
    if raw is None:
        raise WorldFileError(rendered, _records(recs))
    return World(raw, str(p), text, tuple(notes))


def _is_world_json(p: Path) -> bool:
    """Whether a .json file is a run directory's world.json (a room with its size and circles) rather than a
    HouseExpo plan (whose importer reports whatever else is wrong with it)."""
    try:
        doc = json.loads(p.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):
        return False
    return isinstance(doc, dict) and "verts" not in doc and "width" in doc and "obstacles" in doc


def world_from_json(path: str | Path) -> World:
    """A run directory's ``world.json`` as a world: the same geometry, regions and scale, colliding exactly as the
    recorded run did. Starts are drawn from each run's seed, so the same seed and behavior repeat a run in a world
    that gave no starts."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as e:
        raise WorldError(f"{p}: cannot read: {e}") from None
    raw, recs, rendered = _core.world_from_json(text, str(p))
    if raw is None:
        raise WorldFileError(rendered, _records(recs))
    return World(raw, str(p))


def load_world(path: str | Path, *, resolution: float | None = None) -> World:
    """Read a world file from disk, a bundled world by name (``flat``, ``dining_room``, ...), a run directory (or its
    ``world.json``), or a map (``map.yaml``, a HouseExpo ``.json``; an image with its ``resolution``): see
    :func:`import_map`."""
    from cleansweep.bundled import bundled_worlds
    from cleansweep.registry import suggest_name

    if isinstance(path, str) and not path.strip():
        raise ConfigError(f"no world given (an empty name; worlds: paper, {', '.join(bundled_worlds())}, or a world file's path)")
    p = Path(path)
    if not p.exists():
        names = bundled_worlds()
        name = str(path).removesuffix(".toml")
        if name in names:
            return parse_world(names[name].read_text(encoding="utf-8"), str(names[name]))
        if "/" not in str(path) and not str(path).endswith(".toml"):
            raise ConfigError(f"unknown world `{path}`{suggest_name(name, ['paper', *names])} (worlds: paper, {', '.join(names)}, or a world file's path)")
        raise WorldError(f"{p}: no such world file (a world is `paper`, a bundled world's name or a world file's path)")
    if p.is_dir():
        if (p / "world.json").is_file():
            return world_from_json(p / "world.json")
        raise WorldError(f"{p}: is a directory, not a world file (nor a run directory with a world.json)")
    if p.suffix.lower() == ".json" and _is_world_json(p):
        return world_from_json(p)
    if p.suffix.lower() in MAP_KINDS:
        return import_map(p, resolution=resolution)
    try:
        text = p.read_text(encoding="utf-8-sig")  # a byte-order mark is no part of the text
    except UnicodeDecodeError as e:
        raise WorldError(not_utf8(p, e)) from None
    except OSError as e:
        raise WorldError(f"{p}: cannot read: {e.strerror}") from None
    return parse_world(text, str(p))
