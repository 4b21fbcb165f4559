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


def load_behavior(spec: str | Path) -> Behavior:
    """Compile a behavior file, or a bundled behavior by name (``"mop_floor"``).

    Raises BehaviorFileError with every diagnostic, or a BehaviorError naming the bundled behaviors
    when ``spec`` is neither a file nor a bundled name.
    """
    src = resolve_behavior(spec)
    return parse_behavior(src.text, src.path)


def format_behavior(text: str, path: str = "<string>") -> str:
    """The canonical layout of ``text`` (raises BehaviorFileError on syntax errors)."""
    out, recs, rendered = _core.format_behavior(text, path)
    if out is None:
        raise BehaviorFileError(rendered, _records(recs))
    return out


def diagnostic_codes() -> list[tuple[str, str]]:
    """Every diagnostic code with its meaning."""
    return _core.diagnostic_codes()
