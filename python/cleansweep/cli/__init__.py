"""The ``cleansweep`` command line: one module per command, the shared helpers in :mod:`.common`.

Every command has ``--help``. Bad input gets one line on stderr saying what is wrong and exit status 2;
nothing already on disk is replaced without ``--force``. A new command is a new module here with
``add_parser(subparsers)`` and ``main(args)``, listed in ``COMMANDS``.
"""

from __future__ import annotations

import argparse
import sys

from cleansweep._core import CleansweepError
from cleansweep.cli import (
    behaviors,
    check,
    compare,
    figure,
    fmt,
    household_report,
    params,
    report,
    reproduce,
    run,
    schemas,
    show,
    sweep,
    verify,
    view,
    world,
    worlds,
)
from cleansweep.cli.common import PROG, MissingExtra, UsageError, fail

# the order `cleansweep --help` lists them in
COMMANDS = (run, behaviors, check, show, fmt, worlds, world, schemas, params, sweep, report, compare, reproduce, household_report, view, verify, figure)


def build_parser() -> argparse.ArgumentParser:
    from cleansweep import __version__

    p = argparse.ArgumentParser(
        prog=PROG,
        description="Behavior-based vacuuming robots after MacKenzie & Balch, 'Making a Clean Sweep' (1993).",
    )
    p.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for command in COMMANDS:
        command.add_parser(sub)
    return p


class Terminated(KeyboardInterrupt):
    """SIGTERM (a polite kill, a batch scheduler's time limit), which stops a command as Ctrl-C does: the
    engine's runs stop at once and an unfinished run directory is removed."""


def _terminated(signum: int, frame: object) -> None:
    raise Terminated


def main(argv: list[str] | None = None) -> int:
    import signal
    import threading

    # a polite kill stops a command as Ctrl-C does, while the command runs (then the caller's handler again)
    own = threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    if own:
        signal.signal(signal.SIGTERM, _terminated)
    try:
        return _main(argv)
    finally:
        if own:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _main(argv: list[str] | None) -> int:
    parser = build_parser()
    a = parser.parse_args(argv)
    try:
        return int(a.func(a))
    except UsageError as e:
        return fail(str(e))
    except MissingExtra as e:
        return fail(str(e), code=1)
    except CleansweepError as e:
        from cleansweep.language import BehaviorFileError

        if isinstance(e, BehaviorFileError):
            # the compiler-style report of every problem, then the one-line summary
            sys.stderr.write(e.rendered)
            n = len([d for d in e.diagnostics if d.severity == "error"])
            return fail(f"the behavior has {n} error{'s' if n != 1 else ''}")
        return fail(str(e))
    except Terminated:
        print(f"{PROG}: terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


__all__ = ["COMMANDS", "build_parser", "main"]
