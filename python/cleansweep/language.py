"""The behavior language from Python: load, check and format `.sweep` files.

>>> from cleansweep.language import parse_behavior
>>> b = parse_behavior("b2 = noise(persistence: 10)\\nmain = [@sum 0.5*b2, vacuum_dirt()]\\n")
>>> b.states()
['main']

Errors come as :class:`BehaviorFileError`, whose ``diagnostics`` are structured records (code, message,
path, line, column, hint) and whose text is the rendered, compiler-style report of all of them.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from cleansweep import _core
from cleansweep._core import Behavior, BehaviorError
from cleansweep.bundled import read_text_file, resolve_behavior


@dataclass(frozen=True)
class Diagnostic:
    code: str
    severity: str
    message: str
    path: str
    line: int
    column: int
    end_line: int
    end_column: int
    label: str | None
    hint: str | None

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}: {self.severity}[{self.code}]: {self.message}"


class BehaviorFileError(BehaviorError):
    """A behavior file with errors: ``diagnostics`` holds them all, ``rendered`` their report."""

    def __init__(self, rendered: str, diagnostics: list[Diagnostic]):
        super().__init__(rendered.rstrip("\n"))
        self.rendered = rendered
        self.diagnostics = diagnostics


def _records(js: str) -> list[Diagnostic]:
    return [Diagnostic(**r) for r in json.loads(js)]


def check_behavior(text: str, path: str = "<string>") -> list[Diagnostic]:
    """Every problem in ``text`` (an empty list when it is sound)."""
    _, recs, _, _ = _core.compile_behavior(text, path)
    return _records(recs)


def parse_behavior(text: str, path: str = "<string>") -> Behavior:
    """Compile behavior text into a runnable :class:`cleansweep.Behavior` (raises BehaviorFileError)."""
    behavior, recs, rendered, _root = _core.compile_behavior(text, path)
    if behavior is None:
        raise BehaviorFileError(rendered, _records(recs))
    return behavior


def read_text(path: str | Path) -> str:
    """A user's behavior file, read as UTF-8 (a clear BehaviorError when it cannot be)."""
    p = Path(path)
    if not p.exists():
        raise BehaviorError(f"{p}: no such behavior file")
    return read_text_file(p, "behavior")


def load_behavior(spec: str | Path, overrides: Mapping[str, float] | None = None) -> Behavior:
    """Compile a behavior file, or a bundled behavior by name (``"mop_floor"``), with parameter overrides.

    ``overrides`` maps override paths (``"b1.gain"``, ``"A_f.b2.gain"``; see :func:`override_paths`) or the
    vacuuming task's parameter names, which are aliases of paths (``"avoid.gain"`` is ``"b1.gain"``), to
    values; each is checked like a written value. Raises BehaviorFileError with every diagnostic, or a
    BehaviorError naming the bundled behaviors when ``spec`` is neither a file nor a bundled name, or an
    override that matches nothing (with a "did you mean").
    """
    src = resolve_behavior(spec)
    if not overrides:
        return parse_behavior(src.text, src.path)
    paths = override_list(overrides)
    behavior, recs, rendered, _root, unused = _core.compile_behavior_with(src.text, src.path, paths)
    if behavior is None:  # the file's own errors (and an override's bad value) first
        raise BehaviorFileError(rendered, _records(recs))
    if unused:
        from cleansweep.registry import suggest_name, task_parameters

        offered = _core.override_paths(src.text)
        names = offered + [p["name"] for p in task_parameters() if p["path"] in offered]
        wrong = next(k for k in overrides if dict(_alias_map()).get(k, k) == unused[0])
        raise BehaviorError(
            f"{src.name or src.path}: the override `{wrong}` matches nothing{suggest_name(wrong, names)} "
            "(paths are STATEMENT.param or ASSEMBLAGE.MEMBER.gain; `cleansweep show BEHAVIOR --paths` lists them)"
        )
    return behavior


def _alias_map() -> dict[str, str | None]:
    from cleansweep.registry import task_parameters

    return {p["name"]: p["path"] for p in task_parameters()}


def override_list(overrides: Mapping[str, float]) -> list[tuple[str, float]]:
    """Overrides as (path, value) pairs, the task's parameter names replaced by the paths they alias."""
    aliases = _alias_map()
    out = []
    for k, v in overrides.items():
        path = aliases.get(k, k)
        if path is None:
            raise BehaviorError(
                f"`{k}` switches a transition of the built-in vacuuming task; it has no path in a behavior file (leave out the behavior to use it)"
            )
        try:
            out.append((path, float(v)))
        except (TypeError, ValueError):
            raise BehaviorError(f"the override `{k}` must be a number, got {v!r}") from None
    return out


def override_paths(spec: str | Path) -> list[str]:
    """Every override path a behavior offers (`STATEMENT.param`, `ASSEMBLAGE.MEMBER.gain`)."""
    return _core.override_paths(resolve_behavior(spec).text)


def format_behavior(text: str, path: str = "<string>") -> str:
    """The canonical layout of ``text`` (raises BehaviorFileError on syntax errors)."""
    out, recs, rendered = _core.format_behavior(text, path)
    if out is None:
        raise BehaviorFileError(rendered, _records(recs))
    return out


def diagnostic_codes() -> list[tuple[str, str]]:
    """Every diagnostic code with its meaning."""
    return _core.diagnostic_codes()
