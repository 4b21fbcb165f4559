"""What every command shares: the error type, the one-line failure, argument converters, optional extras."""

from __future__ import annotations

import argparse
import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path

PROG = "cleansweep"


class UsageError(Exception):
    """The command line is wrong: one line on stderr and exit status 2."""


class MissingExtra(Exception):
    """A command needs an optional dependency that is not installed: one line and exit status 1."""


# the run API's keywords that are flags of `cleansweep run` under another spelling
FLAG_OF = {"agents": "--agents", "seed": "--seed", "max_steps": "--max-steps", "battery": "--battery"}


def as_flags(e: Exception) -> Exception:
    """The API's message about a keyword (`max_steps must be in ...`) as the command line's, naming the flag
    the user typed (`--max-steps must be in ...`); any other error as it is."""
    name, sep, rest = str(e).partition(" must ")
    if sep and name in FLAG_OF:
        return UsageError(f"{FLAG_OF[name]} must {rest}")
    return e


def fail(msg: str, code: int = 2) -> int:
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    return code


def require(command: str, extra: str, *modules: str) -> None:
    """Refuse `command` with the pip line to run when one of `modules` (an optional extra) is missing."""
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        raise MissingExtra(
            f"`cleansweep {command}` needs {', '.join(missing)}, which {'is' if len(missing) == 1 else 'are'} not installed: pip install 'cleansweep[{extra}]'"
        )


def warn(notes) -> None:
    """Warnings (each a line in the compiler style, such as what a map's import left out) on stderr."""
    for n in notes:
        sys.stderr.write(n + "\n")


def world_arg(world: str):
    """`--world`'s value for the API: the paper's room by name as it is; a world file or map read once here, so that
    what a map's import left out (`World.notes`) is said before the run."""
    from cleansweep.api import WORLDS
    from cleansweep.worlds import load_world

    if world in WORLDS:
        return world
    w = load_world(world)
    warn(w.notes)
    return w


def parse_set(items: list[str] | None, flag: str = "--set") -> dict[str, float]:
    """NAME=VALUE pairs (repeatable flags) as a dict of numbers."""
    out: dict[str, float] = {}
    for item in items or []:
        name, eq, value = item.partition("=")
        if not eq or not name:
            raise UsageError(f"{flag} expects NAME=VALUE, got `{item}`")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise UsageError(f"{flag} {name}: `{value}` is not a number") from None
    return out


def parse_starts(items: list[str] | None) -> list[tuple[float, float]] | None:
    """--start X,Y (once per agent) as a list of points."""
    if not items:
        return None
    out = []
    for item in items:
        try:
            x, y = (float(v) for v in item.split(","))
        except ValueError:
            raise UsageError(f"--start expects X,Y (two numbers), got `{item}`") from None
        out.append((x, y))
    return out


def nonneg_int(name: str) -> Callable[[str], int]:
    """An argparse type: a whole number >= 0, with the flag's name in the message."""

    def conv(v: str) -> int:
        try:
            n = int(v)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a whole number, got `{v}`") from None
        if n < 0:
            raise argparse.ArgumentTypeError(f"{name} must not be negative, got {n}")
        return n

    return conv


def positive_int(name: str) -> Callable[[str], int]:
    """An argparse type: a whole number >= 1, with the flag's name in the message."""
    whole = nonneg_int(name)

    def conv(v: str) -> int:
        n = whole(v)
        if n < 1:
            raise argparse.ArgumentTypeError(f"{name} must be at least 1, got {n}")
        return n

    return conv


def port_number(name: str) -> Callable[[str], int]:
    """An argparse type: a TCP port, 0 (a free one) to 65535."""
    whole = nonneg_int(name)

    def conv(v: str) -> int:
        n = whole(v)
        if n > 65535:
            raise argparse.ArgumentTypeError(f"{name} must be a port in 0..=65535 (0: a free one), got {n}")
        return n

    return conv


def out_file(path, force: bool, suffix: str | None = None) -> Path:
    """An output file's path as it will be written (``suffix`` added when it has none, as matplotlib adds
    one), refused when it is a folder, or exists and ``force`` is not given."""
    p = Path(path)
    if p.is_dir():
        raise UsageError(f"{p} is a folder; give a file's name (such as {p / ('NAME' + (suffix or ''))})")
    if suffix and not p.suffix:
        p = p.with_name(p.name + suffix)
        if p.is_dir():
            raise UsageError(f"{p} is a folder; give a file's name")
    if p.exists() and not force:
        raise UsageError(f"{p} already exists; pass --force to replace it, or choose another --out")
    return p


def write_replacing(path, text: str) -> None:
    """Replace a file's text atomically, keeping its permissions (a crash leaves the old or the new)."""
    import os
    import tempfile
    from pathlib import Path

    p = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", dir=p.parent or Path("."))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, p.stat().st_mode & 0o777)
        os.replace(tmp, p)
    except OSError as e:
        Path(tmp).unlink(missing_ok=True)
        raise UsageError(f"cannot write {p}: {e.strerror}") from None
