"""What ships inside the package: behavior files and example experiments, found by name.

Everything here is package data read through :mod:`importlib.resources`, so an installed wheel, a
``pip install .`` and a Ray worker on another machine all find the same files; nothing reaches into a
checkout. The repository's top-level ``behaviors/`` and ``experiments/`` are links to these folders, so
the files that ship are the files in the repository.

>>> sorted(bundled_behaviors())[:2]
['mop_floor', 'priority_vacuum']
>>> resolve_behavior("vacuum").name
'vacuum'
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from importlib.resources import files
from importlib.resources.abc import Traversable
from pathlib import Path

from cleansweep._core import BehaviorError, CleansweepError
from cleansweep.registry import suggest_name

BEHAVIOR_SUFFIX = ".sweep"
EXPERIMENT_SUFFIX = ".toml"
WORLD_SUFFIX = ".toml"
DEFAULT_BEHAVIOR_NAME = "vacuum"
# in a world with walls (a world file), the paper's task with AuRA's planner handing move-to-goal waypoints
DEFAULT_WORLD_BEHAVIOR_NAME = "vacuum_planned"


@dataclass(frozen=True)
class Source:
    """A behavior or experiment text and where it came from.

    ``name`` is the bundled name (``None`` for a user's file); ``path`` is what diagnostics print.
    """

    name: str | None
    path: str
    text: str


def _folder(kind: str) -> Traversable:
    return files("cleansweep") / kind


@functools.cache
def _bundled(kind: str, suffix: str) -> dict[str, Traversable]:
    found = {e.name[: -len(suffix)]: e for e in _folder(kind).iterdir() if e.is_file() and e.name.endswith(suffix)}
    return dict(sorted(found.items()))


def bundled_behaviors() -> dict[str, Traversable]:
    """Every bundled behavior file by name (``vacuum``, ``mop_floor``, ...), in name order."""
    return _bundled("behaviors", BEHAVIOR_SUFFIX)


def bundled_worlds() -> dict[str, Traversable]:
    """Every bundled world file by name (``flat``, ``dining_room``, ...), in name order."""
    return _bundled("worlds", WORLD_SUFFIX)


def bundled_experiments() -> dict[str, Traversable]:
    """Every bundled example experiment by name (``paper_gains``, ...), in name order."""
    return _bundled("experiments", EXPERIMENT_SUFFIX)


def first_line(text: str) -> str:
    """The first sentence of a file's opening comment: what `cleansweep behaviors` prints."""
    lines = []
    for line in text.splitlines():
        s = line.strip()
        if not s.startswith("#"):
            break
        lines.append(s.lstrip("#").strip())
    para = " ".join(lines)
    for stop in (". ", ": "):
        cut = para.find(stop)
        if 0 < cut <= 140:
            return para[:cut]
    if len(para) <= 140:
        return para.rstrip(".")
    return para[:140].rsplit(" ", 1)[0] + " ..."


def not_utf8(path: Path | str, e: UnicodeDecodeError) -> str:
    """Where a file stops being UTF-8, as `path:line:column`, and the byte found there."""
    data = bytes(e.object)
    before = data[: e.start]
    line = before.count(b"\n") + 1
    column = len(before[before.rfind(b"\n") + 1 :].decode("utf-8", "replace")) + 1
    return f"{path}:{line}:{column}: not UTF-8 text (the byte 0x{data[e.start]:02x}); save the file as UTF-8"


def read_text_file(path: Path, what: str) -> str:
    try:
        # utf-8-sig: a byte-order mark that an editor put at the start is no part of the text
        return path.read_text(encoding="utf-8-sig")
    except IsADirectoryError:
        raise BehaviorError(f"{path}: is a directory, not a {what} file") from None
    except UnicodeDecodeError as e:
        raise BehaviorError(not_utf8(path, e)) from None
    except OSError as e:
        raise BehaviorError(f"{path}: cannot read: {e.strerror}") from None


def _as_name(spec: str, suffix: str) -> str | None:
    """`spec` as a bundled name, when it could be one (no folder, optional suffix)."""
    if "/" in spec or "\\" in spec or not spec:
        return None
    return spec[: -len(suffix)] if spec.endswith(suffix) else spec


def _resolve(spec: str | Path, kind: str, suffix: str, table: dict[str, Traversable], base: Path | None) -> Source:
    if isinstance(spec, str) and not spec.strip():
        raise NotFound(f"no {kind[:-1]} given (an empty name); bundled: {', '.join(table)}", spec, "", list(table))
    p = Path(spec)
    if not p.is_absolute() and base is not None:
        p = base / p
    if p.exists():
        return Source(None, str(spec) if base is None else str(p), read_text_file(p, kind[:-1]))
    name = _as_name(str(spec), suffix)
    if name is not None and name in table:
        entry = table[name]
        return Source(name, str(entry), entry.read_text(encoding="utf-8"))
    names = list(table)
    hint = suggest_name(name, names) if name is not None else ""
    raise NotFound(f"{spec}: no such {kind[:-1]} file, and no bundled {kind[:-1]} of that name{hint}; bundled: {', '.join(names)}", str(p), hint, names)


class NotFound(BehaviorError):
    """A behavior or experiment named by the user is neither a file nor bundled.

    ``looked_for`` is the path tried, ``hint`` the "did you mean" (or ""), ``bundled`` the names there are.
    """

    def __init__(self, message: str, looked_for: str, hint: str, bundled: list[str]):
        super().__init__(message)
        self.looked_for = looked_for
        self.hint = hint
        self.bundled = bundled


def resolve_behavior(spec: str | Path, base: Path | None = None) -> Source:
    """A behavior by path (relative to ``base`` when given) or by bundled name.

    A path that exists wins; otherwise a name without folders (``mop_floor`` or ``mop_floor.sweep``) is
    looked up among the bundled behaviors. Anything else raises :class:`NotFound` listing the bundled ones
    with a "did you mean".
    """
    return _resolve(spec, "behaviors", BEHAVIOR_SUFFIX, bundled_behaviors(), base)


def resolve_experiment(spec: str | Path) -> Source:
    """An experiment file by path, or a bundled example by name (``paper_gains``)."""
    try:
        return _resolve(spec, "experiments", EXPERIMENT_SUFFIX, bundled_experiments(), None)
    except NotFound as e:
        raise ExperimentNotFound(str(e)) from None


class ExperimentNotFound(CleansweepError):
    """An experiment file that is neither on disk nor bundled."""


def default_behavior() -> Source:
    """The paper's task, ``behaviors/vacuum.sweep``: what `cleansweep run` runs unless told otherwise."""
    return resolve_behavior(DEFAULT_BEHAVIOR_NAME)
